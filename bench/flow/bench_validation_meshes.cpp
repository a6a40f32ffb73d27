// Generator (not a timing program) of the body meshes of the flow-past-bodies validation cases
// committed next to the cases in examples/validation/:
//   sphere-re100/sphere.stl, sphere-re300/sphere.stl   unit-diameter sphere at the origin
//                                                       (mesh::uv_sphere, 48 latitude bands x 96 meridians)
//   cylinder-re100/cylinder.obj                         unit-diameter circular cylinder along z, 256 sides,
//   cylinder-re3900/cylinder.obj                        spanning the periodic z extent of its case
// Usage: bench_validation_meshes [EXAMPLES_DIR]   (default examples/validation, run from the project root)
//
// The cylinder spans the spanwise-periodic domain: its length is the domain's z extent shortened by
// 1e-9 m so that the body never counts as larger than the domain, while every cell centre in z is
// inside it (the stair-step classification tests cell centres). It is written as OBJ (17 significant
// digits) so that the length survives exactly; the spheres as binary STL (float32 is ample).
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include "core/frames.hpp"
#include "mesh/mesh_io.hpp"
#include "mesh/primitives.hpp"

namespace {

using Mesh = fast::mesh::TriangleMesh<fast::frame::Body>;

// Closed right circular prism of radius r around the z axis from z0 to z1, n sides; the caps are fans
// around a centre vertex. Triangles counter-clockwise seen from outside.
Mesh cylinder(double r, double z0, double z1, int n, const std::string& tag) {
  Mesh m;
  const double pi = std::numbers::pi;
  for (int s = 0; s < n; ++s) {  // vertex 2s at z0, 2s+1 at z1
    const double phi = 2 * pi * s / n;
    m.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi), z0);
    m.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi), z1);
  }
  const auto bottom = static_cast<std::int32_t>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, z0);
  m.vertices.emplace_back(0.0, 0.0, z1);
  const std::int32_t top = bottom + 1;
  for (int s = 0; s < n; ++s) {
    const auto a0 = static_cast<std::int32_t>(2 * s), a1 = a0 + 1;
    const auto b0 = static_cast<std::int32_t>(2 * ((s + 1) % n)), b1 = b0 + 1;
    m.triangles.push_back({a0, b0, b1});  // side, outward normal (cos phi, sin phi, 0)
    m.triangles.push_back({a0, b1, a1});
    m.triangles.push_back({bottom, b0, a0});  // cap at z0, normal -z
    m.triangles.push_back({top, a1, b1});     // cap at z1, normal +z
  }
  m.tags.assign(m.triangles.size(), m.tag_index(tag));
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : "examples/validation";
  const Mesh sphere = fast::mesh::uv_sphere<fast::frame::Body>(Eigen::Vector3d::Zero(), 0.5, 48, 96, "sphere");
  for (const char* c : {"sphere-re100", "sphere-re300"}) {
    fast::mesh::write_stl(dir / c / "sphere.stl", sphere);
    std::printf("%s/sphere.stl: %zu triangles\n", c, sphere.size());
  }
  // spanwise extents of the cases (m): cylinder-re100 z in [-0.5, 0.5], cylinder-re3900 z in [-pi/2, pi/2]
  const double pi = std::numbers::pi;
  const struct {
    const char* name;
    double half_span;
  } cyl[] = {{"cylinder-re100", 0.5}, {"cylinder-re3900", 0.5 * pi}};
  for (const auto& c : cyl) {
    const Mesh m = cylinder(0.5, -c.half_span + 1e-9, c.half_span - 1e-9, 256, "cylinder");
    fast::mesh::write_obj(dir / c.name / "cylinder.obj", m);
    std::printf("%s/cylinder.obj: %zu triangles\n", c.name, m.size());
  }
  return 0;
}
