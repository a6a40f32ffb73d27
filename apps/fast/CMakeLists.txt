# The `fast` command: main.cpp plus one file per top-level command in commands/.
file(GLOB FAST_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(fast main.cpp ${FAST_COMMAND_SOURCES})
target_include_directories(fast PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fast PRIVATE fast_options CLI11::CLI11 nlohmann_json::nlohmann_json)
foreach(module core mesh dynamics manikin flow aero report gui)
  if(TARGET fast_${module})
    target_link_libraries(fast PRIVATE fast::${module})
  endif()
endforeach()
# `fast gui` serves the front end from the source tree's gui/ unless --static-dir or $FAST_GUI_DIR says otherwise.
target_compile_definitions(fast PRIVATE FAST_GUI_SOURCE_DIR="${PROJECT_SOURCE_DIR}/gui")
