#pragma once
/// @file
/// Contact value types and the options of the grasp-quality evaluation (contract §2).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>

namespace trigrasp::quality {

/// A point contact on the object. Both vectors are in the object frame O.
struct Contact {
  /// Contact point C on the object surface [m].
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();
  /// Unit contact normal pointing INTO the object (the direction the finger pushes).
  Eigen::Vector3d nhat_OC = Eigen::Vector3d::UnitZ();
};

/// How a contact transmits force (contract §2).
enum class ContactModel {
  kFrictionless,       ///< one wrench per contact: f = n.
  kPointWithFriction,  ///< m wrenches: the edges of the linearised Coulomb cone.
  kSoftFinger,         ///< 2m wrenches: each cone edge with extra torque +gamma n and -gamma n.
};

/// The JSON name of a model: "frictionless", "point_with_friction", "soft_finger".
std::string_view ContactModelName(ContactModel model);

/// Inverse of ContactModelName(); std::nullopt for an unknown name.
std::optional<ContactModel> ParseContactModel(std::string_view name);

/// Options of the grasp-quality evaluation.
struct QualityOptions {
  /// Coulomb friction coefficient mu >= 0 (ignored by kFrictionless).
  double friction = 0.5;
  /// Number m >= 3 of edges of the linearised friction cone, f_j = n + mu (cos(2 pi j/m) t1 +
  /// sin(2 pi j/m) t2), j = 0..m-1 (ignored by kFrictionless).
  int cone_edges = 8;
  /// Contact model.
  ContactModel model = ContactModel::kPointWithFriction;
  /// Torsional friction gamma >= 0 [m] (kSoftFinger only): extra torque +-gamma n per cone edge.
  double torsional_friction = 0.0;

  /// @return true when every field is in range; otherwise false and, if `error` is not null, a
  /// message naming the first bad field (e.g. "friction: -0.1 is negative").
  bool IsValid(std::string* error) const;
};

/// Reference point and torque scale of the wrench map w = [f; (p - c) x f / rho] (contract §1-2).
struct WrenchFrame {
  /// Object reference point c, object frame [m].
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  /// Torque scale rho > 0 [m].
  double torque_scale = 1.0;
};

}  // namespace trigrasp::quality
