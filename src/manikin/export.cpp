#include "manikin/export.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

#include "core/error.hpp"
#include "mesh/gltf.hpp"
#include "mesh/mesh_io.hpp"

namespace fast::manikin {

ExportFormat parse_export_format(const std::string& s) {
  if (s == "stl") return ExportFormat::stl;
  if (s == "stl-ascii") return ExportFormat::stl_ascii;
  if (s == "obj") return ExportFormat::obj;
  if (s == "glb") return ExportFormat::glb;
  throw InputError(ErrorContext{.key = "--format", .value = s, .expected = "one of: stl, stl-ascii, obj, glb"});
}

ExportFrame parse_export_frame(const std::string& s) {
  if (s == "manikin") return ExportFrame::manikin;
  if (s == "body") return ExportFrame::body;
  throw InputError(ErrorContext{.key = "--frame", .value = s, .expected = "one of: manikin, body"});
}

namespace {
// A loft with a step (two sections at one level, as the upper torso's shoulder cap) meshes as one
// closed shell whose band between the two rings folds over itself in that plane: a self-intersecting
// surface, though its enclosed volume is right. It is meshed here as the lofts below and above each
// step, closed by their flat end faces; they touch in the step's plane and their union is the segment.
std::vector<Loft> pieces_at_steps(const Loft& loft) {
  std::vector<Loft> out;
  Loft piece = loft;
  piece.sections.clear();
  for (std::size_t i = 0; i < loft.sections.size(); ++i) {
    piece.sections.push_back(loft.sections[i]);
    const bool step = i + 1 < loft.sections.size() && loft.sections[i + 1].z == loft.sections[i].z;
    if (step && piece.sections.size() >= 2 && loft.sections.size() - i - 1 >= 2) {
      out.push_back(piece);
      piece.sections.clear();
    }
  }
  out.push_back(piece);
  return out;
}

// Left and right segments are lofted up to the mid-sagittal plane (the thighs): their ring vertices
// in it make the two shells touch along a line, where their union is not a 2-manifold (an edge of
// four faces). Such vertices (|y| ≤ 1 nm, standing pose) are moved kSagittalGap_m / 2 to their own
// side: the union keeps a slit of 10 µm between the thighs instead of a non-manifold line.
constexpr double kSagittalGap_m = 10e-6;
void open_sagittal_contact(mesh::TriangleMesh<frame::Manikin>& standing, std::string_view segment) {
  const double side = segment.ends_with("_l") ? 1 : segment.ends_with("_r") ? -1 : 0;
  if (side == 0) return;
  for (auto& v : standing.vertices)
    if (std::abs(v.y()) <= 1e-9) v.y() = side * kSagittalGap_m / 2;
}
}  // namespace

std::vector<mesh::TriangleMesh<frame::Manikin>> surface_shells(const ManikinModel& m) {
  std::vector<mesh::TriangleMesh<frame::Manikin>> out;
  const int res = m.spec().resolution;
  // each segment as body_mesh() makes it (same rings), split at steps, followed by the filler of its
  // joint: the balanced union merges neighbours first, so a filler meets its segment before the next
  // segment does (the foot meets the leg inside the ankle filler, not along its own edge)
  const auto body = m.body_mesh();
  for (int s = 0; s < kSegmentCount; ++s) {
    const auto si = static_cast<std::size_t>(s);
    const SegmentPose& p = m.segment_poses()[si];
    const Eigen::Vector3d t = p.joint_posed - p.rotation * p.joint_standing;
    for (const Loft& piece : pieces_at_steps(m.geometry().lofts[si])) {
      auto shell = piece.mesh(std::string(kSegmentNames[si]), res, 1.0 / res);
      open_sagittal_contact(shell, kSegmentNames[si]);
      for (auto& v : shell.vertices) v = p.rotation * v + t;
      out.push_back(std::move(shell));
    }
    const std::string filler = "joint_" + joint_of(s).name;
    if (std::find(body.tag_names.begin(), body.tag_names.end(), filler) != body.tag_names.end())
      out.push_back(body.extract(filler));
  }
  for (auto& e : m.equipment_meshes()) out.push_back(std::move(e));
  return out;
}

mesh::TriangleMesh<frame::Manikin> union_surface(const ManikinModel& m, const mesh::UnionOptions& options,
                                                 mesh::UnionStats* stats) {
  return mesh::mesh_union(surface_shells(m), options, stats);
}

mesh::TriangleMesh<frame::Body> union_surface_body(const ManikinModel& m, const mesh::UnionOptions& options,
                                                   mesh::UnionStats* stats) {
  // move the shells first and unite them in body axes: the result is rounded once, in its own frame
  std::vector<mesh::TriangleMesh<frame::Body>> shells;
  const auto x = m.to_body();
  for (const auto& s : surface_shells(m)) shells.push_back(mesh::transformed(s, x));
  return mesh::mesh_union(shells, options, stats);
}

namespace {
template <class F>
void write(const mesh::TriangleMesh<F>& mesh, ExportFormat format, const std::filesystem::path& path, bool y_up) {
  switch (format) {
    case ExportFormat::stl:
      mesh::write_stl(path, mesh, mesh::StlFormat::binary);
      break;
    case ExportFormat::stl_ascii:
      mesh::write_stl(path, mesh, mesh::StlFormat::ascii);
      break;
    case ExportFormat::obj:
      mesh::write_obj(path, mesh);
      break;
    case ExportFormat::glb:
      mesh::write_glb(path, mesh, {.y_up = y_up});
      break;
  }
}
}  // namespace

std::size_t export_geometry(const ManikinModel& m, ExportFormat format, ExportFrame frame,
                            const std::filesystem::path& path, ExportSurface surface, mesh::UnionStats* stats,
                            const std::function<bool(std::size_t, std::size_t)>& on_step) {
  const bool shells = surface == ExportSurface::shells;
  const mesh::UnionOptions options{.float32 = format == ExportFormat::stl || format == ExportFormat::glb,
                                   .on_step = on_step};
  if (frame == ExportFrame::manikin) {
    const auto s = shells ? m.mesh() : union_surface(m, options, stats);
    write(s, format, path, true);
    return s.size();
  }
  // body axes: x toward the head; shown in glTF as is (no up-axis change)
  const auto s = shells ? mesh::transformed(m.mesh(), m.to_body()) : union_surface_body(m, options, stats);
  write(s, format, path, false);
  return s.size();
}

}  // namespace fast::manikin
