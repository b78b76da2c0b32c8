#pragma once
// HandModelBuilder: the only writer of HandModel's members. Reads the description and the URDF,
// resolves couplings, builds the link hulls, then the fingers, pads, roles and preshapes
// (hand_builder.cc, hand_fingers.cc, hand_preshapes.cc).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "kinematics/internal/hand_description.h"

namespace trigrasp::kinematics::internal {

class HandModelBuilder {
 public:
  static HandModel Build(const std::string& description_path);

 private:
  // hand_builder.cc
  void LoadUrdf();
  void SetupCouplings();
  void SetupReference();
  void SetupCollision();
  Pad ResolvePad(const PadSpec& spec, int finger) const;
  // hand_fingers.cc
  void SetupFingerJoints();
  void SetupClosingSigns();
  void SetupRoles();
  void SetupPads();
  void SetupDofRoles();
  // hand_preshapes.cc
  void SetupPreshapes();
  Eigen::VectorXd DerivedFlex(const Eigen::VectorXd& q, std::optional<double> fraction) const;
  void SolveSpread(double angle, Eigen::VectorXd* q) const;

  HandModel m_;
  HandDescription desc_;
  // Per link: raw collision-mesh points in the link frame (for pad derivation and hulls).
  std::vector<Eigen::Matrix3Xd> collision_points_;
  std::vector<std::string> collision_keys_;  // per link: origin + geometry of its collisions
  // Per movable joint: master joint name from URDF mimic (or description), multiplier, offset.
  struct Follow {
    std::string master;
    double multiplier = 1;
    double offset = 0;
  };
  std::vector<std::optional<Follow>> follows_;
};

}  // namespace trigrasp::kinematics::internal
