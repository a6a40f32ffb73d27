#pragma once
// A geometrically stretched axis for the flow tests: n cells from x0, the first 0.1 m wide, each
// next one r times the previous.
#include "flow/grid.hpp"

namespace fast::flow::test {

inline Axis stretched_axis(int n, double x0, double r, bool periodic = false) {
  Axis a;
  double x = x0, w = 0.1;
  for (int i = 0; i <= n; ++i) {
    a.faces.push_back(x);
    x += w;
    w *= r;
  }
  a.periodic = periodic;
  return a;
}

}  // namespace fast::flow::test
