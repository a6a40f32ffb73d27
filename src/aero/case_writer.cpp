#include "aero/case_writer.hpp"

#include <fmt/format.h>

#include "core/atomic_file.hpp"
#include "core/csv.hpp"
#include "core/version.hpp"

namespace fast::aero {

namespace {
// A velocity component below this fraction of the speed counts as along the face (free slip).
constexpr double kLateralFlowTolerance = 1e-6;
std::string num(double x) {
  return format_number(x);
}
std::string vec(const Vec3<frame::Cfd>& v) {
  return fmt::format("[{}, {}, {}]", num(v.x()), num(v.y()), num(v.z()));
}
}  // namespace

std::string case_toml(const FlowCase& c) {
  std::string s;
  s += fmt::format("# Flow case written by {} (aero module). CFD axes: x along the nominal free stream,\n",
                   version_line());
  s += "# y along the body's head-feet axis; lengths m, velocities m/s. Schema: docs/flow.md.\n\n";
  s += "[case]\n";
  s += fmt::format("name = \"{}\"\n\n", c.name);
  s += "[fluid]\n";
  s += fmt::format("nu_m2_s = {}\n", num(c.viscosity_m2_s));
  s += fmt::format("density_kg_m3 = {}\n\n", num(c.density_kg_m3));
  s += "[time]\n";
  s += fmt::format("end_s = {}\n", num(c.end_time_s));
  s += fmt::format("cfl = {}\n\n", num(c.cfl));
  s += "[grid]\n";
  s += fmt::format("growth_limit = {}\n\n",
                   num(std::max({c.grid[0].growth, c.grid[1].growth, c.grid[2].growth}) + 0.01));
  static const char* axis_names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const AxisPlan& a = c.grid[static_cast<std::size_t>(d)];
    s += fmt::format("[grid.{}]\n", axis_names[d]);
    s += "type = \"clustered\"\n";
    s += fmt::format("min_m = {}\nmax_m = {}\n", num(a.min), num(a.max));
    s += fmt::format("refine_min_m = {}\nrefine_max_m = {}\n", num(a.refine_min), num(a.refine_max));
    s += fmt::format("spacing_m = {}\ngrowth = {}\nmax_spacing_m = {}\n\n", num(a.spacing), num(a.growth),
                     num(a.max_spacing));
  }
  // Each face by the sign of the free stream's normal component there: inflow (the whole vector)
  // where the free stream enters, outflow where it leaves, free slip where it runs along the face
  // (or the far field, inflow, with far_field_sides: a test with rate runs).
  // A run away from the test's reference angles has a lateral component (V sin 30° at 30° off):
  // free-slip side walls would block it and turn the flow back toward +x near the body.
  s += "[boundary]\n";
  const double speed = c.inflow_m_s.norm();
  static const char* face_names[3][2] = {{"x_min", "x_max"}, {"y_min", "y_max"}, {"z_min", "z_max"}};
  for (int d = 0; d < 3; ++d) {
    const double u = c.inflow_m_s.v[d];
    for (int side = 0; side < 2; ++side) {
      const double into = side == 0 ? u : -u;  // component pointing into the domain through this face
      if (into > kLateralFlowTolerance * speed)
        s += fmt::format("{} = {{ type = \"inflow\", velocity_m_s = {} }}\n", face_names[d][side], vec(c.inflow_m_s));
      else if (into < -kLateralFlowTolerance * speed)
        s += fmt::format("{} = {{ type = \"outflow\" }}\n", face_names[d][side]);
      else if (c.far_field_sides)  // the far field, also where the free stream runs along the face
        s += fmt::format("{} = {{ type = \"inflow\", velocity_m_s = {} }}\n", face_names[d][side], vec(c.inflow_m_s));
      else
        s += fmt::format("{} = {{ type = \"free_slip\" }}\n", face_names[d][side]);
    }
  }
  s += "\n";
  s += "[initial]\n";
  s += "type = \"uniform\"\n";
  s += fmt::format("velocity_m_s = {}\n\n", vec(c.inflow_m_s));
  s += "[output]\n";
  s += fmt::format("vtk_interval_s = {}\n\n", num(c.output_interval_s));
  // Bodies (already in CFD axes: no placement rotation), their moment reference point (the cg, in
  // the bodies' coordinates) and the subgrid model: the immersed-body keys of the flow case.
  for (const auto& [name, file] : c.bodies) {
    s += "[[body]]\n";
    s += fmt::format("name = \"{}\"\nmesh = \"{}\"\n", name, file);
    s += fmt::format("reference_point_m = {}\n\n", vec(c.moment_reference_m));
  }
  // A rate run: the frame turns with the body about the cg (the solver's rotating-frame section).
  if (c.frame) {
    s += "# Rate run: the frame (and the body fixed in it) turns at rotation_rad_s about center_m (the cg).\n";
    s += "[frame]\n";
    s += fmt::format("rotation_rad_s = {}\n", vec(c.frame->rotation_rad_s));
    s += fmt::format("center_m = {}\n\n", vec(c.frame->center_m));
  }
  s += "[immersed]\n";
  s += fmt::format("method = \"{}\"\n\n", c.immersed_method);
  s += "[les]\n";
  s += fmt::format("model = \"{}\"\n", c.sgs_model);
  return s;
}

void write_case_toml(const std::filesystem::path& file, const FlowCase& c) {
  write_file_atomic(file, case_toml(c));
}

}  // namespace fast::aero
