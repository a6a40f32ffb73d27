// Plane sections, convex-hull girths, breadths and silhouette areas against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mesh/primitives.hpp"
#include "mesh/section.hpp"

using namespace fast::mesh;
using M = TriangleMesh<fast::frame::Manikin>;
using std::numbers::pi;

TEST(Section, HullPerimeterOfSquareAndCirclePoints) {
  // a unit square with interior and collinear points: the hull is the square
  std::vector<Eigen::Vector2d> sq = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.5, 0}, {0.2, 0.7}};
  EXPECT_NEAR(hull_perimeter(sq), 4.0, 1e-12);
  // a concave "C": the tape spans the gap, so the girth is the hull's
  std::vector<Eigen::Vector2d> c = {{0, 0}, {2, 0}, {2, 0.2}, {0.2, 0.2}, {0.2, 1.8}, {2, 1.8}, {2, 2}, {0, 2}};
  EXPECT_NEAR(hull_perimeter(c), 8.0, 1e-12);
  std::vector<Eigen::Vector2d> circle;
  for (int i = 0; i < 1000; ++i)
    circle.emplace_back(0.3 * std::cos(2 * pi * i / 1000), 0.3 * std::sin(2 * pi * i / 1000));
  EXPECT_NEAR(hull_perimeter(circle), 2 * pi * 0.3, 1e-5);
  EXPECT_EQ(hull_perimeter({}), 0.0);
  EXPECT_NEAR(extent(circle, 1), 0.6, 1e-4);
  EXPECT_NEAR(extent(sq, 0), 1.0, 1e-12);
}

TEST(Section, HorizontalSectionOfBoxAndSphere) {
  const M b = box<fast::frame::Manikin>({-0.1, -0.2, 0}, {0.3, 0.4, 1});
  const auto s = horizontal_section(b, 0.37);
  EXPECT_NEAR(hull_perimeter(s), 2 * (0.4 + 0.6), 1e-12);
  EXPECT_NEAR(extent(s, 1), 0.6, 1e-12);
  EXPECT_NEAR(extent(s, 0), 0.4, 1e-12);
  EXPECT_TRUE(horizontal_section(b, 1.5).empty());
  // a sphere cut at height h: a circle of radius sqrt(r² − h²), polygonal to O(1/n²)
  const M sp = uv_sphere<fast::frame::Manikin>({0, 0, 0}, 0.5, 200, 400);
  const double h = 0.3, r = std::sqrt(0.25 - h * h);
  EXPECT_NEAR(hull_perimeter(horizontal_section(sp, h)), 2 * pi * r, 2 * pi * r * 2e-4);
  // tags select the triangles
  M two = b;
  two.append(box<fast::frame::Manikin>({1, 0, 0}, {1.5, 0.5, 1}, "other"));
  EXPECT_NEAR(extent(horizontal_section(two, 0.5, {"other"}), 1), 0.5, 1e-12);
  EXPECT_NEAR(extent(horizontal_section(two, 0.5), 0), 1.6, 1e-12);
}

TEST(Section, SilhouetteOfSphereBoxAndOverlappingSpheres) {
  const double r = 0.2;
  const M sp = uv_sphere<fast::frame::Manikin>({0.1, -0.3, 1.0}, r, 200, 400);
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_NEAR(silhouette_area(sp, axis, 1e-3), pi * r * r, 2e-3 * pi * r * r) << axis;
  const M b = box<fast::frame::Manikin>({0, 0, 0}, {0.3, 0.5, 0.7});
  EXPECT_NEAR(silhouette_area(b, 0, 1e-3), 0.5 * 0.7, 0.35 * 0.005);
  EXPECT_NEAR(silhouette_area(b, 2, 1e-3), 0.3 * 0.5, 0.15 * 0.005);
  // two spheres of radius r, centres d apart: union of two discs (the lens counted once)
  const double d = 0.25;
  M two = uv_sphere<fast::frame::Manikin>({0, 0, 0}, r, 200, 400);
  two.append(uv_sphere<fast::frame::Manikin>({0, d, 0}, r, 200, 400));
  const double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
  const double expected = 2 * pi * r * r - lens;
  EXPECT_NEAR(silhouette_area(two, 0, 1e-3), expected, 2e-3 * expected);
  // seen along y the two spheres are one disc
  EXPECT_NEAR(silhouette_area(two, 1, 1e-3), pi * r * r, 2e-3 * pi * r * r);
}

TEST(Section, VolumeBelowAPlaneOfBoxAndSphere) {
  // a box 0.4 × 0.6 × 1 cut at z = 0.37: 0.4 · 0.6 · 0.37; above the top: all; below the bottom: none
  const M b = box<fast::frame::Manikin>({-0.1, -0.2, 0}, {0.3, 0.4, 1});
  EXPECT_NEAR(volume_below(b, 0.37), 0.4 * 0.6 * 0.37, 1e-14);
  EXPECT_NEAR(volume_below(b, 2.0), 0.24, 1e-14);
  EXPECT_NEAR(volume_below(b, -1.0), 0.0, 1e-15);
  // a sphere of radius r cut at height h above its centre: the cap above holds π (r − h)² (2r + h) / 3
  const double r = 0.5, h = 0.2;
  const M sp = uv_sphere<fast::frame::Manikin>({0.1, -0.3, 1.0}, r, 200, 400);
  const double full = volume_below(sp, 5.0), cap = pi * (r - h) * (r - h) * (2 * r + h) / 3;
  EXPECT_NEAR(full, 4 * pi * r * r * r / 3, 4 * pi * r * r * r / 3 * 2e-4);
  EXPECT_NEAR(full - volume_below(sp, 1.0 + h), cap, cap * 1e-3);
  // tags select the triangles
  M two = b;
  two.append(box<fast::frame::Manikin>({1, 0, 0}, {1.5, 0.5, 1}, "other"));
  EXPECT_NEAR(volume_below(two, 0.5, {"other"}), 0.5 * 0.5 * 0.5, 1e-14);
}
