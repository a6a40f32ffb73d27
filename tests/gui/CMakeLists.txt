# test_*.cpp: the API of `fast gui` in-process over HTTP (httplib::Client against a loopback port).
fast_test_folder(DEPENDS fast::gui fast::manikin)
