// Tests of the immersed-body / LES case sections: keys and defaults, bad input with file:line,
// attaching bodies and model to a solver, forces.csv columns and the total moment transfer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "flow/immersed_case.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/primitives.hpp"

namespace fast::flow {
namespace {

using testing::HasSubstr;
namespace fs = std::filesystem;

fs::path folder() {
  fs::path d = fs::temp_directory_path() / ("fast_test_immersed_case_" + std::to_string(::getpid()));
  fs::create_directories(d);
  mesh::write_stl(d / "cube.stl", mesh::box<frame::Body>({-0.25, -0.25, -0.25}, {0.25, 0.25, 0.25}));
  mesh::write_obj(d / "bag.obj", mesh::uv_sphere<frame::Body>({0, 0, 0}, 0.2, 12, 24));
  mesh::write_stl(d / "cube_mm.stl", mesh::box<frame::Body>({-250, -250, -250}, {250, 250, 250}));  // 0.5 m in mm
  return d;
}

std::string error_of(const std::string& toml) {
  try {
    Config cfg = Config::from_string(toml, "case.toml");
    read_immersed_case(cfg.root(), folder());
    cfg.finish();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(ImmersedCase, ReadsBodiesLesAndForces) {
  const fs::path d = folder();
  Config cfg = Config::from_string(R"(
[[body]]
name = "cube"
mesh = "cube.stl"
translation_m = [1.25, 1.0, 1.0]
[[body]]
name = "bag"
mesh = "bag.obj"
scale = 1.0
translation_m = [2.5, 1.0, 1.0]
reference_point_m = [0.0, 0.1, 0.0]
[les]
model = "dynamic-vreman"
update_every = 6
)",
                                   "case.toml");
  const ImmersedCase c = read_immersed_case(cfg.root(), d);
  cfg.finish();
  ASSERT_EQ(c.bodies.size(), 2u);
  EXPECT_EQ(c.bodies[0].name, "cube");
  EXPECT_EQ(c.bodies[0].mesh, d / "cube.stl");
  EXPECT_THAT(c.bodies[0].where, HasSubstr("case.toml:3"));
  EXPECT_DOUBLE_EQ(c.bodies[1].placement.transform.translation.x(), 2.5);
  EXPECT_DOUBLE_EQ(c.bodies[1].placement.reference_point_body.y(), 0.1);
  EXPECT_EQ(c.les.model, LesCase::Model::dynamic_vreman);
  EXPECT_TRUE(c.les.vreman.dynamic);
  EXPECT_EQ(c.les.vreman.update_every, 6);
  EXPECT_DOUBLE_EQ(c.les.vreman.constant, 0.07);
  EXPECT_EQ(c.mask.min_fluid_cells, 2);

  // attach to a solver: 4×4×4 solid cells of the cube, the bag's cells, hooks installed
  Axis x, y, z;
  for (int i = 0; i <= 32; ++i) x.faces.push_back(4.0 * i / 32);
  for (int i = 0; i <= 16; ++i) y.faces.push_back(2.0 * i / 16), z.faces.push_back(2.0 * i / 16);
  BoundarySet bc;
  bc.faces[0] = {BoundaryType::inflow, {1.0, 0, 0}};
  bc.faces[1] = {BoundaryType::outflow, {}};
  for (int f = 2; f < 6; ++f) bc.faces[static_cast<std::size_t>(f)].type = BoundaryType::free_slip;
  FlowSolver solver(Grid({x, y, z}), bc, SolverSettings{});
  const ImmersedSetup s = setup_immersed(c, solver);
  EXPECT_EQ(s.mask.solid_cells_per_body[0], 64u);
  EXPECT_EQ(s.mask.solid_cells_per_body[1],
            8u);  // centre on a grid vertex: the 8 cells around it (next ring at 0.207 m > r)
  ASSERT_NE(s.les, nullptr);
  EXPECT_EQ(solver.last_loads().size(), 2u);
  EXPECT_TRUE(s.bodies[1].reference_point.isApprox(Eigen::Vector3d(2.5, 1.1, 1.0)));
}

// nu_t_update = "step": ν_t once per step, and the dynamic coefficient then at every evaluation
// unless update_every says otherwise; the default stays "stage" with update_every = 3.
TEST(ImmersedCase, EddyViscosityOncePerStep) {
  auto read = [](const std::string& toml) {
    Config cfg = Config::from_string(toml, "case.toml");
    const ImmersedCase c = read_immersed_case(cfg.root(), folder());
    cfg.finish();
    return c.les;
  };
  const LesCase step = read("[les]\nmodel = \"dynamic-vreman\"\nnu_t_update = \"step\"\n");
  EXPECT_TRUE(step.once_per_step);
  EXPECT_EQ(step.vreman.update_every, 1);
  EXPECT_EQ(read("[les]\nmodel = \"dynamic-vreman\"\nnu_t_update = \"step\"\nupdate_every = 2\n").vreman.update_every,
            2);
  const LesCase stage = read("[les]\nmodel = \"dynamic-vreman\"\n");
  EXPECT_FALSE(stage.once_per_step);
  EXPECT_EQ(stage.vreman.update_every, 3);
}

// [immersed] method: stair-step unless "sharp" is asked for.
TEST(ImmersedCase, ImmersedMethod) {
  auto read = [](const std::string& toml) {
    Config cfg = Config::from_string(toml, "case.toml");
    const ImmersedCase c = read_immersed_case(cfg.root(), folder());
    cfg.finish();
    return c.method;
  };
  EXPECT_EQ(read(""), ImmersedMethod::stair_step);
  EXPECT_EQ(read("[immersed]\nmethod = \"stair_step\"\n"), ImmersedMethod::stair_step);
  EXPECT_EQ(read("[immersed]\nmethod = \"sharp\"\n"), ImmersedMethod::sharp);
  EXPECT_THAT(error_of("[immersed]\nmethod = \"ghost\"\n"), HasSubstr("case.toml:2: immersed.method"));
}

TEST(ImmersedCase, BadInputNamesTheLine) {
  EXPECT_THAT(error_of("[[body]]\nname = \"a b\"\nmesh = \"cube.stl\"\n"), HasSubstr("case.toml:2: body"));
  EXPECT_THAT(error_of("[[body]]\nname = \"a b\"\nmesh = \"cube.stl\"\n"), HasSubstr("letters, digits and '_'"));
  EXPECT_THAT(error_of("[[body]]\nname = \"a\"\nmesh = \"cube.stl\"\n[[body]]\nname = \"a\"\nmesh = \"cube.stl\"\n"),
              HasSubstr("a name not used by another body"));
  EXPECT_THAT(error_of("[[body]]\nname = \"a\"\nmesh = \"cube.stl\"\nalpha_ref_deg = 10.0\n"),
              HasSubstr("alpha_ref_deg and beta_ref_deg together"));
  EXPECT_THAT(error_of("[[body]]\nname = \"a\"\nmesh = \"cube.stl\"\nscale = 0.0\n"), HasSubstr("scale"));
  EXPECT_THAT(error_of("[les]\nmodel = \"smagorinsky\"\n"), HasSubstr("les.model"));
  EXPECT_THAT(error_of("[les]\nmodle = \"vreman\"\n"), HasSubstr("unknown key"));
  EXPECT_THAT(error_of("[les]\nmodel = \"vreman\"\nnu_t_update = \"substep\"\n"), HasSubstr("les.nu_t_update"));
  EXPECT_THAT(error_of("[[body]]\nmesh = \"cube.stl\"\n"), HasSubstr("name"));
}

TEST(ImmersedCase, ForcesColumnsAndTotals) {
  std::vector<ImmersedBody> bodies(2);
  bodies[0].name = "manikin";
  bodies[0].reference_point = {0, 0, 0};
  bodies[1].name = "bag";
  bodies[1].reference_point = {1, 0, 0};
  const auto cols = forces_columns(bodies);
  ASSERT_EQ(cols.size(), 1u + 18u);
  EXPECT_EQ(cols[0], "t");
  EXPECT_EQ(cols[1], "total_Fx");
  EXPECT_EQ(cols[7], "manikin_Fx");
  EXPECT_EQ(cols[18], "bag_Mz");
  std::vector<BodyLoad> loads(2);
  loads[0].momentum = {1, 0, 0};
  loads[1].momentum = {0, 2, 0};  // at x = 1 about the bag's point: moment (0, 0, 2) about the manikin's
  loads[1].angular_momentum = {0, 0, 0.5};
  const auto row = forces_row(0.25, bodies, loads, 1.2);
  ASSERT_EQ(row.size(), cols.size());
  EXPECT_DOUBLE_EQ(row[0], 0.25);
  EXPECT_DOUBLE_EQ(row[1], 1.2);        // total Fx
  EXPECT_DOUBLE_EQ(row[2], 2.4);        // total Fy
  EXPECT_DOUBLE_EQ(row[6], 1.2 * 2.5);  // total Mz = ρ (0.5 + 1 × 2)
  EXPECT_DOUBLE_EQ(row[14], 2.4);       // bag Fy
  EXPECT_DOUBLE_EQ(row[18], 0.6);       // bag Mz about its own point
}

// [forces] average_from_s and [forces.reference]: keys, defaults (the inflow speed, the fluid's
// density, span = length) and the messages when the speed has no default.
TEST(ImmersedCase, ForceReferenceKeysAndDefaults) {
  Config cfg = Config::from_string(R"([forces]
average_from_s = 2.0
[forces.reference]
area_m2 = 0.5
length_m = 0.2
)",
                                   "case.toml");
  const ImmersedCase c = read_immersed_case(cfg.root(), folder());
  cfg.finish();
  ASSERT_TRUE(c.forces.average_from_s);
  EXPECT_DOUBLE_EQ(*c.forces.average_from_s, 2.0);
  EXPECT_THAT(c.forces.average_from_where, HasSubstr("case.toml:2"));
  ASSERT_TRUE(c.forces.reference.given);
  BoundarySet bc;
  bc.faces[0] = {BoundaryType::inflow, {3.0, 4.0, 0.0}};
  bc.faces[1] = {BoundaryType::outflow, {}};
  const auto ref = resolve_force_reference(c.forces.reference, bc, 1.2);
  ASSERT_TRUE(ref);
  EXPECT_DOUBLE_EQ(ref->speed_m_s, 5.0);  // |(3, 4, 0)|
  EXPECT_DOUBLE_EQ(ref->density_kg_m3, 1.2);
  EXPECT_DOUBLE_EQ(ref->span_m, 0.2);
  EXPECT_DOUBLE_EQ(ref->dynamic_pressure_Pa(), 0.5 * 1.2 * 25.0);
  // no reference section: no coefficients
  EXPECT_FALSE(resolve_force_reference(ForceReferenceCase{}, bc, 1.2));
  // given values win over the defaults
  ForceReferenceCase given = c.forces.reference;
  given.speed_m_s = 7.0;
  given.density_kg_m3 = 1000.0;
  given.span_m = 1.5;
  const auto g = resolve_force_reference(given, bc, 1.2);
  EXPECT_DOUBLE_EQ(g->speed_m_s, 7.0);
  EXPECT_DOUBLE_EQ(g->density_kg_m3, 1000.0);
  EXPECT_DOUBLE_EQ(g->span_m, 1.5);
  // no default speed: a periodic box, or two inflow faces that disagree
  auto message = [&](const BoundarySet& b) {
    try {
      resolve_force_reference(c.forces.reference, b, 1.0);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  EXPECT_THAT(message(BoundarySet{}), HasSubstr("case.toml:4: forces.reference.speed_m_s"));
  EXPECT_THAT(message(BoundarySet{}), HasSubstr("no inflow face"));
  BoundarySet two = bc;
  two.faces[2] = {BoundaryType::inflow, {0.0, 1.0, 0.0}};
  EXPECT_THAT(message(two), HasSubstr("different velocities"));
  // an averaging window that would start at or after the end of the run
  EXPECT_NO_THROW(check_forces_case(c.forces, 2.5));
  try {
    check_forces_case(c.forces, 2.0);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("case.toml:2: forces.average_from_s = 2"));
    EXPECT_THAT(m, HasSubstr("time.end_s = 2 s"));
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_THAT(error_of("[forces.reference]\nlength_m = 1.0\n"), HasSubstr("forces.reference.area_m2"));
  EXPECT_THAT(error_of("[forces.reference]\narea_m2 = -1.0\nlength_m = 1.0\n"), HasSubstr("forces.reference.area_m2"));
  EXPECT_THAT(error_of("[forces]\naverage_from = 1.0\n"), HasSubstr("unknown key"));
}

// Coefficient columns against a hand computation: ρ = 1.2 kg/m^3, V = 10 m/s → q = 60 Pa;
// S = 0.5 m^2 → q S = 30 N; c = 0.2 m, b = 2 m.
TEST(ImmersedCase, CoefficientColumnsByHand) {
  std::vector<ImmersedBody> bodies(1);
  bodies[0].name = "bag";
  const auto cols = forces_columns(bodies, true);
  ASSERT_EQ(cols.size(), 1u + 24u);
  EXPECT_EQ(cols[12], "bag_Mz");
  EXPECT_EQ(cols[13], "total_CFx");
  EXPECT_EQ(cols[18], "total_CMz");
  EXPECT_EQ(cols[19], "bag_CFx");
  EXPECT_EQ(cols[24], "bag_CMz");
  const ForceReference ref{.speed_m_s = 10.0, .density_kg_m3 = 1.2, .area_m2 = 0.5, .length_m = 0.2, .span_m = 2.0};
  std::vector<BodyLoad> loads(1);
  loads[0].momentum = {2.5, -1.0, 0.5};          // × ρ = 1.0 kg/m^3 of the flow: F = (2.5, -1, 0.5) N
  loads[0].angular_momentum = {3.0, 1.5, -6.0};  // M = (3, 1.5, -6) N m
  const auto row = forces_row(0.5, bodies, loads, 1.0, &ref);
  ASSERT_EQ(row.size(), cols.size());
  EXPECT_DOUBLE_EQ(row[13], 2.5 / 30);  // C_Fx = F_x / (q S)
  EXPECT_DOUBLE_EQ(row[14], -1.0 / 30);
  EXPECT_DOUBLE_EQ(row[15], 0.5 / 30);
  EXPECT_DOUBLE_EQ(row[16], 3.0 / (30 * 2.0));                             // C_Mx = M_x / (q S b) = 0.05
  EXPECT_DOUBLE_EQ(row[17], 1.5 / (30 * 0.2));                             // C_My = M_y / (q S c) = 0.25
  EXPECT_DOUBLE_EQ(row[18], -6.0 / (30 * 2.0));                            // C_Mz = M_z / (q S b) = -0.1
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(row[19 + k], row[13 + k]);  // one body: total = body
  // a resumed row with stale coefficients gets the current ones
  std::vector<double> old = row;
  const ForceReference twice{.speed_m_s = 10.0, .density_kg_m3 = 2.4, .area_m2 = 0.5, .length_m = 0.2, .span_m = 2.0};
  append_coefficients(old, 2, twice);
  ASSERT_EQ(old.size(), row.size());
  EXPECT_DOUBLE_EQ(old[13], 2.5 / 60);
}

// Bad bodies found when the case is attached to a solver, before any step: a mesh in mm (the
// message gives both sizes and the factor), a body too close to a boundary (the body, the face
// and the gap in cells), each one line.
TEST(ImmersedCase, BodyTooLargeOrTooCloseToABoundary) {
  Axis x, y, z;
  for (int i = 0; i <= 32; ++i) x.faces.push_back(4.0 * i / 32);  // 0.125 m cells
  for (int i = 0; i <= 16; ++i) y.faces.push_back(2.0 * i / 16), z.faces.push_back(2.0 * i / 16);
  BoundarySet bc;
  bc.faces[0] = {BoundaryType::inflow, {1.0, 0, 0}};
  bc.faces[1] = {BoundaryType::outflow, {}};
  for (int f = 2; f < 6; ++f) bc.faces[static_cast<std::size_t>(f)].type = BoundaryType::free_slip;
  auto setup_error = [&](const std::string& toml) {
    try {
      Config cfg = Config::from_string(toml, "case.toml");
      const ImmersedCase c = read_immersed_case(cfg.root(), folder());
      cfg.finish();
      FlowSolver solver(Grid({x, y, z}), bc, SolverSettings{});
      setup_immersed(c, solver);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no InputError)");
  };
  const std::string mm =
      setup_error("[[body]]\nname = \"cube\"\nmesh = \"cube_mm.stl\"\ntranslation_m = [2.0, 1.0, 1.0]\n");
  EXPECT_THAT(mm, HasSubstr("body 'cube'"));
  EXPECT_THAT(mm, HasSubstr("500 m across in x but the domain is 4 m"));
  EXPECT_THAT(mm, HasSubstr("scale = 0.001, a mesh in mm, would make it 0.5 m"));
  EXPECT_EQ(mm.find('\n'), std::string::npos);
  // the same mesh with its scale given fits
  EXPECT_EQ(setup_error(
                "[[body]]\nname = \"cube\"\nmesh = \"cube_mm.stl\"\nscale = 0.001\ntranslation_m = [2.0, 1.0, 1.0]\n"),
            "(no InputError)");
  // 0.5 m cube centred 0.375 m from y_max = 2: it covers y up to 1.875, the cells to j = 14 (centre
  // 1.8125), leaving one fluid cell (j = 15) where min_fluid_cells = 2 asks for two
  const std::string close =
      setup_error("[[body]]\nname = \"cube\"\nmesh = \"cube.stl\"\ntranslation_m = [2.0, 1.625, 1.0]\n");
  EXPECT_THAT(close, HasSubstr("body 'cube'"));
  EXPECT_THAT(close, HasSubstr("leaves 1 fluid cell(s) between it and the y_max boundary (at least 2 needed)"));
  // with min_fluid_cells = 1 it is accepted
  EXPECT_EQ(setup_error("[[body]]\nname = \"cube\"\nmesh = \"cube.stl\"\ntranslation_m = [2.0, 1.625, 1.0]\n"
                        "[forces]\nmin_fluid_cells = 1\n"),
            "(no InputError)");
}

}  // namespace
}  // namespace fast::flow
