// The manikin's surface measured as the survey measures a person, and its silhouette areas.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "core/error.hpp"
#include "manikin/measure.hpp"

using namespace fast::manikin;

namespace {
ManikinSpec mean_subject(Sex sex) {
  for (const auto& p : ansur2_populations())
    if (p.sex == sex) {
      ManikinSpec s;
      s.body = {p.stature_mean_mm / 1000, p.mass_mean_kg, sex, {}};
      return s;
    }
  return {};
}
std::map<std::string, SurfaceMeasure> measured(Sex sex) {
  std::map<std::string, SurfaceMeasure> m;
  for (const auto& x : measure_like_survey(mean_subject(sex))) m[x.name] = x;
  return m;
}
}  // namespace

// The shape is built from these girths and breadths at these levels; slicing the tessellated
// surface must give them back (second method: mesh sections and convex hulls, not the loft formulas).
TEST(Measure, SurfaceGivesBackTheGirthsAndBreadthsItWasBuiltFrom) {
  for (Sex sex : {Sex::male, Sex::female}) {
    const auto m = measured(sex);
    for (const std::string name :
         {"headcircumference", "neckcircumference", "chestcircumference", "waistcircumference", "thighcircumference",
          "calfcircumference", "bicepscircumferenceflexed", "hipbreadth"}) {
      ASSERT_TRUE(m.count(name)) << name;
      EXPECT_NEAR(m.at(name).mesh_m, m.at(name).model_m, 0.01 * m.at(name).model_m) << to_string(sex) << " " << name;
    }
    // the chest is widened in proportion where the breadth and depth cannot hold the girth (men)
    for (const std::string name : {"chestbreadth", "chestdepth", "bideltoidbreadth"})
      EXPECT_NEAR(m.at(name).mesh_m, m.at(name).model_m, 0.04 * m.at(name).model_m) << to_string(sex) << " " << name;
    // the forearm's largest section is 0.97 of the flexed girth (relaxed, fist open)
    EXPECT_NEAR(m.at("forearmcircumferenceflexed").mesh_m, 0.97 * m.at("forearmcircumferenceflexed").model_m,
                0.01 * m.at("forearmcircumferenceflexed").model_m);
    EXPECT_EQ(m.size(), 14u);
  }
}

// ANSUR II (Gordon et al. 2014, public data): mean sitting height of the 4082 men and 1986 women,
// and the RMS residual of its stature-and-mass regression (src/manikin/data/ansur2_regressions.csv).
// The seat is kSeatCompression_m above the rigid body (measure.hpp).
TEST(Measure, SittingHeightOfTheMeanSubjectsAgainstTheSurvey) {
  for (auto [sex, mean_mm, rmse_mm] : {std::tuple{Sex::male, 918.3, 22.3}, std::tuple{Sex::female, 856.6, 21.4}}) {
    const auto m = measured(sex);
    EXPECT_NEAR(m.at("sittingheight").mesh_m, mean_mm / 1000, rmse_mm / 1000) << to_string(sex);
  }
}

// Seated, the buttocks stay with the pelvis: the hip flexes at the gluteal furrow, so the lowest
// point of the lower torso does not move, and it lies within the survey's error of the survey's
// seat (stature − sitting height, where the compressed buttock rests); a thigh that carried the
// buttock would turn it down under the seat, about half the buttock depth below the hip joint.
TEST(Measure, SeatedButtocksStayWithThePelvis) {
  auto lowest = [](const fast::mesh::TriangleMesh<fast::frame::Manikin>& m, const std::string& tag) {
    double lo = INFINITY;
    for (std::size_t t = 0; t < m.size(); ++t)
      if (m.tag_names[static_cast<std::size_t>(m.tags[t])] == tag)
        for (auto i : m.triangles[t]) lo = std::min(lo, m.vertices[static_cast<std::size_t>(i)].z());
    return lo;
  };
  for (auto [sex, sitting_mm, rmse_mm] : {std::tuple{Sex::male, 918.3, 22.3}, std::tuple{Sex::female, 856.6, 21.4}}) {
    ManikinSpec spec = mean_subject(sex);
    const ManikinModel standing = ManikinModel::build(spec);
    spec.angles_deg = {{"hip_l.flexion_deg", 90}, {"hip_r.flexion_deg", 90}};
    const ManikinModel seated = ManikinModel::build(spec);
    const double pelvis = lowest(seated.body_mesh(), "lower_torso");
    EXPECT_NEAR(pelvis, lowest(standing.body_mesh(), "lower_torso"), 1e-9) << to_string(sex);
    EXPECT_NEAR(pelvis, spec.body.stature_m - sitting_mm / 1000, rmse_mm / 1000) << to_string(sex);
  }
}

// Projected areas of the standing body against ISO 7726 / Fanger (1970): projected-area factors of a
// standing person 0.35 (front), 0.23 (side), 0.08 (top) of the effective radiation area 0.725 A_DuBois.
TEST(Measure, StandingSilhouettesAgainstProjectedAreaFactors) {
  for (Sex sex : {Sex::male, Sex::female}) {
    const ManikinSpec s = mean_subject(sex);
    const ManikinModel m = ManikinModel::build(s);
    const Silhouettes a = silhouettes(m, 2e-3);
    const double ar = 0.725 * dubois_surface_area_m2(s.body.stature_m, s.body.mass_kg);
    EXPECT_NEAR(a.front_m2 / ar, 0.35, 0.05) << to_string(sex);
    EXPECT_NEAR(a.side_m2 / ar, 0.23, 0.035) << to_string(sex);
    EXPECT_NEAR(a.top_m2 / ar, 0.08, 0.015) << to_string(sex);
  }
  EXPECT_NEAR(dubois_surface_area_m2(1.80, 80), 0.007184 * std::pow(80, 0.425) * std::pow(180, 0.725), 1e-12);
  EXPECT_NEAR(dubois_surface_area_m2(1.80, 80), 1.99, 0.01);  // the DuBois nomogram's value
}

TEST(Measure, BoxPoseShowsLessFrontAndMoreTopThanStanding) {
  ManikinSpec s = mean_subject(Sex::male);
  const Silhouettes stand = silhouettes(ManikinModel::build(s), 2e-3);
  s.pose = "box";
  const Silhouettes box = silhouettes(ManikinModel::build(s), 2e-3);
  EXPECT_LT(box.front_m2, stand.front_m2);  // shins folded behind the thighs
  EXPECT_GT(box.top_m2, 2 * stand.top_m2);  // thighs and arms raised
}

// A person's own girths from a measurements file reach the surface (measured by slicing it).
TEST(Measure, MeasurementsFileOverridesTheRegressionOnTheSurface) {
  const auto file = std::filesystem::temp_directory_path() / "fast_test_measurements.toml";
  {
    std::ofstream f(file);
    f << "[measurements]\nchestcircumference_mm = 1120\nwaistcircumference_m = 1.02\n";
  }
  ManikinSpec s = mean_subject(Sex::male);
  s.body.overrides_m = read_measurements_file(file);
  ASSERT_EQ(s.body.overrides_m.size(), 2u);
  EXPECT_DOUBLE_EQ(s.body.overrides_m.at("chestcircumference"), 1.120);
  std::map<std::string, SurfaceMeasure> m;
  for (const auto& x : measure_like_survey(s)) m[x.name] = x;
  EXPECT_NEAR(m.at("chestcircumference").mesh_m, 1.120, 0.01 * 1.120);
  EXPECT_NEAR(m.at("waistcircumference").mesh_m, 1.02, 0.01 * 1.02);
  std::filesystem::remove(file);
}

TEST(Measure, BadMeasurementsFilesNameFileLineAndKey) {
  const auto file = std::filesystem::temp_directory_path() / "fast_test_bad_measurements.toml";
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    {
      std::ofstream f(file);
      f << text;
    }
    try {
      read_measurements_file(file);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const fast::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.filename().string()), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  };
  expect_error("[measurements]\nchestcircumference = 1.1\n", "_mm or _m");
  expect_error("[measurements]\nchestgirth_mm = 1100\n", "chestgirth_mm");
  expect_error("[measurements]\n\nwaistcircumference_mm = -3\n", ":3");
  expect_error("[measurements]\nwaistcircumference_mm = 900\n[extra]\nx = 1\n", "extra");
  expect_error("chestcircumference_mm = 1100\n", "measurements");
  std::filesystem::remove(file);
}
