#pragma once
// The JSON API of `fast gui` over the manikin library, without HTTP: the server (server.hpp) maps
// each route to one call here. The browser computes nothing that this side owns (shape, pose, IK,
// equipment, mass properties); it sends inputs and draws what comes back.
//
// Working manikins: a manikin being edited lives in memory under an id ("m1", "m2", ...) until it is
// saved to the workspace database; every edit rebuilds it through ManikinModel::build, so an edit
// that the library refuses leaves the manikin as it was. Units: SI (m, kg, kg m²) in every field,
// angles in degrees only in keys ending _deg; positions in the manikin frame (floor between the heels,
// x forward, y left, z up), inertia about the cg in body axes (manikin.hpp).
//
// Errors: ApiError carries the HTTP status and a one-line message (400 bad input, 404 unknown
// manikin or name, 409 a name that exists); fast::InputError from the library becomes 400.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "manikin/manikin.hpp"

namespace fast::gui {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const noexcept { return status_; }

 private:
  int status_;
};

// A 400 answer with `message`; the request body as a JSON object (else 400).
[[noreturn]] inline void bad_request(const std::string& message) {
  throw ApiError(400, message);
}
inline const nlohmann::json& object_body(const nlohmann::json& body) {
  if (!body.is_object()) bad_request("the request body: expected a JSON object");
  return body;
}

// Stature (m) and mass (kg) of the ANSUR II population of `sex` at a percentile (1–99): the
// survey's mean + z·SD of each, z the standard normal quantile (both at the same percentile).
struct Preset {
  double stature_m = 0, mass_kg = 0;
};
Preset percentile_preset(manikin::Sex sex, double percentile);

// The standard normal quantile z with Φ(z) = p, 0 < p < 1 (bisection on erfc, to 1e-12).
double normal_quantile(double p);

// A posed, equipped manikin mesh as flat arrays for WebGL: positions (m, manikin frame, float32),
// triangle vertex indices and a tag index per triangle into tag_names (segment, "joint_<joint>" or
// item instance name).
struct MeshArrays {
  std::vector<float> positions;        // 3 per vertex
  std::vector<std::uint32_t> indices;  // 3 per triangle
  std::vector<std::uint32_t> tags;     // 1 per triangle
  std::vector<std::string> tag_names;
};
MeshArrays mesh_arrays(const manikin::ManikinModel& m);
nlohmann::json mesh_json(const MeshArrays& a);
// Binary form: "FASTMESH" (8 bytes), uint32 header length H, H bytes of JSON
// {"vertices", "triangles", "tag_names"}, zero padding to a multiple of 4, then float32 positions,
// uint32 indices, uint32 tags; little-endian.
std::string mesh_binary(const MeshArrays& a);

// Not thread-safe: the server calls it under one lock.
class Api {
 public:
  // Uploaded item meshes go to `<db file>.meshes/` beside the database.
  explicit Api(std::filesystem::path db_file);

  // Static facts for the panels: poses, joints with DOFs and limits (deg), effectors, catalogue,
  // presets, stature/mass limits, export formats.
  nlohmann::json info() const;

  // POST /api/manikins: {stature_m, mass_kg, sex} or {preset: percentile, sex}; optional name, pose.
  nlohmann::json create(const nlohmann::json& body);
  // GET /api/manikins/{id}: the state (see state()).
  nlohmann::json get(const std::string& id);
  // PUT /api/manikins/{id}/body: any of {stature_m, mass_kg, sex, preset}.
  nlohmann::json set_body(const std::string& id, const nlohmann::json& body);
  // PUT /api/manikins/{id}/pose: {pose} (clears the explicit angles) and/or {angles_deg: {"joint.dof_deg": deg}}
  // (each within the joint's limits, else 400 naming the joint and the limit).
  nlohmann::json set_pose(const std::string& id, const nlohmann::json& body);
  // POST /api/manikins/{id}/reach: {effector, target_m: [x, y, z], clamp?}; the state plus
  // ik {reached_m, residual_m, converged, iterations}.
  nlohmann::json reach(const std::string& id, const nlohmann::json& body);
  // POST /api/manikins/{id}/equipment {item}; DELETE /api/manikins/{id}/equipment/{instance}.
  nlohmann::json add_equipment(const std::string& id, const nlohmann::json& body);
  nlohmann::json remove_equipment(const std::string& id, const std::string& instance);
  // POST /api/manikins/{id}/equipment/upload?name&mass_kg&segment[&anchor&mesh_scale&format]: a user's
  // closed STL or OBJ (the request body) as an item of that mass (uniform density), attached to the
  // segment. The file is kept in mesh_dir (the item's specification refers to it); a mesh that the
  // library refuses (unreadable, open, inside out) is 400 and nothing is kept.
  nlohmann::json upload_equipment(const std::string& id, const std::map<std::string, std::string>& params,
                                  const std::string& bytes);
  // PUT /api/manikins/{id}/equipment/{instance}: move or rotate an item on the body,
  // {offset_m: [x, y, z]} (manikin axes of the standing pose, m) and/or {rotation_deg: [x, y, z]}.
  nlohmann::json place_equipment(const std::string& id, const std::string& instance, const nlohmann::json& body);
  // GET /api/manikins/{id}/mass: mass properties (mass, cg, inertia in body axes, principal axes, warnings).
  nlohmann::json mass(const std::string& id);
  MeshArrays mesh(const std::string& id);
  // POST /api/manikins/{id}/undo, /redo: back to the specification before the last edit (body,
  // pose, reach, equipment), or forward again; 409 when there is nothing to undo or redo.
  nlohmann::json undo(const std::string& id);
  nlohmann::json redo(const std::string& id);
  // DELETE /api/manikins/{id}: forget a working manikin (the database is not touched).
  void close(const std::string& id);

  // The database: list, save a working manikin under a name, load one into a new working id,
  // rename, delete.
  nlohmann::json db_list();
  nlohmann::json db_save(const nlohmann::json& body);    // {id, name, replace?}
  nlohmann::json db_load(const nlohmann::json& body);    // {name} → state of a new working manikin
  nlohmann::json db_rename(const nlohmann::json& body);  // {from, to}
  nlohmann::json db_delete(const std::string& name);

  // The export file of a working manikin: bytes, MIME type and a safe download name.
  struct Export {
    std::string bytes, mime, filename;
  };
  // format stl | stl-ascii | obj | glb; frame manikin | body; surface union | shells.
  Export export_file(const std::string& id, const std::string& format, const std::string& frame,
                     const std::string& surface);
  // The same of a model, outside the API's lock (an export job): `on_step` sees each union step and may
  // stop it (UnionOptions::on_step). check_export() refuses bad parameters first (400).
  static void check_export(const std::string& format, const std::string& frame, const std::string& surface);
  static Export export_model(const manikin::ManikinModel& model, const std::string& name, const std::string& format,
                             const std::string& frame, const std::string& surface,
                             const std::function<bool(std::size_t, std::size_t)>& on_step = {});

  // A working manikin's model (shared, immutable: a job may use it while the manikin is edited) and
  // the label of an aero test made of it (its saved name, else "<id>-unsaved").
  std::shared_ptr<const manikin::ManikinModel> model(const std::string& id);
  std::string label(const std::string& id);
  // Its saved name (empty when not saved).
  std::string saved_name(const std::string& id);
  const std::filesystem::path& db_file() const { return db_file_; }

 private:
  struct Working {
    manikin::ManikinSpec spec;
    std::shared_ptr<const manikin::ManikinModel> model;
    std::vector<manikin::ManikinSpec> undo, redo;  // earlier / undone specifications, newest last
  };
  static constexpr std::size_t kMaxUndo = 200;
  Working& find(const std::string& id);
  // Build `spec` (validates it) and store it under `id`; the old state stays when build throws.
  // An edit (`record`) puts the old specification on the undo stack and clears the redo stack.
  nlohmann::json commit(const std::string& id, manikin::ManikinSpec spec, bool record = true);
  // {id, name, spec (spec_json.hpp), equipment (instance names), angles_deg (resolved), mesh_bounds_m
  // [lo, hi], effectors_m {effector: position}, skeleton_m [{joint, from_m, to_m, axes}] (bones between joint
  // centres; axes: each DOF's unit rotation axis, posed, manikin frame), principal_axes_manikin (3 unit vectors,
  // ascending moments), undo and redo (steps available), mass (report_json)}.
  nlohmann::json state(const std::string& id, const Working& w) const;
  std::string new_id();

  std::filesystem::path db_file_, mesh_dir_;
  std::map<std::string, Working> working_;
  int next_id_ = 1;
};

}  // namespace fast::gui
