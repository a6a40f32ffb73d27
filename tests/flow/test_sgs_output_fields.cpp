// Tests of the LES visualization fields: solid-body rotation gives λ_ci = Ω and Q = Ω² in every cell
// (the cell gradient is exact for a linear field), the solid ids and ν_t pass through.
#include <gtest/gtest.h>

#include "flow/sgs_output_fields.hpp"

namespace fast::flow {
namespace {

TEST(SgsOutputFields, RotationSolidAndViscosity) {
  Axis a;
  for (int i = 0; i <= 6; ++i) a.faces.push_back(-1.0 + i / 3.0);
  const Grid g({a, a, a});
  const std::array<int, 3> dec = {6, 6, 6};
  VelocityField u(dec, 1);
  const double W = 1.5;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = -1; i < 6; ++i) {
        // u = −Ω y at x-faces, v = Ω x at y-faces
        u[0](i, j, k) = -W * g.axes[1].centre(j);
        const int jj = i;  // reuse the loop index for the y-face index
        if (jj >= -1) u[1](j, jj, k) = W * g.axes[0].centre(j);
      }
  std::vector<std::uint8_t> solid(216, 0);
  solid[5] = 2;
  Field nu(dec, 1);
  nu(1, 2, 3) = 0.25;
  const auto fields = les_output_fields(Block::whole(g), u, &solid, &nu);
  ASSERT_EQ(fields.size(), 4u);
  EXPECT_EQ(fields[0].name, "swirl_strength");
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) {
        EXPECT_NEAR(fields[0].value(std::size_t(i), std::size_t(j), std::size_t(k), 0), W, 1e-12);
        EXPECT_NEAR(fields[1].value(std::size_t(i), std::size_t(j), std::size_t(k), 0), W * W, 1e-12);
      }
  EXPECT_EQ(fields[2].value(1, 2, 3, 0), 0.25);
  EXPECT_EQ(fields[3].value(5, 0, 0, 0), 2.0);
  EXPECT_EQ(fields[3].value(4, 0, 0, 0), 0.0);
}

}  // namespace
}  // namespace fast::flow
