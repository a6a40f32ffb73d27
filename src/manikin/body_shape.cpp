#include "manikin/body_shape.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fast::manikin {

namespace {

constexpr double kPi = std::numbers::pi;

double lerp(double a, double b, double t) {
  return a + t * (b - a);
}

// Circle-like section of a girth with ratio depth/breadth, centred at (cx, cy).
CrossSection girth_section(double z, double girth, double ratio_a_over_b, double cx, double cy, double n = 2.0) {
  const Eigen::Vector2d ab = axes_for_girth(girth, ratio_a_over_b, n);
  return {z, ab.x(), ab.y(), cx, cy, n};
}

// Half-depth a for a given half-breadth b so that the ellipse-like section keeps its girth.
double depth_for_girth(double b, double girth, double n) {
  double lo = 1e-4, hi = girth;  // perimeter grows with a
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    (superellipse_perimeter(mid, b, n) < girth ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Mirror a loft of the left side to the right (y → −y).
Loft mirrored(const Loft& l) {
  Loft r = l;
  for (auto& s : r.sections) s.cy = -s.cy;
  return r;
}

}  // namespace

double dempster_density(int segment) {
  switch (segment) {
    case head:
    case neck:
      return 1110;
    case upper_torso:
      return 920;
    case center_torso:
    case lower_torso:
      return 1010;
    case upper_arm_l:
    case upper_arm_r:
      return 1070;
    case lower_arm_l:
    case lower_arm_r:
      return 1130;
    case hand_l:
    case hand_r:
      return 1160;
    case upper_leg_l:
    case upper_leg_r:
      return 1050;
    case lower_leg_l:
    case lower_leg_r:
      return 1090;
    default:
      return 1100;  // feet
  }
}

BodyGeometry body_geometry(const Anthropometry& A) {
  BodyGeometry g;
  const double S = A.stature_m;

  // --- landmark levels (m above the floor) ---
  const double tragion_top = A("tragiontopofhead");
  const double z_chin = S - 1.75 * tragion_top;
  const double z_head_joint = S - tragion_top - 0.25 * (0.75 * tragion_top);
  const double z_neck = 0.5 * (A("cervicaleheight") + A("suprasternaleheight"));
  const double z_acromion = A("acromialheight");
  const double z_shoulder = z_acromion - 0.035;
  const double z_axilla = std::min(A("axillaheight"), z_shoulder - 0.03);
  const double z_chest = std::min(A("chestheight"), z_axilla - 0.02);
  const double z_waist = A("waistheightomphalion");
  const double z_xiphion = z_chest - 0.35 * (z_chest - z_waist);
  const double z_hip = std::min(A("trochanterionheight"), z_waist - 0.08);
  const double z_crotch = std::min(A("crotchheight"), z_hip - 0.03);
  const double z_knee = A("lateralfemoralepicondyleheight");
  const double z_ankle = A("lateralmalleolusheight");
  const double z_elbow = z_acromion - A("shoulderelbowlength") + 0.02;
  const double z_wrist = std::min(A("wristheight"), z_elbow - 0.15);
  // the survey's hand length starts at the wrist crease, distal of the stylion of its wrist height:
  // the fingertip also from the forearm-hand length, taken from the olecranon of the flexed elbow,
  // 0.02 m behind the joint centre (as for z_elbow); the lower of the two
  const double z_tip = std::min(z_wrist - A("handlength"), z_elbow - A("forearmhandlength") + 0.02);
  const double hand_len = z_wrist - z_tip, hand_br = A("handbreadth");

  // --- breadths, depths (half) and girths ---
  // A man's chest girth is close to the perimeter of the rectangle of his chest breadth and depth
  // (pectorals in front, scapulae and latissimi behind): the exponent goes up to 10 (a rounded box),
  // and where that is still short of the girth, breadth and depth grow in proportion.
  const double n_chest =
      exponent_for_girth(A("chestdepth") / 2, A("chestbreadth") / 2, A("chestcircumference"), 2.0, 10.0);
  const double chest_grow = std::max(
      1.0, A("chestcircumference") / superellipse_perimeter(A("chestdepth") / 2, A("chestbreadth") / 2, n_chest));
  const double chest_b = chest_grow * A("chestbreadth") / 2, chest_a = chest_grow * A("chestdepth") / 2;
  const double waist_b = A("waistbreadth") / 2, waist_a = A("waistdepth") / 2;
  const double hip_b = A("hipbreadth") / 2, hip_a = A("buttockdepth") / 2;
  const double n_waist = exponent_for_girth(waist_a, waist_b, A("waistcircumference"));
  const double n_hip = exponent_for_girth(hip_a, hip_b, A("buttockcircumference"));
  const double r_biceps = kArmRelaxedOverFlexed * A("bicepscircumferenceflexed") / (2 * kPi);
  const double r_arm_top = r_biceps;
  const double r_forearm = A("forearmcircumferenceflexed") / (2 * kPi);
  const double deltoid_b = A("bideltoidbreadth") / 2;
  // elbow and wrist far enough out that the hanging arm clears waist and hips (carrying angle); the
  // shoulder then moves in so that the leaning arm's outer edge at the axilla, the lowest level of
  // the survey's bideltoid breadth, stays within that breadth
  const double y_clear = std::max(waist_b, hip_b) + r_forearm + 0.005;
  double y_shoulder = std::max(deltoid_b - r_arm_top, chest_b * 0.8);
  if (y_clear > y_shoulder) {
    const double t = (z_axilla - z_elbow) / (z_shoulder - z_elbow);  // the axilla along the arm: 0 elbow, 1 shoulder
    const double r_axilla = lerp(0.9 * r_forearm, r_arm_top, t);
    y_shoulder = std::max(chest_b * 0.8, std::min(y_shoulder, (deltoid_b - r_axilla - (1 - t) * y_clear) / t));
  }
  const double y_arm_low = std::max(y_shoulder, y_clear);
  const Eigen::Vector2d neck_base = axes_for_girth(A("neckcircumferencebase"), 0.9);
  const Eigen::Vector2d neck_top = axes_for_girth(A("neckcircumference"), 0.9);

  // the arm's centre line and radius, to keep the torso clear of the hanging arms
  auto arm_y = [&](double z) {
    if (z >= z_shoulder) return y_shoulder;
    if (z >= z_elbow) return lerp(y_arm_low, y_shoulder, (z - z_elbow) / (z_shoulder - z_elbow));
    return y_arm_low;
  };
  auto arm_r = [&](double z) {
    if (z >= z_elbow) return lerp(0.9 * r_forearm, r_arm_top, (z - z_elbow) / (z_shoulder - z_elbow));
    return r_forearm;
  };
  auto torso_b = [&](double z, double b) { return std::min(b, arm_y(z) - arm_r(z) - 0.002); };

  // --- head: chin to vertex, a dome above the widest level ---
  {
    const double hl = A("headlength") / 2, hb = A("headbreadth") / 2;
    const double n_head = exponent_for_girth(hl, hb, A("headcircumference"), 2.0, 3.0);
    const double h = S - z_chin;
    Loft l;
    // (t, a fraction, b fraction, cx fraction of hl): jaw forward, widest at 60 % of the height
    const double prof[][4] = {{0.00, 0.50, 0.55, 0.30},
                              {0.15, 0.72, 0.80, 0.18},
                              {0.30, 0.88, 0.91, 0.08},
                              {0.45, 0.97, 0.97, 0.02},
                              {0.60, 1.00, 1.00, 0.0}};
    for (const auto& p : prof)
      l.sections.push_back({z_chin + p[0] * h, p[1] * hl, p[2] * hb, 0.015 + p[3] * hl, 0, n_head});
    for (double t : {0.70, 0.80, 0.88, 0.94, 0.98, 1.0}) {
      const double f = std::max(0.04, std::sqrt(std::max(0.0, 1 - std::pow((t - 0.6) / 0.4, 2))));
      l.sections.push_back({z_chin + t * h, f * hl, f * hb, 0.015, 0, n_head});
    }
    g.lofts[head] = l;
    g.joint_centres[head] = {0, 0, z_head_joint};
    g.head_centre = {0.015, 0, z_chin + 0.55 * h};
  }
  // --- neck ---
  {
    Loft l;
    // the survey's neck girth is taken below the larynx, about half-way up; the same girth at the chin
    l.sections.push_back({z_neck, neck_base.x(), neck_base.y(), -0.005, 0, 2});
    l.sections.push_back({0.5 * (z_neck + z_chin), neck_top.x(), neck_top.y(), -0.005, 0, 2});
    l.sections.push_back({z_chin, neck_top.x(), neck_top.y(), -0.005, 0, 2});
    g.lofts[neck] = l;
    g.joint_centres[neck] = {0, 0, z_neck};
  }
  // --- upper torso: xiphion to the neck, with the shoulder caps over the arms ---
  {
    Loft l;
    auto& s = l.sections;
    s.push_back({z_xiphion, 0.95 * chest_a, torso_b(z_xiphion, 0.97 * chest_b), 0, 0, lerp(n_waist, n_chest, 0.6)});
    s.push_back({z_chest, chest_a, torso_b(z_chest, chest_b), 0, 0, n_chest});
    s.push_back({z_axilla, 0.97 * chest_a, torso_b(z_axilla, chest_b), 0, 0, n_chest});
    s.push_back({z_shoulder, 0.9 * chest_a, torso_b(z_shoulder, chest_b), 0, 0, n_chest});
    // the shoulder cap sits on the top of the upper arms
    s.push_back({z_shoulder, 0.8 * chest_a, 0.98 * deltoid_b, 0, 0, 2.5});
    s.push_back({lerp(z_shoulder, z_acromion, 0.6), 0.75 * chest_a, 0.95 * deltoid_b, 0, 0, 2.5});
    s.push_back({z_acromion, 0.7 * chest_a, std::max(A("biacromialbreadth") / 2, y_shoulder + 0.01), -0.005, 0, 2.5});
    s.push_back({lerp(z_acromion, z_neck, 0.5), 0.6 * chest_a, 0.62 * A("biacromialbreadth") / 2, -0.01, 0, 2.5});
    s.push_back({z_neck, 1.25 * neck_base.x(), 1.3 * neck_base.y(), -0.01, 0, 2.2});
    g.lofts[upper_torso] = l;
    g.joint_centres[upper_torso] = {0, 0, z_xiphion};
  }
  // --- centre torso: omphalion to xiphion ---
  {
    Loft l;
    const double zm = 0.5 * (z_waist + z_xiphion);
    l.sections.push_back({z_waist, waist_a, torso_b(z_waist, waist_b), 0, 0, n_waist});
    l.sections.push_back({zm, 0.5 * (waist_a + 0.95 * chest_a), torso_b(zm, 0.5 * (waist_b + 0.97 * chest_b)), 0, 0,
                          lerp(n_waist, n_chest, 0.3)});
    l.sections.push_back(g.lofts[upper_torso].sections.front());
    g.lofts[center_torso] = l;
    g.joint_centres[center_torso] = {0, 0, z_waist};
  }
  // --- the thigh's sections; the one at the gluteal furrow (crotch level) meets the pelvis ---
  const double y_hip = hip_b / 2;
  const double r_knee = 0.92 * A("lowerthighcircumference") / (2 * kPi);
  const double y_knee = r_knee + 0.005;
  auto thigh_y = [&](double z) { return lerp(y_knee, y_hip, (z - z_knee) / (z_hip - z_knee)); };
  auto thigh_section = [&](double z, double girth) {
    CrossSection s = girth_section(z, girth, 1.1, -0.02 * hip_a, thigh_y(z));
    if (s.b > s.cy) {
      // thighs that touch stop at the mid-sagittal plane and flatten against each other there: the
      // section squares off (exponent up to 4) to keep its girth, and only deepens beyond that
      s.b = s.cy;
      s.n = exponent_for_girth(s.a, s.b, girth, 2.0, 4.0);
      if (superellipse_perimeter(s.a, s.b, s.n) < girth) s.a = depth_for_girth(s.b, girth, s.n);
    }
    return s;
  };
  const CrossSection furrow = thigh_section(z_crotch, A("thighcircumference"));
  // --- lower torso: gluteal furrow to omphalion ---
  // The thigh ends at the gluteal furrow (crotch level), as the dissected thighs of the segment
  // tables do behind the hip (Clauser et al. 1969: a plane from the furrow to the anterior iliac
  // spine): the buttocks below the hip joints are pelvis, and stay with it when the hip flexes. The
  // lowest section spans both thighs' furrow sections; the buttock is fullest (buttock depth and
  // circumference) at buttock height and the hip joints.
  {
    Loft l;
    const double zm = 0.5 * (z_hip + z_waist);
    const double z_buttock = std::clamp(A("buttockheight"), z_crotch + 0.01, z_hip - 0.005);
    l.sections.push_back({z_crotch, furrow.a, furrow.cy + furrow.b, furrow.cx, 0, furrow.n});
    l.sections.push_back({z_buttock, hip_a, hip_b, -0.1 * hip_a, 0, n_hip});
    l.sections.push_back({z_hip, hip_a, hip_b, -0.1 * hip_a, 0, n_hip});
    l.sections.push_back(
        {zm, 0.5 * (hip_a + waist_a), 1.02 * 0.5 * (hip_b + waist_b), -0.05 * hip_a, 0, 0.5 * (n_hip + n_waist)});
    l.sections.push_back(g.lofts[center_torso].sections.front());
    g.lofts[lower_torso] = l;
    g.joint_centres[lower_torso] = {0, 0, z_hip};
  }
  // --- legs (left, then mirrored) ---
  {
    Loft thigh;  // knee to the gluteal furrow; above it, the pelvis
    thigh.sections.push_back({z_knee, r_knee, r_knee, 0, y_knee, 2});
    const double z_lower = z_knee + 0.1;
    thigh.sections.push_back(girth_section(z_lower, A("lowerthighcircumference"), 1.0, 0, thigh_y(z_lower)));
    thigh.sections.push_back(
        thigh_section(lerp(z_knee, z_crotch, 0.6), lerp(A("lowerthighcircumference"), A("thighcircumference"), 0.8)));
    thigh.sections.push_back(furrow);
    g.lofts[upper_leg_l] = thigh;
    g.joint_centres[upper_leg_l] = {0, y_hip, z_hip};

    Loft shank;
    const double L = z_knee - z_ankle;
    shank.sections.push_back({z_ankle, 1.05 * A("anklecircumference") / (2 * kPi),
                              1.05 * A("anklecircumference") / (2 * kPi), 0, y_knee, 2});
    shank.sections.push_back(girth_section(z_ankle + 0.1 * L, A("anklecircumference"), 1.0, 0, y_knee));
    shank.sections.push_back(girth_section(z_ankle + 0.4 * L, 0.5 * (A("anklecircumference") + A("calfcircumference")),
                                           1.05, -0.005, y_knee));
    shank.sections.push_back(girth_section(z_knee - 0.3 * L, A("calfcircumference"), 1.1, -0.012, y_knee));
    shank.sections.push_back(girth_section(z_knee - 0.08, 0.85 * A("calfcircumference"), 1.0, -0.005, y_knee));
    shank.sections.push_back({z_knee, r_knee, r_knee, 0, y_knee, 2});
    g.lofts[lower_leg_l] = shank;
    g.joint_centres[lower_leg_l] = {0, y_knee, z_knee};

    // foot: lofted along +x (local z), local x = −z_manikin (down), local y = y
    Loft foot;
    foot.placement << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    const double FL = A("footlength"), W = A("footbreadthhorizontal") / 2;
    const double x_heel = -0.21 * FL;
    // (t along the foot from heel to toe, half-width fraction, height fraction of the ankle level)
    const double prof[][3] = {{0.00, 0.45, 0.55}, {0.04, 0.70, 0.85}, {0.12, 0.78, 1.00}, {0.21, 0.80, 1.00},
                              {0.30, 0.82, 0.95}, {0.45, 0.88, 0.75}, {0.62, 0.97, 0.55}, {0.72, 1.00, 0.45},
                              {0.85, 0.92, 0.35}, {0.94, 0.75, 0.28}, {1.00, 0.40, 0.18}};
    for (const auto& p : prof) {
      const double top = p[2] * z_ankle;
      foot.sections.push_back({x_heel + p[0] * FL, top / 2, p[1] * W, -top / 2, y_knee, 2.5});
    }
    g.lofts[foot_l] = foot;
    g.joint_centres[foot_l] = {0, y_knee, z_ankle};
  }
  // --- arms (left, then mirrored) ---
  {
    Loft ua;
    const double L = z_shoulder - z_elbow;
    const Eigen::Vector2d elbow_ab = axes_for_girth(0.9 * A("forearmcircumferenceflexed"), 0.85);
    ua.sections.push_back({z_elbow, elbow_ab.x(), elbow_ab.y(), 0, y_arm_low, 2});
    ua.sections.push_back(
        girth_section(z_elbow + 0.15 * L, 0.86 * A("bicepscircumferenceflexed"), 0.95, 0, arm_y(z_elbow + 0.15 * L)));
    ua.sections.push_back(girth_section(z_elbow + 0.6 * L, kArmRelaxedOverFlexed * A("bicepscircumferenceflexed"), 1.0,
                                        0, arm_y(z_elbow + 0.6 * L)));
    ua.sections.push_back({z_shoulder, r_arm_top, r_arm_top, 0, y_shoulder, 2});
    g.lofts[upper_arm_l] = ua;
    g.joint_centres[upper_arm_l] = {0, y_shoulder, z_shoulder};

    Loft fa;
    const double F = z_elbow - z_wrist;
    const Eigen::Vector2d wrist_ab = axes_for_girth(A("wristcircumference"), 0.65);
    fa.sections.push_back({z_wrist, wrist_ab.x(), wrist_ab.y(), 0, y_arm_low, 2});
    fa.sections.push_back(girth_section(z_wrist + 0.1 * F, 1.03 * A("wristcircumference"), 0.7, 0, y_arm_low));
    fa.sections.push_back(girth_section(z_elbow - 0.3 * F, 0.97 * A("forearmcircumferenceflexed"), 0.85, 0, y_arm_low));
    fa.sections.push_back({z_elbow, elbow_ab.x(), elbow_ab.y(), 0, y_arm_low, 2});
    g.lofts[lower_arm_l] = fa;
    g.joint_centres[lower_arm_l] = {0, y_arm_low, z_elbow};

    Loft hand;
    // (t from fingertip (0) to wrist (1), half-thickness fraction of the breadth, half-breadth fraction)
    const double prof[][3] = {{0.00, 0.06, 0.50 / 2}, {0.08, 0.11, 0.80 / 2}, {0.25, 0.135, 0.92 / 2},
                              {0.45, 0.17, 1.00 / 2}, {0.60, 0.20, 1.05 / 2}, {0.85, 0.19, 0.90 / 2}};
    for (const auto& p : prof)
      hand.sections.push_back(
          {z_wrist - hand_len + p[0] * hand_len, p[1] * hand_br, p[2] * hand_br, 0, y_arm_low, 2.5});
    hand.sections.push_back({z_wrist, wrist_ab.x(), wrist_ab.y(), 0, y_arm_low, 2});
    g.lofts[hand_l] = hand;
    g.joint_centres[hand_l] = {0, y_arm_low, z_wrist};
    g.palm_l = {0, y_arm_low, z_wrist - 0.4 * hand_len};
  }
  // mirror the left limbs to the right
  for (auto [l, r] :
       {std::pair{upper_arm_l, upper_arm_r}, std::pair{lower_arm_l, lower_arm_r}, std::pair{hand_l, hand_r},
        std::pair{upper_leg_l, upper_leg_r}, std::pair{lower_leg_l, lower_leg_r}, std::pair{foot_l, foot_r}}) {
    g.lofts[static_cast<std::size_t>(r)] = mirrored(g.lofts[static_cast<std::size_t>(l)]);
    const Eigen::Vector3d c = g.joint_centres[static_cast<std::size_t>(l)];
    g.joint_centres[static_cast<std::size_t>(r)] = {c.x(), -c.y(), c.z()};
  }
  g.palm_r = {g.palm_l.x(), -g.palm_l.y(), g.palm_l.z()};

  // --- the manikin frame's origin: on the floor midway between the backs of the heels ---
  const Eigen::Vector3d shift(0.21 * A("footlength"), 0, 0);
  for (auto& l : g.lofts) l.offset += shift;
  for (auto& c : g.joint_centres) c += shift;
  g.palm_l += shift;
  g.palm_r += shift;
  g.head_centre += shift;

  // --- joint fillers: an ellipsoid with the child's section at the joint, flattened along z ---
  for (int s = 0; s < kSegmentCount; ++s) {
    if (s == lower_torso) continue;
    const Loft& l = g.lofts[static_cast<std::size_t>(s == foot_l ? lower_leg_l : s == foot_r ? lower_leg_r : s)];
    const Eigen::Vector3d c = g.joint_centres[static_cast<std::size_t>(s)];
    // the section of the loft nearest to the joint level
    const CrossSection* best = &l.sections.front();
    for (const auto& sec : l.sections)
      if (std::abs(sec.z - c.z()) < std::abs(best->z - c.z())) best = &sec;
    JointFiller& f = g.fillers[static_cast<std::size_t>(s)];
    f.present = true;
    f.centre = Eigen::Vector3d(best->cx, best->cy, c.z()) + l.offset;
    const double r = std::min(best->a, best->b);
    f.semi_axes = {0.95 * best->a, 0.95 * best->b, 0.95 * r};
  }
  return g;
}

}  // namespace fast::manikin
