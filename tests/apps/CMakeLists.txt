# Tests that run the built `fast` and `fast-flow` commands (exit codes, one-line errors, outputs).
file(GLOB app_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${app_tests})
  get_filename_component(base ${src} NAME_WE)
  fast_test(apps_${base} SOURCES ${src} DEPENDS fast::core fast::mesh LABELS unit TIMEOUT 300)
  target_compile_definitions(apps_${base} PRIVATE FAST_BINARY="$<TARGET_FILE:fast>"
                             FAST_FLOW_BINARY="$<TARGET_FILE:fast-flow>" MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(apps_${base} fast fast-flow)
endforeach()
