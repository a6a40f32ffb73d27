// Tests of the solver-facing subgrid model: the cell-centred gradient of a staggered field (exact
// for linear fields, on a stretched grid, at boundary cells too), ν_t of the VremanModel against the
// point kernel, ν_t = 0 in solid cells, and the dynamic coefficient on a linear field (0 by You &
// Moin's formula; see test_sgs_dynamic_vreman.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "flow/sgs_models.hpp"
#include "stretched_axis.hpp"

namespace fast::flow {
namespace {

using test::stretched_axis;

// u_d = Σ_m A[d][m] x_m sampled on the staggered faces (component d on the high-d face of each cell).
void fill_linear(const Grid& g, VelocityField& u, const double A[3][3]) {
  for (int d = 0; d < 3; ++d)
    for (int k = -1; k <= g.n(2); ++k)
      for (int j = -1; j <= g.n(1); ++j)
        for (int i = -1; i <= g.n(0); ++i) {
          const int idx[3] = {i, j, k};
          double x[3];
          for (int m = 0; m < 3; ++m) {
            const int c = idx[m];
            const auto& f = g.axes[m].faces;
            const int n = g.n(m);
            // cell centres (ghosts mirrored by one width) or, along d, the high face of the cell
            if (m == d)
              x[m] = c + 1 < 0 ? f[0] - (f[1] - f[0]) : (c + 1 > n ? f[n] + (f[n] - f[n - 1]) : f[c + 1]);
            else
              x[m] = c < 0 ? f[0] - 0.5 * (f[1] - f[0])
                           : (c >= n ? f[n] + 0.5 * (f[n] - f[n - 1]) : 0.5 * (f[c] + f[c + 1]));
          }
          u[d](i, j, k) = A[d][0] * x[0] + A[d][1] * x[1] + A[d][2] * x[2];
        }
}

TEST(SgsModels, CellGradientIsExactForLinearFieldsOnStretchedGrids) {
  const Grid g({stretched_axis(6, 0.0, 1.1), stretched_axis(5, -0.3, 0.9), stretched_axis(4, 1.0, 1.2)});
  VelocityField u({6, 5, 4}, 1);
  const double A[3][3] = {{0.5, -1.0, 0.25}, {2.0, 0.1, -0.3}, {0.7, 0.4, -0.6}};
  fill_linear(g, u, A);
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        const GradientTensor a = cell_gradient(g, u, i, j, k);
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q)
            EXPECT_NEAR(a[static_cast<std::size_t>(p)][static_cast<std::size_t>(q)], A[q][p], 1e-12) << i << j << k;
        const auto uc = cell_centre_velocity(g, u, i, j, k);
        const double x = g.axes[0].centre(i), y = g.axes[1].centre(j), z = g.axes[2].centre(k);
        for (int d = 0; d < 3; ++d)
          EXPECT_NEAR(uc[static_cast<std::size_t>(d)], A[d][0] * x + A[d][1] * y + A[d][2] * z, 1e-12);
      }
}

TEST(SgsModels, VremanModelMatchesKernelAndZeroInSolid) {
  const Grid g({stretched_axis(6, 0.0, 1.1), stretched_axis(5, -0.3, 0.9), stretched_axis(4, 1.0, 1.2)});
  const std::array<int, 3> dec = {6, 5, 4};
  VelocityField u(dec, 1);
  const double A[3][3] = {{0.5, -1.0, 0.25}, {2.0, 0.1, -0.3}, {0.7, 0.4, -0.6}};
  fill_linear(g, u, A);
  Field nu_t(dec, 1);
  VremanModel model(VremanSettings{.constant = 0.07});
  std::vector<std::uint8_t> solid(6 * 5 * 4, 0);
  solid[7] = 1;  // cell (1, 1, 0)
  model.set_solid_cells(solid);
  model.compute(Block::whole(g), u, nu_t);
  GradientTensor alpha{};
  for (int p = 0; p < 3; ++p)
    for (int q = 0; q < 3; ++q) alpha[static_cast<std::size_t>(p)][static_cast<std::size_t>(q)] = A[q][p];
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        const double want =
            (i == 1 && j == 1 && k == 0)
                ? 0.0
                : vreman_viscosity(alpha, {g.axes[0].width(i), g.axes[1].width(j), g.axes[2].width(k)}, 0.07);
        EXPECT_NEAR(nu_t(i, j, k), want, 1e-12 * want + 1e-300);
      }
}

TEST(SgsModels, DynamicModelOnALinearFieldGivesZero) {
  // You & Moin's coefficient is ∝ ⟨(α:α)~ − α̃:α̃⟩, which vanishes for a uniform gradient; the
  // boundary layer of cells is marked solid (left out of the average, ν_t = 0 there)
  Axis ax, ay, az;
  for (int i = 0; i <= 8; ++i) ax.faces.push_back(0.1 * i);
  for (int i = 0; i <= 7; ++i) ay.faces.push_back(0.15 * i);
  for (int i = 0; i <= 6; ++i) az.faces.push_back(0.12 * i);
  const Grid g({ax, ay, az});
  const std::array<int, 3> dec = {8, 7, 6};
  VelocityField u(dec, 1);
  const double A[3][3] = {{-2.0, -0.3, 0.0}, {-0.1, 0.5, -0.2}, {0.0, 0.4, 1.5}};
  fill_linear(g, u, A);
  std::vector<std::uint8_t> solid(8 * 7 * 6, 0);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 8; ++i)
        solid[static_cast<std::size_t>(i + 8 * (j + 7 * k))] = i == 0 || j == 0 || k == 0 || i == 7 || j == 6 || k == 5;
  VremanModel model(VremanSettings{.dynamic = true});
  model.set_solid_cells(solid);
  Field nu_t(dec, 1);
  EXPECT_THROW(model.compute(Block::whole(g), u, nu_t), RuntimeError);  // ν not set
  model.set_viscosity(1e-3);
  model.compute(Block::whole(g), u, nu_t);
  EXPECT_NEAR(model.last_dynamic().numerator, 0.0, 1e-12);
  EXPECT_LT(model.last_dynamic().denominator, 0.0);
  EXPECT_LT(model.coefficient(), 1e-15);
  EXPECT_LT(nu_t(3, 3, 3), 1e-15);
  EXPECT_EQ(nu_t(0, 3, 3), 0.0);
}

}  // namespace
}  // namespace fast::flow
