#pragma once
// The shape of the standing (anatomical) body from its anthropometry: for each of the 17 segments a
// lofted solid (loft.hpp) of superellipse sections at landmark levels, the joint centres, and the
// massless joint fillers that close the creases of bent joints for the flow solver.
//
// Landmark levels (ANSUR II names): vertex = stature, tragion (tragiontopofhead), chin
// (1.75 × tragion-to-top below the vertex), neck joint (mean of cervicale and suprasternale height),
// shoulder joint 35 mm below acromion, axilla, chest (nipple) level, xiphion (35 % of the way from
// chest level to omphalion), omphalion (waist), hip joint at trochanterion height, crotch, knee at
// the lateral femoral epicondyle, ankle at the lateral malleolus, elbow at acromion −
// shoulder–elbow length + 20 mm, wrist at wrist height. Breadths, depths and girths at those levels
// set the half-axes and the superellipse exponent of each section (a girth fixes the exponent for a
// given breadth and depth). The sections are in the manikin frame (x forward, y left, z up, origin
// on the floor between the heels); the feet are lofted along x.
//
// Segments do not overlap in the standing pose (torso breadth is limited by the arms, each thigh
// stops at the mid-sagittal plane and, above, at the gluteal furrow (crotch level), where the pelvis
// with the buttocks begins), so their volumes add up without counting any mass twice.

#include <Eigen/Core>
#include <array>

#include "manikin/anthropometry.hpp"
#include "manikin/loft.hpp"
#include "manikin/skeleton.hpp"

namespace fast::manikin {

struct JointFiller {
  bool present = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     // standing pose, manikin frame, m
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();  // along manikin x, y, z in the standing pose, m
};

struct BodyGeometry {
  std::array<Loft, kSegmentCount> lofts;                     // standing pose, manikin frame
  std::array<Eigen::Vector3d, kSegmentCount> joint_centres;  // centre of the joint moving each segment, m
  std::array<JointFiller, kSegmentCount> fillers;            // at the joint moving each segment
  Eigen::Vector3d palm_l, palm_r, head_centre;               // IK effector points, standing, m
};

BodyGeometry body_geometry(const Anthropometry& a);

// The manikin's arm is relaxed; the survey measured the biceps girth flexed. Relaxed ≈ 0.9 × flexed.
inline constexpr double kArmRelaxedOverFlexed = 0.9;

// Dempster (WADC-TR-55-159, 1955) segment densities, kg/m³, as listed in docs/references.md:
// head-neck 1110, thorax 920, abdomen-pelvis 1010, upper arm 1070, forearm 1130, hand 1160,
// thigh 1050, shank 1090, foot 1100 (upper torso: thorax; centre and lower torso: abdomen-pelvis).
double dempster_density(int segment);

}  // namespace fast::manikin
