#include "flow/immersed_case.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/units.hpp"
#include "flow/sharp_forcing.hpp"
#include "mesh/mesh_io.hpp"

namespace fast::flow {

namespace {

Eigen::Vector3d vec3(const Section& s, std::string_view key, std::vector<double> def) {
  const auto v = s.reals(key, 3, {}, def);
  return {v[0], v[1], v[2]};
}

}  // namespace

ImmersedCase read_immersed_case(const Section& root, const std::filesystem::path& folder) {
  ImmersedCase c;
  for (const Section& b : root.sections("body")) {
    BodyCase bc;
    bc.where = b.where("name");
    bc.name = b.text("name");
    if (bc.name.empty() || !std::all_of(bc.name.begin(), bc.name.end(), [](char ch) {
          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
        }))
      b.fail("name", "letters, digits and '_' (it names the columns of forces.csv)");
    for (const auto& other : c.bodies)
      if (other.name == bc.name) b.fail("name", "a name not used by another body", "first used at " + other.where);
    bc.mesh = b.text("mesh");
    if (bc.mesh.is_relative()) bc.mesh = folder / bc.mesh;
    bc.placement.scale = b.real("scale", {.def = 1.0, .min = 0.0, .min_open = true});
    const Eigen::Vector3d t = vec3(b, "translation_m", {0, 0, 0});
    const auto alpha = b.optional_real("alpha_ref_deg", {.min = -180.0, .max = 180.0});
    const auto beta = b.optional_real("beta_ref_deg", {.min = -90.0, .max = 90.0});
    Rotation<frame::Cfd, frame::Body> rot;
    if (alpha.has_value() != beta.has_value())
      b.fail(alpha ? "beta_ref_deg" : "alpha_ref_deg", "alpha_ref_deg and beta_ref_deg together (or neither)");
    if (alpha) {
      try {
        rot = body_to_cfd(units::deg_to_rad(*alpha), units::deg_to_rad(*beta));
      } catch (const std::invalid_argument& e) {
        b.fail("alpha_ref_deg", "reference angles for which body_to_cfd is defined", e.what());
      }
    }
    bc.placement.transform = RigidTransform<frame::Cfd, frame::Body>{rot, Vec3<frame::Cfd>(t)};
    bc.placement.reference_point_body = vec3(b, "reference_point_m", {0, 0, 0});
    bc.spin = vec3(b, "spin_rad_s", {0, 0, 0});
    c.bodies.push_back(std::move(bc));
  }

  const Section immersed = root.section("immersed");
  c.method = immersed.text("method", {.def = "stair_step", .choices = {"stair_step", "sharp"}}) == "sharp"
                 ? ImmersedMethod::sharp
                 : ImmersedMethod::stair_step;

  const Section les = root.section("les");
  const std::string model = les.text("model", {.def = "none", .choices = {"none", "vreman", "dynamic-vreman"}});
  c.les.model = model == "vreman" ? LesCase::Model::vreman
                                  : (model == "dynamic-vreman" ? LesCase::Model::dynamic_vreman : LesCase::Model::none);
  c.les.vreman.constant = les.real("constant", {.def = vreman_default_constant, .min = 0.0});
  c.les.vreman.test_filter_ratio = les.real("test_filter_ratio", {.def = 2.0, .min = 1.0, .min_open = true});
  c.les.once_per_step = les.text("nu_t_update", {.def = "stage", .choices = {"stage", "step"}}) == "step";
  c.les.vreman.update_every =
      static_cast<int>(les.integer("update_every", {.def = c.les.once_per_step ? 1 : 3, .min = 1}));
  c.les.vreman.dynamic = c.les.model == LesCase::Model::dynamic_vreman;

  const Section forces = root.section("forces");
  c.mask.min_fluid_cells = static_cast<int>(forces.integer("min_fluid_cells", {.def = 2, .min = 0}));
  c.forces.surface_check = forces.boolean("surface_check", false);
  c.forces.average_from_s = forces.optional_real("average_from_s", {.min = 0.0});
  if (c.forces.average_from_s) c.forces.average_from_where = forces.where("average_from_s");
  const Section ref = forces.section("reference");
  if (ref.present()) {
    auto& r = c.forces.reference;
    r.given = true;
    r.where = ref.where("area_m2");
    r.area_m2 = ref.real("area_m2", {.min = 0.0, .min_open = true});
    r.length_m = ref.real("length_m", {.min = 0.0, .min_open = true});
    r.span_m = ref.optional_real("span_m", {.min = 0.0, .min_open = true});
    r.speed_m_s = ref.optional_real("speed_m_s", {.min = 0.0, .min_open = true});
    r.density_kg_m3 = ref.optional_real("density_kg_m3", {.min = 0.0, .min_open = true});
  }
  return c;
}

void check_forces_case(const ForcesCase& f, double end_time_s) {
  if (f.average_from_s && *f.average_from_s >= end_time_s)
    throw InputError(
        ErrorContext{.file = f.average_from_where,
                     .key = "forces.average_from_s",
                     .value = fmt::format("{:g}", *f.average_from_s),
                     .expected = fmt::format("a start before the end of the run, time.end_s = {:g} s", end_time_s),
                     .detail = "the averaging window would be empty"});
}

std::optional<ForceReference> resolve_force_reference(const ForceReferenceCase& r, const BoundarySet& bc,
                                                      double fluid_density) {
  if (!r.given) return std::nullopt;
  ForceReference ref;
  ref.area_m2 = r.area_m2;
  ref.length_m = r.length_m;
  ref.span_m = r.span_m.value_or(r.length_m);
  ref.density_kg_m3 = r.density_kg_m3.value_or(fluid_density);
  if (r.speed_m_s) {
    ref.speed_m_s = *r.speed_m_s;
    return ref;
  }
  // the free stream: the inflow velocity, the same on every inflow face
  auto fail = [&](const std::string& why) {
    throw InputError(ErrorContext{
        .file = r.where, .key = "forces.reference.speed_m_s", .expected = "a reference speed, m/s", .detail = why});
  };
  std::optional<std::array<double, 3>> inflow;
  for (int f = 0; f < 6; ++f) {
    const FaceBoundary& face = bc.faces[static_cast<std::size_t>(f)];
    if (face.type != BoundaryType::inflow) continue;
    if (inflow && *inflow != face.velocity)
      fail(fmt::format("the inflow faces have different velocities (face {}), so there is no default",
                       BoundarySet::face_name(f)));
    inflow = face.velocity;
  }
  if (!inflow) fail("the case has no inflow face to take it from");
  ref.speed_m_s = std::hypot((*inflow)[0], (*inflow)[1], (*inflow)[2]);
  if (!(ref.speed_m_s > 0)) fail("the inflow velocity is zero");
  return ref;
}

ImmersedSetup setup_immersed(const ImmersedCase& c, FlowSolver& solver) {
  ImmersedSetup s;
  for (const auto& b : c.bodies) {
    const auto mesh = mesh::read_mesh<frame::Body>(b.mesh);
    s.bodies.push_back(place_body(b.name, mesh, b.placement, b.mesh.filename().string() + ", " + b.where));
    s.bodies.back().spin = b.spin;
    if (c.forces.surface_check && c.method == ImmersedMethod::stair_step && b.spin.squaredNorm() > 0)
      throw InputError(
          ErrorContext{.key = "forces.surface_check",
                       .value = "true",
                       .expected = "false with a spinning body (the surface evaluations assume bodies at rest)",
                       .detail = "body '" + b.name + "' has spin_rad_s"});
    log::info("body '{}': {} triangles, volume {:.4g} m^3 (mesh units), {} shell(s)", b.name, mesh.triangles.size(),
              s.bodies.back().report.signed_volume, s.bodies.back().report.shells.size());
  }
  if (!s.bodies.empty()) {
    const bool sharp = c.method == ImmersedMethod::sharp;
    s.method = c.method;
    s.mask =
        sharp ? build_sharp_mask(solver.grid(), s.bodies, c.mask) : build_solid_mask(solver.grid(), s.bodies, c.mask);
    for (std::size_t b = 0; b < s.bodies.size(); ++b)
      log::info("body '{}': {} solid cells", s.bodies[b].name, s.mask.solid_cells_per_body[b]);
    const BoundarySet& bc = solver.boundaries();
    if (sharp) {
      auto hook = std::make_unique<SharpForcing>(solver.grid(), s.bodies, s.mask, &solver.block());
      hook->set_frame(solver.grid(), bc.frame, bc.free_stream());
      log::info("sharp interface: {} inside ({} of them ghosts) and {} interface velocity points on this rank",
                hook->inside_points(), hook->ghost_points(), hook->interface_points());
      s.surface_integral = c.forces.surface_check;
      if (bc.frame.active()) solver.set_frame_exempt_faces({s.mask.n, hook->forced_points()});
      solver.set_forcing(std::move(hook));
    } else if (c.forces.surface_check) {
      auto hook = std::make_unique<BalancedDirectForcing>(solver.grid(), bc, solver.settings().nu, s.bodies, s.mask,
                                                          &solver.block());
      hook->set_frame(solver.grid(), bc.frame, bc.free_stream());
      s.surface_check = hook.get();
      solver.set_forcing(std::move(hook));
    } else {
      auto hook = std::make_unique<DirectForcing>(solver.grid(), s.bodies, s.mask, &solver.block());
      hook->set_frame(solver.grid(), bc.frame, bc.free_stream());
      solver.set_forcing(std::move(hook));
    }
    // a rotating frame's Coriolis term stays off the solid faces (they hold the body's velocity)
    if (bc.frame.active() && !sharp) solver.set_frame_exempt_faces({s.mask.n, s.mask.face_body});
  }
  if (c.les.model != LesCase::Model::none) {
    auto model = std::make_unique<VremanModel>(c.les.vreman);
    model->set_viscosity(solver.settings().nu);  // the dynamic procedure (You & Moin) needs ν
    if (!s.bodies.empty()) model->set_solid_cells(s.mask.solid_cells_mask(solver.block().offset, solver.block().local));
    model->set_frame_rotation(solver.boundaries().frame.rotation);
    s.les = model.get();
    solver.set_eddy_viscosity(std::move(model), c.les.once_per_step ? FlowSolver::EddyViscosityUpdate::once_per_step
                                                                    : FlowSolver::EddyViscosityUpdate::every_stage);
  }
  return s;
}

std::vector<std::string> forces_columns(const std::vector<ImmersedBody>& bodies, bool coefficients) {
  std::vector<std::string> cols{"t"};
  auto add = [&](const std::string& who, const char* prefix) {
    for (const char* q : {"Fx", "Fy", "Fz", "Mx", "My", "Mz"}) cols.push_back(who + "_" + prefix + q);
  };
  for (const char* prefix : {"", "C"}) {
    if (*prefix && !coefficients) break;
    add("total", prefix);
    for (const auto& b : bodies) add(b.name, prefix);
  }
  return cols;
}

void append_coefficients(std::vector<double>& row, std::size_t whos, const ForceReference& r) {
  const std::size_t dimensional = 1 + 6 * whos;
  if (row.size() < dimensional)
    throw RuntimeError(fmt::format("forces: a row of {} values for {} force sets", row.size(), whos));
  row.resize(dimensional);
  const double qs = r.dynamic_pressure_Pa() * r.area_m2;
  // per "who": forces by q S, rolling and yawing moments by q S b, pitching moment by q S c
  const double scale[6] = {qs, qs, qs, qs * r.span_m, qs * r.length_m, qs * r.span_m};
  for (std::size_t w = 0; w < whos; ++w)
    for (std::size_t q = 0; q < 6; ++q) row.push_back(row[1 + 6 * w + q] / scale[q]);
}

std::vector<double> forces_row(double t, const std::vector<ImmersedBody>& bodies, const std::vector<BodyLoad>& loads,
                               double density, const ForceReference* reference) {
  if (loads.size() != bodies.size())
    throw RuntimeError(fmt::format("forces: {} loads for {} bodies", loads.size(), bodies.size()));
  std::vector<double> row{t};
  Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
  const Eigen::Vector3d r0 = bodies.empty() ? Eigen::Vector3d::Zero() : bodies[0].reference_point;
  std::vector<double> per_body;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Eigen::Vector3d f =
        density * Eigen::Vector3d(loads[b].momentum[0], loads[b].momentum[1], loads[b].momentum[2]);
    const Eigen::Vector3d m = density * Eigen::Vector3d(loads[b].angular_momentum[0], loads[b].angular_momentum[1],
                                                        loads[b].angular_momentum[2]);
    F += f;
    M += m + (bodies[b].reference_point - r0).cross(f);  // moved to the first body's reference point
    for (int c = 0; c < 3; ++c) per_body.push_back(f[c]);
    for (int c = 0; c < 3; ++c) per_body.push_back(m[c]);
  }
  for (int c = 0; c < 3; ++c) row.push_back(F[c]);
  for (int c = 0; c < 3; ++c) row.push_back(M[c]);
  row.insert(row.end(), per_body.begin(), per_body.end());
  if (reference) append_coefficients(row, bodies.size() + 1, *reference);
  return row;
}

}  // namespace fast::flow
