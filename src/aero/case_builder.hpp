#pragma once
// Putting the configuration into the CFD grid (paper, section V.B) and writing one self-contained
// case directory per run.
//
// Per test (place_configuration):
//   R_cb = body_to_cfd(α_ref, β_ref): the free stream at the reference angles runs along +x_c and the
//   body x axis (head–feet, the longest dimension of a manikin) along y_c. The parts are rotated by
//   R_cb; the bounding box of all rotated parts is then translated so that its centre lies at
//   x = inflow_fraction · L_x (a quarter of the domain downstream of the inflow face x = 0) and at
//   y = z = 0 (centred laterally in a domain [0, L_x] × [−L_y/2, L_y/2] × [−L_z/2, L_z/2]). The cg,
//   origin of body axes, lands at t = the translation: the moment reference point of every run.
//   Domain lengths are multiples of the longest box dimension D; the grid is uniform with spacing
//   h = D / cells_per_length inside the box grown by `refine_margin · D` on every side, and
//   stretched geometrically (ratio ≤ growth) outside up to `max_spacing_factor · D`.
// Per run (build_run_case): the inflow u∞ = cfd_inflow(R_cb, {V, α, β}); the run is refused when the
//   inflow is more than max_inflow_angle_deg from +x_c (the grid was built for the reference angles).
//   A rate run (non-zero p̂, q̂, r̂) turns the frame with the body in it: body rates
//   ω_b = (p̂ 2V/b, q̂ 2V/c, r̂ 2V/b) rad/s, Ω = R_cb ω_b in CFD axes (the same rotation as any vector
//   of the test), about the cg (the moment reference point): the case's [frame] section. u∞ stays
//   the free stream relative to the body at the cg; the solver adds −Ω × (x − cg) on inflow faces.
//
// Case directory (one per run, runs/<label>/):
//   case.toml        the flow case (written by write_case_toml, case_writer.hpp)
//   bodies/<part>.stl  the parts in CFD axes, binary STL (hard links to the test template's files
//                    when possible, else copies)
//   aero_run.json    what importing the results needs: α, β, V, ρ, ν, R_cb, cg in CFD axes, S c b
//   output/          written by `fast-flow case.toml -o output`

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aero/configuration.hpp"
#include "core/frames.hpp"
#include "mesh/triangle_mesh.hpp"

namespace fast::aero {

// Grid resolution by name: cells per longest body dimension D.
int cells_per_length_for_level(const std::string& level);  // coarse 16, medium 32, fine 64

struct PlacementOptions {
  double inflow_fraction = 0.25;     // box centre at this fraction of L_x downstream of the inflow
  double domain_length = 8.0;        // L_x / D
  double domain_width = 3.0;         // L_y / D
  double domain_height = 3.0;        // L_z / D
  int cells_per_length = 16;         // D / h inside the refined box
  double refine_margin = 0.1;        // refined box = bounding box grown by this · D on each side
  double growth = 1.05;              // max ratio of neighbouring cell widths outside
  double max_spacing_factor = 0.25;  // cap on the outside cell width, in D
  double max_inflow_angle_deg = 45;  // accepted angle between a run's inflow and +x_c
};

// One direction of the planned grid (the [grid.x|y|z] of the case).
struct AxisPlan {
  double min = 0, max = 0;                // domain, m
  double refine_min = 0, refine_max = 0;  // uniformly refined interval, m
  double spacing = 0;                     // m, inside
  double growth = 1.05;
  double max_spacing = 0;   // m
  int estimated_cells = 0;  // uniform inside + geometric outside (the flow solver's rule)
};

struct TestGeometry {
  double alpha_ref = 0, beta_ref = 0;          // rad
  Rotation<frame::Cfd, frame::Body> rotation;  // R_cb
  Vec3<frame::Cfd> translation;                // = cg in CFD axes (body origin)
  mesh::BoundingBox body_box;                  // all parts, CFD axes, after placement
  double body_length = 0;                      // D, m: longest box dimension
  std::array<AxisPlan, 3> grid;                // x, y, z
  long long estimated_cells() const;
  Vec3<frame::Cfd> cg() const { return translation; }
  RigidTransform<frame::Cfd, frame::Body> transform() const { return {rotation, translation}; }
};

TestGeometry place_configuration(const AeroConfiguration& c, double alpha_ref, double beta_ref,
                                 const PlacementOptions& options = {});

// Number of cells the clustered rule gives over [min, max] (uniform h over the refined interval,
// geometric growth by `growth` outward, capped at max_spacing).
int clustered_cell_count(const AxisPlan& a);

// Flow settings shared by every run of a test.
struct FlowRunSettings {
  double flow_lengths = 20;  // run end time = flow_lengths · D / V
  double cfl = 0.5;
  std::string sgs_model = "vreman";            // vreman | dynamic-vreman | none
  std::string immersed_method = "stair_step";  // stair_step | sharp (the flow case's [immersed] method)
  double output_interval_lengths = 0;          // field output every · D / V (0: only at the end)
  // The faces the free stream runs along: the far field (inflow faces) instead of free slip. Set
  // for every run of a test with rate runs: a turning frame's far field V∞ − Ω × r crosses those
  // faces, and the static runs the rate derivatives are taken against need the same boundaries.
  bool far_field_sides = false;
};

// One run's physical inputs.
struct RunInputs {
  double alpha = 0, beta = 0;  // rad
  double airspeed_m_s = 0;
  double density_kg_m3 = 1.225;
  double viscosity_m2_s = 1.5e-5;    // kinematic
  std::array<double, 3> rate_hat{};  // p̂ = p b/2V, q̂ = q c/2V, r̂ = r b/2V (body axes); all 0: static
  bool is_rate_run() const { return rate_hat[0] != 0 || rate_hat[1] != 0 || rate_hat[2] != 0; }
};

// Body-axis angular rates (rad/s) of non-dimensional ones: p = p̂ 2V/b, q = q̂ 2V/c, r = r̂ 2V/b.
Vec3<frame::Body> body_rates_rad_s(const std::array<double, 3>& rate_hat, double airspeed_m_s,
                                   const ReferenceGeometry& reference);

// A rotating frame of a rate run (the flow case's [frame]): angular velocity and centre, CFD axes.
struct RotatingFrame {
  Vec3<frame::Cfd> rotation_rad_s;  // Ω
  Vec3<frame::Cfd> center_m;        // the cg
};

// Everything a run's case needs, assembled from the test geometry and the run inputs.
struct FlowCase {
  std::string name = "run";  // case.name (the run label)
  std::array<AxisPlan, 3> grid;
  Vec3<frame::Cfd> inflow_m_s;
  double viscosity_m2_s = 0, density_kg_m3 = 0;
  double end_time_s = 0;
  double cfl = 0.5;
  std::string sgs_model;
  std::string immersed_method = "stair_step";  // FlowRunSettings::immersed_method
  double output_interval_s = 0;
  std::vector<std::pair<std::string, std::string>> bodies;  // name, mesh file relative to the case
  Vec3<frame::Cfd> moment_reference_m;                      // the cg
  double dynamic_pressure_Pa = 0;
  ReferenceGeometry reference;
  std::optional<RotatingFrame> frame;  // rate runs only
  bool far_field_sides = false;        // FlowRunSettings::far_field_sides
};

// Angle between the inflow of a run and +x_c, rad.
double inflow_angle(const TestGeometry& g, const RunInputs& run);
// InputError when a run lies outside the angular range the test grid was built for.
void check_run_angles(const TestGeometry& g, const RunInputs& run, const PlacementOptions& options);

FlowCase make_flow_case(const TestGeometry& g, const std::vector<std::string>& part_names,
                        const ReferenceGeometry& reference, const RunInputs& run, const FlowRunSettings& settings,
                        const std::string& name = "run");

// Write the parts in CFD axes to `template_dir`/bodies/<name>.stl (once per test).
void write_test_template(const std::filesystem::path& template_dir, const TestGeometry& g, const AeroConfiguration& c);

// Write the case directory of one run (case.toml, bodies/, aero_run.json); bodies come from the
// template. Returns the path of case.toml. RuntimeError when the template is missing.
std::filesystem::path build_run_case(const std::filesystem::path& run_dir, const std::filesystem::path& template_dir,
                                     const TestGeometry& g, const std::vector<std::string>& part_names,
                                     const ReferenceGeometry& reference, const RunInputs& run,
                                     const FlowRunSettings& settings);

// The test geometry as JSON (stored with the test) and back.
std::string test_geometry_json(const TestGeometry& g);
TestGeometry test_geometry_from_json(const std::string& json);

// The run descriptor aero_run.json, read back for importing results.
struct RunDescriptor {
  RunInputs inputs;
  Rotation<frame::Cfd, frame::Body> rotation;
  Vec3<frame::Cfd> cg_m;
  ReferenceGeometry reference;
  std::string case_file = "case.toml";
  std::string output_dir = "output";
  double end_time_s = 0;
};
RunDescriptor read_run_descriptor(const std::filesystem::path& run_dir);
void write_run_descriptor(const std::filesystem::path& run_dir, const RunDescriptor& d);

}  // namespace fast::aero
