# fast-flow: the flow solver executable (a thin front end of fast::flow's run_flow_case).
add_executable(fast-flow main.cpp)
target_link_libraries(fast-flow PRIVATE fast_options fast::flow fast::core CLI11::CLI11 MPI::MPI_CXX)
