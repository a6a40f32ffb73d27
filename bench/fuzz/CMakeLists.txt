# Fuzz harnesses of the file readers (docs/reliability.md, "Fuzzing"). Each fuzz_<name>.cpp holds
# fast_fuzz_one() for one reader, built twice:
#   FAST_FUZZ=ON (clang):  fuzz_<name>, a libFuzzer executable (bench/fuzz/run.sh runs them);
#   with the tests:        fuzz_replay_<name>, which replays corpus/<name>/ (seeds, minimised corpus,
#                          crash reproducers) as the `unit` test fuzz_replay.<name>.

# fast_fuzz_harness(NAME DEPENDS libs...)
function(fast_fuzz_harness name)
  cmake_parse_arguments(H "" "" "DEPENDS" ${ARGN})
  set(common ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_common.cpp)
  if(FAST_FUZZ)
    add_executable(fuzz_${name} ${common} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_main.cpp)
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(fuzz_${name} PRIVATE fast_options ${H_DEPENDS})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
  if(FAST_BUILD_TESTS)
    add_executable(fuzz_replay_${name} ${common} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    target_include_directories(fuzz_replay_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(fuzz_replay_${name} PRIVATE fast_options ${H_DEPENDS})
    add_test(NAME fuzz_replay.${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
endfunction()

fast_fuzz_harness(csv DEPENDS fast::core)
fast_fuzz_harness(config DEPENDS fast::core)
fast_fuzz_harness(stl DEPENDS fast::mesh)
fast_fuzz_harness(obj DEPENDS fast::mesh)
fast_fuzz_harness(flow_case DEPENDS fast::flow)
fast_fuzz_harness(checkpoint DEPENDS fast::flow)
fast_fuzz_harness(aero_model DEPENDS fast::dynamics)
fast_fuzz_harness(pose DEPENDS fast::manikin)
fast_fuzz_harness(equipment DEPENDS fast::manikin)
fast_fuzz_harness(aero_configuration DEPENDS fast::aero)
fast_fuzz_harness(run_descriptor DEPENDS fast::aero)
fast_fuzz_harness(forces DEPENDS fast::aero)
fast_fuzz_harness(gui_api DEPENDS fast::gui)

# The seeds of the checkpoint harness (bench/fuzz/make_seeds.sh): checkpoints of its solver.
if(FAST_BUILD_TESTS)
  add_executable(fuzz_make_checkpoint_seeds make_checkpoint_seeds.cpp fuzz_checkpoint.cpp fuzz_common.cpp)
  target_include_directories(fuzz_make_checkpoint_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_make_checkpoint_seeds PRIVATE fast_options fast::flow)
endif()
