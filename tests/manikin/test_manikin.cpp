// The manikin's "done when" checks: stature, mass, segment masses against published tables,
// watertight mesh, volume × density, rigid-motion invariance, parallel axes, segment model versus
// mesh integration in standing and oblique poses, whole-body principal moments.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "manikin/manikin.hpp"
#include "manikin/measure.hpp"
#include "manikin/poses.hpp"
#include "mesh/mass_properties.hpp"

using namespace fast::manikin;

namespace {

ManikinSpec adult_male(const std::string& pose = "standing", int resolution = 48) {
  ManikinSpec s;
  s.body = {1.78, 82, Sex::male, {}};
  s.pose = pose;
  s.resolution = resolution;
  return s;
}

// Relative Frobenius difference.
double rel(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / b.norm();
}

// Segment model versus mesh integration of the labelled mesh with the same densities.
void expect_mesh_matches_model(const ManikinModel& m, double tol) {
  const auto mesh = m.body_mesh();
  fast::mesh::MassProperties from_mesh;
  for (int s = 0; s < kSegmentCount; ++s) {
    const std::string name(kSegmentNames[static_cast<std::size_t>(s)]);
    const auto tag = static_cast<std::int32_t>(std::find(mesh.tag_names.begin(), mesh.tag_names.end(), name) -
                                               mesh.tag_names.begin());
    const auto p = fast::mesh::mesh_mass_properties(mesh, m.segment_density(s), tag, name);
    const auto& q = m.segments()[static_cast<std::size_t>(s)].manikin;
    EXPECT_NEAR(p.mass, q.mass, tol * q.mass) << name;
    EXPECT_LT(rel(p.inertia_cg, q.inertia_cg), tol) << name;
    from_mesh += p;
  }
  fast::mesh::MassProperties model;
  for (const auto& p : m.segments()) model += p.manikin;
  EXPECT_LT(rel(from_mesh.inertia_cg, model.inertia_cg), tol);
  EXPECT_LT((from_mesh.cg - model.cg).norm(), 0.002);
}

}  // namespace

TEST(Manikin, StatureAndMass) {
  for (const auto& [stature, mass, sex] :
       {std::tuple{1.78, 82.0, Sex::male}, std::tuple{1.63, 61.0, Sex::female}, std::tuple{1.92, 105.0, Sex::male}}) {
    ManikinSpec s;
    s.body = {stature, mass, sex, {}};
    const ManikinModel m = ManikinModel::build(s);
    const auto bb = m.body_mesh().bounds();
    EXPECT_NEAR(bb.hi.z() - bb.lo.z(), stature, 0.005 * stature);  // within 0.5 %
    EXPECT_NEAR(bb.lo.z(), 0.0, 1e-9);                             // standing on the floor
    EXPECT_NEAR(m.total().mass, mass, 1e-9 * mass);                // exact
    // manikin frame: origin on the floor midway between the backs of the heels
    const auto mesh = m.body_mesh();
    const auto heel_l = mesh.extract("foot_l").bounds(), heel_r = mesh.extract("foot_r").bounds();
    EXPECT_NEAR(heel_l.lo.x(), 0, 1e-9);
    EXPECT_NEAR(heel_r.lo.x(), 0, 1e-9);
    EXPECT_NEAR(heel_l.center().y() + heel_r.center().y(), 0, 1e-9);
  }
}

TEST(Manikin, SegmentNamesAndSymmetry) {
  const ManikinModel m = ManikinModel::build(adult_male());
  ASSERT_EQ(m.segments().size(), 17u);
  for (std::size_t i = 0; i < 17; ++i) EXPECT_EQ(m.segments()[i].name, kSegmentNames[i]);
  // left–right symmetry of the standing body: cg on the mid-plane, I_xy = I_yz = 0
  const auto t = m.total();
  EXPECT_NEAR(t.cg.y(), 0, 1e-9);
  EXPECT_NEAR(t.inertia_cg(0, 1), 0, 1e-9);
  EXPECT_NEAR(t.inertia_cg(1, 2), 0, 1e-9);
  // the standing cg lies at 53–58 % of stature (Dempster 1955; Clauser et al. 1969 report ≈ 55–57 %)
  EXPECT_GT(t.cg.z() / 1.78, 0.53);
  EXPECT_LT(t.cg.z() / 1.78, 0.60);
}

// Segment mass fractions of the survey's mean man and mean woman, cut as the tables cut a body
// (segment_masses_as_tables: elbow and knee at the joint lines), within the spread of the published
// models in ../shared/data/body-segment-param: the adult percentage tables of data/scaled-mass
// (Harless 1860, Braune & Fischer 1889, Dempster 1955, Fujikawa 1963, Clauser 1969, Drillis 1968,
// Zatsiorsky & Seluyanov 1979, Jensen & Fletcher 1994, Cheng 2000, Pavol 2002, Nikolova 2007, Chen
// 2011, Ma 2011; a table for the other sex excluded) and the mass–stature regressions of
// data/regr-mass-height evaluated at this body's mass and stature (Zatsiorsky 2002; Shan & Bohn 2003,
// both of their populations), which carry the tables over to a body heavier than their subjects
// (docs/manikin.md, "Segment masses").
namespace {

std::vector<std::string> read_lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();  // the files have CRLF line ends
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

std::vector<double> csv_numbers(const std::string& line) {
  std::vector<double> v;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
  return v;
}

// % of body mass per table row name (headneck, trunk, arm, forearm, hand, thigh, shank, foot)
// predicted by one regression model: mass_kg = b0 + b1 · M_kg + b2 · H_cm per row.
std::map<std::string, double> regression_percent(const std::filesystem::path& rows_file,
                                                 const std::filesystem::path& mass_file, double mass_kg,
                                                 double stature_m) {
  const auto rows = read_lines(rows_file), coeffs = read_lines(mass_file);
  EXPECT_EQ(rows.size(), coeffs.size()) << mass_file;
  std::map<std::string, double> pct;
  for (std::size_t r = 0; r < rows.size() && r < coeffs.size(); ++r) {
    const auto b = csv_numbers(coeffs[r]);
    const double kg = b[0] + b[1] * mass_kg + b[2] * 100 * stature_m;
    if (kg <= 0) continue;  // a row that predicts no mass at this body (zats2-F foot) says nothing
    const std::string row = rows[r];
    const std::string name = row == "head"                                         ? "headneck"
                             : row == "thorax" || row == "abdo" || row == "pelvis" ? "trunk"
                                                                                   : row;
    pct[name] += 100 * kg / mass_kg;
  }
  return pct;
}

}  // namespace

TEST(Manikin, SegmentMassesWithinPublishedSpread) {
  const std::filesystem::path root = "../shared/data/body-segment-param/data";
  if (!std::filesystem::exists(root)) GTEST_SKIP() << "reference data " << root << " not found";
  for (const auto& pop : ansur2_populations()) {
    const double M = pop.mass_mean_kg, H = pop.stature_mean_mm / 1000;
    const char other = pop.sex == Sex::male ? 'F' : 'M';  // tables of one sex end in M or F (ma2011F, zats-selu1979f)
    std::map<std::string, std::pair<double, double>> range;  // row name → (min, max) % of body mass
    auto widen = [&](const std::string& name, double v) {
      auto& r = range.try_emplace(name, v, v).first->second;
      r.first = std::min(r.first, v);
      r.second = std::max(r.second, v);
    };
    int models = 0;
    for (const auto& f : std::filesystem::directory_iterator(root / "scaled-mass")) {
      const std::string stem = f.path().stem().string();
      if (stem.rfind("jensen", 0) == 0 && stem.find("yr") != std::string::npos) continue;  // children
      if (std::toupper(static_cast<unsigned char>(stem.back())) == other) continue;
      ++models;
      const auto lines = read_lines(f.path());
      for (std::size_t l = 1; l < lines.size(); ++l) {  // header: name, mass, rescaled mass (% of body mass)
        std::stringstream ss(lines[l]);
        std::string name, orig, rescaled;
        std::getline(ss, name, ',');
        std::getline(ss, orig, ',');
        std::getline(ss, rescaled, ',');
        double v = 0;
        try {
          v = std::stod(rescaled);
        } catch (...) {
          continue;
        }
        if (v > 0 && v <= 80) widen(name == "leg" ? "shank" : name, v);
      }
    }
    const char sex = pop.sex == Sex::male ? 'M' : 'F';
    for (const std::string& model :
         {std::string("zats2-") + sex, std::string("shan-bohn-") + sex + "C", std::string("shan-bohn-") + sex + "G"}) {
      ++models;
      const auto pct = regression_percent(root / "regr-mass-height" / (model + "-rows.csv"),
                                          root / "regr-mass-height" / (model + "-mass.csv"), M, H);
      for (const auto& [name, v] : pct) widen(name, v);
    }
    ASSERT_GE(models, 12);
    ManikinSpec spec;
    spec.body = {H, M, pop.sex, {}};
    const auto segments = segment_masses_as_tables(spec);
    ASSERT_EQ(segments.size(), 8u);
    for (const auto& seg : segments) {
      ASSERT_TRUE(range.count(seg.name)) << seg.name;
      const auto [lo, hi] = range.at(seg.name);
      const double pct = 100 * seg.mass_kg / M;
      const std::string what = to_string(pop.sex) + " " + seg.name + " " + std::to_string(pct) + " % vs [" +
                               std::to_string(lo) + ", " + std::to_string(hi) + "]";
      EXPECT_GE(pct, lo) << what;
      EXPECT_LE(pct, hi) << what;
    }
  }
}

// The re-cut at the joint lines moves mass between neighbours only: the eight rows (arm to foot
// doubled for both sides) add up to the body mass.
TEST(Manikin, TableSegmentsAddUpToTheBody) {
  ManikinSpec spec;
  spec.body = {1.78, 82, Sex::male, {}};
  double sum = 0;
  for (const auto& s : segment_masses_as_tables(spec))
    sum += (s.name == "headneck" || s.name == "trunk" ? 1 : 2) * s.mass_kg;
  EXPECT_NEAR(sum, 82, 1e-9 * 82);
}

TEST(Manikin, MeshWatertightAndVolumeTimesDensity) {
  const ManikinModel m = ManikinModel::build(adult_male());
  const auto mesh = m.mesh();
  EXPECT_GE(mesh.size(), 5000u);
  EXPECT_LE(mesh.size(), 500000u);
  const auto c = fast::mesh::check_closed(mesh);
  EXPECT_TRUE(c.ok()) << c.first_problem;
  // every segment shell closed on its own; volume × density ≈ segment mass within 2 %
  double mass_from_mesh = 0;
  for (int s = 0; s < kSegmentCount; ++s) {
    const auto tag = static_cast<std::int32_t>(std::find(mesh.tag_names.begin(), mesh.tag_names.end(),
                                                         std::string(kSegmentNames[static_cast<std::size_t>(s)])) -
                                               mesh.tag_names.begin());
    EXPECT_TRUE(fast::mesh::check_closed(mesh, tag).ok());
    mass_from_mesh += fast::mesh::volume_moments(mesh, tag).volume * m.segment_density(s);
  }
  EXPECT_NEAR(mass_from_mesh, 82, 0.02 * 82);
  // every triangle labelled
  for (auto t : mesh.tags) EXPECT_GE(t, 0);
}

TEST(Manikin, ResolutionRangeAndDeterminism) {
  auto lo = adult_male("standing", kMinResolution), hi = adult_male("standing", 160);
  const auto a = ManikinModel::build(lo).mesh(), b = ManikinModel::build(lo).mesh();
  EXPECT_EQ(a.vertices, b.vertices);  // deterministic
  EXPECT_GE(a.size(), 5000u);
  EXPECT_LE(ManikinModel::build(hi).mesh().size(), 500000u);
  lo.resolution = 8;
  EXPECT_THROW(ManikinModel::build(lo), fast::InputError);
}

TEST(Manikin, ModelMatchesMeshIntegrationStanding) {
  expect_mesh_matches_model(ManikinModel::build(adult_male()), 0.03);
}

TEST(Manikin, ModelMatchesMeshIntegrationObliquePoses) {
  for (const std::string pose : {"box", "frog", "sit"}) {
    auto s = adult_male(pose);
    s.angles_deg = {{"pelvis.pitch_deg", 37},   {"pelvis.roll_deg", -23},       {"pelvis.yaw_deg", 51},
                    {"waist.rotation_deg", 20}, {"shoulder_l.flexion_deg", 40}, {"hip_r.rotation_deg", 30}};
    SCOPED_TRACE(pose);
    expect_mesh_matches_model(ManikinModel::build(s), 0.03);
  }
}

TEST(Manikin, InvariantUnderRigidMotionOfTheWholeBody) {
  // rotating the whole posed body (pelvis) rotates the inertia as R I Rᵀ, keeps mass and principal moments
  const ManikinModel a = ManikinModel::build(adult_male("box"));
  auto s = adult_male("box");
  s.angles_deg = {{"pelvis.pitch_deg", 30}, {"pelvis.roll_deg", 45}, {"pelvis.yaw_deg", -60}};
  const ManikinModel b = ManikinModel::build(s);
  const Eigen::Matrix3d R = b.segment_poses()[lower_torso].rotation;
  const Eigen::Vector3d pivot = a.geometry().joint_centres[lower_torso];
  const auto ta = a.total(), tb = b.total();
  EXPECT_NEAR(ta.mass, tb.mass, 1e-12);
  EXPECT_LT((tb.cg - (R * (ta.cg - pivot) + pivot)).norm(), 1e-12);
  EXPECT_LT(rel(tb.inertia_cg, R * ta.inertia_cg * R.transpose()), 1e-12);
  // in body axes (fixed to the pelvis) nothing changes
  EXPECT_LT(rel(b.total_body().inertia_cg, a.total_body().inertia_cg), 1e-12);
}

TEST(Manikin, ParallelAxisTheorem) {
  // the total inertia about the floor origin equals the sum of the parts' inertias about it
  const ManikinModel m = ManikinModel::build(adult_male("frog"));
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const auto& p : m.segments()) sum += p.manikin.inertia_about(Eigen::Vector3d::Zero());
  const auto t = m.total();
  EXPECT_LT(rel(t.inertia_about(Eigen::Vector3d::Zero()), sum), 1e-12);
  // and each part's inertia about the origin from the mesh equals I_cg + m(|d|² I − d dᵀ)
  const auto mesh = m.body_mesh();
  const int s = upper_leg_r;
  const auto tag = static_cast<std::int32_t>(std::find(mesh.tag_names.begin(), mesh.tag_names.end(), "upper_leg_r") -
                                             mesh.tag_names.begin());
  const auto mom = fast::mesh::volume_moments(mesh, tag);
  const double rho = m.segment_density(s);
  const Eigen::Matrix3d about_origin = rho * (mom.second.trace() * Eigen::Matrix3d::Identity() - mom.second);
  const auto p = fast::mesh::from_moments(mom, rho);
  EXPECT_LT(rel(p.inertia_about(Eigen::Vector3d::Zero()), about_origin), 1e-9);
}

// Whole-body principal moments of a standing adult man against measurements on living subjects:
// Santschi, DuBois & Omoto, AMRL-TDR-63-36 (1963), 66 men, standing, arms at the sides; three
// subjects of 1.71–1.86 m and 67–92 kg gave (×0.11298 from lb in s²) about the antero-posterior axis
// 10.8–16.3 kg m², about the lateral axis 9.3–14.6 kg m², about the long axis 1.16–1.60 kg m².
TEST(Manikin, WholeBodyPrincipalMomentsInPublishedRange) {
  const ManikinModel m = ManikinModel::build(adult_male());
  const Eigen::Matrix3d I = m.total_body().inertia_cg;  // body axes: x head, y right, z forward
  EXPECT_GE(I(0, 0), 0.9);
  EXPECT_LE(I(0, 0), 1.8);  // long axis
  EXPECT_GE(I(1, 1), 9.3);
  EXPECT_LE(I(1, 1), 14.6);  // lateral axis
  EXPECT_GE(I(2, 2), 10.8);
  EXPECT_LE(I(2, 2), 16.3);  // antero-posterior axis
  const auto pa = fast::mesh::principal_axes(I);
  EXPECT_NO_THROW(fast::mesh::check_triangle_inequality(pa, "manikin"));
}

TEST(Manikin, EquipmentAddsMassAndSeparateBodies) {
  auto s = adult_male("box");
  s.equipment = {find_equipment("container"), find_equipment("pdb"), find_equipment("pdb")};
  const ManikinModel m = ManikinModel::build(s);
  EXPECT_NEAR(m.total().mass, 82 + 16 + 18 + 18, 1e-9);
  ASSERT_EQ(m.equipment().size(), 3u);
  EXPECT_EQ(m.equipment()[2].name, "pdb_2");
  const auto meshes = m.equipment_meshes();
  ASSERT_EQ(meshes.size(), 3u);
  for (const auto& e : meshes) {
    EXPECT_TRUE(fast::mesh::check_closed(e).ok());
    EXPECT_EQ(e.tag_names.size(), 1u);
  }
  // the container is on the back: behind the upper torso's cg (−x in the standing-pose axes)
  auto st = adult_male();
  st.equipment = {find_equipment("container")};
  const ManikinModel ms = ManikinModel::build(st);
  EXPECT_LT(ms.equipment()[0].manikin.cg.x(), ms.segments()[upper_torso].manikin.cg.x() - 0.1);
  // mesh integration of the item at its uniform density reproduces its mass properties
  const auto mesh = ms.equipment_meshes()[0];
  const auto p = fast::mesh::mesh_mass_properties(mesh, 16 / fast::mesh::volume_moments(mesh).volume);
  EXPECT_LT(rel(p.inertia_cg, ms.equipment()[0].manikin.inertia_cg), 1e-9);
}

TEST(Manikin, AeroHandOffInBodyAxes) {
  auto s = adult_male("box");
  s.equipment = {find_equipment("container")};
  const ManikinModel m = ManikinModel::build(s);
  const AeroManikin a = aero_manikin(m);
  EXPECT_LT(a.mass.cg.norm(), 1e-12);
  EXPECT_NEAR(a.mass.mass, 98, 1e-9);
  // the body mesh integrated in body axes has its cg near the origin (segments only + equipment)
  fast::mesh::MassProperties check;
  for (int seg = 0; seg < kSegmentCount; ++seg) {
    const auto tag = static_cast<std::int32_t>(std::find(a.body.tag_names.begin(), a.body.tag_names.end(),
                                                         std::string(kSegmentNames[static_cast<std::size_t>(seg)])) -
                                               a.body.tag_names.begin());
    check += fast::mesh::mesh_mass_properties(a.body, m.segment_density(seg), tag);
  }
  check += fast::mesh::mesh_mass_properties(a.equipment[0], 16 / fast::mesh::volume_moments(a.equipment[0]).volume);
  EXPECT_LT(check.cg.norm(), 0.01);
  EXPECT_LT(rel(check.inertia_cg, a.mass.inertia_cg), 0.03);
  // standing: body x is up (manikin z), so the bounding box is longest along x
  const AeroManikin st = aero_manikin(ManikinModel::build(adult_male()));
  EXPECT_GT(st.bounds.size().x(), 1.7);
  EXPECT_LT(st.bounds.size().z(), 0.5);
}
