#pragma once
// Tensor-product Cartesian grid of the flow solver.
//
// Each direction is an Axis: n cells between n+1 face coordinates, built uniform, from given face
// coordinates, or clustered around a refinement interval (uniform inside, geometric growth outside
// with a bounded ratio). An AxisSpec is the editable description read from the case; build_axis()
// compiles it into the immutable Axis. The Grid is three axes plus which of them are periodic.
//
// Staggered (MAC) indexing used everywhere in src/flow: cell i spans [face(i), face(i+1)];
// the x-velocity stored at index i lives on face i+1 (the right face of cell i), so index -1 (a
// ghost slot) is the low-x domain face and index n-1 the high-x domain face.

#include <array>
#include <string>
#include <vector>

namespace fast::flow {

// One direction of the grid. All lengths in m.
struct Axis {
  std::vector<double> faces;  // n+1 face coordinates, strictly increasing
  bool periodic = false;

  int n() const { return static_cast<int>(faces.size()) - 1; }
  double min() const { return faces.front(); }
  double max() const { return faces.back(); }
  double length() const { return faces.back() - faces.front(); }
  double width(int i) const { return faces[i + 1] - faces[i]; }
  double centre(int i) const { return 0.5 * (faces[i] + faces[i + 1]); }
  std::vector<double> widths() const;  // n cell widths

  // Largest ratio of neighbouring cell widths (>= 1), including the wrap-around pair when periodic.
  double max_growth_ratio() const;
};

// Per-axis metric arrays with one ghost entry on each side, indexed -1..n through `at(i)`:
//   width[i]   cell width w_i (ghost widths: wrap-around when periodic, mirror at a boundary)
//   centre[i]  cell-centre coordinate
//   dist[i]    distance between centres i and i+1, h_{i+1/2} = (w_i + w_{i+1})/2, for i = -1..n-1
// and their inverses. These are the numbers every kernel reads; they are built once.
struct AxisMetrics {
  static constexpr int ghosts = 1;
  std::vector<double> width, inv_width, centre, dist, inv_dist;  // each n + 2 entries
  int n = 0;
  explicit AxisMetrics(const Axis& axis);
  AxisMetrics() = default;
  // Pointer such that p[i] is the value for index i (i = -1..n).
  const double* w() const { return width.data() + ghosts; }
  const double* iw() const { return inv_width.data() + ghosts; }
  const double* xc() const { return centre.data() + ghosts; }
  const double* h() const { return dist.data() + ghosts; }
  const double* ih() const { return inv_dist.data() + ghosts; }
};

struct Grid {
  std::array<Axis, 3> axes;            // x, y, z
  std::array<AxisMetrics, 3> metrics;  // built from axes by finalize()

  Grid() = default;
  explicit Grid(std::array<Axis, 3> a);
  int n(int d) const { return axes[d].n(); }
  long long cells() const { return 1LL * n(0) * n(1) * n(2); }
  double cell_volume(int i, int j, int k) const { return axes[0].width(i) * axes[1].width(j) * axes[2].width(k); }
};

// Editable description of one axis, as read from the case ([grid.x] etc.).
struct AxisSpec {
  enum class Kind { uniform, coordinates, clustered };
  Kind kind = Kind::uniform;
  double min = 0.0, max = 1.0;                // domain extent, m (uniform, clustered)
  int cells = 0;                              // uniform: number of cells
  std::vector<double> faces;                  // coordinates: the n+1 face coordinates, m
  double refine_min = 0.0, refine_max = 0.0;  // clustered: the uniformly refined interval, m
  double spacing = 0.0;                       // clustered: cell width inside the refined interval, m
  double growth = 1.05;                       // clustered: growth ratio of consecutive cells outside (>= 1)
  double max_spacing = 0.0;                   // clustered: cap on the cell width outside (0: no cap), m
};

// Compile a spec into an axis. InputError (naming `where`, e.g. "grid.x") when the spec cannot
// be realised: non-increasing coordinates, refinement interval outside the domain, etc.
Axis build_axis(const AxisSpec& spec, bool periodic, const std::string& where);

// Grid report: per axis the cell count, spacing range, largest growth ratio; largest cell aspect
// ratio of the grid. Multi-line text for the log.
struct GridReport {
  std::array<double, 3> min_spacing{}, max_spacing{}, max_growth{};
  double max_aspect_ratio = 1.0;  // max over cells of (largest width / smallest width)
  long long cells = 0;
  std::string text() const;
};
GridReport grid_report(const Grid& grid);

}  // namespace fast::flow
