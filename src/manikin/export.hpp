#pragma once
// Export of a built manikin: geometry as STL (binary or ASCII), OBJ (a group per tag) or GLB (a node
// per tag), in the manikin frame or in body axes; mass properties as JSON or a table (spec_json.hpp).
//
// What is written (ExportSurface):
//   union   (default) ONE closed, outward oriented, self-intersection-free 2-manifold: the union of
//           the 17 segment shells, the massless joint fillers and the equipment items, computed by
//           exact corefinement (mesh/mesh_union.hpp) in the requested frame. Every triangle keeps the
//           tag of the shell it lies on (segment name, "joint_<joint>", item name). Its volume is the
//           body's outer volume: segment shells + the parts of the fillers and items outside them −
//           the overlaps of bent segments (docs/manikin.md, section 9).
//   shells  the shells as they are, overlapping and touching at the joints (the pre-union export;
//           closed per shell but not as a whole: a reader sees duplicated edges where they touch).
// Mass properties and the flow solver use the per-segment solids, not this surface.

#include <filesystem>
#include <string>
#include <vector>

#include "manikin/manikin.hpp"
#include "mesh/mesh_union.hpp"

namespace fast::manikin {

enum class ExportFormat { stl, stl_ascii, obj, glb };
enum class ExportFrame { manikin, body };
enum class ExportSurface { union_of_shells, shells };

// "stl", "stl-ascii", "obj", "glb" / "manikin", "body"; InputError listing the valid ones otherwise.
ExportFormat parse_export_format(const std::string& s);
ExportFrame parse_export_frame(const std::string& s);

// Every closed shell of the posed, equipped manikin, manikin frame (m): the 17 segments (tag = segment
// name; a segment lofted with a step, two sections at one level, as the upper torso's shoulder cap,
// comes as the two shells below and above the step, which touch there), each followed by the filler
// of its joint ("joint_<joint>"), then the items (tag = instance name). Each shell is closed, outward
// oriented and free of self-intersections; their segment shells enclose volume_m3 of the report.
// Left/right segments that reach the mid-sagittal plane (the thighs) have the vertices they have in
// it moved 5 µm to their own side, so that the two do not touch along a line (a non-manifold union).
std::vector<mesh::TriangleMesh<frame::Manikin>> surface_shells(const ManikinModel& m);

// The union of surface_shells(m), manikin frame or body axes (m; the shells are moved first and
// united in the frame asked for); RuntimeError when a union step fails (names the shells). `stats`
// receives the counts and timings.
mesh::TriangleMesh<frame::Manikin> union_surface(const ManikinModel& m, const mesh::UnionOptions& options = {},
                                                 mesh::UnionStats* stats = nullptr);
mesh::TriangleMesh<frame::Body> union_surface_body(const ManikinModel& m, const mesh::UnionOptions& options = {},
                                                   mesh::UnionStats* stats = nullptr);

// Write the chosen surface to `path`, atomically; nothing is written when the union fails. For binary
// STL and GLB (float32 coordinates) the union is rounded to float32 and checked so.
// Returns the number of triangles written. `on_step` (UnionOptions::on_step) sees each union step and
// may stop the union there.
std::size_t export_geometry(const ManikinModel& m, ExportFormat format, ExportFrame frame,
                            const std::filesystem::path& path, ExportSurface surface = ExportSurface::union_of_shells,
                            mesh::UnionStats* stats = nullptr,
                            const std::function<bool(std::size_t, std::size_t)>& on_step = {});

}  // namespace fast::manikin
