#pragma once
/// @file
/// The few hand dimensions a preform needs, derived from the hand's geometry (finger bases at the
/// reference pose, the preshapes, the spread joints' range), and the preshape joints per grasp
/// type. The preforms themselves are hand-agnostic.

#include <Eigen/Core>
#include <array>

#include "kinematics/hand_model.h"
#include "taxonomy/grasp_type.h"

namespace trigrasp::taxonomy {

/// Hand dimensions for the preforms. Grasp-frame roles: F1 and F2 are the pair of fingers that
/// oppose the thumb F3 (kinematics::HandModel::pair / thumb). The defaults describe a
/// Barrett-like hand.
struct HandLayout {
  /// Distance between the F1 and F2 tip pads at the pinch preshape [m]: the pinch's nominal
  /// F1-F2 separation.
  double finger_separation = 0.05;
  /// Smallest F1-F2 tip separation the hand makes in a pinch [m] (<= finger_separation): the
  /// spread joints turned and the fingers flexed while both still close within 45 degrees of
  /// the thumb and their tip links stay side by side without touching.
  double min_finger_separation = 0.05;
  /// Number of closing samples in spherical_radius / spherical_separation.
  static constexpr int kClosingSamples = 11;
  /// The F1-F2 tip pad distance [m] against the pair tips' mean distance from the centroid of
  /// the three tips [m], as every flex dof closes from the spherical preshape by 0, 0.1, .. 1 of
  /// its remaining travel (sorted by radius). Used by the spherical preforms of a pair without
  /// spread joints, whose separation depends on how far the fingers have closed.
  std::array<double, kClosingSamples> spherical_radius{};
  std::array<double, kClosingSamples> spherical_separation{};
  /// Height of the three tip pads above the palm pad along the approach at each grasp type's
  /// preshape (GraspType order) [m]. The wrist seed keeps the palm at least this far behind the
  /// finger-prints, so the seed fits a hand shaped like its preshape; 0: no minimum.
  std::array<double, 4> tip_height{};
  /// How far below the palm surface the fingertips reach comfortably [m]; bounds depths.
  double max_depth = 0.08;
  /// True when the hand is the mirror image of the grasp-frame convention (F1 at +x_G): from the
  /// finger bases at the reference pose.
  bool mirrored = false;
  /// True when F1 and F2 sit on spread joints (they can turn their closing directions).
  bool pair_spreads = true;
  /// Range of kinematics::PairFingerSpreadAngle both F1 and F2 reach over their spread joints'
  /// travel [rad] (0: closing straight at the thumb, pi/3: evenly spread, pi/2: opposing).
  double spread_angle_lower = 0;
  double spread_angle_upper = 3.14159265358979323846;
};

/// Derives HandLayout from the hand's geometry: finger bases and the thumb's length at the
/// reference pose (q = 0 clamped), tip pads at every preshape, a closing sweep from the spherical
/// preshape (11 configurations), and a sweep of the spread joints and flexion (36) for the spread
/// range and the smallest pinch separation. About 55 forward-kinematics evaluations; no
/// allocation beyond one HandData.
/// @throws std::invalid_argument if a preshape's tip pads are below the palm pad.
HandLayout ComputeHandLayout(const kinematics::HandModel& hand);

/// @brief The hand's preshape joints for a grasp type (the IK start): the description's
/// preshape, or the one derived from the geometry (kinematics::HandModel::preshape).
Eigen::VectorXd NominalJoints(const kinematics::HandModel& hand, GraspType type);

}  // namespace trigrasp::taxonomy
