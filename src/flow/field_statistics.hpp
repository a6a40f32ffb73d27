#pragma once
// Time-averaged field statistics of a flow run (the channel's mean profile and
// Reynolds stresses; the mean fields of a wake).
//
// Spec/model/state: StatisticsSpec is the editable [statistics] section of the case (schema in
// docs/flow.md, "Time-averaged statistics"); FieldStatistics holds the running sums of one run.
//
// What is accumulated, per cell (interior cells only, nx*ny*nz each, i fastest), with the cell-
// centred velocity (mean of the two faces of each component, FlowSolver::cell_velocity) and the
// kinematic pressure p (m^2/s^2):
//   S_q = sum_n w_n q_n for q in {u, v, w, p, uu, vv, ww, uv, uw, vw, nu_t}
// with weight w_n = the simulated time since the previous sample (s), so that S_q / W (W = sum w_n)
// is the time average over [start_s, t] by the rectangle rule (exact for a field that is constant
// between samples). Covariances follow from the sums: <u'v'> = <uv> - <u><v>. Sums of raw products
// are safe here: for a channel <uu> / <u'u'> ~ 100, which costs about 2 of the 16 digits.
//
// Profiles: when exactly one direction is not periodic, the sums are also averaged over the
// (periodic, homogeneous) planes with weights of cell area, and the plane-and-time covariances
// written to statistics/profile_<axis>.csv, columns
//   <axis> (m), U, V, W (m/s), P (Pa = density * p), uu, vv, ww, uv, uw, vw (m^2/s^2),
//   nu_t (m^2/s), samples, averaging_time_s
// (uu = <u'u'> with u' the fluctuation about the plane-and-time mean).
// The sums travel in the checkpoint (checkpoint.hpp) so that --restart continues them bit for bit.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "flow/field.hpp"
#include "flow/grid.hpp"
#include "flow/vtk_writer.hpp"

namespace fast {
class Section;
}

namespace fast::flow {

class FlowSolver;

struct StatisticsSpec {
  bool enabled = false;    // a [statistics] section is present
  double start = 0.0;      // s: samples are taken at steps that end after this time
  std::int64_t every = 1;  // steps between samples
  // mean fields added to the VTK output: "velocity", "pressure", "reynolds_stresses", "eddy_viscosity"
  std::vector<std::string> vtk_fields = {"velocity", "pressure", "reynolds_stresses", "eddy_viscosity"};
};

// Read [statistics] (absent: disabled). InputError for bad values.
StatisticsSpec read_statistics(const Section& root);

// The accumulated quantities, in storage order.
enum class Moment : int { u, v, w, p, uu, vv, ww, uv, uw, vw, nu_t };
inline constexpr int moment_count = 11;

// Running sums of one run; sizes fixed at construction.
struct MomentSums {
  std::array<std::vector<double>, moment_count> sum;  // per cell, i fastest
  double weight = 0.0;                                // W = sum of sample weights, s
  std::int64_t samples = 0;                           // number of samples taken
  double last_time = 0.0;  // s, time of the previous sample (or the start time before the first)
  bool started = false;    // a sample has been taken (last_time is a sample time)
};

// Kernel: add w * (u, v, w, p, products, nu_t) of cells k in [k_begin, k_end) (all i, j) to the
// sums of an n[0] × n[1] × n[2] block of cells. u: the staggered velocity with valid ghosts; nu_t
// may be null (zero). Pure; OpenMP over k.
void accumulate_moments(const std::array<int, 3>& n, const VelocityField& u, const Field& p, const Field* nu_t,
                        double w, int k_begin, int k_end, MomentSums& sums);

// Plane-and-time averages along the one non-periodic direction `axis` of the grid.
struct Profile {
  int axis = 1;
  std::vector<double> coordinate;                      // cell centres, m
  std::array<std::vector<double>, moment_count> mean;  // U, V, W, P (kinematic), then the covariances, nu_t
};
// Averages of the sums over the planes normal to `axis` (area-weighted), covariances about the
// plane means. Requires sums.weight > 0.
Profile plane_average(const Grid& grid, const MomentSums& sums, int axis);

// On several MPI ranks each rank's FieldStatistics holds the sums of its block (`local` cells) and
// samples them; rank 0's copy of the whole grid receives them (gather_statistics, rank_io.hpp)
// and is the one that writes profiles, VTK fields and checkpoints.
class FieldStatistics {
 public:
  // local: the cells of this rank's block, whose sums it holds; zero: the whole grid.
  FieldStatistics(StatisticsSpec spec, const Grid& grid, std::array<int, 3> local = {});
  const StatisticsSpec& spec() const { return spec_; }
  bool enabled() const { return spec_.enabled; }

  // Called after every completed step (state time t, step counter n): samples when t > start and
  // n is a multiple of `every`, with the weight t - (previous sample time, or start).
  void after_step(const FlowSolver& solver);
  // Same with the fields given directly (tests; after_step calls it).
  void sample(const VelocityField& u, const Field& p, const Field* nu_t, double time, std::int64_t step);

  const MomentSums& sums() const { return sums_; }
  const std::array<int, 3>& local() const { return n_; }
  // The sums are the whole grid's (the profiles need that; mean() and the VTK fields are per cell of the sums).
  bool whole() const { return n_ == std::array<int, 3>{grid_.n(0), grid_.n(1), grid_.n(2)}; }
  MomentSums& sums() { return sums_; }  // checkpoint restore
  // Time mean of quantity q at cell (i, j, k); covariances for the products (q >= uu). 0 before the first sample.
  double mean(Moment q, int i, int j, int k) const;
  double covariance(Moment a, Moment b, Moment ab, int i, int j, int k) const;

  // The non-periodic direction when there is exactly one, else -1 (no profile).
  int profile_axis() const;
  // Write statistics/profile_<axis>.csv into `folder` (nothing before the first sample or without
  // a profile axis). density converts p to Pa.
  void write_profile(const std::filesystem::path& folder, double density) const;
  // The mean fields for the VTK output (empty before the first sample): mean_velocity (m/s),
  // mean_pressure (Pa), reynolds_normal (<u'u'>, <v'v'>, <w'w'>), reynolds_shear (<u'v'>, <u'w'>,
  // <v'w'>) (m^2/s^2, time covariances per cell), mean_nu_t (m^2/s), as selected by vtk_fields;
  // over the cells of the sums (a rank's block: its piece of a .pvtr).
  std::vector<VtkCellField> vtk_fields(double density) const;

 private:
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + nx_ * (static_cast<std::size_t>(j) + ny_ * static_cast<std::size_t>(k));
  }
  StatisticsSpec spec_;
  Grid grid_;
  std::array<int, 3> n_;  // cells of the sums
  std::size_t nx_, ny_;
  MomentSums sums_;
};

// Profile CSV text (used by write_profile; exposed for tests).
std::string profile_csv(const Profile& profile, const MomentSums& sums, double density);

}  // namespace fast::flow
