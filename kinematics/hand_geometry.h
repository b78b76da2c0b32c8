#pragma once
// Geometric summaries of a hand used to derive what a description leaves out (closing signs,
// thumb, handedness, preshapes) and by the preforms: finger bases and closing directions. All in
// the hand frame H.

#include <Eigen/Core>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"

namespace trigrasp::kinematics {

/// Where finger `finger` attaches: the origin of its first flex joint in H, from `data` (any FK
/// level).
Eigen::Vector3d FingerBase(const HandModel& model, const HandData& data, int finger);

/// @brief The direction finger `finger` closes across the palm, a unit vector in the plane
/// perpendicular to the approach a: for a revolute first flex joint with axis e (in H) and closing
/// sign s, s * (e x a) normalised (where a fingertip standing up along a moves when the joint
/// closes); for a prismatic one, s * e projected onto that plane. Zero when undefined (an axis
/// parallel to the approach). Depends on the spread joint only, not on the flexion.
Eigen::Vector3d FingerClosingDirection(const HandModel& model, const HandData& data, int finger);

/// @brief Signed angle [rad] of the pair finger `finger`'s closing direction from the direction
/// opposite the thumb's, in the palm plane, positive when it turns away from the side of the
/// thumb's closing line the finger's base lies on (towards the hand's axis): 0 when it closes
/// straight at the thumb (pair side by side), pi/3 for an even three-finger distribution (each
/// finger closing at the centre), pi/2 when the pair close at each other. `data` must hold FK of
/// the configuration.
double PairFingerSpreadAngle(const HandModel& model, const HandData& data, int finger);

}  // namespace trigrasp::kinematics
