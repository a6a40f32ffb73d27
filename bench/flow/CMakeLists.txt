# One executable per bench_*.cpp (Google Benchmark or a plain timing program).
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${benches})
  get_filename_component(base ${src} NAME_WE)
  add_executable(${base} ${src})
  target_link_libraries(${base} PRIVATE fast_options fast::flow benchmark::benchmark)
endforeach()

# The validation cases of immersed bodies at their finer resolutions (hours of CPU on 2 cores; results in
# docs/validation/bodies.md and docs/validation/channel.md, which the scripts rewrite):
#   ninja -C <build> bench-validation-bodies     sphere Re 100/300, cylinder Re 100/3900
#   ninja -C <build> bench-validation-channel    channel Re_tau 180, Vreman and dynamic Vreman
# The scripts' environment variables (RES_<case>, CASES, THREADS, CHANNEL_FINE, ...) apply.
add_custom_target(bench-validation-bodies
  COMMAND bash scripts/validation/bodies.sh ${CMAKE_BINARY_DIR} /tmp/fast-bodies-validation
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DEPENDS fast-flow USES_TERMINAL VERBATIM)
add_custom_target(bench-validation-channel
  COMMAND bash scripts/validation/channel.sh ${CMAKE_BINARY_DIR} /tmp/fast-channel-validation
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DEPENDS fast-flow USES_TERMINAL VERBATIM)
