#include "manikin/measure.hpp"

#include <algorithm>
#include <cmath>

#include "mesh/section.hpp"

namespace fast::manikin {

namespace {

using Mesh = mesh::TriangleMesh<frame::Manikin>;
using Tags = std::vector<std::string>;

const Tags kTorso = {"upper_torso", "center_torso", "lower_torso"};
const Tags kPelvisThighs = {"lower_torso", "upper_leg_l", "upper_leg_r"};
const Tags kShoulders = {"upper_torso", "upper_arm_l", "upper_arm_r"};

double girth(const Mesh& m, double z, const Tags& tags) {
  return mesh::hull_perimeter(mesh::horizontal_section(m, z, tags));
}
double breadth(const Mesh& m, double z, const Tags& tags) {
  return mesh::extent(mesh::horizontal_section(m, z, tags), 1);
}
double depth(const Mesh& m, double z, const Tags& tags) {
  return mesh::extent(mesh::horizontal_section(m, z, tags), 0);
}

// Largest value of f(z) over [z0, z1], sampled every 2 mm (a tape slid along the limb).
template <class Fn>
double largest(double z0, double z1, Fn f) {
  double best = 0;
  const int n = std::max(2, static_cast<int>(std::ceil((z1 - z0) / 0.002)));
  for (int i = 0; i <= n; ++i) best = std::max(best, f(z0 + (z1 - z0) * i / n));
  return best;
}

// Lowest and highest z of the vertices of triangles with the given tags.
std::pair<double, double> z_range(const Mesh& m, const Tags& tags) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t t = 0; t < m.size(); ++t) {
    if (std::find(tags.begin(), tags.end(), m.tag_names[static_cast<std::size_t>(m.tags[t])]) == tags.end()) continue;
    for (auto i : m.triangles[t]) {
      lo = std::min(lo, m.vertices[static_cast<std::size_t>(i)].z());
      hi = std::max(hi, m.vertices[static_cast<std::size_t>(i)].z());
    }
  }
  return {lo, hi};
}

// Volume of the part of a loft (placed without rotation) below z_top and in front of x > x0, m³:
// the superellipse sections' area beyond x0, integrated along z (midpoint rules).
double volume_below_in_front(const Loft& l, double z_top, double x0) {
  constexpr int kSlices = 40, kStrips = 400;
  double v = 0;
  for (std::size_t i = 0; i + 1 < l.sections.size(); ++i) {
    const CrossSection &s0 = l.sections[i], &s1 = l.sections[i + 1];
    const double z1 = std::min(s1.z, z_top);
    if (z1 <= s0.z) continue;
    const double dz = (z1 - s0.z) / kSlices;
    for (int k = 0; k < kSlices; ++k) {
      const double t = (s0.z + (k + 0.5) * dz - s0.z) / (s1.z - s0.z);
      auto mix = [t](double a, double b) { return a + t * (b - a); };
      const double a = mix(s0.a, s1.a), b = mix(s0.b, s1.b), cx = mix(s0.cx, s1.cx), n = mix(s0.n, s1.n);
      const double u0 = std::clamp((x0 - l.offset.x() - cx) / a, -1.0, 1.0);  // from the centre, in units of a
      const double du = (1 - u0) / kStrips;
      double area = 0;
      for (int j = 0; j < kStrips; ++j) {
        const double u = u0 + (j + 0.5) * du;
        area += 2 * b * std::pow(std::max(0.0, 1 - std::pow(std::abs(u), n)), 1 / n) * a * du;
      }
      v += area * dz;
    }
  }
  return v;
}

// The body of `spec` standing, without equipment.
ManikinSpec standing_body(const ManikinSpec& spec) {
  ManikinSpec standing = spec;
  standing.pose = "standing";
  standing.angles_deg.clear();
  standing.equipment.clear();
  return standing;
}

}  // namespace

std::vector<SurfaceMeasure> measure_like_survey(const ManikinSpec& spec) {
  const ManikinSpec standing = standing_body(spec);
  const ManikinModel m = ManikinModel::build(standing);
  const Anthropometry& A = m.anthropometry();
  const Mesh body = m.body_mesh();
  const auto& g = m.geometry();
  const double z_knee = g.joint_centres[lower_leg_l].z(), z_ankle = g.joint_centres[foot_l].z();
  const double z_shoulder = g.joint_centres[upper_arm_l].z(), z_elbow = g.joint_centres[lower_arm_l].z();
  const double z_wrist = g.joint_centres[hand_l].z();

  std::vector<SurfaceMeasure> out;
  auto add = [&](const std::string& name, double mesh_m) { out.push_back({name, mesh_m, A(name)}); };
  const auto [head_lo, head_hi] = z_range(body, {"head"});
  add("headcircumference", largest(head_lo, head_hi, [&](double z) { return girth(body, z, {"head"}); }));
  const auto [neck_lo, neck_hi] = z_range(body, {"neck"});
  add("neckcircumference", girth(body, 0.5 * (neck_lo + neck_hi), {"neck"}));
  add("chestcircumference", girth(body, A("chestheight"), kTorso));
  add("waistcircumference", girth(body, A("waistheightomphalion"), kTorso));
  add("buttockcircumference", girth(body, A("buttockheight"), kPelvisThighs));
  // just below the gluteal furrow, where the thigh meets the pelvis (crotch height unless overridden higher)
  const double z_furrow = std::min(A("crotchheight"), g.lofts[upper_leg_l].sections.back().z);
  add("thighcircumference", girth(body, z_furrow - 0.001, {"upper_leg_l"}));
  add("calfcircumference", largest(z_ankle, z_knee, [&](double z) { return girth(body, z, {"lower_leg_l"}); }));
  add("bicepscircumferenceflexed",
      largest(z_elbow, z_shoulder, [&](double z) { return girth(body, z, {"upper_arm_l"}); }) / kArmRelaxedOverFlexed);
  add("forearmcircumferenceflexed",
      largest(z_wrist, z_elbow, [&](double z) { return girth(body, z, {"lower_arm_l"}); }));
  add("bideltoidbreadth",
      largest(A("axillaheight"), A("acromialheight"), [&](double z) { return breadth(body, z, kShoulders); }));
  add("chestbreadth", breadth(body, A("chestheight"), kTorso));
  add("chestdepth", depth(body, A("chestheight"), kTorso));
  add("hipbreadth",
      largest(A("crotchheight"), A("iliocristaleheight"), [&](double z) { return breadth(body, z, kPelvisThighs); }));

  ManikinSpec sitting = standing;
  sitting.angles_deg = {
      {"hip_l.flexion_deg", 90}, {"hip_r.flexion_deg", 90}, {"knee_l.flexion_deg", 90}, {"knee_r.flexion_deg", 90}};
  const ManikinModel s = ManikinModel::build(sitting);
  const Mesh seated = s.body_mesh();
  add("sittingheight", z_range(seated, {"head"}).second - (z_range(seated, kPelvisThighs).first + kSeatCompression_m));
  return out;
}

std::vector<TableSegment> segment_masses_as_tables(const ManikinSpec& spec) {
  const ManikinSpec standing = standing_body(spec);
  const ManikinModel m = ManikinModel::build(standing);
  const Anthropometry& A = m.anthropometry();
  const Mesh body = m.body_mesh();
  auto mass = [&](int s) { return m.segments()[static_cast<std::size_t>(s)].manikin.mass; };
  // mass of segment s below the plane z (its shell is closed: the density times the cut volume)
  auto below = [&](int s, double z) {
    return m.segment_density(s) *
           mesh::volume_below(body, z, {std::string(kSegmentNames[static_cast<std::size_t>(s)])});
  };
  // a proximal and a distal segment re-cut at the joint line z: the distal one is what lies below
  auto recut = [&](int proximal, int distal, double z) {
    const double d = below(proximal, z) + below(distal, z);
    return std::pair{mass(proximal) + mass(distal) - d, d};
  };
  const auto [arm, forearm] = recut(upper_arm_l, lower_arm_l, A("wristheight") + A("radialestylionlength"));
  const auto [thigh_only, shank] = recut(upper_leg_l, lower_leg_l, A("tibialheight"));
  const Eigen::Vector3d& hip = m.geometry().joint_centres[upper_leg_l];
  const double groin =
      m.segment_density(lower_torso) * volume_below_in_front(m.geometry().lofts[lower_torso], hip.z(), hip.x());
  const double thigh = thigh_only + groin / 2;
  return {{"headneck", mass(head) + mass(neck)},
          {"trunk", mass(upper_torso) + mass(center_torso) + mass(lower_torso) - groin},
          {"arm", arm},
          {"forearm", forearm},
          {"hand", mass(hand_l)},
          {"thigh", thigh},
          {"shank", shank},
          {"foot", mass(foot_l)}};
}

Silhouettes silhouettes(const ManikinModel& m, double pixel_m) {
  const Mesh all = m.mesh();
  return {mesh::silhouette_area(all, 0, pixel_m), mesh::silhouette_area(all, 1, pixel_m),
          mesh::silhouette_area(all, 2, pixel_m)};
}

double dubois_surface_area_m2(double stature_m, double mass_kg) {
  return 0.007184 * std::pow(mass_kg, 0.425) * std::pow(100 * stature_m, 0.725);
}

}  // namespace fast::manikin
