#include "dataset/grasp_record.h"

#include <stdexcept>
#include <string>

#include "taxonomy/grasp_type.h"

namespace trigrasp::dataset {

Eigen::Vector4d QuaternionWxyz(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

GraspRecord MakeGraspRecord(const planning::PlannedGrasp& grasp,
                            const kinematics::HandModel& hand) {
  if (grasp.q.size() != hand.num_dofs()) {
    throw std::invalid_argument("grasp.q: " + std::to_string(grasp.q.size()) + " values for " +
                                std::to_string(hand.num_dofs()) + " dofs of hand '" + hand.name() +
                                "'");
  }
  GraspRecord r;
  r.type = std::string(taxonomy::GraspTypeName(grasp.type));
  r.preform = grasp.preform;
  r.p_OH = grasp.X_OH.translation();
  r.quaternion_wxyz = QuaternionWxyz(grasp.X_OH);
  r.joints = hand.JointValues(grasp.q);
  r.contacts.reserve(grasp.contacts.size());
  for (const planning::GraspContact& c : grasp.contacts) {
    r.contacts.push_back({c.finger, c.link, c.p_OC, c.nhat_OC});
  }
  r.force_closure = grasp.quality.force_closure;
  r.J = grasp.quality.J;
  r.J_normalized = grasp.quality.J_normalized;
  r.epsilon = grasp.quality.epsilon;
  r.volume = grasp.quality.volume;
  r.max_penetration_m = grasp.max_penetration_m;
  r.max_reach_error_m = grasp.max_reach_error_m;
  return r;
}

}  // namespace trigrasp::dataset
