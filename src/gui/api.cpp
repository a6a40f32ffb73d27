// The JSON API of `fast gui`: every call validates its input, asks the manikin library, answers JSON.

#include "gui/api.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>

#include "core/error.hpp"
#include "manikin/export.hpp"
#include "manikin/ik.hpp"
#include "manikin/poses.hpp"
#include "manikin/spec_json.hpp"
#include "manikin/store.hpp"

namespace fast::gui {

using nlohmann::json;
using namespace fast::manikin;

namespace {

[[noreturn]] void bad(const std::string& message) {
  bad_request(message);
}

// A finite number under `key` (unit in the message), or nothing when absent.
std::optional<double> number(const json& body, const std::string& key, const char* unit) {
  if (!body.contains(key)) return std::nullopt;
  const json& v = body.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    bad(fmt::format("{}: expected a finite number, {}", key, unit));
  return v.get<double>();
}

std::optional<std::string> text(const json& body, const std::string& key) {
  if (!body.contains(key)) return std::nullopt;
  const json& v = body.at(key);
  if (!v.is_string()) bad(fmt::format("{}: expected a string", key));
  return v.get<std::string>();
}

std::string required_text(const json& body, const std::string& key) {
  auto t = text(body, key);
  if (!t) bad(fmt::format("{}: missing (a string)", key));
  return *t;
}

bool flag(const json& body, const std::string& key) {
  if (!body.contains(key)) return false;
  if (!body.at(key).is_boolean()) bad(fmt::format("{}: expected true or false", key));
  return body.at(key).get<bool>();
}

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// Apply {stature_m, mass_kg, sex, preset} to a body; the library checks the values when it builds.
void apply_body(AnthropometryInput& b, const json& body) {
  if (auto s = text(body, "sex")) b.sex = parse_sex(*s);
  if (auto p = number(body, "preset", "a percentile 1-99")) {
    const Preset pr = percentile_preset(b.sex, *p);
    b.stature_m = pr.stature_m;
    b.mass_kg = pr.mass_kg;
  }
  if (auto v = number(body, "stature_m", "m")) b.stature_m = *v;
  if (auto v = number(body, "mass_kg", "kg")) b.mass_kg = *v;
}

// The library's message without its hint at the command line's --clamp: "use --clamp ..." becomes
// `hint`, "...; --clamp ..." is cut at the semicolon.
[[noreturn]] void rethrow_for_gui(const InputError& e, const std::string& hint) {
  ErrorContext c = e.context();
  const auto at = c.detail.find("--clamp");
  if (at == std::string::npos) throw e;
  const auto semi = c.detail.rfind(';', at);
  c.detail = semi == std::string::npos ? hint : c.detail.substr(0, semi);
  throw InputError(c);
}

std::string random_hex(int bytes) {
  std::random_device rd;
  std::string s;
  for (int i = 0; i < bytes; ++i) s += fmt::format("{:02x}", rd() & 0xffu);
  return s;
}

}  // namespace

double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) throw ApiError(400, fmt::format("normal quantile: p = {} is not in (0, 1)", p));
  double lo = -10, hi = 10;
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Preset percentile_preset(Sex sex, double percentile) {
  if (!(percentile >= 1 && percentile <= 99))
    bad(fmt::format("preset: {} is not a percentile from 1 to 99", percentile));
  const double z = normal_quantile(percentile / 100);
  for (const auto& pop : ansur2_populations())
    if (pop.sex == sex)
      return {1e-3 * (pop.stature_mean_mm + z * pop.stature_sd_mm), pop.mass_mean_kg + z * pop.mass_sd_kg};
  throw ApiError(500, "no ANSUR II population for " + to_string(sex));
}

MeshArrays mesh_arrays(const ManikinModel& m) {
  const auto mesh = m.mesh();
  MeshArrays a;
  a.positions.reserve(3 * mesh.vertices.size());
  for (const auto& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) a.positions.push_back(static_cast<float>(v(k)));
  a.indices.reserve(3 * mesh.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) a.indices.push_back(static_cast<std::uint32_t>(t[static_cast<std::size_t>(k)]));
  a.tags.assign(mesh.tags.begin(), mesh.tags.end());
  a.tag_names = mesh.tag_names;
  return a;
}

json mesh_json(const MeshArrays& a) {
  return {{"vertices", a.positions.size() / 3},
          {"triangles", a.indices.size() / 3},
          {"positions", a.positions},
          {"indices", a.indices},
          {"tags", a.tags},
          {"tag_names", a.tag_names}};
}

std::string mesh_binary(const MeshArrays& a) {
  const std::string header = json{
      {"vertices", a.positions.size() / 3},
      {"triangles", a.indices.size() / 3},
      {"tag_names", a.tag_names}}.dump();
  std::string out = "FASTMESH";
  const auto h = static_cast<std::uint32_t>(header.size());
  out.append(reinterpret_cast<const char*>(&h), 4);
  out += header;
  out.append((4 - out.size() % 4) % 4, '\0');
  auto append = [&out](const auto& v) { out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0])); };
  append(a.positions);
  append(a.indices);
  append(a.tags);
  return out;
}

Api::Api(std::filesystem::path db_file)
    : db_file_(std::move(db_file)), mesh_dir_(std::filesystem::absolute(db_file_).string() + ".meshes") {
  open_manikin_database(db_file_);  // creates the file and the schema, or refuses a bad file now
}

json Api::info() const {
  json joints = json::array();
  for (const auto& j : joint_table()) {
    json dofs = json::array();
    for (const auto& d : j.dofs) dofs.push_back({{"name", d.name}, {"min_deg", d.min_deg}, {"max_deg", d.max_deg}});
    joints.push_back({{"name", j.name}, {"dofs", dofs}});
  }
  json catalogue = json::array();
  for (const auto& e : builtin_equipment())
    catalogue.push_back({{"name", e.name},
                         {"shape", e.shape},
                         {"size_m", vec(e.size_m)},
                         {"mass_kg", e.mass_kg},
                         {"segment", e.segment},
                         {"anchor", e.anchor},
                         {"note", e.note}});
  json presets = json::array();
  for (const double p : {5.0, 50.0, 95.0})
    for (const Sex s : {Sex::male, Sex::female}) {
      const Preset pr = percentile_preset(s, p);
      presets.push_back(
          {{"percentile", p}, {"sex", to_string(s)}, {"stature_m", pr.stature_m}, {"mass_kg", pr.mass_kg}});
    }
  return {{"poses", pose_names()},
          {"joints", joints},
          {"effectors", effector_names()},
          {"equipment", catalogue},
          {"presets", presets},
          {"segments", std::vector<std::string>(kSegmentNames.begin(), kSegmentNames.end())},
          {"limits",
           {{"stature_m", {kMinStature_m, kMaxStature_m}},
            {"mass_kg", {kMinMass_kg, kMaxMass_kg}},
            {"bmi_kg_m2", {kMinBmi, kMaxBmi}}}},
          {"export_formats", {"stl", "stl-ascii", "obj", "glb"}},
          {"anchors", equipment_anchors()},
          {"database", db_file_.string()}};
}

std::string Api::new_id() {
  return "m" + std::to_string(next_id_++);
}

Api::Working& Api::find(const std::string& id) {
  const auto it = working_.find(id);
  if (it == working_.end()) throw ApiError(404, fmt::format("no working manikin {}", id));
  return it->second;
}

json Api::commit(const std::string& id, ManikinSpec spec, bool record) {
  auto model = std::make_shared<const ManikinModel>(ManikinModel::build(spec));  // throws: nothing stored
  Working& w = working_[id];
  if (record && w.model) {
    w.undo.push_back(w.spec);
    if (w.undo.size() > kMaxUndo) w.undo.erase(w.undo.begin());
    w.redo.clear();
  }
  w.spec = std::move(spec);
  w.model = std::move(model);
  return state(id, w);
}

json Api::state(const std::string& id, const Working& w) const {
  const auto b = w.model->mesh().bounds();
  json effectors = json::object();
  for (const auto& e : effector_names())
    effectors[e] = vec(effector_position(w.model->geometry(), w.model->angles_deg(), e));
  // the skeleton: a bone from the centre of each joint to that of its child segment's joints
  const auto& poses = w.model->segment_poses();
  json bones = json::array();
  const JointAngles& angles = w.model->angles_deg();
  for (const auto& j : joint_table()) {
    if (j.parent < 0) continue;
    // each DOF's axis, posed: the parent's rotation, then the joint's earlier elementary rotations
    const Eigen::Matrix3d parent = poses[static_cast<std::size_t>(j.parent)].rotation;
    JointAngles earlier;
    json dof_axes = json::object();
    for (const auto& d : j.dofs) {
      dof_axes[d.name] = vec(parent * joint_rotation(j, earlier) * d.axis);
      const auto it = angles.find(j.name + "." + d.name);
      if (it != angles.end()) earlier[it->first] = it->second;
    }
    bones.push_back({{"joint", j.name},
                     {"from_m", vec(poses[static_cast<std::size_t>(j.parent)].joint_posed)},
                     {"to_m", vec(poses[static_cast<std::size_t>(j.child)].joint_posed)},
                     {"axes", dof_axes}});
  }
  // principal axes of inertia, body axes → manikin frame (ascending moments)
  const Eigen::Matrix3d to_manikin = w.model->to_body().rotation.matrix().transpose();
  const Eigen::Matrix3d axes = to_manikin * mesh::principal_axes(w.model->total_body().inertia_cg).axes;
  return {{"id", id},
          {"name", w.spec.name},
          {"skeleton_m", bones},
          {"undo", w.undo.size()},
          {"redo", w.redo.size()},
          {"principal_axes_manikin", {vec(axes.col(0)), vec(axes.col(1)), vec(axes.col(2))}},
          {"spec", spec_to_json(w.spec)},
          {"equipment", equipment_instance_names(w.spec)},
          {"angles_deg", w.model->angles_deg()},
          {"mesh_bounds_m", {vec(b.lo), vec(b.hi)}},
          {"effectors_m", effectors},
          {"mass", report_json(*w.model)}};
}

json Api::create(const json& body) {
  object_body(body);
  ManikinSpec spec;
  if (!body.contains("preset") && (!body.contains("stature_m") || !body.contains("mass_kg")))
    bad("give stature_m (m) and mass_kg (kg), or a preset (percentile 1-99)");
  apply_body(spec.body, body);
  if (auto p = text(body, "pose")) {
    named_pose(*p);
    spec.pose = *p;
  }
  const std::string id = new_id();
  return commit(id, std::move(spec));
}

json Api::get(const std::string& id) {
  return state(id, find(id));
}

json Api::set_body(const std::string& id, const json& body) {
  object_body(body);
  ManikinSpec spec = find(id).spec;
  apply_body(spec.body, body);
  return commit(id, std::move(spec));
}

json Api::set_pose(const std::string& id, const json& body) {
  object_body(body);
  ManikinSpec spec = find(id).spec;
  if (auto p = text(body, "pose")) {
    named_pose(*p);  // validates the name
    spec.pose = *p;
    spec.angles_deg.clear();
  }
  if (body.contains("angles_deg")) {
    const json& a = body.at("angles_deg");
    if (!a.is_object()) bad("angles_deg: expected an object {\"joint.dof_deg\": deg}");
    JointAngles angles;
    for (const auto& [k, v] : a.items()) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        bad(fmt::format("angles_deg.{}: expected a finite number, deg", k));
      angles[k] = v.get<double>();
    }
    try {
      for (const auto& [k, v] : validate_angles(angles, false, "angles_deg")) spec.angles_deg[k] = v;
    } catch (const InputError& e) {
      rethrow_for_gui(e, "");
    }
  }
  return commit(id, std::move(spec));
}

json Api::reach(const std::string& id, const json& body) {
  object_body(body);
  Working& w = find(id);
  const std::string effector = required_text(body, "effector");
  const auto names = effector_names();
  if (std::find(names.begin(), names.end(), effector) == names.end())
    bad(fmt::format("effector: {} is not one of {}", effector, fmt::join(names, ", ")));
  if (!body.contains("target_m") || !body.at("target_m").is_array() || body.at("target_m").size() != 3)
    bad("target_m: expected [x, y, z] in m, manikin frame");
  Eigen::Vector3d target;
  for (int k = 0; k < 3; ++k) {
    const json& v = body.at("target_m").at(static_cast<std::size_t>(k));
    if (!v.is_number() || !std::isfinite(v.get<double>())) bad("target_m: expected three finite numbers, m");
    target(k) = v.get<double>();
  }
  IkResult ik;
  try {
    ik = reach_target(w.model->geometry(), w.model->angles_deg(), effector, target, flag(body, "clamp"), "target_m");
  } catch (const InputError& e) {
    rethrow_for_gui(e, "");
  }
  ManikinSpec spec = w.spec;
  spec.angles_deg = ik.angles_deg;
  json out = commit(id, std::move(spec));
  out["ik"] = {{"effector", effector},        {"target_m", vec(target)},   {"reached_m", vec(ik.reached)},
               {"residual_m", ik.residual_m}, {"converged", ik.converged}, {"iterations", ik.iterations}};
  return out;
}

json Api::add_equipment(const std::string& id, const json& body) {
  object_body(body);
  ManikinSpec spec = find(id).spec;
  spec.equipment.push_back(find_equipment(required_text(body, "item")));
  return commit(id, std::move(spec));
}

namespace {
// Index of an attached item by instance name; 404 listing the attached ones otherwise.
std::size_t item_index(const ManikinSpec& spec, const std::string& id, const std::string& instance) {
  const auto names = equipment_instance_names(spec);
  const auto it = std::find(names.begin(), names.end(), instance);
  if (it == names.end())
    throw ApiError(404, fmt::format("no item {} on {} (attached: {})", instance, id,
                                    names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
  return static_cast<std::size_t>(it - names.begin());
}

// Three finite numbers under `key` (unit in the message), or nothing when absent.
std::optional<Eigen::Vector3d> vector3(const json& body, const std::string& key, const char* unit) {
  if (!body.contains(key)) return std::nullopt;
  const json& a = body.at(key);
  if (!a.is_array() || a.size() != 3) bad(fmt::format("{}: expected [x, y, z], {}", key, unit));
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    const json& x = a.at(static_cast<std::size_t>(k));
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      bad(fmt::format("{}: expected three finite numbers, {}", key, unit));
    v(k) = x.get<double>();
  }
  return v;
}
}  // namespace

json Api::remove_equipment(const std::string& id, const std::string& instance) {
  ManikinSpec spec = find(id).spec;
  spec.equipment.erase(spec.equipment.begin() + static_cast<std::ptrdiff_t>(item_index(spec, id, instance)));
  return commit(id, std::move(spec));
}

json Api::upload_equipment(const std::string& id, const std::map<std::string, std::string>& params,
                           const std::string& bytes) {
  ManikinSpec spec = find(id).spec;
  auto param = [&](const std::string& key) -> std::optional<std::string> {
    const auto it = params.find(key);
    return it == params.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
  auto positive = [&](const std::string& key, const char* unit, double fallback) {
    const auto t = param(key);
    if (!t) {
      if (fallback > 0) return fallback;
      bad(fmt::format("{}: missing (a positive number, {})", key, unit));
    }
    char* end = nullptr;
    const double v = std::strtod(t->c_str(), &end);
    if (end == t->c_str() || *end != '\0' || !std::isfinite(v) || v <= 0)
      bad(fmt::format("{}: {} is not a positive number, {}", key, *t, unit));
    return v;
  };
  EquipmentDef e;
  e.name = param("name").value_or("");
  try {
    check_manikin_name(e.name);  // the same rule: 1-64 of letters, digits, '-', '_', '.'
  } catch (const InputError&) {
    bad(fmt::format("name: '{}' is not 1-64 letters, digits, '-', '_' or '.'", e.name));
  }
  e.shape = "mesh";
  e.mass_kg = positive("mass_kg", "kg", 0);
  e.mesh_scale = positive("mesh_scale", "factor to m", 1);
  e.segment = param("segment").value_or("");
  segment_index(e.segment);  // InputError listing the segments
  e.anchor = param("anchor").value_or("origin");
  const auto& anchors = equipment_anchors();
  if (std::find(anchors.begin(), anchors.end(), e.anchor) == anchors.end())
    bad(fmt::format("anchor: {} is not one of {}", e.anchor, fmt::join(anchors, ", ")));
  const std::string format = param("format").value_or("stl");
  if (format != "stl" && format != "obj") bad(fmt::format("format: {} is not stl or obj", format));
  if (bytes.empty()) bad("the request body: expected the mesh file's bytes");
  e.note = "uploaded in fast gui";
  std::filesystem::create_directories(mesh_dir_);
  const std::filesystem::path file = mesh_dir_ / fmt::format("{}-{}.{}", e.name, random_hex(8), format);
  {
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) throw RuntimeError(fmt::format("cannot write {}", file.string()));
  }
  e.file = file.string();
  spec.equipment.push_back(e);
  try {
    return commit(id, std::move(spec));
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(file, ec);
    throw;
  }
}

json Api::place_equipment(const std::string& id, const std::string& instance, const json& body) {
  object_body(body);
  ManikinSpec spec = find(id).spec;
  EquipmentDef& e = spec.equipment[item_index(spec, id, instance)];
  const auto offset = vector3(body, "offset_m", "m");
  const auto rotation = vector3(body, "rotation_deg", "deg");
  if (!offset && !rotation) bad("give offset_m [x, y, z] (m) and/or rotation_deg [x, y, z] (deg)");
  if (offset) {
    if (offset->norm() > 1.0)
      bad(fmt::format("offset_m: {:.3f} m from its anchor: expected at most 1 m", offset->norm()));
    e.offset_m = *offset;
  }
  if (rotation) {
    if (rotation->cwiseAbs().maxCoeff() > 360) bad("rotation_deg: expected angles within ±360 deg");
    e.rotation_deg = *rotation;
  }
  return commit(id, std::move(spec));
}

json Api::mass(const std::string& id) {
  return report_json(*find(id).model);
}

MeshArrays Api::mesh(const std::string& id) {
  return mesh_arrays(*find(id).model);
}

json Api::undo(const std::string& id) {
  Working& w = find(id);
  if (w.undo.empty()) throw ApiError(409, "nothing to undo");
  ManikinSpec now = w.spec, back = w.undo.back();
  back.name = now.name;  // the saved name is not an edit
  commit(id, std::move(back), false);
  w.undo.pop_back();
  w.redo.push_back(std::move(now));
  return state(id, w);
}

json Api::redo(const std::string& id) {
  Working& w = find(id);
  if (w.redo.empty()) throw ApiError(409, "nothing to redo");
  ManikinSpec now = w.spec, forward = w.redo.back();
  forward.name = now.name;
  commit(id, std::move(forward), false);
  w.redo.pop_back();
  w.undo.push_back(std::move(now));
  return state(id, w);
}

void Api::close(const std::string& id) {
  find(id);
  working_.erase(id);
}

json Api::db_list() {
  auto db = open_manikin_database(db_file_);
  json rows = json::array();
  for (const auto& r : list_manikins(db))
    rows.push_back({{"name", r.name},
                    {"sex", r.sex},
                    {"stature_m", r.stature_m},
                    {"mass_kg", r.mass_kg},
                    {"pose", r.pose},
                    {"equipment_items", r.equipment_items},
                    {"updated_utc", r.updated_utc}});
  return rows;
}

json Api::db_save(const json& body) {
  object_body(body);
  const std::string id = required_text(body, "id");
  const std::string name = required_text(body, "name");
  const bool replace = flag(body, "replace");
  Working& w = find(id);
  check_manikin_name(name);
  auto db = open_manikin_database(db_file_);
  if (!replace && manikin_exists(db, name))
    throw ApiError(409, fmt::format("name: a manikin named {} exists (save with replace to overwrite it)", name));
  ManikinSpec spec = w.spec;
  spec.name = name;
  save_manikin(db, spec, replace);
  w.spec.name = name;
  return state(id, w);
}

json Api::db_load(const json& body) {
  object_body(body);
  const std::string name = required_text(body, "name");
  auto db = open_manikin_database(db_file_);
  if (!manikin_exists(db, name)) throw ApiError(404, fmt::format("no manikin named {} in the database", name));
  const std::string id = new_id();
  return commit(id, load_spec(db, name));
}

json Api::db_rename(const json& body) {
  object_body(body);
  const std::string from = required_text(body, "from"), to = required_text(body, "to");
  check_manikin_name(to);
  auto db = open_manikin_database(db_file_);
  if (!manikin_exists(db, from)) throw ApiError(404, fmt::format("no manikin named {} in the database", from));
  if (manikin_exists(db, to)) throw ApiError(409, fmt::format("to: a manikin named {} exists", to));
  rename_manikin(db, from, to);
  for (auto& [id, w] : working_)
    if (w.spec.name == from) w.spec.name = to;
  return db_list();
}

json Api::db_delete(const std::string& name) {
  auto db = open_manikin_database(db_file_);
  if (!manikin_exists(db, name)) throw ApiError(404, fmt::format("no manikin named {} in the database", name));
  delete_manikin(db, name);
  return db_list();
}

std::shared_ptr<const ManikinModel> Api::model(const std::string& id) {
  return find(id).model;
}

std::string Api::label(const std::string& id) {
  const Working& w = find(id);
  return w.spec.name.empty() ? id + "-unsaved" : w.spec.name;
}

std::string Api::saved_name(const std::string& id) {
  return find(id).spec.name;
}

void Api::check_export(const std::string& format, const std::string& frame, const std::string& surface) {
  parse_export_format(format);
  parse_export_frame(frame);
  if (surface != "union" && surface != "shells") bad(fmt::format("surface: {} is not union or shells", surface));
}

Api::Export Api::export_file(const std::string& id, const std::string& format, const std::string& frame,
                             const std::string& surface) {
  const Working& w = find(id);
  return export_model(*w.model, w.spec.name, format, frame, surface);
}

Api::Export Api::export_model(const ManikinModel& model, const std::string& name, const std::string& format,
                              const std::string& frame, const std::string& surface,
                              const std::function<bool(std::size_t, std::size_t)>& on_step) {
  check_export(format, frame, surface);
  const ExportFormat f = parse_export_format(format);
  const ExportFrame fr = parse_export_frame(frame);
  const std::string ext = f == ExportFormat::obj ? "obj" : f == ExportFormat::glb ? "glb" : "stl";
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / fmt::format("fast-gui-{}.{}", random_hex(8), ext);
  Export out;
  try {
    export_geometry(model, f, fr, tmp, surface == "shells" ? ExportSurface::shells : ExportSurface::union_of_shells,
                    nullptr, on_step);
    std::ifstream in(tmp, std::ios::binary);
    out.bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  out.mime = ext == "glb" ? "model/gltf-binary" : ext == "obj" ? "model/obj" : "model/stl";
  out.filename = (name.empty() ? std::string("manikin") : name) + "." + ext;  // name: [A-Za-z0-9._-]
  return out;
}

}  // namespace fast::gui
