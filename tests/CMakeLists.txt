# Tests mirror src/: tests/<module>/ holds one test file per source file of src/<module>/.
# Labels: `unit` (the whole set in a few minutes), `validation` (physics at coarse resolution).
foreach(module core mesh dynamics manikin flow aero report gui)
  if(TARGET fast_${module} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(NOT FAST_UNIT_ONLY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
