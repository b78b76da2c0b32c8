#pragma once
// HandModel: an immutable three-fingered hand loaded from a URDF plus a small hand description
// (JSON) that names the fingers, their contact pads, the palm surface and extra joint couplings.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp::kinematics {

namespace internal {
class HandModelBuilder;
}  // namespace internal

/// Largest number of independent variables q a hand may have (fixed-size scratch in HandData).
inline constexpr int kMaxDofs = 16;
/// Largest number of movable URDF joints (mimic joints included).
inline constexpr int kMaxJoints = 32;

/// Vector of independent joint variables q; never allocates (capacity kMaxDofs).
using DofVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;
/// 3 x num_dofs Jacobian of a 3-vector w.r.t. q; never allocates.
using DofJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDofs>;

/// Contact pads every hand description provides. Fingertip pads sit on the distal links, inner
/// pads on the proximal links (used by supported pinches), the palm pad on the root link.
enum class PadId {
  kF1Tip = 0,
  kF2Tip = 1,
  kF3Tip = 2,
  kF1Inner = 3,
  kF2Inner = 4,
  kF3Inner = 5,
  kPalm = 6,
};
/// Number of PadId values.
inline constexpr int kNumPads = 7;

/// Pad name used in JSON: "F1_tip", "F2_tip", "F3_tip", "F1_inner", "F2_inner", "F3_inner", "palm".
std::string_view PadName(PadId pad);
/// Inverse of PadName; std::nullopt for an unknown name.
std::optional<PadId> PadFromName(std::string_view name);
/// Finger a pad belongs to, as the contract's `contacts[].finger`: "F1", "F2", "F3" or "palm".
std::string_view PadFinger(PadId pad);
/// Finger index 0, 1, 2 (F1, F2, F3) of a pad, or -1 for the palm pad.
int PadFingerIndex(PadId pad);

/// Kind of the joint between a link and its parent.
enum class JointType { kFixed, kRevolute, kPrismatic };

/// A contact pad: point and outward unit normal of the pad surface in its link frame L.
/// The outward normal points from the finger towards the object, i.e. it is the direction the
/// pad pushes (the same direction as the contract's contact normal, which points into the object).
struct Pad {
  std::string link_name;                               ///< URDF link carrying the pad.
  int link = -1;                                       ///< Index into HandModel::links().
  Eigen::Vector3d p_LP = Eigen::Vector3d::Zero();      ///< Pad point, link frame [m].
  Eigen::Vector3d nhat_LP = Eigen::Vector3d::UnitZ();  ///< Outward unit normal, link frame.
};

/// Convex collision hull of one link (Qhull hull of the link's collision mesh), in the link frame.
struct LinkHull {
  Eigen::Matrix3Xd vertices;   ///< Hull vertices, link frame [m] (3 x V); empty: no geometry.
  Eigen::Matrix3Xi triangles;  ///< Outward-oriented hull triangles (3 x T), indices into vertices.
  Eigen::Matrix4Xd planes;     ///< Facet planes [n; -n.p0] with outward unit n (4 x F).
  /// Points used for distance queries against an object: hull vertices plus points spread over
  /// the hull facets (spacing about HandDescription sample_spacing), link frame (3 x S).
  Eigen::Matrix3Xd samples;
  /// Samples are ordered in groups (cubic cells of 1.5 cm): group g holds columns
  /// [group_begin[g], group_begin[g+1]) and lies within group_radius[g] of group_center.col(g).
  /// Distance queries skip a whole group when the object's distance at its centre minus its
  /// radius cannot beat the best sample so far (signed distance is 1-Lipschitz).
  std::vector<int> group_begin;
  Eigen::Matrix3Xd group_center;
  Eigen::VectorXd group_radius;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< Bounding-sphere centre, link frame.
  double radius = 0;                                 ///< Bounding-sphere radius [m].
  bool empty() const { return vertices.cols() == 0; }
};

/// One link of the kinematic tree. Links are stored parents first (index 0 = root link).
struct Link {
  std::string name;  ///< URDF link name.
  int parent = -1;   ///< Parent link index, -1 for the root.
  /// Pose of the joint frame J in the parent link frame (URDF joint <origin>); the link frame
  /// equals the joint frame moved by the joint: X_PL = X_PJ * Motion(axis_J, value).
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  JointType joint_type = JointType::kFixed;
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();  ///< Unit joint axis in J (= in L).
  std::string joint_name;   ///< URDF joint connecting to the parent ("" for the root).
  int joint = -1;           ///< Movable-joint index (into joint_names()), -1 when fixed/root.
  int finger = -1;          ///< 0, 1, 2 for F1, F2, F3 links; -1 for palm and other links.
  std::string visual_mesh;  ///< Absolute path of the visual mesh file, "" if none.
  Eigen::Isometry3d X_LV = Eigen::Isometry3d::Identity();  ///< Visual origin in L.
  Eigen::Vector3d visual_scale = Eigen::Vector3d::Ones();  ///< URDF mesh scale.
  LinkHull hull;  ///< Convex collision hull (collision origin and scale applied), link frame.
};

/// One finger: its links (base to tip) and which independent variables move it.
struct Finger {
  std::string name;        ///< "F1", "F2" or "F3".
  std::vector<int> links;  ///< Link indices of this finger, base to tip.
  std::vector<int> dofs;   ///< Independent variables that move a joint of this finger.
  int spread_dof = -1;     ///< Dof of the spread joint (-1: none, e.g. the thumb F3).
  int proximal_dof = -1;   ///< Dof of the proximal flexion joint.
  int distal_dof = -1;     ///< Dof of the distal joint (may equal proximal_dof when coupled).
};

/// Immutable hand: kinematic tree, couplings, limits, pads, collision hulls. Thread-safe to share.
///
/// Joint values: every movable URDF joint j (mimic ones included) has the value
/// `value_j = coupling()(j, :) * q + coupling_offset()(j)`, where q are the independent variables
/// (num_dofs of them). URDF mimic joints follow their master (unless the description says
/// `"mimic": "independent"`, as barrett8 does); the description may add further couplings.
class HandModel {
 public:
  /// Loads a hand from a description JSON file (see kinematics/hands/README in the repository
  /// README: fields `name`, `urdf`, `mimic`, `couplings`, `fingers`, `palm`).
  /// @throws std::invalid_argument naming the file and field on any bad input.
  static HandModel FromDescriptionFile(const std::string& path);

  const std::string& name() const { return name_; }
  /// Absolute path of the URDF file the hand came from.
  const std::string& urdf_path() const { return urdf_path_; }
  /// Absolute path of the description JSON file the hand came from.
  const std::string& description_path() const { return description_path_; }
  /// Name of the URDF root link; the hand frame H is this link's frame.
  const std::string& root_link_name() const { return links_.front().name; }

  int num_dofs() const { return static_cast<int>(dof_names_.size()); }
  int num_joints() const { return static_cast<int>(joint_names_.size()); }
  int num_links() const { return static_cast<int>(links_.size()); }

  /// Every movable URDF joint (mimic ones included), in URDF file order.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// The URDF joint that defines each independent variable (its value equals q_i).
  const std::vector<std::string>& dof_names() const { return dof_names_; }
  /// Movable-joint index of the joint named `name`, or -1.
  int JointIndex(std::string_view name) const;
  /// Link index of the link named `name`, or -1.
  int LinkIndex(std::string_view name) const;

  /// Limits of q (the URDF limits of every joint mapped through the couplings, intersected).
  const Eigen::VectorXd& q_lower() const { return q_lower_; }
  const Eigen::VectorXd& q_upper() const { return q_upper_; }
  /// URDF limits of every movable joint (num_joints).
  const Eigen::VectorXd& joint_lower() const { return joint_lower_; }
  const Eigen::VectorXd& joint_upper() const { return joint_upper_; }

  /// Coupling matrix C (num_joints x num_dofs) and offset c: joint values = C q + c.
  const Eigen::MatrixXd& coupling() const { return coupling_; }
  const Eigen::VectorXd& coupling_offset() const { return coupling_offset_; }
  /// For each movable joint: the dof it follows and the multiplier (each joint follows one dof).
  const std::vector<int>& joint_dof() const { return joint_dof_; }
  const std::vector<double>& joint_multiplier() const { return joint_multiplier_; }

  /// Joint values (num_joints) of every movable joint for independent variables q.
  /// @throws std::invalid_argument if q.size() != num_dofs().
  Eigen::VectorXd JointValues(const Eigen::VectorXd& q) const;
  /// q from a full set of joint values (num_joints): reads each dof's defining joint; fails
  /// (returns false, `error` says which joint) when another joint disagrees with the couplings
  /// by more than `tolerance`.
  bool DofsFromJointValues(const Eigen::VectorXd& joint_values, Eigen::VectorXd* q,
                           std::string* error, double tolerance = 1e-9) const;
  /// True when lower - tol <= q <= upper + tol for every dof.
  bool WithinLimits(const Eigen::VectorXd& q, double tol = 0) const;

  const std::vector<Link>& links() const { return links_; }
  const Link& link(int i) const { return links_[i]; }
  const std::vector<Finger>& fingers() const { return fingers_; }  ///< F1, F2, F3.
  const Pad& pad(PadId id) const { return pads_[static_cast<int>(id)]; }

  /// Movable joints between the root and link `i`, root side first (indices into joint_names()).
  const std::vector<int>& ancestor_joints(int link) const { return ancestor_joints_[link]; }
  /// Link index whose joint is movable joint `j`.
  int joint_link(int j) const { return joint_link_[j]; }

 private:
  HandModel() = default;
  friend class internal::HandModelBuilder;

  std::string name_;
  std::string urdf_path_;
  std::string description_path_;
  std::vector<Link> links_;
  std::vector<std::string> joint_names_;
  std::vector<std::string> dof_names_;
  Eigen::VectorXd q_lower_, q_upper_, joint_lower_, joint_upper_;
  Eigen::MatrixXd coupling_;
  Eigen::VectorXd coupling_offset_;
  std::vector<int> joint_dof_;
  std::vector<double> joint_multiplier_;
  std::vector<int> joint_link_;
  std::vector<std::vector<int>> ancestor_joints_;
  std::vector<Finger> fingers_;
  std::vector<Pad> pads_;
};

/// Names of the bundled hands: "barrett8", "bh282", "bh280".
std::vector<std::string> BundledHandNames();

/// Loads a bundled hand by name (`barrett8`, `bh282`, `bh280`) or a hand description JSON by path.
/// Bundled descriptions are kinematics/hands/*.json of the data folder (meshes/data_directory.h).
/// @throws std::invalid_argument naming the hand or file.
HandModel LoadHand(const std::string& name_or_path);

}  // namespace trigrasp::kinematics
