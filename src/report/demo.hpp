#pragma once
// The end-to-end FAST job (`fast demo`, the README's first command): the default manikin — a
// 50th-percentile male of the ANSUR II survey in the box pose with a parachute container — a CFD
// test over angle of attack at β = 0 sized for about ten minutes on two cores, the fits, the
// dynamics (trim, terminal velocity at sea level and 3,000 m, modes) and the report; then
// summary.json and a printed summary. With `full`, pitch-rate runs add the pitch damping from CFD
// (C_mq and the other rate derivatives) and the modes with the paper-style damping beside them. Everything lives in one
// output folder with its own workspace database, so a second `fast demo` resumes (complete runs are kept) and Ctrl-C is
// safe.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace fast::report {

struct DemoOptions {
  std::filesystem::path out_dir = "demo-out";
  // ANSUR II (2012) male medians, computed from the public data (4,082 men): 1,755 mm, 84.6 kg.
  double stature_m = 1.755;
  double mass_kg = 84.6;
  std::string pose = "box";
  std::string equipment = "container";
  std::string alpha = "80:140:10";  // deg: seven runs around the paper's trim (113–115°)
  // 20 cells per body length: the 7 runs take about 6 minutes on 2 cores; the trim moves from 88°
  // at 16 ("coarse") to 102° at 20 (the paper: 113°), docs/validation/demo.md
  std::string grid = "20";
  double airspeed_m_s = 50;  // the paper's typical free-fall speed
  double reynolds = 1e5;     // the paper's scaled Reynolds number (Sec. III.C)
  double flow_lengths = 24;  // simulated time, body lengths of flow (the start-up transient
                             // of C_m lasts 5–8 of them: docs/validation/demo.md)
  // --full: pitch-rate runs (rotating frame) beside the static ones, so that the pitch damping
  // C_mq and the pitch mode's stability come from CFD; their own test ("demo-full", all its runs
  // with far-field side faces), 4 more runs: about twice the demo's run time
  bool full = false;
  std::string rates = "q=-0.05,0.05";  // non-dimensional q̂ = q c / 2V (docs/validation/rates.md: linear to 0.03–0.05)
  std::string rate_alpha = "100,110";  // deg: the two α of the grid around the demo's trim (≈ 106°)
  int jobs = 2;                        // concurrent runs
  int threads = 1;                     // solver threads per run
  std::filesystem::path solver;        // fast-flow (default: beside fast, else PATH)
};

// Run (or resume) the demo; returns summary.json's content (also written to out_dir/summary.json).
nlohmann::json run_demo(const DemoOptions& options);

// Human-readable summary of summary.json.
std::string format_demo_summary(const nlohmann::json& summary);

}  // namespace fast::report
