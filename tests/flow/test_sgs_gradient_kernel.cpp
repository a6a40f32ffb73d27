// The whole-grid gradient kernel against the point function cell_gradient() (an independent, slower
// evaluation of the same discrete gradient, itself checked exactly on linear fields in
// test_sgs_models.cpp): random staggered fields on stretched grids with every combination of periodic
// and bounded axes, and an axis of a single cell (a 2-D case).
#include <gtest/gtest.h>

#include <random>

#include "flow/sgs_gradient_kernel.hpp"
#include "flow/sgs_models.hpp"
#include "stretched_axis.hpp"

namespace fast::flow {
namespace {

using test::stretched_axis;

void expect_kernel_matches_point_function(const std::array<int, 3> n, const std::array<bool, 3> periodic,
                                          unsigned seed) {
  const Grid g({stretched_axis(n[0], 0.0, 1.1, periodic[0]), stretched_axis(n[1], -0.3, 0.9, periodic[1]),
                stretched_axis(n[2], 1.0, 1.2, periodic[2])});
  VelocityField u(n, 1);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  for (int d = 0; d < 3; ++d)
    for (int k = -1; k <= n[2]; ++k)
      for (int j = -1; j <= n[1]; ++j)
        for (int i = -1; i <= n[0]; ++i) u[d](i, j, k) = value(rng);
  const Block b = Block::whole(g);
  CellGradientKernel kernel(b);
  ASSERT_TRUE(kernel.fits(b));
  kernel.load(b, u);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const GradientTensor fast = kernel.gradient(u, i, j, k), reference = cell_gradient(g, u, i, j, k);
        for (std::size_t p = 0; p < 3; ++p)
          for (std::size_t q = 0; q < 3; ++q)
            ASSERT_NEAR(fast[p][q], reference[p][q], 1e-12 * (1 + std::abs(reference[p][q])))
                << "cell " << i << "," << j << "," << k << " component " << p << q << " periodic " << periodic[0]
                << periodic[1] << periodic[2];
      }
}

TEST(SgsGradientKernel, MatchesThePointFunctionForEveryBoundaryCombination) {
  unsigned seed = 1;
  for (int mask = 0; mask < 8; ++mask)
    expect_kernel_matches_point_function({7, 5, 4}, {(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0}, seed++);
}

TEST(SgsGradientKernel, AxisOfOneCellHasNoDerivativeAlongIt) {
  expect_kernel_matches_point_function({6, 5, 1}, {false, false, true}, 11);
  const Grid g(
      {stretched_axis(6, 0.0, 1.1, false), stretched_axis(5, -0.3, 0.9, false), stretched_axis(1, 0.0, 1.0, true)});
  VelocityField u({6, 5, 1}, 1);
  for (int d = 0; d < 3; ++d)
    for (int j = -1; j <= 5; ++j)
      for (int i = -1; i <= 6; ++i) u[d](i, j, 0) = 0.3 * i - 0.7 * j + d;
  const Block b = Block::whole(g);
  CellGradientKernel kernel(b);
  kernel.load(b, u);
  for (std::size_t q = 0; q < 2; ++q) EXPECT_EQ(kernel.gradient(u, 3, 2, 0)[2][q], 0.0) << q;
}

TEST(SgsGradientKernel, FitsOnlyItsGridShape) {
  const Grid a({stretched_axis(4, 0, 1, false), stretched_axis(6, 0, 1, false), stretched_axis(3, 0, 1, false)});
  const Grid b({stretched_axis(6, 0, 1, false), stretched_axis(4, 0, 1, false), stretched_axis(3, 0, 1, false)});
  const CellGradientKernel kernel(Block::whole(a));
  EXPECT_TRUE(kernel.fits(Block::whole(a)));
  EXPECT_FALSE(kernel.fits(Block::whole(b)));
}

}  // namespace
}  // namespace fast::flow
