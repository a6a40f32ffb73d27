#pragma once
// What the wind tunnel needs of a posed, equipped manikin: its parts as closed triangle meshes in body
// axes (origin at the cg), its mass properties and its reference geometry. The manikin module
// (src/manikin) is the normal source; a configuration file is the other (and the one to use until the
// manikin library lands, or for any other body):
//
//   # configuration.toml — every length in m, body axes (x head, y right hand, z out of the chest)
//   name = "ellipsoid"                 # optional, default: the file stem
//   [reference]                        # optional: default from the bounding box (see default_reference)
//   area_m2 = 0.6
//   length_m = 1.8
//   span_m = 1.7
//   [mass]
//   mass_kg = 90.0
//   inertia_kg_m2 = [[12, 0, -0.4], [0, 13.5, 0], [-0.4, 0, 2.5]]   # about the cg, body axes
//   cg_m = [0, 0, 0]                   # optional: cg in the mesh coordinates, default origin
//   [[part]]                           # one or more; each becomes a separate body of the case
//   name = "manikin"
//   mesh = "manikin.stl"               # STL or OBJ, relative to this file, coordinates in body axes
//   scale = 1.0                        # optional, e.g. 0.001 for a mesh in mm

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/frames.hpp"
#include "mesh/triangle_mesh.hpp"

namespace fast::manikin {
class ManikinModel;
}

namespace fast::aero {

struct BodyPart {
  std::string name;                      // body name in the case and in forces.csv
  mesh::TriangleMesh<frame::Body> mesh;  // m, body axes, origin at the cg
};

struct AeroConfiguration {
  std::string name;             // manikin (or configuration) name
  std::vector<BodyPart> parts;  // at least one
  double mass_kg = 0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  // about the cg, body axes
  ReferenceGeometry reference;                              // S, c, b
  std::string source;                                       // where it came from (file path or "manikin NAME")

  mesh::BoundingBox bounds() const;  // of all parts, body axes
};

// A part name usable as a flow body name (it names forces.csv columns): letters, digits and '_';
// every other character becomes '_'.
std::string body_name(const std::string& name);

// Planform area: the area of the silhouette of all parts together seen along z_b (their union:
// overlapping segments, joint fillers and equipment count once), m². Computed on a raster of the
// (x_b, y_b) plane with `pixels_along_longest_side` pixels along the longer side of the bounding
// box; a pixel counts when its centre lies inside the projection of a triangle. The error is of the
// order of perimeter × pixel / 2 at worst and averages out along smooth outlines (an ellipsoid: < 0.2 %).
double planform_area(const std::vector<BodyPart>& parts, int pixels_along_longest_side = 1000);

// Reference geometry from the parts when none is given: c = extent along x_b (head to feet),
// b = extent along y_b (span), S = planform_area (the silhouette seen along z_b).
ReferenceGeometry default_reference(const std::vector<BodyPart>& parts);

// Read a configuration file (format above). InputError with file:line for a bad key or value, a
// missing mesh file, an empty mesh.
AeroConfiguration load_configuration_file(const std::filesystem::path& file);

// A configuration for `manikin`: a configuration file when the argument ends in .toml, else a saved
// manikin of the workspace database (manikin::load_manikin + aero_manikin: the body as one part
// "manikin", each equipment item as a part named after it; reference geometry default_reference()).
// InputError naming the known manikins when there is no such manikin.
AeroConfiguration load_configuration(const std::string& manikin, const std::filesystem::path& database);
// The same for a manikin built in memory (not saved, e.g. the working manikin of fast gui), named
// `name` in the test; `source` says where it came from.
AeroConfiguration aero_configuration(const manikin::ManikinModel& model, const std::string& name,
                                     const std::string& source);

// The snapshot of a configuration stored with a test (JSON: name, source, mass, inertia, reference,
// per part its name, triangle count and bounding box in body axes).
std::string configuration_snapshot(const AeroConfiguration& c);

}  // namespace fast::aero
