#pragma once
// HandModel: an immutable three-fingered hand loaded from a URDF plus a hand description (JSON)
// that names the fingers (an optional spread joint and a chain of 1-4 flex joints each, with a
// closing sign per joint), the contact pads on any link, the palm, extra joint couplings and the
// hand's preshapes per grasp type. Whatever the description leaves out is derived from the
// geometry at the reference pose (q = 0 clamped to the joint limits).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace trigrasp::kinematics {

namespace internal {
class HandModelBuilder;
struct LinkShape;
}  // namespace internal

/// Largest number of independent variables q a hand may have (fixed-size scratch in HandData).
inline constexpr int kMaxDofs = 16;
/// Largest number of movable URDF joints (mimic ones included).
inline constexpr int kMaxJoints = 32;
/// Largest number of flex joints in one finger chain.
inline constexpr int kMaxFlexJoints = 4;

/// Vector of independent joint variables q; never allocates (capacity kMaxDofs).
using DofVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;
/// 3 x num_dofs Jacobian of a 3-vector w.r.t. q; never allocates.
using DofJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxDofs>;

/// Index of a pad in HandModel::pads(). The first seven indices are the grasp roles every hand
/// has (the tip and inner pad of the two fingers opposing the thumb, of the thumb, and the palm
/// pad); a description's further pads follow them (PadId(7), PadId(8), ...).
enum class PadId {
  kF1Tip = 0,    ///< Tip pad of the first finger of the pair that opposes the thumb.
  kF2Tip = 1,    ///< Tip pad of the second finger of that pair.
  kF3Tip = 2,    ///< Tip pad of the thumb.
  kF1Inner = 3,  ///< Inner pads (on the first flex link) of the same three fingers.
  kF2Inner = 4,
  kF3Inner = 5,
  kPalm = 6,  ///< The palm pad (first palm pad of the description).
};
/// Number of role pads (PadId values kF1Tip .. kPalm); every hand has at least these.
inline constexpr int kNumPads = 7;

/// Role name of a role pad: "F1_tip", "F2_tip", "F3_tip", "F1_inner", "F2_inner", "F3_inner",
/// "palm". The pad's own name (Pad::name) is the description's; for descriptions whose fingers
/// are F1, F2 and the thumb F3 the two agree.
std::string_view PadName(PadId pad);
/// Inverse of PadName; std::nullopt for an unknown name.
std::optional<PadId> PadFromName(std::string_view name);
/// Role finger of a role pad: "F1", "F2", "F3" (the thumb) or "palm". HandModel::PadFingerName
/// gives the description's finger name.
std::string_view PadFinger(PadId pad);
/// Role finger index 0, 1, 2 (F1, F2, F3 = thumb) of a role pad, or -1 for the palm pad.
int PadFingerIndex(PadId pad);

/// Kind of the joint between a link and its parent.
enum class JointType { kFixed, kRevolute, kPrismatic };

/// A contact pad: point and outward unit normal of the pad surface in its link frame L.
/// The outward normal points from the finger towards the object, i.e. it is the direction the
/// pad pushes (the same direction as the contract's contact normal, which points into the object).
struct Pad {
  std::string name;       ///< Unique pad name (e.g. "F1_tip", "palm").
  int finger = -1;        ///< Index into HandModel::fingers(), -1 for a palm pad.
  std::string link_name;  ///< URDF link carrying the pad.
  int link = -1;          ///< Index into HandModel::links().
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
  /// The hull as a collision shape for finger-finger and finger-palm distances (an FCL convex),
  /// built once with the hull and shared by its copies; null when the hull is empty or was filled
  /// in by hand (SelfCollisionChecker then builds its own).
  std::shared_ptr<const internal::LinkShape> shape;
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
  int finger = -1;          ///< Index into HandModel::fingers(); -1 for palm and other links.
  std::string visual_mesh;  ///< Absolute path of the visual mesh file, "" if none.
  Eigen::Isometry3d X_LV = Eigen::Isometry3d::Identity();  ///< Visual origin in L.
  Eigen::Vector3d visual_scale = Eigen::Vector3d::Ones();  ///< URDF mesh scale.
  LinkHull hull;  ///< Convex collision hull (collision origin and scale applied), link frame.
};

/// One finger: its links (base to tip), its spread joint, its chain of flex joints with their
/// closing signs, and its pads.
struct Finger {
  std::string name;        ///< The description's finger name (contract `contacts[].finger`).
  std::vector<int> links;  ///< Link indices of this finger, base to tip.
  std::vector<int> dofs;   ///< Independent variables that move a joint of this finger.
  int spread_joint = -1;   ///< Movable-joint index of the spread joint, -1: none.
  int spread_dof = -1;     ///< Dof that drives the spread joint, -1: none.
  /// Flex joints base to tip (1 .. kMaxFlexJoints movable-joint indices); a coupled joint
  /// (URDF mimic or description coupling, including one held at a constant) is still listed.
  std::vector<int> flex_joints;
  /// Per flex joint: +1 when increasing the joint closes the finger (its tip moves towards the
  /// object the hand grasps), -1 when it opens it.
  std::vector<int> closing_signs;
  int tip_pad = -1;       ///< Pad index of the fingertip pad (on the last flex link).
  int inner_pad = -1;     ///< Pad index of the inner pad (on the first flex link).
  std::vector<int> pads;  ///< Every pad of this finger (tip and inner included).
  int proximal_dof = -1;  ///< Dof of the first flex joint.
  int distal_dof = -1;    ///< Dof of the last flex joint (may equal proximal_dof).
};

/// A preshape: the hand's open configuration for one grasp type, the start of inverse kinematics.
struct Preshape {
  std::string
      grasp_type;  ///< "pinch", "thumb_supported_pinch", "spherical", "palm_supported_pinch".
  /// False when the description says the hand cannot make this grasp type.
  bool enabled = true;
  Eigen::VectorXd q;  ///< Independent variables (within the limits).
  /// True when every dof came from the description's joint values; false when some came from a
  /// rule (flex fraction, spread angle) or from the geometric default.
  bool explicit_values = false;
};

/// Grasp types a description may give preshapes for, in GraspType order.
inline constexpr std::array<std::string_view, 4> kPreshapeGraspTypes = {
    "pinch", "thumb_supported_pinch", "spherical", "palm_supported_pinch"};

/// Immutable hand: kinematic tree, couplings, limits, fingers, pads, collision hulls and
/// preshapes. Thread-safe to share.
///
/// Joint values: every movable URDF joint j (mimic ones included) has the value
/// `value_j = coupling()(j, :) * q + coupling_offset()(j)`, where q are the independent variables
/// (num_dofs of them). URDF mimic joints follow their master (unless the description says
/// `"mimic": "independent"`, as barrett8 does); the description may add further couplings,
/// including multiplier 0 (a joint held at its offset).
class HandModel {
 public:
  /// Loads a hand from a description JSON file (format in the repository README, "Hand
  /// descriptions").
  /// @throws std::invalid_argument naming the file and field on any bad input.
  static HandModel FromDescriptionFile(const std::string& path);

  const std::string& name() const { return name_; }
  /// Absolute path of the description file the hand came from.
  const std::string& description_path() const { return description_path_; }
  /// Absolute path of the URDF file the hand came from.
  const std::string& urdf_path() const { return urdf_path_; }
  /// Name of the URDF root link; the hand frame H is this link's frame.
  const std::string& root_link_name() const { return links_.front().name; }
  /// The approach direction in H (unit): the palm pad's outward normal.
  const Eigen::Vector3d& approach() const { return approach_; }

  int num_dofs() const { return static_cast<int>(dof_names_.size()); }
  int num_joints() const { return static_cast<int>(joint_names_.size()); }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_pads() const { return static_cast<int>(pads_.size()); }

  /// Every movable URDF joint (mimic ones included), in URDF file order.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// The URDF joint that defines each independent variable (its value equals q_i).
  const std::vector<std::string>& dof_names() const { return dof_names_; }
  /// Movable-joint index of the joint named `name`, or -1.
  int JointIndex(std::string_view name) const;
  /// Link index of the link named `name`, or -1.
  int LinkIndex(std::string_view name) const;
  /// Pad index of the pad named `name`, or -1.
  int PadIndex(std::string_view name) const;
  /// Finger index of the finger named `name`, or -1.
  int FingerIndex(std::string_view name) const;

  /// Limits of q (the URDF limits of every joint mapped through the couplings, intersected).
  const Eigen::VectorXd& q_lower() const { return q_lower_; }
  const Eigen::VectorXd& q_upper() const { return q_upper_; }
  /// URDF limits of every movable joint (num_joints).
  const Eigen::VectorXd& joint_lower() const { return joint_lower_; }
  const Eigen::VectorXd& joint_upper() const { return joint_upper_; }
  /// The reference pose: q = 0 clamped to the limits. Finger bases, closing signs, handedness
  /// and the default preshapes are derived here.
  const Eigen::VectorXd& q_reference() const { return q_reference_; }

  /// Coupling matrix C (num_joints x num_dofs) and offset c: joint values = C q + c.
  const Eigen::MatrixXd& coupling() const { return coupling_; }
  const Eigen::VectorXd& coupling_offset() const { return coupling_offset_; }
  /// For each movable joint: the dof it follows and the multiplier (each joint follows one dof;
  /// multiplier 0: the joint is held at its coupling offset).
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
  /// The fingers in description order.
  const std::vector<Finger>& fingers() const { return fingers_; }
  /// Index of the thumb: the finger that opposes the other two (the description's `thumb`, else
  /// the only finger without a spread joint, else the finger whose closing direction opposes the
  /// other two most at the reference pose).
  int thumb() const { return thumb_; }
  /// The two fingers opposing the thumb, in description order (roles F1 and F2).
  const std::array<int, 2>& pair() const { return pair_; }
  /// Finger index of role r (0, 1: the pair, 2: the thumb).
  int RoleFinger(int role) const { return role == 2 ? thumb_ : pair_[role]; }

  /// Every pad: the seven role pads (PadId order) first, then the description's further pads.
  const std::vector<Pad>& pads() const { return pads_; }
  const Pad& pad(PadId id) const { return pads_[static_cast<int>(id)]; }
  const Pad& pad(int index) const { return pads_[index]; }
  /// The description's name of the finger carrying `pad`, or "palm".
  std::string_view PadFingerName(PadId pad) const;

  /// +1 when increasing dof d closes a finger, -1 when it opens it, 0 for dofs that drive no
  /// flex joint (spread joints, joints outside the fingers).
  int dof_closing_sign(int d) const { return dof_closing_sign_[d]; }
  /// True when dof d drives a spread joint.
  bool is_spread_dof(int d) const { return dof_is_spread_[d] != 0; }

  /// The preshape for a grasp type (one of kPreshapeGraspTypes): the description's, or the
  /// geometric default.
  /// @throws std::invalid_argument for an unknown grasp type name.
  const Preshape& preshape(std::string_view grasp_type) const;

  /// What the loader had to assume (e.g. q = 0 outside a joint's limits, clamped), one line
  /// each; the CLI prints them, the library never does.
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Movable joints between the root and link `i`, root side first (indices into joint_names()).
  const std::vector<int>& ancestor_joints(int link) const { return ancestor_joints_[link]; }
  /// Link index whose joint is movable joint `j`.
  int joint_link(int j) const { return joint_link_[j]; }

 private:
  HandModel() = default;
  friend class internal::HandModelBuilder;

  std::string name_;
  std::string description_path_;
  std::string urdf_path_;
  std::vector<Link> links_;
  std::vector<std::string> joint_names_;
  std::vector<std::string> dof_names_;
  Eigen::VectorXd q_lower_, q_upper_, joint_lower_, joint_upper_, q_reference_;
  Eigen::MatrixXd coupling_;
  Eigen::VectorXd coupling_offset_;
  std::vector<int> joint_dof_;
  std::vector<double> joint_multiplier_;
  std::vector<int> joint_link_;
  std::vector<std::vector<int>> ancestor_joints_;
  std::vector<Finger> fingers_;
  int thumb_ = 2;
  std::array<int, 2> pair_ = {0, 1};
  std::vector<Pad> pads_;
  Eigen::Vector3d approach_ = Eigen::Vector3d::UnitZ();
  std::vector<int> dof_closing_sign_;
  std::vector<char> dof_is_spread_;
  std::vector<Preshape> preshapes_;  // kPreshapeGraspTypes order
  std::vector<std::string> warnings_;
};

/// Names of the bundled hands: "barrett8", "bh282", "bh280", "sdh", "kg3".
std::vector<std::string> BundledHandNames();

/// Loads a bundled hand by name or a hand description JSON by path.
/// Bundled descriptions are kinematics/hands/*.json of the data folder (meshes/data_directory.h).
/// @throws std::invalid_argument naming the hand or file.
HandModel LoadHand(const std::string& name_or_path);

}  // namespace trigrasp::kinematics
