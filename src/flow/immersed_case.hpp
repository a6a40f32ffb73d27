#pragma once
// The case sections of the immersed-body / LES stage, and the one call that attaches them to a
// solver. The solver core's case reader (flow/case.cpp) calls read_immersed_case() in its "later
// stages" block and setup_immersed() after building the FlowSolver; the run loop appends
// forces_row() to forces.csv (columns forces_columns()). Schema (every key optional unless noted):
//
//   [[body]]                    one table per body
//   name = "manikin"            required; letters, digits, '_' (used in column names)
//   mesh = "manikin.stl"        required; STL (binary/ASCII) or OBJ, relative to the case file
//   scale = 1.0                 mesh units → m (0.001 for a mesh in mm), > 0
//   translation_m = [0, 0, 0]   where the body origin goes, CFD axes, m
//   alpha_ref_deg, beta_ref_deg attitude: both given → R = body_to_cfd(α_ref, β_ref) (core/frames);
//                               absent → R = identity (mesh already in CFD axes)
//   reference_point_m = [0,0,0] moment reference (cg) in body axes, m (after scaling)
//   spin_rad_s = [0, 0, 0]      the surface moves at spin × (x − reference point), CFD axes, rad/s;
//                               the shape stays (a body of revolution spinning about its axis)
//
//   [immersed]
//   method = "stair_step"       "stair_step": whole cells (DirectForcing, flow/immersed_forcing.hpp);
//                               "sharp": interpolated direct forcing at the velocity points next to
//                               the surface (SharpForcing, flow/sharp_forcing.hpp; docs/les.md)
//
//   [les]
//   model = "none"              "none" (DNS), "vreman", "dynamic-vreman"
//   constant = 0.07             c of the fixed Vreman model, >= 0
//   test_filter_ratio = 2.0     dynamic: Δ̃/Δ, > 1
//   update_every = 3            dynamic: evaluations of ν_t between updates of C (3 = once per
//                               step; with nu_t_update = "step" the default is 1, once per step)
//   nu_t_update = "stage"       "stage": ν_t from the velocity of every RK stage; "step": once per
//                               step from its initial velocity, kept over its three stages (the
//                               subgrid cost / 3)
//
//   [forces]
//   min_fluid_cells = 2         fluid cells required between a body and a non-periodic boundary
//   average_from_s              start of the averaging window of the force statistics in
//                               summary.json, s of solver time, < time.end_s; absent: automatic
//                               (MSER-5, core/statistics.hpp)
//   surface_check = false       true: forces_surface.csv, the forcing integral of every step split
//                               into pressure, convective and viscous surface parts
//                               (BalancedDirectForcing, flow/immersed_forcing.hpp; one extra
//                               Poisson solve per stage); with method = "sharp" the pressure and
//                               viscous stress integrated over the triangles after each step
//                               (triangle_surface_loads, flow/sharp_forcing.hpp), residual = the
//                               forcing's force minus theirs
//
//   [forces.reference]          present: coefficient columns in forces.csv and summary.json
//   area_m2                     required; S, m^2, > 0
//   length_m                    required; c, m, > 0 (pitching moment C_My and the Strouhal number)
//   span_m = length_m           b, m, > 0 (rolling and yawing moments C_Mx, C_Mz)
//   speed_m_s                   V, m/s, > 0; default: the speed of the inflow face(s)
//   density_kg_m3               ρ, kg/m^3, > 0; default: fluid.density_kg_m3
//   q = ½ ρ V²; C_Fi = F_i / (q S); C_Mx = M_x / (q S b), C_My = M_y / (q S c), C_Mz = M_z / (q S b)
//   (core/frames.hpp ReferenceGeometry: rolling and yawing moments with b, pitching with c).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "flow/boundary.hpp"
#include "flow/immersed_bodies.hpp"
#include "flow/immersed_forcing.hpp"
#include "flow/sgs_models.hpp"
#include "flow/solver.hpp"

namespace fast::flow {

struct BodyCase {
  std::string name;
  std::filesystem::path mesh;  // resolved against the case folder
  BodyPlacement placement;
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();  // rad/s, CFD axes
  std::string where;                               // "case.toml:12" of the [[body]] table, for messages
};

struct LesCase {
  enum class Model { none, vreman, dynamic_vreman };
  Model model = Model::none;
  VremanSettings vreman;
  bool once_per_step = false;  // nu_t_update = "step"
};

// [forces.reference] as given (absent values take their defaults in resolve_force_reference()).
struct ForceReferenceCase {
  bool given = false;                   // the section is present
  double area_m2 = 1.0;                 // S
  double length_m = 1.0;                // c
  std::optional<double> span_m;         // b (default c)
  std::optional<double> speed_m_s;      // V (default: inflow speed)
  std::optional<double> density_kg_m3;  // ρ (default: the fluid's)
  std::string where;                    // "case.toml:12" of the section, for messages
};

// The reference quantities of the coefficients, resolved.
struct ForceReference {
  double speed_m_s = 1.0;
  double density_kg_m3 = 1.0;
  double area_m2 = 1.0;
  double length_m = 1.0;
  double span_m = 1.0;
  double dynamic_pressure_Pa() const { return 0.5 * density_kg_m3 * speed_m_s * speed_m_s; }
};

// [forces] keys of the statistics.
struct ForcesCase {
  std::optional<double> average_from_s;  // s; absent: automatic window
  std::string average_from_where;        // "case.toml:7" of the key
  bool surface_check = false;            // forces_surface.csv (BalancedDirectForcing)
  ForceReferenceCase reference;
};

enum class ImmersedMethod { stair_step, sharp };

struct ImmersedCase {
  std::vector<BodyCase> bodies;
  ImmersedMethod method = ImmersedMethod::stair_step;
  LesCase les;
  MaskOptions mask;
  ForcesCase forces;
};

// Read the [[body]], [les] and [forces] sections (keys declared with type, default and range).
ImmersedCase read_immersed_case(const Section& root, const std::filesystem::path& case_folder);

// What setup_immersed() built; the solver owns the hooks.
struct ImmersedSetup {
  std::vector<ImmersedBody> bodies;
  SolidMask mask;
  VremanModel* les = nullptr;                            // owned by the solver; null without a model
  const BalancedDirectForcing* surface_check = nullptr;  // owned by the solver; [forces] surface_check
  ImmersedMethod method = ImmersedMethod::stair_step;
  bool surface_integral = false;  // sharp with [forces] surface_check: triangle_surface_loads per step
};

// Read and check the meshes, build the masks (all bad-input checks happen here, before any step),
// and attach DirectForcing and the subgrid model to the solver.
ImmersedSetup setup_immersed(const ImmersedCase& c, FlowSolver& solver);

// Checks of the [forces] keys against the rest of the case, before any time step (InputError):
// an averaging start at or after the end of the run.
void check_forces_case(const ForcesCase& forces, double end_time_s);

// The reference of the coefficients (nullopt without [forces.reference]): the speed defaults to
// the magnitude of the inflow velocity (InputError naming forces.reference.speed_m_s when there is
// no inflow face, the inflow faces differ, or the inflow speed is zero), the density to the fluid's.
std::optional<ForceReference> resolve_force_reference(const ForceReferenceCase& reference,
                                                      const BoundarySet& boundaries, double fluid_density_kg_m3);

// forces.csv: "t", then for "total" and each body <name>_Fx, _Fy, _Fz, _Mx, _My, _Mz (N, N m; CFD
// axes; moments about each body's reference point, the total's about the first body's); with a
// reference, then for "total" and each body <name>_CFx, _CFy, _CFz, _CMx, _CMy, _CMz.
std::vector<std::string> forces_columns(const std::vector<ImmersedBody>& bodies, bool coefficients = false);
// One row from the solver's last_loads() (kinematic) and the fluid density (kg/m^3); with a
// reference, the coefficient columns too.
std::vector<double> forces_row(double t, const std::vector<ImmersedBody>& bodies, const std::vector<BodyLoad>& loads,
                               double density, const ForceReference* reference = nullptr);
// The coefficients of the dimensional part of a row (t, then 6 values per "who"), appended to it:
// the row is cut to its dimensional columns first (a resumed forces.csv may carry old ones).
void append_coefficients(std::vector<double>& row, std::size_t whos, const ForceReference& reference);

}  // namespace fast::flow
