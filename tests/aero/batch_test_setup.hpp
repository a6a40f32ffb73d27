#pragma once
// What the tests of the batch back ends share: a small test of the fake solver's configuration (two
// runs at α = 80, 100° unless told) and runner options for a given back end (fast polling, quiet).
#include <string>

#include "aero/aero_test.hpp"
#include "shapes.hpp"

namespace aero_test {

inline fast::aero::TestSpec batch_spec(const Workspace& w, const std::string& name,
                                       const std::string& alpha = "80:100:20") {
  fast::aero::TestSpec s;
  s.name = name;
  s.manikin = w.config.string();
  s.alpha = alpha;
  s.beta = "0";
  s.airspeed_m_s = 40;
  s.reynolds = 1e5;
  return s;
}

inline fast::aero::RunOptions batch_run_options(fast::aero::Executor* ex) {
  fast::aero::RunOptions o;
  o.executor = ex;
  o.runner.poll_s = 0.05;
  o.runner.report_interval_s = 1e9;
  return o;
}

}  // namespace aero_test
