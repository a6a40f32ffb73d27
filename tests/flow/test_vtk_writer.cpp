// Tests of vtk_writer: files are read back by an independent little parser (XML attributes by regex,
// appended raw / base64 blocks decoded here) and the values compared with what was written.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>

#include "core/error.hpp"
#include "flow/vtk_writer.hpp"

namespace fast::flow {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("fast_test_vtk_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::vector<unsigned char> base64_decode(const std::string& s) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  for (std::size_t i = 0; i + 4 <= s.size(); i += 4) {
    int v[4];
    int n = 0;
    for (int k = 0; k < 4; ++k) {
      v[k] = val(s[i + static_cast<std::size_t>(k)]);
      if (v[k] >= 0)
        ++n;
      else
        v[k] = 0;
    }
    const std::uint32_t w =
        (std::uint32_t(v[0]) << 18) | (std::uint32_t(v[1]) << 12) | (std::uint32_t(v[2]) << 6) | std::uint32_t(v[3]);
    out.push_back(static_cast<unsigned char>(w >> 16));
    if (n > 2) out.push_back(static_cast<unsigned char>((w >> 8) & 255));
    if (n > 3) out.push_back(static_cast<unsigned char>(w & 255));
  }
  return out;
}

// A VTK XML file with appended data, read back: every DataArray by name, its type and decoded bytes.
struct ReadBack {
  std::string xml;  // the part before the appended data
  struct Array {
    std::string type;
    int components = 1;
    std::vector<unsigned char> bytes;
  };
  std::map<std::string, Array> arrays;

  template <class T>
  std::vector<T> values(const std::string& name) const {
    const auto& a = arrays.at(name);
    std::vector<T> v(a.bytes.size() / sizeof(T));
    std::memcpy(v.data(), a.bytes.data(), a.bytes.size());
    return v;
  }
};

ReadBack read_back(const fs::path& p) {
  const std::string text = slurp(p);
  ReadBack r;
  const auto app = text.find("<AppendedData encoding=\"");
  EXPECT_NE(app, std::string::npos);
  r.xml = text.substr(0, app);
  const bool raw = text.compare(app + 24, 3, "raw") == 0;
  const auto start = text.find('_', app) + 1;
  static const std::regex da(
      R"re(<DataArray type="(\w+)" Name="([^"]+)"( NumberOfComponents="(\d)")? format="appended" offset="(\d+)"/>)re");
  for (auto it = std::sregex_iterator(r.xml.begin(), r.xml.end(), da); it != std::sregex_iterator(); ++it) {
    ReadBack::Array a;
    a.type = (*it)[1].str();
    a.components = (*it)[4].matched ? std::stoi((*it)[4].str()) : 1;
    const std::size_t off = start + std::stoull((*it)[5].str());
    std::uint64_t n = 0;
    if (raw) {
      std::memcpy(&n, text.data() + off, 8);
      a.bytes.assign(text.begin() + static_cast<std::ptrdiff_t>(off + 8),
                     text.begin() + static_cast<std::ptrdiff_t>(off + 8 + n));
    } else {
      const auto head = base64_decode(text.substr(off, 12));
      std::memcpy(&n, head.data(), 8);
      a.bytes = base64_decode(text.substr(off + 12, 4 * ((n + 2) / 3)));
      EXPECT_EQ(a.bytes.size(), n);
    }
    r.arrays[(*it)[2].str()] = std::move(a);
  }
  EXPECT_THAT(text.substr(text.size() - 40), testing::HasSubstr("</AppendedData>\n</VTKFile>"));
  return r;
}

TEST(VtkWriter, Base64MatchesRfc4648Vectors) {
  auto enc = [](const std::string& s) {
    return base64_encode(std::span<const unsigned char>(reinterpret_cast<const unsigned char*>(s.data()), s.size()));
  };
  // RFC 4648 section 10 test vectors
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foob"), "Zm9vYg==");
  EXPECT_EQ(enc("fooba"), "Zm9vYmE=");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
}

struct Grid {
  std::vector<double> xf{0.0, 0.5, 1.25, 2.5}, yf{-1.0, 0.0, 0.1}, zf{0.0, 1.0, 3.0, 4.0, 4.5};
  std::size_t nx() const { return xf.size() - 1; }
  std::size_t ny() const { return yf.size() - 1; }
  std::size_t nz() const { return zf.size() - 1; }
};

double pressure(std::size_t i, std::size_t j, std::size_t k) {
  return 1.0 / 3.0 + double(i) + 10.0 * double(j) + 100.0 * double(k);
}

void check_rectilinear(VtkEncoding enc, VtkPrecision prec) {
  const Grid g;
  const fs::path p = temp_dir() / fmt::format("grid_{}_{}.vtr", int(enc), int(prec));
  // velocity as a contiguous array (component fastest), pressure through a callback
  std::vector<double> vel(g.nx() * g.ny() * g.nz() * 3);
  for (std::size_t n = 0; n < vel.size(); ++n) vel[n] = std::sin(0.1 * double(n));
  std::vector<VtkCellField> fields;
  fields.push_back(
      VtkCellField{"p", 1, [](std::size_t i, std::size_t j, std::size_t k, int) { return pressure(i, j, k); }});
  fields.push_back(VtkCellField::from_array("velocity", 3, vel, g.nx(), g.ny()));
  write_vtr(p, g.xf, g.yf, g.zf, fields, VtkOptions{.encoding = enc, .precision = prec, .time = 0.25});

  const ReadBack r = read_back(p);
  EXPECT_THAT(r.xml, testing::HasSubstr("<RectilinearGrid WholeExtent=\"0 3 0 2 0 4\">"));
  EXPECT_THAT(r.xml, testing::HasSubstr("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">0.25<"));
  EXPECT_THAT(r.xml, testing::HasSubstr("<CellData Scalars=\"p\" Vectors=\"velocity\">"));
  EXPECT_EQ(r.values<double>("x_faces"), g.xf);
  EXPECT_EQ(r.values<double>("y_faces"), g.yf);
  EXPECT_EQ(r.values<double>("z_faces"), g.zf);
  EXPECT_EQ(r.arrays.at("velocity").components, 3);
  const bool f32 = prec == VtkPrecision::float32;
  EXPECT_EQ(r.arrays.at("p").type, f32 ? "Float32" : "Float64");
  auto as_double = [&](const std::string& name) {
    std::vector<double> v;
    if (f32)
      for (float x : r.values<float>(name)) v.push_back(x);
    else
      v = r.values<double>(name);
    return v;
  };
  const auto pv = as_double("p");
  const auto vv = as_double("velocity");
  ASSERT_EQ(pv.size(), g.nx() * g.ny() * g.nz());
  ASSERT_EQ(vv.size(), vel.size());
  const double tol = f32 ? 1e-7 : 0.0;
  for (std::size_t k = 0; k < g.nz(); ++k)
    for (std::size_t j = 0; j < g.ny(); ++j)
      for (std::size_t i = 0; i < g.nx(); ++i) {
        const double want = pressure(i, j, k);
        EXPECT_NEAR(pv[(k * g.ny() + j) * g.nx() + i], want, tol * std::abs(want));
      }
  for (std::size_t n = 0; n < vel.size(); ++n) EXPECT_NEAR(vv[n], vel[n], f32 ? 1e-7 : 0.0);
}

TEST(VtkWriter, RectilinearRawFloat32) {
  check_rectilinear(VtkEncoding::raw, VtkPrecision::float32);
}
TEST(VtkWriter, RectilinearRawFloat64) {
  check_rectilinear(VtkEncoding::raw, VtkPrecision::float64);
}
TEST(VtkWriter, RectilinearBase64Float32) {
  check_rectilinear(VtkEncoding::base64, VtkPrecision::float32);
}
TEST(VtkWriter, RectilinearBase64Float64) {
  check_rectilinear(VtkEncoding::base64, VtkPrecision::float64);
}

TEST(VtkWriter, Base64FileIsPlainText) {
  const Grid g;
  const fs::path p = temp_dir() / "text.vtr";
  write_vtr(p, g.xf, g.yf, g.zf, {}, VtkOptions{.encoding = VtkEncoding::base64});
  for (unsigned char c : slurp(p)) ASSERT_TRUE(c == '\n' || (c >= 32 && c < 127)) << int(c);
}

TEST(VtkWriter, RejectsBadGrids) {
  const fs::path p = temp_dir() / "bad.vtr";
  const std::vector<double> ok{0, 1, 2}, bad{0, 1, 1};
  EXPECT_THROW(write_vtr(p, ok, bad, ok, {}), InputError);
  EXPECT_THROW(write_vtr(p, ok, std::vector<double>{0}, ok, {}), InputError);
  std::vector<VtkCellField> two{VtkCellField{"t", 2, [](std::size_t, std::size_t, std::size_t, int) { return 0.0; }}};
  EXPECT_THROW(write_vtr(p, ok, ok, ok, two), InputError);
  EXPECT_FALSE(fs::exists(p));
}

// A grid of 3 x 2 x 4 cells in two pieces split along z (cells 0-1 and 2-3): each piece carries its
// own faces and the global extents; the .pvtr lists the arrays and both pieces; pieces that
// overlap, leave a gap or reach outside are refused, and no file is written.
TEST(VtkWriter, ParallelRectilinearGridOfTwoPieces) {
  const Grid g;
  const fs::path d = temp_dir() / "pieces";
  std::vector<VtkCellField> fields{
      VtkCellField{"p", 1, [](std::size_t i, std::size_t j, std::size_t k, int) { return pressure(i, j, k); }},
      VtkCellField{"velocity", 3, [](std::size_t, std::size_t, std::size_t, int c) { return double(c); }}};
  std::vector<VtkPiece> pieces;
  for (int part = 0; part < 2; ++part) {
    VtkOptions o{.precision = VtkPrecision::float64};
    o.piece_offset = {0, 0, 2 * part};
    o.whole_cells = {3, 2, 4};
    const std::vector<double> zf(g.zf.begin() + 2 * part, g.zf.begin() + 2 * part + 3);
    const fs::path file = d / "s" / fmt::format("piece_{}.vtr", part);
    write_vtr(file, g.xf, g.yf, zf, fields, o);
    const ReadBack r = read_back(file);
    EXPECT_THAT(r.xml, testing::HasSubstr("<RectilinearGrid WholeExtent=\"0 3 0 2 0 4\">"));
    EXPECT_THAT(r.xml, testing::HasSubstr(fmt::format("<Piece Extent=\"0 3 0 2 {} {}\">", 2 * part, 2 * part + 2)));
    EXPECT_EQ(r.values<double>("z_faces"), zf);
    // local cell (i, j, k) of the piece holds the field's value at local (i, j, k)
    EXPECT_EQ(r.values<double>("p")[1 + 3 * (1 + 2 * 1)], pressure(1, 1, 1));
    pieces.push_back(VtkPiece{{0, 0, 2 * part}, {3, 2, 2}, fmt::format("s/piece_{}.vtr", part)});
  }
  write_pvtr(d / "s.pvtr", {3, 2, 4}, pieces, fields, VtkOptions{.precision = VtkPrecision::float64});
  const std::string x = slurp(d / "s.pvtr");
  EXPECT_THAT(x, testing::HasSubstr("<VTKFile type=\"PRectilinearGrid\""));
  EXPECT_THAT(x, testing::HasSubstr("<PRectilinearGrid WholeExtent=\"0 3 0 2 0 4\" GhostLevel=\"0\">"));
  EXPECT_THAT(x, testing::HasSubstr("<PDataArray type=\"Float64\" Name=\"p\"/>"));
  EXPECT_THAT(x, testing::HasSubstr("<PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>"));
  EXPECT_THAT(x, testing::HasSubstr("<PDataArray type=\"Float64\" Name=\"z_faces\"/>"));
  EXPECT_THAT(x, testing::HasSubstr("<Piece Extent=\"0 3 0 2 2 4\" Source=\"s/piece_1.vtr\"/>"));

  auto refused = [&](std::vector<VtkPiece> bad) {
    const fs::path p = d / "bad.pvtr";
    EXPECT_THROW(write_pvtr(p, {3, 2, 4}, bad, fields), InputError);
    EXPECT_FALSE(fs::exists(p));
  };
  refused({pieces[0]});                                                      // a gap
  refused({pieces[0], pieces[1], VtkPiece{{0, 0, 1}, {3, 2, 1}, "x.vtr"}});  // an overlap
  refused({pieces[0], VtkPiece{{0, 0, 2}, {3, 2, 3}, "x.vtr"}});             // outside
  VtkOptions outside{.precision = VtkPrecision::float64};
  outside.piece_offset = {0, 0, 3};
  outside.whole_cells = {3, 2, 4};
  EXPECT_THROW(
      write_vtr(d / "bad.vtr", g.xf, g.yf, std::vector<double>(g.zf.begin(), g.zf.begin() + 3), fields, outside),
      InputError);
}

TEST(VtkWriter, PolydataOfTaggedTriangles) {
  mesh::TriangleMesh<frame::Cfd> m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.0 / 3.0}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const auto a = m.tag_index("body");
  const auto b = m.tag_index("drop-bag");
  m.tags = {a, a, b, a};
  for (auto enc : {VtkEncoding::raw, VtkEncoding::base64}) {
    const fs::path p = temp_dir() / fmt::format("tet_{}.vtp", int(enc));
    write_vtp(p, m, {VtkTriangleField{"cp", {0.5, -1.0, 2.0, 0.25}}},
              VtkOptions{.encoding = enc, .precision = VtkPrecision::float64});
    const ReadBack r = read_back(p);
    EXPECT_THAT(r.xml, testing::HasSubstr("NumberOfPoints=\"4\""));
    EXPECT_THAT(r.xml, testing::HasSubstr("NumberOfPolys=\"4\""));
    EXPECT_THAT(r.xml, testing::HasSubstr("<!-- tags: 0=body 1=drop_bag -->"));
    const auto pts = r.values<double>("Points");
    ASSERT_EQ(pts.size(), 12u);
    EXPECT_EQ(pts[11], 1.0 / 3.0);
    EXPECT_EQ(r.values<std::int32_t>("connectivity"), (std::vector<std::int32_t>{0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2}));
    EXPECT_EQ(r.values<std::int32_t>("offsets"), (std::vector<std::int32_t>{3, 6, 9, 12}));
    EXPECT_EQ(r.values<std::int32_t>("tag"), (std::vector<std::int32_t>{0, 0, 1, 0}));
    EXPECT_EQ(r.values<double>("cp"), (std::vector<double>{0.5, -1.0, 2.0, 0.25}));
  }
  EXPECT_THROW(write_vtp(temp_dir() / "x.vtp", m, {VtkTriangleField{"cp", {1.0}}}), InputError);
}

TEST(VtkWriter, PvdSeriesIsRewrittenAndResumes) {
  const fs::path d = temp_dir() / "series";
  fs::remove_all(d);
  PvdSeries s(d / "flow.pvd");
  s.add(0.0, d / "flow_000000.vtr");
  s.add(0.5, d / "flow_000001.vtr");
  s.add(0.5, d / "body.vtp", 1);
  s.add(1.0, "flow_000002.vtr");
  const std::string text = slurp(d / "flow.pvd");
  EXPECT_THAT(text, testing::HasSubstr("type=\"Collection\""));
  EXPECT_THAT(text, testing::HasSubstr("<DataSet timestep=\"0.5\" group=\"\" part=\"1\" file=\"body.vtp\"/>"));
  EXPECT_THAT(text, testing::HasSubstr("timestep=\"1\" group=\"\" part=\"0\" file=\"flow_000002.vtr\""));
  const PvdSeries back = PvdSeries::resume(d / "flow.pvd", 0.5);
  ASSERT_EQ(back.entries().size(), 3u);
  EXPECT_EQ(back.entries()[1].file, "flow_000001.vtr");
  EXPECT_EQ(back.entries()[2].part, 1);
  EXPECT_THAT(slurp(d / "flow.pvd"), testing::Not(testing::HasSubstr("flow_000002")));
  std::ofstream(d / "not.pvd") << "<VTKFile type=\"RectilinearGrid\">";
  EXPECT_THROW(PvdSeries::resume(d / "not.pvd", 1.0), InputError);
}

}  // namespace
}  // namespace fast::flow
