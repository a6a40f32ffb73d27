fast_glob_module(flow DEPENDS fast::core fast::mesh OpenMP::OpenMP_CXX PkgConfig::FFTW3 ${FFTW3_OMP_LIB}
                 PkgConfig::OPENBLAS PkgConfig::LAPACKE nlohmann_json::nlohmann_json MPI::MPI_CXX)
