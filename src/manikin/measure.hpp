#pragma once
// The manikin's surface measured the way the ANSUR II survey measured its subjects (Hotzman et al.,
// Measurer's Handbook: US Army and Marine Corps Anthropometric Surveys 2010–2011, NATICK/TR-11/017;
// Gordon et al. 2014, NATICK/TR-15/007): girths with a tape, breadths with an anthropometer, at the
// survey's landmark levels, on the standing body mesh; sitting height on the body sitting erect.
//
// Girth = convex-hull perimeter of the horizontal section (mesh/section.hpp), breadth = its extent
// along y; levels are the model's own landmark heights (the same regressions the shape is built
// from). Each measurement:
//   headcircumference     head, the largest horizontal girth (the survey: above the brow ridges)
//   neckcircumference     neck at mid-height (the survey: just below the larynx)
//   chestcircumference    torso at chest (nipple) height
//   waistcircumference    torso at omphalion height
//   buttockcircumference  pelvis and both thighs at buttock height
//   thighcircumference    left thigh 1 mm below the gluteal furrow (crotch height), the top of the
//                         thigh (the survey: just below the furrow)
//   calfcircumference     left shank, the largest girth (the survey's definition)
//   bicepscircumferenceflexed   left upper arm, the largest girth, divided by kArmRelaxedOverFlexed:
//                         the manikin's arm is relaxed, the survey's is flexed
//   forearmcircumferenceflexed  left forearm, the largest girth
//   bideltoidbreadth      torso and both upper arms, the largest breadth between axilla and acromion
//   chestbreadth          torso at chest height
//   chestdepth            torso at chest height, along x
//   hipbreadth            pelvis and thighs, the largest breadth between crotch and iliac crest
//   sittingheight         vertex above the seat, sitting erect (hips and knees flexed 90°, trunk
//                         upright): the seat is kSeatCompression_m above the lowest point of the
//                         rigid pelvis and thighs, the depth by which a seated person's tissue is
//                         compressed on the survey's hard seat
// Units: m; frame: manikin (z up from the floor).

#include <string>
#include <vector>

#include "manikin/manikin.hpp"

namespace fast::manikin {

// The seated tissue's compression on a hard seat, m. Makhsous et al. (Clinical Anatomy 24:638, 2011,
// MRI of 11 subjects; from the abstract): the soft tissue under the ischial tuberosities is
// 73.8 ± 9.0 mm thick with the hips flexed 90° (135.9 mm supine), and the sitting load nearly halves
// it: 0.035 m, a little under half. The rigid manikin keeps its unloaded shape; the survey's seat is
// where its compressed tissue ends.
inline constexpr double kSeatCompression_m = 0.035;

struct SurfaceMeasure {
  std::string name;    // ANSUR II measurement name
  double mesh_m = 0;   // measured on the manikin's surface, m
  double model_m = 0;  // the anthropometry the shape was built from (regression or override), m
};

// Build the standing and the sitting-erect manikin of `spec` (its pose and equipment are ignored)
// and measure both; in the order listed above.
std::vector<SurfaceMeasure> measure_like_survey(const ManikinSpec& spec);

// The standing manikin's segment masses cut as the published tables cut a body (dissection and
// scanning studies: Dempster 1955, Clauser et al. 1969, Zatsiorsky & Seluyanov 1979, ...), kg, in
// their row names: headneck, trunk (the three torso segments), and one side's arm (upper arm),
// forearm, hand, thigh, shank, foot. The model's elbow and knee turn about joint centres; the
// tables cut at the joint lines, the survey's radiale (wrist height + radiale–stylion length) and
// tibiale (tibiale height): the mass between a joint centre and its joint line moves to the segment
// on the other side of the line (mesh::volume_below of the two segments' shells at the line). The
// model's thigh ends at the gluteal furrow, the tables' at a plane from the furrow behind up to the
// anterior iliac spine in front: the pelvis below the hip joints and in front of them (the groin)
// moves to the thighs, half to each (loft integrals).
struct TableSegment {
  std::string name;
  double mass_kg = 0;
};
std::vector<TableSegment> segment_masses_as_tables(const ManikinSpec& spec);

// Silhouette areas of the posed, equipped manikin: shadows along manikin x (front view; for a
// face-to-earth pose, the area presented to the relative wind), y (side view) and z (top view).
struct Silhouettes {
  double front_m2 = 0, side_m2 = 0, top_m2 = 0;
};
Silhouettes silhouettes(const ManikinModel& m, double pixel_m = 1e-3);

// Body surface area of DuBois & DuBois (1916), m²: 0.007184 · mass_kg^0.425 · stature_cm^0.725.
double dubois_surface_area_m2(double stature_m, double mass_kg);

}  // namespace fast::manikin
