#pragma once
// The hand description JSON read into plain specs (what the file says, checked for type and
// shape, field paths kept for messages). Resolving names against the URDF and deriving what is
// left out happens in the builder.

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace trigrasp::kinematics::internal {

/// One pad as the description gives it: an explicit point and normal, or a support direction
/// (a vector or "closing") on the link's collision mesh, optionally restricted to a region.
struct PadSpec {
  std::string where;  ///< JSON path, for messages.
  std::string name;   ///< "" = the default name of its slot.
  std::string link;   ///< "" = the slot's default link (tip/inner pads only).
  std::optional<Eigen::Vector3d> point, normal;
  std::optional<Eigen::Vector3d> direction;
  bool closing = false;  ///< direction "closing".
  Eigen::Vector3d region_center = Eigen::Vector3d::Zero();
  double region_radius = std::numeric_limits<double>::infinity();
};

/// One finger as the description gives it.
struct FingerSpec {
  std::string where;
  std::string name;
  std::vector<std::string> links;
  bool spread_given = false;          ///< "spread_joint" present (a name or null).
  std::optional<std::string> spread;  ///< the spread joint's name (given and not null).
  std::vector<std::string> flex;      ///< "flex_joints", or proximal/distal of the older form.
  std::vector<int> closing;           ///< "closing": one +1/-1 per flex joint; empty = derive.
  std::optional<PadSpec> tip_pad, inner_pad;
  std::vector<PadSpec> pads;  ///< further pads (each named).
};

/// One extra coupling: `joint` = multiplier x `follows` + offset.
struct CouplingSpec {
  std::string where, joint, follows;
  double multiplier = 1, offset = 0;
};

/// A preshape entry: explicit joint values and/or rules; `where` names the entry.
struct PreshapeSpec {
  std::string where;
  std::string grasp_type;  ///< one of kPreshapeGraspTypes, or "default".
  std::optional<bool> enabled;
  std::vector<std::pair<std::string, double>> joints;  ///< joint name, value.
  std::optional<double> flex;                          ///< closing fraction in [-1, 1].
  /// Angle of each pair finger's closing direction from the direction opposite the thumb's
  /// (kinematics::PairFingerSpreadAngle) [rad], in [-pi, pi].
  std::optional<double> spread_angle;
};

/// A whole description.
struct HandDescription {
  std::string path;  ///< absolute path of the JSON file.
  std::string name;
  std::string urdf_path;  ///< absolute, normalised.
  std::string mimic_mode = "urdf";
  double sample_spacing = 0.006;
  std::vector<CouplingSpec> couplings;
  std::vector<FingerSpec> fingers;
  std::vector<PadSpec> palm;         ///< first = the palm pad; further ones are named.
  std::optional<std::string> thumb;  ///< finger name.
  std::vector<PreshapeSpec> preshapes;
  /// The older form: fingers F1, F2, F3 in that order and none of flex_joints, closing, pads,
  /// thumb, preshapes. There F3 is the thumb and "closing" means "the joint increases", so
  /// closing signs default to +1.
  bool legacy = false;
};

/// Throws std::invalid_argument("<where>: <what>"): every loader error names its file and field.
[[noreturn]] void Fail(const std::string& where, const std::string& what);

/// Reads and checks a description file (types, shapes, value ranges).
/// @throws std::invalid_argument naming the file and the JSON field.
HandDescription ReadHandDescription(const std::string& path);

}  // namespace trigrasp::kinematics::internal
