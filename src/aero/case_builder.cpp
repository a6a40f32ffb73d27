#include "aero/case_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <system_error>

#include "aero/case_writer.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "mesh/mesh_io.hpp"

namespace fast::aero {

using frame::Body;
using frame::Cfd;

int cells_per_length_for_level(const std::string& level) {
  if (level == "coarse") return 16;
  if (level == "medium") return 32;
  if (level == "fine") return 64;
  throw InputError(ErrorContext{
      .key = "--grid", .value = level, .expected = "coarse, medium, fine or a number of cells per body length"});
}

long long TestGeometry::estimated_cells() const {
  long long n = 1;
  for (const auto& a : grid) n *= a.estimated_cells;
  return n;
}

int clustered_cell_count(const AxisPlan& a) {
  int n = static_cast<int>(std::ceil((a.refine_max - a.refine_min) / a.spacing - 1e-9));
  for (double gap : {a.refine_min - a.min, a.max - a.refine_max}) {
    double covered = 0, w = a.spacing;
    while (covered < gap - 1e-9 * a.spacing) {
      w = std::min(w * a.growth, a.max_spacing > 0 ? a.max_spacing : w * a.growth);
      covered += w;
      ++n;
    }
  }
  return n;
}

TestGeometry place_configuration(const AeroConfiguration& c, double alpha_ref, double beta_ref,
                                 const PlacementOptions& o) {
  if (c.parts.empty())
    throw InputError(ErrorContext{.key = "configuration", .value = c.name, .detail = "no body parts to place"});
  if (!(o.inflow_fraction > 0 && o.inflow_fraction < 1))
    throw InputError(
        ErrorContext{.key = "inflow_fraction", .value = fmt::format("{}", o.inflow_fraction), .expected = "0 < f < 1"});
  if (o.cells_per_length < 2)
    throw InputError(
        ErrorContext{.key = "cells_per_length", .value = std::to_string(o.cells_per_length), .expected = ">= 2"});
  TestGeometry g;
  g.alpha_ref = alpha_ref;
  g.beta_ref = beta_ref;
  try {
    g.rotation = body_to_cfd(alpha_ref, beta_ref);
  } catch (const std::invalid_argument&) {
    throw InputError(ErrorContext{.key = "reference angles",
                                  .value = fmt::format("alpha {} deg, beta {} deg", alpha_ref * 180 / std::numbers::pi,
                                                       beta_ref * 180 / std::numbers::pi),
                                  .expected = "a free stream not along the body x axis"});
  }
  // Box of the rotated parts (rotation about the cg, the body origin).
  mesh::BoundingBox rotated;
  for (const auto& p : c.parts)
    for (const auto& v : p.mesh.vertices) rotated.expand((g.rotation * Vec3<Body>(v)).v);
  const Eigen::Vector3d size = rotated.size();
  g.body_length = size.maxCoeff();
  if (!(g.body_length > 0))
    throw InputError(ErrorContext{.key = "configuration", .value = c.name, .detail = "the parts have no extent"});
  const double D = g.body_length;
  const double Lx = o.domain_length * D, Ly = o.domain_width * D, Lz = o.domain_height * D;
  const Eigen::Vector3d target(o.inflow_fraction * Lx, 0.0, 0.0);
  g.translation = Vec3<Cfd>(target - rotated.center());
  g.body_box.lo = rotated.lo + g.translation.v;
  g.body_box.hi = rotated.hi + g.translation.v;
  const double lo[3] = {0.0, -0.5 * Ly, -0.5 * Lz}, hi[3] = {Lx, 0.5 * Ly, 0.5 * Lz};
  for (int d = 0; d < 3; ++d) {
    AxisPlan& a = g.grid[static_cast<std::size_t>(d)];
    a.min = lo[d];
    a.max = hi[d];
    a.spacing = D / o.cells_per_length;
    a.refine_min = g.body_box.lo[d] - o.refine_margin * D;
    a.refine_max = g.body_box.hi[d] + o.refine_margin * D;
    a.growth = o.growth;
    a.max_spacing = std::max(o.max_spacing_factor * D, a.spacing);
    if (a.refine_min <= a.min || a.refine_max >= a.max)
      throw InputError(ErrorContext{
          .key = "domain",
          .value = fmt::format("axis {} [{}, {}] m", "xyz"[d], a.min, a.max),
          .expected = fmt::format("a domain containing the refined box [{}, {}] m", a.refine_min, a.refine_max),
          .detail = "enlarge the domain factors or move the body (inflow_fraction)"});
    a.estimated_cells = clustered_cell_count(a);
  }
  return g;
}

Vec3<Body> body_rates_rad_s(const std::array<double, 3>& h, double V, const ReferenceGeometry& ref) {
  return Vec3<Body>(h[0] * 2 * V / ref.span_m, h[1] * 2 * V / ref.length_m, h[2] * 2 * V / ref.span_m);
}

double inflow_angle(const TestGeometry& g, const RunInputs& run) {
  const Vec3<Cfd> u = cfd_inflow(g.rotation, {1.0, run.alpha, run.beta});
  return std::acos(std::clamp(u.x() / u.norm(), -1.0, 1.0));
}

void check_run_angles(const TestGeometry& g, const RunInputs& run, const PlacementOptions& o) {
  const double angle_deg = inflow_angle(g, run) * 180 / std::numbers::pi;
  if (angle_deg > o.max_inflow_angle_deg + 1e-9)
    throw InputError(ErrorContext{
        .key = "alpha/beta",
        .value = fmt::format("alpha {:.6g} deg, beta {:.6g} deg", run.alpha * 180 / std::numbers::pi,
                             run.beta * 180 / std::numbers::pi),
        .expected = fmt::format(
            "a free stream within {} deg of the test grid's axis (reference alpha {:.6g} deg, beta {:.6g} deg)",
            o.max_inflow_angle_deg, g.alpha_ref * 180 / std::numbers::pi, g.beta_ref * 180 / std::numbers::pi),
        .detail = fmt::format("this run's inflow is {:.1f} deg off +x; split the test or raise max_inflow_angle_deg",
                              angle_deg)});
}

FlowCase make_flow_case(const TestGeometry& g, const std::vector<std::string>& part_names,
                        const ReferenceGeometry& reference, const RunInputs& run, const FlowRunSettings& s,
                        const std::string& name) {
  if (!(run.airspeed_m_s > 0))
    throw InputError(
        ErrorContext{.key = "--speed", .value = fmt::format("{}", run.airspeed_m_s), .expected = "> 0 m/s"});
  FlowCase fc;
  fc.name = name;
  fc.grid = g.grid;
  fc.inflow_m_s = cfd_inflow(g.rotation, {run.airspeed_m_s, run.alpha, run.beta});
  fc.viscosity_m2_s = run.viscosity_m2_s;
  fc.density_kg_m3 = run.density_kg_m3;
  const double flow_time = g.body_length / run.airspeed_m_s;
  fc.end_time_s = s.flow_lengths * flow_time;
  fc.cfl = s.cfl;
  fc.sgs_model = s.sgs_model;
  fc.immersed_method = s.immersed_method;
  fc.output_interval_s = s.output_interval_lengths * flow_time;
  for (const auto& n : part_names) fc.bodies.emplace_back(n, "bodies/" + n + ".stl");
  fc.moment_reference_m = g.cg();
  fc.dynamic_pressure_Pa = dynamic_pressure(run.density_kg_m3, run.airspeed_m_s);
  fc.reference = reference;
  fc.far_field_sides = s.far_field_sides || run.is_rate_run();
  if (run.is_rate_run())
    fc.frame = RotatingFrame{g.rotation * body_rates_rad_s(run.rate_hat, run.airspeed_m_s, reference), g.cg()};
  return fc;
}

void write_test_template(const std::filesystem::path& dir, const TestGeometry& g, const AeroConfiguration& c) {
  std::filesystem::create_directories(dir / "bodies");
  for (const auto& p : c.parts)
    mesh::write_stl(dir / "bodies" / (p.name + ".stl"), mesh::transformed(p.mesh, g.transform()),
                    mesh::StlFormat::binary);
  write_file_atomic(dir / "geometry.json", test_geometry_json(g));
}

std::filesystem::path build_run_case(const std::filesystem::path& run_dir, const std::filesystem::path& template_dir,
                                     const TestGeometry& g, const std::vector<std::string>& part_names,
                                     const ReferenceGeometry& reference, const RunInputs& run,
                                     const FlowRunSettings& s) {
  std::filesystem::create_directories(run_dir / "bodies");
  for (const auto& n : part_names) {
    const auto src = template_dir / "bodies" / (n + ".stl");
    const auto dst = run_dir / "bodies" / (n + ".stl");
    if (!std::filesystem::exists(src))
      throw RuntimeError(
          ErrorContext{.file = src.string(),
                       .detail = "the test template is missing (folder deleted?); delete and create the test again"});
    std::error_code ec;
    std::filesystem::remove(dst, ec);
    std::filesystem::create_hard_link(src, dst, ec);
    if (ec) std::filesystem::copy_file(src, dst, std::filesystem::copy_options::overwrite_existing);
  }
  const FlowCase fc = make_flow_case(g, part_names, reference, run, s, run_dir.filename().string());
  const auto case_file = run_dir / "case.toml";
  write_case_toml(case_file, fc);
  RunDescriptor d;
  d.inputs = run;
  d.rotation = g.rotation;
  d.cg_m = g.cg();
  d.reference = reference;
  d.end_time_s = fc.end_time_s;
  write_run_descriptor(run_dir, d);
  return case_file;
}

// --- JSON ---------------------------------------------------------------------------------------

namespace {
nlohmann::json matrix_json(const Eigen::Matrix3d& m) {
  return {{m(0, 0), m(0, 1), m(0, 2)}, {m(1, 0), m(1, 1), m(1, 2)}, {m(2, 0), m(2, 1), m(2, 2)}};
}
Eigen::Matrix3d matrix_from(const nlohmann::json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m(r, c) = j.at(static_cast<std::size_t>(r)).at(static_cast<std::size_t>(c)).get<double>();
  return m;
}
nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d vec_from(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
}  // namespace

std::string test_geometry_json(const TestGeometry& g) {
  nlohmann::json j;
  j["alpha_ref_rad"] = g.alpha_ref;
  j["beta_ref_rad"] = g.beta_ref;
  j["body_to_cfd"] = matrix_json(g.rotation.matrix());
  j["cg_cfd_m"] = vec_json(g.translation.v);
  j["body_box_lo_m"] = vec_json(g.body_box.lo);
  j["body_box_hi_m"] = vec_json(g.body_box.hi);
  j["body_length_m"] = g.body_length;
  for (const auto& a : g.grid)
    j["grid"].push_back({{"min", a.min},
                         {"max", a.max},
                         {"refine_min", a.refine_min},
                         {"refine_max", a.refine_max},
                         {"spacing", a.spacing},
                         {"growth", a.growth},
                         {"max_spacing", a.max_spacing},
                         {"estimated_cells", a.estimated_cells}});
  j["estimated_cells"] = g.estimated_cells();
  return j.dump(2);
}

TestGeometry test_geometry_from_json(const std::string& text) {
  try {
    const auto j = nlohmann::json::parse(text);
    TestGeometry g;
    g.alpha_ref = j.at("alpha_ref_rad").get<double>();
    g.beta_ref = j.at("beta_ref_rad").get<double>();
    g.rotation = Rotation<Cfd, Body>(matrix_from(j.at("body_to_cfd")));
    g.translation = Vec3<Cfd>(vec_from(j.at("cg_cfd_m")));
    g.body_box.lo = vec_from(j.at("body_box_lo_m"));
    g.body_box.hi = vec_from(j.at("body_box_hi_m"));
    g.body_length = j.at("body_length_m").get<double>();
    for (std::size_t d = 0; d < 3; ++d) {
      const auto& a = j.at("grid").at(d);
      g.grid[d] = {a.at("min").get<double>(),         a.at("max").get<double>(),
                   a.at("refine_min").get<double>(),  a.at("refine_max").get<double>(),
                   a.at("spacing").get<double>(),     a.at("growth").get<double>(),
                   a.at("max_spacing").get<double>(), a.at("estimated_cells").get<int>()};
    }
    return g;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        ErrorContext{.key = "test geometry", .detail = std::string("unreadable stored geometry: ") + e.what()});
  }
}

void write_run_descriptor(const std::filesystem::path& run_dir, const RunDescriptor& d) {
  nlohmann::json j;
  j["alpha_deg"] = d.inputs.alpha * 180 / std::numbers::pi;
  j["beta_deg"] = d.inputs.beta * 180 / std::numbers::pi;
  j["airspeed_m_s"] = d.inputs.airspeed_m_s;
  j["density_kg_m3"] = d.inputs.density_kg_m3;
  j["viscosity_m2_s"] = d.inputs.viscosity_m2_s;
  j["body_to_cfd"] = matrix_json(d.rotation.matrix());
  j["cg_cfd_m"] = vec_json(d.cg_m.v);
  j["reference"] = {
      {"area_m2", d.reference.area_m2}, {"length_m", d.reference.length_m}, {"span_m", d.reference.span_m}};
  j["case_file"] = d.case_file;
  j["output_dir"] = d.output_dir;
  j["end_time_s"] = d.end_time_s;
  if (d.inputs.is_rate_run()) {
    j["rate_hat"] = d.inputs.rate_hat;
    j["body_rates_rad_s"] = vec_json(body_rates_rad_s(d.inputs.rate_hat, d.inputs.airspeed_m_s, d.reference).v);
  }
  write_file_atomic(run_dir / "aero_run.json", j.dump(2));
}

RunDescriptor read_run_descriptor(const std::filesystem::path& run_dir) {
  const auto file = run_dir / "aero_run.json";
  if (!std::filesystem::exists(file))
    throw InputError(
        ErrorContext{.file = file.string(), .detail = "no run descriptor (not a case folder written by fast aero)"});
  try {
    const auto j = nlohmann::json::parse(read_file(file));
    RunDescriptor d;
    d.inputs.alpha = j.at("alpha_deg").get<double>() * std::numbers::pi / 180;
    d.inputs.beta = j.at("beta_deg").get<double>() * std::numbers::pi / 180;
    d.inputs.airspeed_m_s = j.at("airspeed_m_s").get<double>();
    d.inputs.density_kg_m3 = j.at("density_kg_m3").get<double>();
    d.inputs.viscosity_m2_s = j.at("viscosity_m2_s").get<double>();
    d.rotation = Rotation<Cfd, Body>(matrix_from(j.at("body_to_cfd")));
    d.cg_m = Vec3<Cfd>(vec_from(j.at("cg_cfd_m")));
    d.reference = {j.at("reference").at("area_m2").get<double>(), j.at("reference").at("length_m").get<double>(),
                   j.at("reference").at("span_m").get<double>()};
    d.case_file = j.at("case_file").get<std::string>();
    d.output_dir = j.at("output_dir").get<std::string>();
    d.end_time_s = j.at("end_time_s").get<double>();
    if (j.contains("rate_hat")) d.inputs.rate_hat = j.at("rate_hat").get<std::array<double, 3>>();
    return d;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        ErrorContext{.file = file.string(), .detail = std::string("malformed run descriptor: ") + e.what()});
  } catch (const std::invalid_argument& e) {
    throw InputError(
        ErrorContext{.file = file.string(), .detail = std::string("malformed run descriptor: ") + e.what()});
  }
}

}  // namespace fast::aero
