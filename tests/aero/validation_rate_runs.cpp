// Rate runs through the whole chain with the real flow solver: the frame and a plate in it turn
// about the cg (case.toml [frame]) → fast-flow → forces → coefficients → fitted rate derivatives.
// The plate 1.0 × 0.6 × 0.16 m is centred on the cg at α = 90° (broadside), pitch rates q c/2V =
// ±0.03. Exact checks, from the mirror symmetry x_b → −x_b of plate, grid and domain (CFD y → −y),
// which turns q into −q and keeps the free stream: C_m and C_X (along x_b) are odd in q, C_Z is even,
// the static C_m is 0. And C_mq against quasi-steady
// strip theory (each strip at its local normal speed V − q x with the static normal-force
// coefficient C_N): C_m = −C_N q L/(6V), C_mq = ∂C_m/∂(q c/2V) = −C_N/3 (c = L): damping, C_mq < 0
// (2 SE), within a factor of 3 of the strip value. Coarse: 10 cells per plate length, 8 flow
// lengths (with 3 the averages lie in the start-up transient and C_mq came out +1.3:
// docs/validation/aero.md), three runs (≈ 40 s of CPU in all, one thread).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>

#include "aero/aero_test.hpp"
#include "core/validation_record.hpp"
#include "shapes.hpp"

using namespace fast;

namespace {
std::filesystem::path flow_solver() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = 0;
  return std::filesystem::path(buf).parent_path() / "fast-flow";
}

// Closed plate [−0.5, 0.5] × [−0.3, 0.3] × [−0.08, 0.08] m in body axes, centred on the cg.
std::filesystem::path write_plate(const std::filesystem::path& dir) {
  mesh::TriangleMesh<frame::Body> m;
  for (int k = 0; k < 8; ++k) m.vertices.emplace_back(k & 1 ? 0.5 : -0.5, k & 2 ? 0.3 : -0.3, k & 4 ? 0.08 : -0.08);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  m.tags.assign(m.triangles.size(), m.tag_index("plate"));
  std::filesystem::create_directories(dir);
  mesh::write_stl(dir / "plate.stl", m);
  std::ofstream f(dir / "plate.toml");
  f << "name = \"plate\"\n[reference]\narea_m2 = 0.6\nlength_m = 1.0\nspan_m = 0.6\n"
    << "[mass]\nmass_kg = 80.0\ninertia_kg_m2 = [[3, 0, 0], [0, 7, 0], [0, 0, 9]]\n"
    << "[[part]]\nname = \"plate\"\nmesh = \"plate.stl\"\n";
  return dir / "plate.toml";
}
}  // namespace

TEST(AeroValidation, PitchDampingOfABroadsidePlateFromRateRuns) {
  const auto solver = flow_solver();
  if (!std::filesystem::exists(solver)) GTEST_SKIP() << "fast-flow not built beside this test (" << solver << ")";
  const auto dir = aero_test::scratch("rate-plate");
  const auto db = dir / "fast.db";
  aero::TestSpec s;
  s.name = "plate-q";
  s.manikin = write_plate(dir / "config").string();
  s.alpha = "90";
  s.airspeed_m_s = 50;
  s.reynolds = 1e5;
  s.grid = "10";
  s.flow.flow_lengths = 8;
  s.rates = "q=-0.03,0.03";
  if (const char* w = std::getenv("FAST_RATE_PLATE_DOMAIN")) {  // "width,height" in plate lengths (docs)
    std::sscanf(w, "%lf,%lf", &s.placement.domain_width, &s.placement.domain_height);
  }
  aero::create_test(db, s);
  aero::RunOptions o;
  o.jobs = 1;
  o.solver.program = solver;
  const auto r = aero::run_test(db, "plate-q", o);
  ASSERT_EQ(r.summary.succeeded, 3);
  const aero::FitSet f = aero::fit_test(db, "plate-q", {.order = 0});
  const aero::RateDerivativeFit* cmq = f.find_rate("Cmq");
  ASSERT_NE(cmq, nullptr);
  ASSERT_EQ(cmq->at_alpha.size(), 1u);
  const aero::RateSlope m = cmq->at_alpha[0];
  const auto res = aero::load_results(db, "plate-q");
  double CN = 0;
  for (const auto& run : res.runs)
    if (!run.is_rate_run()) CN = std::hypot(res.results.at(run.id).mean[0], res.results.at(run.id).mean[2]);
  const double strip = -CN / 3;
  std::map<double, aero::ResultRecord> by_q;
  for (const auto& run : res.runs) by_q[run.rate_hat[1]] = res.results.at(run.id);
  ASSERT_EQ(by_q.size(), 3u);
  const auto &minus = by_q.at(-0.03), &zero = by_q.at(0.0), &plus = by_q.at(0.03);
  auto tol = [&](std::size_t k) { return 3 * std::hypot(plus.standard_error[k], minus.standard_error[k]) + 1e-3; };
  std::printf("C_m(-q, 0, +q) = %.4f, %.4f, %.4f; C_X = %.4f, %.4f; C_Z = %.4f, %.4f, %.4f\n", minus.mean[4],
              zero.mean[4], plus.mean[4], minus.mean[0], plus.mean[0], minus.mean[2], zero.mean[2], plus.mean[2]);
  std::printf("C_mq = %.4f +- %.4f (strip theory %.4f, C_N %.4f), C_Xq = %.4f +- %.4f\n", m.slope, m.standard_error,
              strip, CN, f.find_rate("CXq")->at_alpha[0].slope, f.find_rate("CXq")->at_alpha[0].standard_error);
  EXPECT_NEAR(zero.mean[4], 0, 3 * zero.standard_error[4] + 1e-3);
  EXPECT_NEAR(plus.mean[4], -minus.mean[4], tol(4));  // C_m odd in q
  EXPECT_NEAR(plus.mean[0], -minus.mean[0], tol(0));  // C_X odd in q
  EXPECT_NEAR(plus.mean[2], minus.mean[2], tol(2));   // C_Z even in q
  EXPECT_LT(m.slope, -2 * m.standard_error);          // damping
  EXPECT_GT(m.slope / strip, 1.0 / 3);
  EXPECT_LT(m.slope / strip, 3.0);
  const bool symmetric =
      std::abs(plus.mean[4] + minus.mean[4]) <= tol(4) && std::abs(plus.mean[2] - minus.mean[2]) <= tol(2);
  validation::record({.section = "aero",
                      .case_name = "broadside plate pitching about its centre, q c/2V = ±0.03",
                      .quantity = "C_m(+q) + C_m(−q) (mirror symmetry)",
                      .value = plus.mean[4] + minus.mean[4],
                      .reference = 0.0,
                      .tolerance = tol(4),
                      .source = "mirror symmetry of plate, grid and domain",
                      .grid = "10 cells per plate length, 8 flow lengths",
                      .passed = symmetric});
  validation::record({.section = "aero",
                      .case_name = "broadside plate pitching about its centre, q c/2V = ±0.03",
                      .quantity = "C_mq / (-C_N/3)",
                      .value = m.slope / strip,
                      .reference = 1.0,
                      .tolerance = 2.0,
                      .source = "quasi-steady strip theory",
                      .grid = "10 cells per plate length, 8 flow lengths",
                      .passed = m.slope < -2 * m.standard_error && m.slope / strip > 1.0 / 3 && m.slope / strip < 3});
}
