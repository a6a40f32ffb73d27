// The case file parses as TOML and carries the case's values (read back through fast::Config).
#include <gtest/gtest.h>

#include "aero/case_writer.hpp"
#include "core/config.hpp"

using namespace fast;
using namespace fast::aero;

TEST(CaseWriter, CaseTomlReadsBack) {
  FlowCase c;
  for (int d = 0; d < 3; ++d) c.grid[static_cast<std::size_t>(d)] = {-1.0 - d, 2.0 + d, -0.5, 0.5, 0.1, 1.05, 0.4, 0};
  c.inflow_m_s = Vec3<frame::Cfd>(49.2, -8.7, 0.25);
  c.viscosity_m2_s = 1.5e-5;
  c.density_kg_m3 = 1.225;
  c.end_time_s = 0.72;
  c.sgs_model = "vreman";
  c.bodies = {{"manikin", "bodies/manikin.stl"}, {"container", "bodies/container.stl"}};
  c.moment_reference_m = Vec3<frame::Cfd>(3.6, 0.01, -0.02);
  c.dynamic_pressure_Pa = 1531.25;
  c.reference = {0.6, 1.8, 0.7};
  Config cfg = Config::from_string(case_toml(c), "case.toml");
  Section root = cfg.root();
  EXPECT_DOUBLE_EQ(root.section("fluid").real("nu_m2_s"), 1.5e-5);
  EXPECT_DOUBLE_EQ(root.section("time").real("end_s"), 0.72);
  Section gy = root.section("grid").section("y");
  EXPECT_EQ(gy.text("type"), "clustered");
  EXPECT_DOUBLE_EQ(gy.real("min_m"), -2.0);
  EXPECT_DOUBLE_EQ(gy.real("spacing_m"), 0.1);
  Section inflow = root.section("boundary").section("x_min");
  EXPECT_EQ(inflow.text("type"), "inflow");
  auto u = inflow.reals("velocity_m_s", 3);
  EXPECT_DOUBLE_EQ(u[0], 49.2);
  EXPECT_DOUBLE_EQ(u[1], -8.7);
  EXPECT_DOUBLE_EQ(u[2], 0.25);
  // Faces by the free stream's direction (49.2, −8.7, 0.25): it enters through x_min, y_max and z_min
  // and leaves through x_max, y_min and z_max; side walls would block its lateral components.
  Section b = root.section("boundary");
  EXPECT_EQ(b.section("x_max").text("type"), "outflow");
  EXPECT_EQ(b.section("y_max").text("type"), "inflow");
  EXPECT_DOUBLE_EQ(b.section("y_max").reals("velocity_m_s", 3)[1], -8.7);
  EXPECT_EQ(b.section("y_min").text("type"), "outflow");
  EXPECT_EQ(b.section("z_min").text("type"), "inflow");
  EXPECT_EQ(b.section("z_max").text("type"), "outflow");
  auto bodies = root.sections("body");
  ASSERT_EQ(bodies.size(), 2u);
  EXPECT_EQ(bodies[1].text("mesh"), "bodies/container.stl");
  auto ref = bodies[0].reals("reference_point_m", 3);
  EXPECT_DOUBLE_EQ(ref[0], 3.6);
  EXPECT_DOUBLE_EQ(ref[2], -0.02);
  EXPECT_EQ(root.section("les").text("model"), "vreman");
  EXPECT_EQ(root.section("immersed").text("method"), "stair_step");
  c.immersed_method = "sharp";
  Config sharp = Config::from_string(case_toml(c), "case.toml");
  EXPECT_EQ(sharp.root().section("immersed").text("method"), "sharp");
}

// A free stream along +x (a run at the test's reference angles): free-slip side walls.
TEST(CaseWriter, SideWallsFreeSlipForAStreamAlongX) {
  FlowCase c;
  for (int d = 0; d < 3; ++d) c.grid[static_cast<std::size_t>(d)] = {-1.0, 1.0, -0.5, 0.5, 0.1, 1.05, 0.4, 0};
  c.inflow_m_s = Vec3<frame::Cfd>(50.0, 0.0, 1e-12);
  c.viscosity_m2_s = 1.5e-5;
  c.density_kg_m3 = 1.225;
  c.end_time_s = 0.1;
  c.sgs_model = "none";
  Config cfg = Config::from_string(case_toml(c), "case.toml");
  Section b = cfg.root().section("boundary");
  EXPECT_EQ(b.section("x_min").text("type"), "inflow");
  EXPECT_EQ(b.section("x_max").text("type"), "outflow");
  for (const char* f : {"y_min", "y_max", "z_min", "z_max"}) EXPECT_EQ(b.section(f).text("type"), "free_slip") << f;
}
