#pragma once
/// @file
/// The dataset file format: one HDF5 file per (object, hand) holding every grasp planned for it,
/// with the settings, versions and seed that made it. Written and read through the HDF5 C API;
/// laid out as parallel datasets so that h5py reads each field as one numpy array.
///
/// Layout (format "trigrasp.grasps", format_version 1). N grasps, M contacts in all, P preform
/// entries in all, K hand joints; strings are variable-length UTF-8; booleans are h5py's
/// convention (an int8 enum FALSE = 0, TRUE = 1, read as numpy bool); doubles IEEE float64.
///
///     /                       attrs format, format_version, hand, planner, seed (uint64),
///                                   status, message, num_grasps (int64)
///     /object                 attrs source, name, scale, center [3], torque_scale
///     /settings               attrs: one per setting (bool, int64, float64 or string),
///                                   in the order given
///     /versions               attrs: one string per component (trigrasp, git_commit, hdf5, ...)
///     /stats                  attrs: one per counter (time_ms, quality_evaluations, ...)
///     /joint_names            (K,)   URDF names of every movable joint, mimic ones too
///     /grasps/type            (N,)   "pinch", "thumb_supported_pinch", "spherical", ...
///     /grasps/position        (N,3)  wrist (hand root-link frame) origin in the object frame [m]
///     /grasps/quaternion      (N,4)  its orientation [w, x, y, z], unit, w >= 0
///     /grasps/joints          (N,K)  joint values, column k is joint_names[k] [rad or m]
///     /grasps/quality/force_closure (N,) bool
///     /grasps/quality/J       (N,)   ray-shooting J (+inf when d = 0, stored as inf)
///     /grasps/quality/J_normalized, epsilon, volume (N,)
///     /grasps/max_penetration_m, max_reach_error_m (N,) acceptance residuals [m]
///     /grasps/contacts/offset (N+1,) int64: grasp i owns contact rows offset[i] .. offset[i+1]-1
///     /grasps/contacts/finger (M,)   "F1", "F2", "F3" or "palm"
///     /grasps/contacts/link   (M,)   URDF link touching the object
///     /grasps/contacts/point  (M,3)  contact point, object frame [m]
///     /grasps/contacts/normal (M,3)  unit normal into the object
///     /grasps/preform/offset  (N+1,) int64: grasp i owns preform rows offset[i] .. offset[i+1]-1
///     /grasps/preform/name    (P,)   preform parameter names, in the grasp's order
///     /grasps/preform/value   (P,)   their values
///     /grasps/physics/held    (N,)   bool     } only when the grasps were replayed in physics
///     /grasps/physics/failed_phase (N,) ""    } when held, else the phase that dropped it
///     /grasps/physics/max_push_held_g (N,)    } largest push held in every direction [g]
///
/// Grasps are stored in the order given (best first, as planned).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace trigrasp::dataset {

/// Name of the format (root attribute `format`).
inline constexpr const char* kFormatName = "trigrasp.grasps";
/// Version of the layout above (root attribute `format_version`).
inline constexpr std::int64_t kFormatVersion = 1;

/// A scalar attribute value: HDF5 bool enum, int64, float64 or UTF-8 string.
using AttributeValue = std::variant<bool, std::int64_t, double, std::string>;
/// Named attribute values, in order (names unique and non-empty).
using Attributes = std::vector<std::pair<std::string, AttributeValue>>;

/// One contact of a grasp (object frame O).
struct ContactRecord {
  std::string finger;                                  ///< "F1", "F2", "F3" or "palm".
  std::string link;                                    ///< URDF link that touches the object.
  Eigen::Vector3d p_OC = Eigen::Vector3d::Zero();      ///< Contact point [m].
  Eigen::Vector3d nhat_OC = Eigen::Vector3d::UnitZ();  ///< Unit normal into the object.

  bool operator==(const ContactRecord& other) const;
  bool operator!=(const ContactRecord& other) const { return !(*this == other); }
};

/// Verdict of a physics replay of one grasp.
struct PhysicsRecord {
  bool held = false;
  std::string failed_phase;    ///< "" when held, else the replay phase that dropped the object.
  double max_push_held_g = 0;  ///< Largest push held in every direction [g] (0: none).

  bool operator==(const PhysicsRecord& other) const;
  bool operator!=(const PhysicsRecord& other) const { return !(*this == other); }
};

/// One grasp as stored: the contract §7 grasp fields, joints by URDF name (the file's
/// joint_names), plus an optional physics verdict.
struct GraspRecord {
  std::string type;  ///< Contract grasp-type name.
  /// Preform parameters by name, in the planner's order.
  std::vector<std::pair<std::string, double>> preform;
  Eigen::Vector3d p_OH = Eigen::Vector3d::Zero();  ///< Wrist position in O [m].
  /// Wrist orientation as [w, x, y, z] (unit, w >= 0).
  Eigen::Vector4d quaternion_wxyz = Eigen::Vector4d(1, 0, 0, 0);
  Eigen::VectorXd joints;  ///< One value per GraspFile::joint_names entry.
  std::vector<ContactRecord> contacts;
  bool force_closure = false;
  double J = -1;  ///< +inf allowed (d = 0).
  double J_normalized = -1;
  double epsilon = 0;
  double volume = 0;
  double max_penetration_m = 0;
  double max_reach_error_m = 0;
  std::optional<PhysicsRecord> physics;

  /// Field-wise equality; doubles compared exactly (bit-for-bit up to the sign of zero).
  bool operator==(const GraspRecord& other) const;
  bool operator!=(const GraspRecord& other) const { return !(*this == other); }
};

/// The content of one dataset file: one object, one hand, every grasp planned for them.
struct GraspFile {
  std::string object_source;  ///< Path or spec the object was loaded from.
  std::string object_name;    ///< Short name (file stem or spec).
  /// Scale the object was loaded with (meshes::MeshLoadOptions::scale); 0 = none given.
  double object_scale = 0;
  Eigen::Vector3d object_center = Eigen::Vector3d::Zero();  ///< Contract `center` c [m].
  double object_torque_scale = 1;                           ///< Contract `torque_scale` rho [m].
  std::string hand;     ///< Hand name as given (bundled name or path).
  std::string planner;  ///< "optimize" or "random".
  std::uint64_t seed = 1;
  std::string status;   ///< Contract §7 status of the plan.
  std::string message;  ///< The plan's one-line message.
  Attributes settings;  ///< Everything else that determines the grasps (friction, K, ...).
  Attributes versions;  ///< Component versions (trigrasp, git_commit, hdf5, ...).
  Attributes stats;     ///< Counters of the run (time_ms, quality_evaluations, ...).
  std::vector<std::string> joint_names;  ///< Every movable joint of the hand (URDF names).
  std::vector<GraspRecord> grasps;       ///< Best first.

  bool operator==(const GraspFile& other) const;
  bool operator!=(const GraspFile& other) const { return !(*this == other); }
};

/// @brief Checks that `file` can be written: finite values (J may be +inf), joints sized like
/// joint_names, every grasp with a physics verdict or none, attribute names unique and non-empty.
/// @return "" when valid, else the first problem naming the field (e.g. "grasps[2].joints: 7
///   values for 8 joint_names").
std::string ValidateGraspFile(const GraspFile& file);

/// @brief Writes `file` to `path` atomically: a temporary file in the same folder, fsync, rename
/// over `path`, fsync of the folder. On failure nothing is left at `path` (an existing file there
/// is untouched) and the temporary is removed.
/// @throws std::invalid_argument when ValidateGraspFile fails (its message);
///   std::runtime_error naming the path when the file cannot be written (with HDF5's or the
///   system's reason).
/// Thread-safe (Debian's libhdf5 is built thread-safe); HDF5 prints nothing.
void WriteGraspFile(const std::string& path, const GraspFile& file);

/// @brief Reads a file written by WriteGraspFile.
/// @throws std::invalid_argument naming the path and the dataset or attribute when the file is
///   missing, not HDF5, not format "trigrasp.grasps", of an unknown format_version, or
///   inconsistent (shapes, offsets).
GraspFile ReadGraspFile(const std::string& path);

}  // namespace trigrasp::dataset
