#pragma once
// The cases of the pencil Poisson tests (one rank and MPI): every mix of periodic and Neumann
// directions, each uniform or stretched, and a right-hand side with a non-zero mean.
#include <array>
#include <cmath>
#include <vector>

#include "flow/grid.hpp"
#include "flow/poisson.hpp"

namespace fast::flow::test {

// n cells over [0, 1] (uniform) or stretched by a smooth one-sided map.
inline std::vector<double> pencil_widths(int n, bool stretched) {
  std::vector<double> w;
  for (int i = 0; i < n; ++i) {
    const auto x = [&](int m) {
      const double s = static_cast<double>(m) / n;
      return stretched ? s + 0.3 * s * (1 - s) : s;
    };
    w.push_back(x(i + 1) - x(i));
  }
  return w;
}

inline Axis axis_of(const std::vector<double>& w, bool periodic) {
  Axis a;
  a.faces.push_back(0.0);
  for (double x : w) a.faces.push_back(a.faces.back() + x);
  a.periodic = periodic;
  return a;
}

struct PencilCase {
  std::array<PoissonAxis, 3> axes;
  Grid grid;
  std::array<bool, 3> periodic;
};

// mask bit d: direction d periodic; stretch bit d: direction d stretched.
inline PencilCase pencil_case(int mask, int stretch, std::array<int, 3> n = {9, 8, 7}) {
  PencilCase c;
  std::array<Axis, 3> ax;
  for (int d = 0; d < 3; ++d) {
    c.periodic[d] = (mask >> d) & 1;
    const auto w = pencil_widths(n[d], (stretch >> d) & 1);
    c.axes[d] = PoissonAxis{w, c.periodic[d] ? PoissonBoundary::periodic : PoissonBoundary::neumann};
    ax[d] = axis_of(w, c.periodic[d]);
  }
  c.grid = Grid(ax);
  return c;
}

// A smooth right-hand side plus a constant (the solver must remove the mean), at global cell (i, j, k).
inline double pencil_rhs(int i, int j, int k) {
  return std::sin(0.9 * i + 0.3) * std::cos(0.7 * j - 0.2) + 0.5 * std::sin(1.3 * k) + 0.25 + 0.01 * i * j;
}

}  // namespace fast::flow::test
