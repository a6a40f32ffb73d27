#pragma once
// A small dependency-free writer of VTK XML files for ParaView:
//   .vtr  rectilinear grid: the cell-face coordinates x_f (nx+1), y_f (ny+1), z_f (nz+1) are the
//         rectilinear points, fields are CellData (scalars and 3-vectors) at the cell centres;
//   .vtp  polydata: a triangle mesh (body surfaces) with an Int32 per-triangle array "tag" and optional
//         per-triangle scalars;
//   .pvtr a parallel rectilinear grid: the whole extent, the arrays' names and types, and the piece
//         files (.vtr, each a block of cells with its own face coordinates) that tile it; ParaView
//         reads the pieces itself. A run on several MPI ranks writes one piece per rank;
//   .pvd  a collection (time series) of such files, rewritten atomically after each added step.
//
// Encoding: binary data appended after the XML (<AppendedData>), either raw bytes (default; the
// fastest, what ParaView writes itself) or base64 text (the file stays valid XML). Every array is a
// block "UInt64 byte count, then the bytes", little-endian (header_type="UInt64"); with base64 the
// count and the bytes are encoded as two separate base64 runs, as VTK's own writer does.
// Grid coordinates and polydata points are always Float64; field values are Float32 (default) or
// Float64 (VtkOptions::precision).
//
// Data layout of a cell field: value(i, j, k, c) for cell (i, j, k), 0 <= i < nx etc., component
// c < components. VtkCellField::from_array views a contiguous array with c fastest, then i, then j,
// then k (VTK's own order); any other layout (ghost layers, staggered arrays) goes through a callback.
// All files are written atomically (core/atomic_file.hpp).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.hpp"

namespace fast::flow {

enum class VtkEncoding { raw, base64 };
enum class VtkPrecision { float32, float64 };

struct VtkOptions {
  VtkEncoding encoding = VtkEncoding::raw;
  VtkPrecision precision = VtkPrecision::float32;  // of field values (coordinates are always Float64)
  std::optional<double> time;                      // s; written as FieldData "TimeValue" when set
  // A piece of a larger grid (a rank's block, listed by write_pvtr): the global index of its first
  // cell and the whole grid's cells per direction. whole_cells zero: the file is the whole grid.
  std::array<int, 3> piece_offset{};
  std::array<int, 3> whole_cells{};
};

// One cell-centred field of a rectilinear grid (see the layout above).
struct VtkCellField {
  std::string name;
  int components = 1;  // 1 (scalar) or 3 (vector)
  std::function<double(std::size_t i, std::size_t j, std::size_t k, int c)> value;

  // View of a contiguous array of nx*ny*nz*components values, component fastest, then i, j, k.
  // The array must outlive the write.
  static VtkCellField from_array(std::string name, int components, std::span<const double> values, std::size_t nx,
                                 std::size_t ny);
};

// Write a .vtr file. x_faces, y_faces, z_faces: cell-face coordinates in m (sizes nx+1, ny+1, nz+1,
// strictly increasing). InputError on inconsistent sizes; RuntimeError on a write failure.
void write_vtr(const std::filesystem::path& path, std::span<const double> x_faces, std::span<const double> y_faces,
               std::span<const double> z_faces, const std::vector<VtkCellField>& fields,
               const VtkOptions& options = {});

// One piece of a .pvtr: its first cell (global index), its cells per direction and its .vtr file,
// relative to the folder of the .pvtr.
struct VtkPiece {
  std::array<int, 3> offset{};
  std::array<int, 3> cells{};
  std::string file;
};

// Write a .pvtr file over `pieces` of a grid of `whole_cells` cells, which they must tile (no
// overlap, no gap: InputError otherwise). The field list gives the arrays' names and components;
// options.precision their type (as in the pieces); the values are not read.
void write_pvtr(const std::filesystem::path& path, std::array<int, 3> whole_cells, const std::vector<VtkPiece>& pieces,
                const std::vector<VtkCellField>& fields, const VtkOptions& options = {});

// One per-triangle scalar of a polydata file (size: number of triangles).
struct VtkTriangleField {
  std::string name;
  std::vector<double> values;
};

// Write a .vtp file of a triangle mesh: points (n_vertices × 3, m), triangles, CellData "tag" (Int32,
// index into tag_names; the names are listed in an XML comment "tags: 0=name 1=name ...").
void write_vtp(const std::filesystem::path& path, const std::vector<Eigen::Vector3d>& vertices,
               const std::vector<std::array<std::int32_t, 3>>& triangles, const std::vector<std::int32_t>& tags,
               const std::vector<std::string>& tag_names, const std::vector<VtkTriangleField>& fields = {},
               const VtkOptions& options = {});

template <class Frame>
void write_vtp(const std::filesystem::path& path, const mesh::TriangleMesh<Frame>& m,
               const std::vector<VtkTriangleField>& fields = {}, const VtkOptions& options = {}) {
  write_vtp(path, m.vertices, m.triangles, m.tags, m.tag_names, fields, options);
}

// A .pvd collection: a list of (time, part, file) rewritten atomically whenever a step is added.
// File names are stored relative to the folder of the .pvd file when they lie below it.
class PvdSeries {
 public:
  struct Entry {
    double time = 0;  // s
    int part = 0;     // several datasets per time step (grid, body surfaces) use different parts
    std::string file;
  };

  // A new, empty series at `path` (the file is written at the first add()).
  explicit PvdSeries(std::filesystem::path path);

  // Continue a series written earlier (after a restart): reads `path` if it exists, keeps the entries
  // with time <= t_keep_until, and rewrites it. InputError when the file is not a collection.
  static PvdSeries resume(std::filesystem::path path, double t_keep_until);

  void add(double time, const std::filesystem::path& dataset, int part = 0);
  const std::vector<Entry>& entries() const { return entries_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  void write() const;
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

// Base64 (RFC 4648, with padding) of a byte string; exposed for tests.
std::string base64_encode(std::span<const unsigned char> bytes);

}  // namespace fast::flow
