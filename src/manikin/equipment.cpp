#include "manikin/equipment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "manikin/loft.hpp"
#include "manikin/skeleton.hpp"
#include "mesh/mesh_io.hpp"

namespace fast::manikin {

namespace {
const std::vector<std::string> kShapes = {"rounded_box", "cylinder", "ellipsoid", "mesh"};
const std::vector<std::string> kAnchors = {"origin", "back", "front", "top", "bottom", "left", "right"};
}  // namespace

const std::vector<std::string>& equipment_anchors() {
  return kAnchors;
}

Eigen::Matrix3d EquipmentDef::rotation() const {
  return (Eigen::AngleAxisd(units::deg_to_rad(rotation_deg.z()), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(units::deg_to_rad(rotation_deg.y()), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(units::deg_to_rad(rotation_deg.x()), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

const std::string& builtin_catalogue_toml() {
  // Typical sizes and masses, assumed (not from a specification): a military free-fall main and
  // reserve container with harness ~16 kg; a drop bag (PDB) with combat load ~18 kg; a rucksack
  // ~25 kg; an aviator's oxygen bottle ~3.5 kg; a combat helmet ~1.5 kg.
  static const std::string t = R"(
[[equipment]]
name = "container"
shape = "rounded_box"
size_m = [0.20, 0.40, 0.60]
exponent = 6.0
mass_kg = 16.0
segment = "upper_torso"
anchor = "back"
offset_m = [0.03, 0.0, -0.10]
note = "main and reserve parachute container with harness on the back; typical, assumed"

[[equipment]]
name = "pdb"
shape = "rounded_box"
size_m = [0.25, 0.36, 0.50]
exponent = 5.0
mass_kg = 18.0
segment = "lower_torso"
anchor = "front"
offset_m = [-0.02, 0.0, -0.30]
note = "parachutist drop bag at the front, below the reserve; typical, assumed"

[[equipment]]
name = "rucksack"
shape = "rounded_box"
size_m = [0.28, 0.40, 0.55]
exponent = 5.0
mass_kg = 25.0
segment = "center_torso"
anchor = "back"
offset_m = [0.02, 0.0, -0.05]
note = "rucksack on the back; typical, assumed"

[[equipment]]
name = "oxygen-bottle"
shape = "cylinder"
size_m = [0.11, 0.11, 0.45]
bulge = 0.0
mass_kg = 3.5
segment = "lower_torso"
anchor = "left"
offset_m = [0.0, -0.02, 0.05]
note = "bail-out oxygen bottle on the left hip; typical, assumed"

[[equipment]]
name = "helmet"
shape = "ellipsoid"
size_m = [0.28, 0.23, 0.20]
mass_kg = 1.5
segment = "head"
anchor = "top"
offset_m = [0.0, 0.0, -0.11]
note = "combat/parachutist helmet; typical, assumed"
)";
  return t;
}

std::vector<EquipmentDef> parse_equipment_catalogue(const std::string& text, const std::string& origin,
                                                    const std::filesystem::path& base_dir) {
  const Config cfg = Config::from_string(text, origin);
  std::vector<EquipmentDef> out;
  for (const Section& s : cfg.root().sections("equipment")) {
    EquipmentDef e;
    e.name = s.text("name");
    if (e.name.empty()) s.fail("name", "a non-empty name");
    e.shape = s.text("shape", {.choices = kShapes});
    if (e.shape == "mesh") {
      e.file = s.text("file");
      std::filesystem::path p(e.file);
      if (p.is_relative()) p = base_dir / p;
      e.file = p.lexically_normal().string();
      e.mesh_scale = s.real("mesh_scale", {.def = 1.0, .min = 0.0, .min_open = true});
    } else {
      const auto v = s.reals("size_m", 3, {.min = 0.0, .min_open = true});
      e.size_m = {v[0], v[1], v[2]};
    }
    if (e.shape == "rounded_box") e.exponent = s.real("exponent", {.def = 6.0, .min = 2.0, .max = 40.0});
    if (e.shape == "cylinder") e.bulge = s.real("bulge", {.def = 0.0, .min = 0.0, .max = 1.0});
    e.mass_kg = s.real("mass_kg", {.min = 0.0, .min_open = true});
    e.segment = s.text("segment", {.choices = std::vector<std::string>(kSegmentNames.begin(), kSegmentNames.end())});
    e.anchor = s.text("anchor", {.def = std::string("origin"), .choices = kAnchors});
    const auto off = s.reals("offset_m", 3, {}, std::vector<double>{0, 0, 0});
    e.offset_m = {off[0], off[1], off[2]};
    const auto rot = s.reals("rotation_deg", 3, {.min = -360.0, .max = 360.0}, std::vector<double>{0, 0, 0});
    e.rotation_deg = {rot[0], rot[1], rot[2]};
    if (s.has("cg_m")) {
      const auto c = s.reals("cg_m", 3);
      e.cg_m = Eigen::Vector3d(c[0], c[1], c[2]);
      const Eigen::Matrix3d I = s.matrix("inertia_kg_m2", 3, 3);
      if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, I.cwiseAbs().maxCoeff()))
        s.fail("inertia_kg_m2", "a symmetric 3x3 inertia tensor");
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
      const auto m = es.eigenvalues();
      if (m(0) <= 0 || m(0) + m(1) < m(2) * (1 - 1e-9))
        s.fail("inertia_kg_m2", "a positive-definite inertia whose principal moments obey I1 + I2 >= I3");
      e.inertia_kg_m2 = I;
    }
    e.note = s.text("note", {.def = std::string()});
    for (const auto& o : out)
      if (o.name == e.name) s.fail("name", "a name not used by another item of this catalogue");
    out.push_back(e);
  }
  cfg.finish();
  return out;
}

std::vector<EquipmentDef> read_equipment_catalogue(const std::filesystem::path& file) {
  std::string text;
  {
    std::FILE* f = std::fopen(file.string().c_str(), "rb");
    if (!f) throw InputError(ErrorContext{.file = file.string(), .detail = "cannot open the equipment catalogue"});
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
    std::fclose(f);
  }
  return parse_equipment_catalogue(text, file.string(), file.parent_path());
}

std::vector<EquipmentDef> builtin_equipment() {
  static const std::vector<EquipmentDef> b =
      parse_equipment_catalogue(builtin_catalogue_toml(), "built-in equipment", ".");
  return b;
}

EquipmentDef find_equipment(const std::string& name, const std::vector<EquipmentDef>& user_catalogue) {
  for (auto it = user_catalogue.rbegin(); it != user_catalogue.rend(); ++it)
    if (it->name == name) return *it;
  for (const auto& e : builtin_equipment())
    if (e.name == name) return e;
  std::vector<std::string> names;
  for (const auto& e : builtin_equipment()) names.push_back(e.name);
  for (const auto& e : user_catalogue)
    if (std::find(names.begin(), names.end(), e.name) == names.end()) names.push_back(e.name);
  throw InputError(
      ErrorContext{.key = "equipment", .value = name, .expected = fmt::format("one of: {}", fmt::join(names, ", "))});
}

mesh::TriangleMesh<frame::Manikin> superellipsoid_mesh(const Eigen::Vector3d& semi, double n, int around,
                                                       const std::string& tag) {
  // latitude–longitude parametrisation with signed powers: x = a c(φ)^e c(θ)^e, ..., z = c s(φ)^e
  using std::numbers::pi;
  const int n_lat = std::max(4, around / 2);
  const double e = 2.0 / n;
  auto spow = [e](double v) { return std::copysign(std::pow(std::abs(v), e), v); };
  mesh::TriangleMesh<frame::Manikin> m;
  const std::int32_t t = m.tag_index(tag);
  m.vertices.emplace_back(0, 0, -semi.z());
  for (int i = 1; i < n_lat; ++i) {
    const double phi = -pi / 2 + pi * i / n_lat;
    for (int j = 0; j < around; ++j) {
      const double th = 2 * pi * j / around;
      m.vertices.emplace_back(semi.x() * spow(std::cos(phi)) * spow(std::cos(th)),
                              semi.y() * spow(std::cos(phi)) * spow(std::sin(th)), semi.z() * spow(std::sin(phi)));
    }
  }
  m.vertices.emplace_back(0, 0, semi.z());
  const int top = static_cast<int>(m.vertices.size()) - 1;
  auto idx = [around](int ring, int j) { return 1 + ring * around + (j % around); };
  auto add = [&](int a, int b, int c) {
    m.triangles.push_back({a, b, c});
    m.tags.push_back(t);
  };
  for (int j = 0; j < around; ++j) add(0, idx(0, j + 1), idx(0, j));
  for (int i = 0; i + 2 < n_lat; ++i)
    for (int j = 0; j < around; ++j) {
      add(idx(i, j), idx(i, j + 1), idx(i + 1, j + 1));
      add(idx(i, j), idx(i + 1, j + 1), idx(i + 1, j));
    }
  for (int j = 0; j < around; ++j) add(top, idx(n_lat - 2, j), idx(n_lat - 2, j + 1));
  return m;
}

mesh::TriangleMesh<frame::Manikin> equipment_shape(const EquipmentDef& e, const std::string& tag, int resolution) {
  const Eigen::Vector3d half = e.size_m / 2;
  if (e.shape == "rounded_box") return superellipsoid_mesh(half, e.exponent, resolution, tag);
  if (e.shape == "ellipsoid") return superellipsoid_mesh(half, 2.0, resolution, tag);
  if (e.shape == "cylinder") {
    Loft l;
    const int k = 8;
    for (int i = 0; i <= k; ++i) {
      const double t = static_cast<double>(i) / k;
      const double f = 1 + e.bulge * 4 * t * (1 - t);  // parabolic barrel
      l.sections.push_back({-half.z() + t * e.size_m.z(), f * half.x(), f * half.y(), 0, 0, 2});
    }
    return l.mesh(tag, resolution, e.size_m.z() / k);
  }
  // a mesh file: read, scale, centre on its bounding box, check closed and outward oriented
  mesh::TriangleMesh<frame::Manikin> m;
  try {
    m = mesh::read_mesh<frame::Manikin>(e.file);
  } catch (const Error& err) {
    throw InputError(fmt::format("equipment '{}': {}", e.name, err.what()));
  }
  if (m.triangles.empty())
    throw InputError(fmt::format("equipment '{}': mesh file {} has no triangles", e.name, e.file));
  mesh::scale(m, e.mesh_scale);
  const Eigen::Vector3d c = m.bounds().center();
  for (auto& v : m.vertices) v -= c;
  m.tags.assign(m.triangles.size(), 0);
  m.tag_names = {tag};
  const auto check = mesh::check_closed(m);
  if (!check.ok())
    throw InputError(fmt::format("equipment '{}': mesh file {} is not a closed, consistently oriented surface: {}",
                                 e.name, e.file, check.first_problem));
  if (mesh::volume_moments(m).volume <= 0)
    throw InputError(fmt::format("equipment '{}': mesh file {} is inside out (negative volume)", e.name, e.file));
  return m;
}

mesh::MassProperties equipment_mass(const EquipmentDef& e, const mesh::TriangleMesh<frame::Manikin>& shape) {
  if (e.cg_m && e.inertia_kg_m2) {
    mesh::MassProperties p;
    p.mass = e.mass_kg;
    p.cg = *e.cg_m;
    p.inertia_cg = *e.inertia_kg_m2;
    return p;
  }
  const auto mom = mesh::volume_moments(shape);
  return mesh::from_moments(mom, e.mass_kg / mom.volume);
}

}  // namespace fast::manikin
