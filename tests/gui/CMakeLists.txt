# test_*.cpp: the API of `fast gui` in-process over HTTP (httplib::Client against a loopback port).
fast_test_folder(DEPENDS fast::gui fast::manikin fast::aero fast::mesh)
# The browser test: `fast gui` driven in Debian's chromium by playwright-core (gui/tests/browser.test.mjs;
# skips, exit 77, without chromium or gui/node_modules). Screenshots stay in the build folder.
find_program(FAST_NODE node)
if(NOT FAST_UNIT_ONLY AND FAST_NODE)
  add_test(NAME gui.browser
           COMMAND ${FAST_NODE} ${PROJECT_SOURCE_DIR}/gui/tests/browser.test.mjs --fast $<TARGET_FILE:fast>
                   --out ${CMAKE_CURRENT_BINARY_DIR}/browser
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(gui.browser PROPERTIES LABELS unit TIMEOUT 180 SKIP_RETURN_CODE 77)
elseif(NOT FAST_UNIT_ONLY)
  message(STATUS "node not found: the browser test of fast gui (gui.browser) is not registered")
endif()
