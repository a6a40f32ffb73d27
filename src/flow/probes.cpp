#include "flow/probes.hpp"

#include <algorithm>

#include "flow/block.hpp"

namespace fast::flow {

namespace {

// Index and weight of the position x among positions pos(i) for i = lo..hi (increasing):
// pos(i0) <= x <= pos(i0+1), returns i0 and the weight of i0+1 (clamped to the range).
template <class Pos>
std::pair<int, double> bracket(double x, int lo, int hi, Pos pos) {
  if (x <= pos(lo)) return {lo, 0.0};
  if (x >= pos(hi)) return {hi - 1, 1.0};
  int a = lo, b = hi;
  while (b - a > 1) {
    const int m = (a + b) / 2;
    (pos(m) <= x ? a : b) = m;
  }
  return {a, (x - pos(a)) / (pos(a + 1) - pos(a))};
}

// The low corner (global indices) and weights of the trilinear stencil of x.
void stencil(const Grid& g, std::array<bool, 3> staggered, const std::array<double, 3>& x, int (&i0)[3],
             double (&w)[3]) {
  for (int d = 0; d < 3; ++d) {
    const Axis& a = g.axes[d];
    const double* xc = g.metrics[d].xc();
    const int n = a.n();
    std::pair<int, double> b;
    if (staggered[d])
      b = bracket(x[d], -1, n - 1, [&](int i) { return a.faces[i + 1]; });
    else
      b = bracket(x[d], -1, n, [&](int i) { return xc[i]; });
    i0[d] = b.first;
    w[d] = b.second;
  }
}

// The interpolated value from the stencil's corner i0 in f's own indices.
double combine(const Field& f, const int (&i0)[3], const double (&w)[3]) {
  double v = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const double wt = (di ? w[0] : 1 - w[0]) * (dj ? w[1] : 1 - w[1]) * (dk ? w[2] : 1 - w[2]);
    if (wt != 0.0) v += wt * f(i0[0] + di, i0[1] + dj, i0[2] + dk);
  }
  return v;
}

// Trilinear interpolation of field f whose index i along each axis d lies at the face (i + 1)
// when staggered[d], else at the cell centre (ghost centres included).
double interpolate(const Grid& g, const Field& f, std::array<bool, 3> staggered, const std::array<double, 3>& x) {
  int i0[3];
  double w[3];
  stencil(g, staggered, x, i0, w);
  return combine(f, i0, w);
}

}  // namespace

double interpolate_share(const Grid& g, const Block& b, const Field& f, std::array<bool, 3> staggered,
                         const std::array<double, 3>& x) {
  int i0[3];
  double w[3];
  stencil(g, staggered, x, i0, w);
  for (int d = 0; d < 3; ++d) {
    const int cell = std::max(i0[d], 0);
    if (cell < b.offset[d] || cell >= b.offset[d] + b.local[d]) return -0.0;
    i0[d] -= b.offset[d];
  }
  return combine(f, i0, w);
}

Sample sample_point(const FlowSolver& s, const std::array<double, 3>& x) {
  Sample out;
  const auto& st = s.state();
  for (int d = 0; d < 3; ++d) {
    std::array<bool, 3> stag{false, false, false};
    stag[d] = true;
    out.velocity[d] = interpolate(s.grid(), st.u[d], stag, x);
  }
  out.pressure = interpolate(s.grid(), st.p, {false, false, false}, x);
  return out;
}

std::array<double, 4> sample_point_share(const FlowSolver& s, const std::array<double, 3>& x) {
  const auto& st = s.state();
  std::array<double, 4> out{};
  for (int d = 0; d < 3; ++d) {
    std::array<bool, 3> stag{false, false, false};
    stag[d] = true;
    out[static_cast<std::size_t>(d)] = interpolate_share(s.grid(), s.block(), st.u[d], stag, x);
  }
  out[3] = interpolate_share(s.grid(), s.block(), st.p, {false, false, false}, x);
  return out;
}

std::array<double, 3> cell_vorticity(const FlowSolver& s, int i, int j, int k) {
  const auto& u = s.state().u;
  const auto& m = s.block().metrics;  // local indices of this rank's block
  const double *ihx = m[0].ih(), *ihy = m[1].ih(), *ihz = m[2].ih();
  // omega_z at edge (i+1/2, j+1/2) = dv/dx - du/dy, mean of the four edges around the centre
  auto oz = [&](int a, int b) {
    return (u[1](a + 1, b, k) - u[1](a, b, k)) * ihx[a] - (u[0](a, b + 1, k) - u[0](a, b, k)) * ihy[b];
  };
  auto ox = [&](int b, int c) {
    return (u[2](i, b + 1, c) - u[2](i, b, c)) * ihy[b] - (u[1](i, b, c + 1) - u[1](i, b, c)) * ihz[c];
  };
  auto oy = [&](int a, int c) {
    return (u[0](a, j, c + 1) - u[0](a, j, c)) * ihz[c] - (u[2](a + 1, j, c) - u[2](a, j, c)) * ihx[a];
  };
  return {0.25 * (ox(j - 1, k - 1) + ox(j, k - 1) + ox(j - 1, k) + ox(j, k)),
          0.25 * (oy(i - 1, k - 1) + oy(i, k - 1) + oy(i - 1, k) + oy(i, k)),
          0.25 * (oz(i - 1, j - 1) + oz(i, j - 1) + oz(i - 1, j) + oz(i, j))};
}

}  // namespace fast::flow
