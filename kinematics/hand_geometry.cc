#include "kinematics/hand_geometry.h"

#include <cmath>

namespace trigrasp::kinematics {

Eigen::Vector3d FingerBase(const HandModel& model, const HandData& data, int finger) {
  const int j = model.fingers()[finger].flex_joints.front();
  return data.origin_H[j];
}

Eigen::Vector3d FingerClosingDirection(const HandModel& model, const HandData& data, int finger) {
  const Finger& f = model.fingers()[finger];
  const int j = f.flex_joints.front();
  const Eigen::Vector3d a = model.approach();
  const Eigen::Vector3d& e = data.axis_H[j];
  Eigen::Vector3d c = model.link(model.joint_link(j)).joint_type == JointType::kRevolute
                          ? Eigen::Vector3d(e.cross(a))
                          : Eigen::Vector3d(e - a * a.dot(e));
  const double n = c.norm();
  if (!(n > 1e-9)) return Eigen::Vector3d::Zero();
  return (f.closing_signs.front() / n) * c;
}

double PairFingerSpreadAngle(const HandModel& model, const HandData& data, int finger) {
  const Eigen::Vector3d a = model.approach();
  const int thumb = model.thumb();
  const Eigen::Vector3d back = -FingerClosingDirection(model, data, thumb);
  const Eigen::Vector3d c = FingerClosingDirection(model, data, finger);
  // Side of the thumb's closing line the finger's base lies on.
  Eigen::Vector3d side = a.cross(back);
  const Eigen::Vector3d rel = FingerBase(model, data, finger) - FingerBase(model, data, thumb);
  if (side.dot(rel) < 0) side = -side;
  return std::atan2(-c.dot(side), c.dot(back));
}

}  // namespace trigrasp::kinematics
