#pragma once
// From a finished run folder to the run's mean coefficients.
//
//   <run>/aero_run.json          the run descriptor (case_builder.hpp)
//   <run>/output/forces.csv      per step: t, total_Fx, total_Fy, total_Fz, total_Mx, total_My, total_Mz
//                                (N and N m, CFD axes, moments about the case's reference point, the cg),
//                                then the same six per body; only the total is used here.
// Each row is turned into the nine coefficients (coefficients.hpp), the common averaging window is
// chosen over the six body-axis coefficients (averaging.hpp), and each coefficient gets its mean and
// standard error. The digest (FNV-1a 64 of forces.csv and the averaging options) makes a repeated
// import of the same data a no-op in the database.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "aero/averaging.hpp"
#include "aero/case_builder.hpp"
#include "aero/database.hpp"

namespace fast::aero {

struct CoefficientHistory {
  std::vector<double> t;                      // s
  std::array<std::vector<double>, 9> values;  // in the order of coefficient_names()
};

// Read forces.csv (InputError naming the file when the total columns are missing) and convert it.
CoefficientHistory read_coefficient_history(const std::filesystem::path& forces_csv, const RunDescriptor& run);

struct RunAnalysis {
  ResultRecord record;  // run_id left 0
  AveragingWindow window;
  std::array<SeriesStatistics, 9> statistics;
};

// Analyse a run folder (descriptor + output/forces.csv).
RunAnalysis analyse_run(const std::filesystem::path& run_dir, const AveragingOptions& options = {});

// 64-bit FNV-1a of a byte string, as 16 hex digits.
std::string fnv1a_hex(const std::string& bytes);

}  // namespace fast::aero
