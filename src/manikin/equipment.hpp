#pragma once
// Equipment: rigid items attached to a segment, from a TOML catalogue that users can extend.
//
// Catalogue file (strict TOML; every key with its unit):
//   [[equipment]]
//   name = "container"           # unique name (required)
//   shape = "rounded_box"        # rounded_box | cylinder | ellipsoid | mesh (required)
//   size_m = [0.20, 0.40, 0.60]  # full extents along the item's x, y, z (rounded_box, ellipsoid);
//                                #   cylinder: [diameter_x, diameter_y, length_z]; required but mesh
//   exponent = 6.0               # rounded_box: superellipsoid exponent (2 = ellipsoid, ≥ 2; default 6)
//   bulge = 0.0                  # cylinder: radius increase at mid-length as a fraction (barrel; default 0)
//   file = "item.stl"            # mesh: STL or OBJ, closed and outward oriented; relative to the catalogue
//   mesh_scale = 1.0             # mesh: factor to metres (0.001 for mm; default 1)
//   mass_kg = 16.0               # (required, > 0)
//   segment = "upper_torso"      # segment it is attached to (required)
//   anchor = "back"              # origin | back | front | top | bottom | left | right (default origin):
//                                #   origin = the segment's joint centre; the others put the item
//                                #   against that face of the segment's standing-pose bounding box
//   offset_m = [0, 0, 0]         # added offset in the manikin axes of the standing pose, m
//   rotation_deg = [0, 0, 0]     # item rotation about x, then y, then z (R = Rz Ry Rx), deg
//   cg_m = [0, 0, 0]             # optional: cg in the item's axes (else uniform density)
//   inertia_kg_m2 = [[..],[..],[..]]  # optional with cg_m: inertia about the cg, item axes
//   note = "typical, assumed"    # provenance of the numbers (default "")
//
// Built-in items (builtin_catalogue_toml()): container, pdb, rucksack, oxygen-bottle, helmet, with
// typical sizes and masses (typical, assumed).

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesh/mass_properties.hpp"
#include "mesh/triangle_mesh.hpp"

namespace fast::manikin {

struct EquipmentDef {
  std::string name;
  std::string shape = "rounded_box";                 // rounded_box | cylinder | ellipsoid | mesh
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // full extents, m
  double exponent = 6;                               // rounded_box exponent
  double bulge = 0;                                  // cylinder barrel bulge fraction
  std::string file;                                  // mesh file (absolute after reading)
  double mesh_scale = 1;
  double mass_kg = 0;
  std::string segment;
  std::string anchor = "origin";
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();      // manikin axes, standing pose
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero();  // about x, y, z
  std::optional<Eigen::Vector3d> cg_m;                     // item axes
  std::optional<Eigen::Matrix3d> inertia_kg_m2;            // about cg, item axes
  std::string note;

  // Rotation item axes → manikin axes (standing pose).
  Eigen::Matrix3d rotation() const;
};

// The anchor names: origin, back, front, top, bottom, left, right.
const std::vector<std::string>& equipment_anchors();
const std::string& builtin_catalogue_toml();
std::vector<EquipmentDef> builtin_equipment();
// Read a catalogue file; InputError with file:line for bad keys or values.
std::vector<EquipmentDef> read_equipment_catalogue(const std::filesystem::path& file);
// Parse catalogue text (origin names it in messages; relative mesh paths resolve against base_dir).
std::vector<EquipmentDef> parse_equipment_catalogue(const std::string& text, const std::string& origin,
                                                    const std::filesystem::path& base_dir);
// An item by name from the built-ins overlaid with the user catalogues (later entries win);
// InputError listing the valid names otherwise.
EquipmentDef find_equipment(const std::string& name, const std::vector<EquipmentDef>& user_catalogue = {});

// The closed surface of the item in its own axes, centred on its bounding box, tagged `tag`
// (the mesh file, scaled, for shape = mesh: InputError when it is not closed and outward oriented).
mesh::TriangleMesh<frame::Manikin> equipment_shape(const EquipmentDef& e, const std::string& tag, int resolution);
// Mass properties in the item's axes: uniform density over `shape`, or the given cg and inertia.
mesh::MassProperties equipment_mass(const EquipmentDef& e, const mesh::TriangleMesh<frame::Manikin>& shape);

// A superellipsoid |x/a|^n + |y/b|^n + |z/c|^n ≤ 1 (n = 2: ellipsoid), latitude–longitude mesh.
mesh::TriangleMesh<frame::Manikin> superellipsoid_mesh(const Eigen::Vector3d& semi_axes, double n, int around,
                                                       const std::string& tag);

}  // namespace fast::manikin
