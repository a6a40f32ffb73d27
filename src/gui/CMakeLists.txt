# cpp-httplib from Debian (compiled library; its pkg-config flags select the matching ABI).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
fast_glob_module(gui DEPENDS fast::manikin fast::aero fast::report fast::core PkgConfig::HTTPLIB Threads::Threads nlohmann_json::nlohmann_json
                 fmt::fmt)
