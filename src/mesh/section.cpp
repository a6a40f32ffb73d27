#include "mesh/section.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace fast::mesh {

namespace {

template <class F>
std::vector<char> selected(const TriangleMesh<F>& mesh, const std::vector<std::string>& tags) {
  std::vector<char> want(mesh.tag_names.size() + 1, tags.empty() ? 1 : 0);
  for (std::size_t i = 0; i < mesh.tag_names.size(); ++i)
    if (std::find(tags.begin(), tags.end(), mesh.tag_names[i]) != tags.end()) want[i] = 1;
  return want;
}

template <class F>
bool use(const TriangleMesh<F>& mesh, const std::vector<char>& want, std::size_t t) {
  if (mesh.tags.empty()) return want.back() != 0;
  return want[static_cast<std::size_t>(mesh.tags[t])] != 0;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

}  // namespace

template <class F>
std::vector<Eigen::Vector2d> horizontal_section(const TriangleMesh<F>& mesh, double z,
                                                const std::vector<std::string>& tags) {
  const auto want = selected(mesh, tags);
  std::vector<Eigen::Vector2d> pts;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (!use(mesh, want, t)) continue;
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>(k)])];
      const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[static_cast<std::size_t>((k + 1) % 3)])];
      if (a.z() == z) pts.emplace_back(a.x(), a.y());
      if ((a.z() < z && b.z() > z) || (a.z() > z && b.z() < z)) {
        const double s = (z - a.z()) / (b.z() - a.z());
        pts.emplace_back(a.x() + s * (b.x() - a.x()), a.y() + s * (b.y() - a.y()));
      }
    }
  }
  return pts;
}

double hull_perimeter(std::vector<Eigen::Vector2d> p) {
  if (p.size() < 2) return 0;
  // Andrew's monotone chain
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (const auto& q : p) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], q) <= 0) --k;
    h[k++] = q;
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  double perimeter = 0;
  for (std::size_t i = 0; i + 1 < k; ++i) perimeter += (h[i + 1] - h[i]).norm();
  return perimeter;
}

double extent(const std::vector<Eigen::Vector2d>& points, int axis) {
  if (points.empty()) return 0;
  const auto [lo, hi] = std::minmax_element(points.begin(), points.end(),
                                            [axis](const auto& a, const auto& b) { return a[axis] < b[axis]; });
  return (*hi)[axis] - (*lo)[axis];
}

template <class F>
double silhouette_area(const TriangleMesh<F>& mesh, int axis, double pixel_m, const std::vector<std::string>& tags) {
  const auto want = selected(mesh, tags);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  double ulo = INFINITY, uhi = -INFINITY, vlo = INFINITY, vhi = -INFINITY;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (!use(mesh, want, t)) continue;
    for (auto i : mesh.triangles[t]) {
      const auto& p = mesh.vertices[static_cast<std::size_t>(i)];
      ulo = std::min(ulo, p[u]), uhi = std::max(uhi, p[u]), vlo = std::min(vlo, p[v]), vhi = std::max(vhi, p[v]);
    }
  }
  if (!(uhi > ulo && vhi > vlo)) return 0;
  const auto nu = static_cast<std::int64_t>(std::ceil((uhi - ulo) / pixel_m)) + 1;
  const auto nv = static_cast<std::int64_t>(std::ceil((vhi - vlo) / pixel_m)) + 1;
  std::vector<char> lit(static_cast<std::size_t>(nu * nv), 0);
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (!use(mesh, want, t)) continue;
    Eigen::Vector2d q[3];
    for (int k = 0; k < 3; ++k) {
      const auto& p = mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][static_cast<std::size_t>(k)])];
      q[k] = {(p[u] - ulo) / pixel_m, (p[v] - vlo) / pixel_m};  // in pixels; pixel i has its centre at i + 1/2
    }
    const double area2 = cross(q[0], q[1], q[2]);
    if (area2 == 0) continue;  // seen edge-on
    if (area2 < 0) std::swap(q[1], q[2]);
    const auto i0 = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::floor(std::min({q[0].x(), q[1].x(), q[2].x()}) - 0.5)));
    const auto i1 =
        std::min<std::int64_t>(nu - 1, static_cast<std::int64_t>(std::ceil(std::max({q[0].x(), q[1].x(), q[2].x()}))));
    const auto j0 = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::floor(std::min({q[0].y(), q[1].y(), q[2].y()}) - 0.5)));
    const auto j1 =
        std::min<std::int64_t>(nv - 1, static_cast<std::int64_t>(std::ceil(std::max({q[0].y(), q[1].y(), q[2].y()}))));
    // scanlines: the triangle's extent along u at each row's centre, edges included
    for (auto j = j0; j <= j1; ++j) {
      const double yc = static_cast<double>(j) + 0.5;
      double xl = INFINITY, xr = -INFINITY;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector2d& a = q[k];
        const Eigen::Vector2d& b = q[(k + 1) % 3];
        if ((a.y() < yc && b.y() < yc) || (a.y() > yc && b.y() > yc)) continue;
        if (a.y() == b.y()) {
          xl = std::min({xl, a.x(), b.x()});
          xr = std::max({xr, a.x(), b.x()});
        } else {
          const double x = a.x() + (yc - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
          xl = std::min(xl, x);
          xr = std::max(xr, x);
        }
      }
      if (!(xl <= xr)) continue;
      const auto from = std::max<std::int64_t>(i0, static_cast<std::int64_t>(std::ceil(xl - 0.5)));
      const auto to = std::min<std::int64_t>(i1, static_cast<std::int64_t>(std::floor(xr - 0.5)));
      if (from <= to) std::fill_n(lit.begin() + j * nu + from, to - from + 1, char{1});
    }
  }
  const auto count = std::count(lit.begin(), lit.end(), 1);
  return static_cast<double>(count) * pixel_m * pixel_m;
}

template <class F>
double volume_below(const TriangleMesh<F>& mesh, double h, const std::vector<std::string>& tags) {
  const auto want = selected(mesh, tags);
  const Eigen::Vector3d apex(0, 0, h);
  double six_v = 0;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    if (!use(mesh, want, t)) continue;
    // clip the triangle to z <= h (Sutherland–Hodgman against one plane): at most four corners
    std::array<Eigen::Vector3d, 4> poly;
    std::size_t n = 0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a =
          mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][static_cast<std::size_t>(k)])] - apex;
      const Eigen::Vector3d b =
          mesh.vertices[static_cast<std::size_t>(mesh.triangles[t][static_cast<std::size_t>((k + 1) % 3)])] - apex;
      if (a.z() <= 0) poly[n++] = a;
      if ((a.z() < 0 && b.z() > 0) || (a.z() > 0 && b.z() < 0)) poly[n++] = a + (b - a) * (a.z() / (a.z() - b.z()));
    }
    for (std::size_t k = 1; k + 1 < n; ++k) six_v += poly[0].dot(poly[k].cross(poly[k + 1]));
  }
  return six_v / 6;
}

#define FAST_SECTION_INSTANTIATE(F)                                                                      \
  template std::vector<Eigen::Vector2d> horizontal_section(const TriangleMesh<F>&, double,               \
                                                           const std::vector<std::string>&);             \
  template double silhouette_area(const TriangleMesh<F>&, int, double, const std::vector<std::string>&); \
  template double volume_below(const TriangleMesh<F>&, double, const std::vector<std::string>&);
FAST_SECTION_INSTANTIATE(frame::Manikin)
FAST_SECTION_INSTANTIATE(frame::Body)
FAST_SECTION_INSTANTIATE(frame::Cfd)
#undef FAST_SECTION_INSTANTIATE

}  // namespace fast::mesh
