// trigrasp::physics built without MuJoCo (configure did not find libmujoco-dev): the model
// builder and options work, the replay itself reports that it is missing.

#include <stdexcept>

#include "physics/grasp_validation.h"

namespace trigrasp::physics {

bool MujocoAvailable() { return false; }

struct GraspReplay::Impl {};

GraspReplay::GraspReplay(const kinematics::HandModel&, const PhysicsObject&,
                         const Eigen::Isometry3d&, const Eigen::VectorXd&,
                         const ValidationOptions&) {
  throw std::runtime_error(
      "trigrasp was built without MuJoCo (install libmujoco-dev and reconfigure)");
}

GraspReplay::~GraspReplay() = default;

ValidationResult GraspReplay::Push(double) { return {}; }

ValidationResult ValidateGrasp(const kinematics::HandModel&, const PhysicsObject&,
                               const Eigen::Isometry3d&, const Eigen::VectorXd&,
                               const ValidationOptions&) {
  throw std::runtime_error(
      "trigrasp was built without MuJoCo (install libmujoco-dev and reconfigure)");
}

}  // namespace trigrasp::physics
