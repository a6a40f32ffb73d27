// Benchmark of the stair-step classification: a 500k-triangle manikin-like body (7 overlapping
// ellipsoid shells, mesh/primitives.hpp) on the paper's 256×128×128 grid, stretched in all three
// directions around the body; cell centres and the three families of face centres.
//   OMP_NUM_THREADS=2 build-mesh/bin/bench_inside_outside
// Target: ≤ 5 s for 500k triangles on 256×128×128 with 2 cores.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mesh/inside_outside.hpp"
#include "mesh/primitives.hpp"

namespace {

// n cells on [a, b], clustered around c: faces x(s) = c + L sinh(β (s - s0)) / sinh(β) style mapping.
std::vector<double> stretched_faces(double a, double b, double c, int n, double beta) {
  // s in [0,1] -> x through an asinh-clustered map that is smooth and monotone
  const double s0 = std::asinh((c - a) / (b - a) * std::sinh(beta)) / beta;
  const double s1 = std::asinh((c - b) / (b - a) * std::sinh(beta)) / beta;
  std::vector<double> f(static_cast<std::size_t>(n + 1));
  for (int i = 0; i <= n; ++i) {
    const double s = s1 + (s0 - s1) * (1.0 - double(i) / n);
    f[static_cast<std::size_t>(i)] = c - (b - a) * std::sinh(beta * s) / std::sinh(beta);
  }
  return f;
}

std::vector<double> centres(const std::vector<double>& f) {
  std::vector<double> c;
  for (std::size_t i = 0; i + 1 < f.size(); ++i) c.push_back(0.5 * (f[i] + f[i + 1]));
  return c;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main() {
  using namespace fast::mesh;
  auto t0 = std::chrono::steady_clock::now();
  const auto body = spread_eagle_body<fast::frame::Cfd>(150, 240);
  std::printf("body: %zu triangles, %zu vertices (built in %.2f s)\n", body.triangles.size(), body.vertices.size(),
              seconds_since(t0));
  const auto xf = stretched_faces(-3.0, 6.0, 0.0, 256, 3.0);
  const auto yf = stretched_faces(-3.0, 3.0, 0.0, 128, 3.0);
  const auto zf = stretched_faces(-3.0, 3.0, 0.0, 128, 3.0);
  const auto xc = centres(xf), yc = centres(yf), zc = centres(zf);
  std::printf("grid: 256 x 128 x 128 cells, spacing at the body %.4f m, threads %d\n", xf[129] - xf[128],
              omp_get_max_threads());

  struct Case {
    const char* name;
    const std::vector<double>*x, *y, *z;
  } cases[] = {{"cell centres", &xc, &yc, &zc},
               {"x-faces", &xf, &yc, &zc},
               {"y-faces", &xc, &yf, &zc},
               {"z-faces", &xc, &yc, &zf}};
  double total = 0;
  for (const auto& c : cases) {
    const LatticeAxes axes{*c.x, *c.y, *c.z};
    std::vector<std::uint8_t> inside(axes.size(), 0);
    InsideOutsideStats st;
    t0 = std::chrono::steady_clock::now();
    classify_lattice_into(body.vertices, body.triangles, axes, inside, CrossingRule::winding, &st);
    const double s = seconds_since(t0);
    total += s;
    std::size_t solid = 0;
    for (auto v : inside) solid += v;
    std::printf("%-13s %9zu points: %.3f s  (%zu solid, %zu line tests, %zu crossings on %zu lines)\n", c.name,
                axes.size(), s, solid, st.line_tests, st.crossings, st.lines_with_crossings);
  }
  std::printf("all four lattices: %.3f s (target for one: <= 5 s on 2 cores)\n", total);

  // worst case: a uniform 256×128×128 lattice of cell centres just enclosing the body's bounding box
  const BoundingBox bb = body.bounds();
  auto uniform = [](double a, double b, int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * (i + 0.5) / n);
    return v;
  };
  const Eigen::Vector3d pad = 0.025 * bb.size();
  const auto ux = uniform(bb.lo.x() - pad.x(), bb.hi.x() + pad.x(), 256);
  const auto uy = uniform(bb.lo.y() - pad.y(), bb.hi.y() + pad.y(), 128);
  const auto uz = uniform(bb.lo.z() - pad.z(), bb.hi.z() + pad.z(), 128);
  const LatticeAxes axes{ux, uy, uz};
  std::vector<std::uint8_t> inside(axes.size(), 0);
  InsideOutsideStats st;
  t0 = std::chrono::steady_clock::now();
  classify_lattice_into(body.vertices, body.triangles, axes, inside, CrossingRule::winding, &st);
  const double s = seconds_since(t0);
  std::size_t solid = 0;
  for (auto v : inside) solid += v;
  std::printf("tight uniform %9zu points: %.3f s  (%zu solid, %zu line tests, %zu crossings on %zu lines)\n",
              axes.size(), s, solid, st.line_tests, st.crossings, st.lines_with_crossings);
  return 0;
}
