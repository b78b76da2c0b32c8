#pragma once
/// @file
/// Preformed grasps (paper §3.2, Steps 2-3): for one (grasp type, virtual primitive) pair, a small
/// parameter vector theta with names, units and bounds, and the map
///   theta -> finger rays on the virtual primitive's surface -> first hits on the real mesh
///   (contacts with smooth inward normals) -> an initial wrist pose for inverse kinematics.
///
/// Discrete choices (which pair of box faces, which cap the thumb presses, from which end the hand
/// comes) are not part of theta: each combination is a *variant* of the preform, numbered
/// 0 .. NumVariants()-1, so that theta is continuous within fixed bounds (optimiser friendly).
///
/// Grasp frame G (object frame O): x_G points from F1 towards F2, y_G from the F1/F2 side towards
/// the thumb F3, z_G = x_G x y_G is the approach direction (from the palm into the object).
/// Hands of the other chirality (F1 at +x when F3 is at +y) are handled by HandLayout::mirrored.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "meshes/ray_cast.h"
#include "quality/contact.h"
#include "taxonomy/grasp_type.h"
#include "taxonomy/hand_layout.h"

namespace trigrasp::taxonomy {

/// Largest number of continuous preform parameters.
inline constexpr int kMaxPreformParams = 8;
/// Largest number of contacts of a preform (three fingers and the palm).
inline constexpr int kMaxPreformContacts = 4;

/// Continuous preform parameters theta; never allocates (capacity kMaxPreformParams).
using PreformVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPreformParams, 1>;
/// 3 x num_params Jacobian of a 3-vector w.r.t. theta; never allocates.
using PreformJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxPreformParams>;

/// One continuous preform parameter.
struct PreformParameter {
  std::string name;    ///< e.g. "depth", "spread", "angle".
  std::string unit;    ///< "m" or "rad".
  double lower = 0;    ///< Lower bound (inclusive).
  double upper = 0;    ///< Upper bound (inclusive; may equal lower: the parameter is then fixed).
  double central = 0;  ///< The central value (a sensible default inside the bounds).
  std::string description;  ///< One line: what the parameter does.
};

/// Options of a preform.
struct PreformOptions {
  /// Rays start this far outside the virtual primitive's surface, as a fraction of its
  /// circumradius, so that a real surface touching the virtual one is still hit from outside.
  double ray_margin_fraction = 0.05;
  /// Distance the palm keeps from the virtual surface in the wrist-pose seed of the types without
  /// a palm contact [m].
  double palm_clearance = 0.01;
  /// Checks every field; on failure writes the field name into *error.
  bool IsValid(std::string* error) const;
};

/// One finger ray (paper Step 2-3), object frame.
struct FingerRay {
  kinematics::PadId pad = kinematics::PadId::kF1Tip;     ///< Pad meant to touch the contact.
  Eigen::Vector3d p_OS = Eigen::Vector3d::Zero();        ///< Finger-print on the virtual surface.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      ///< Ray origin (p_OS moved outward).
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< Unit direction (into the object).
  double t_max = 0;                                      ///< Ray length [m].
};

/// All rays of one preform evaluation plus the grasp frame (object frame).
struct PreformRays {
  int count = 0;  ///< 3, or 4 with the palm.
  std::array<FingerRay, kMaxPreformContacts> rays;
  /// Grasp frame G in O (columns x_G, y_G, z_G; see the file comment).
  Eigen::Matrix3d R_OG = Eigen::Matrix3d::Identity();
  /// Where the palm pad should be in the wrist-pose seed (on the virtual surface for a palm
  /// contact, else palm_clearance outside it), object frame.
  Eigen::Vector3d p_O_palm = Eigen::Vector3d::Zero();
};

/// Outcome of casting the rays on the real mesh.
enum class PreformStatus {
  kOk,          ///< every ray hit the object from outside.
  kRayMissed,   ///< a ray missed the object: the preform is invalid at this theta.
  kBackFacing,  ///< a ray's first hit faces away from it (the ray started inside the object).
};

/// "ok", "ray_missed", "back_facing".
std::string_view PreformStatusName(PreformStatus status);

/// One contact from a finger ray.
struct PreformContact {
  FingerRay ray;
  meshes::RayHit hit;        ///< First hit (t, point, face and smooth outward normals, triangle).
  quality::Contact contact;  ///< Point = hit point, normal = minus the smooth normal (inward).
};

/// Contacts of one preform evaluation.
struct PreformContacts {
  PreformStatus status = PreformStatus::kRayMissed;
  int failed_ray = -1;  ///< Index of the first ray that failed, -1 when kOk.
  int count = 0;        ///< Valid entries (all rays, even after a failure: see status).
  std::array<PreformContact, kMaxPreformContacts> contacts;
  PreformRays rays;  ///< The rays (and grasp frame) the contacts came from.
};

/// @brief One preformed grasp: a grasp type on a virtual primitive, one discrete variant.
///
/// Immutable and thread-safe; ComputeRays / ComputeContacts / ContactPointJacobians do not
/// allocate. Parameters per (type, primitive) (frame P of the primitive, axis z):
/// - pinch on a box (24 variants: pinch axis x/y/z x thumb on the +/- face x 4 approach sides):
///   depth (m, from the palm-side face), offset (m, along x_G), spread (m, F1-F2 distance, from
///   the hand's smallest pinch separation up).
/// - thumb-supported pinch on a box (12 variants: pinch axis x thumb face): depth, thumb_depth,
///   finger_offset (m, F1/F2 line along y_G).
/// - spherical on a sphere (1): azimuth, elevation (rad, where the palm comes from), angle (rad,
///   roll of the finger distribution), spread (rad, half-angle between F1 and F2 seen opposite
///   the thumb; 60 deg = even 120 deg distribution; within what the spread joints reach, or,
///   for a pair without spread joints, around the angle its tip separation spans on the
///   sphere), depth (m, from the top pole).
/// - palm-supported pinch on a sphere (1): as spherical, with a palm contact at the top pole and
///   depth beyond the equator.
/// - pinch on a cylinder (2: F1->F2 along +z or -z): angle (rad, thumb direction about the
///   axis), height (m, along the axis), spread (m).
/// - thumb-supported pinch on a cylinder (2: thumb on the top or bottom cap): angle (rad,
///   F1-F2 diameter), depth (m, of F1/F2 below the thumb's cap), thumb_offset (m, on the cap).
/// - spherical on a cylinder or cone (2: approach from the top or the bottom): angle, spread,
///   depth (m, from the end the hand comes from); rays run horizontally towards the axis.
/// - palm-supported pinch on a cylinder or cone (4 variants; the palm touches the side):
///   variants 0, 1 "wrap" (F1->F2 along +z / -z; a bar grasped firmly): angle (rad, palm
///   direction about the axis), height (m), wrap (rad, angle about the axis from the palm
///   contact to the fingertips), spread (m); variants 2, 3 "caps" (thumb on the bottom / top cap,
///   F1 and F2 on the other cap; the paper's cone lying on a desk): angle, palm_height (m),
///   finger_offset, thumb_offset (m, radial positions on the caps), spread (m).
class Preform {
 public:
  /// @throws std::invalid_argument if the type is not allowed for the primitive (Table 2), the
  /// variant is out of range, the shape is invalid or an option is bad.
  Preform(GraspType type, const meshes::Primitive& virtual_primitive, int variant,
          const HandLayout& hand = {}, const PreformOptions& options = {});

  /// Number of discrete variants of (type, shape); 0 when the type is not allowed for the shape.
  static int NumVariants(GraspType type, const meshes::Shape& shape);

  GraspType type() const { return type_; }
  int variant() const { return variant_; }
  const meshes::Primitive& primitive() const { return primitive_; }
  int num_params() const { return static_cast<int>(params_.size()); }
  const std::vector<PreformParameter>& parameters() const { return params_; }
  /// The variant's discrete choices as (name, value), e.g. {"pinch_axis", 1}, {"thumb_side", -1}.
  const std::vector<std::pair<std::string, double>>& variant_values() const {
    return variant_values_;
  }
  /// Pads that touch, in ray order (F1, F2, F3 tips, then the palm where the type has one).
  int num_contacts() const { return num_contacts_; }
  kinematics::PadId pad(int i) const { return pads_[i]; }

  PreformVector lower() const;
  PreformVector upper() const;
  PreformVector central() const;
  /// theta clamped to the bounds.
  PreformVector Clamp(const PreformVector& theta) const;
  /// The preform as the contract's `grasp.preform` entries: variant values then theta by name.
  std::vector<std::pair<std::string, double>> Describe(const PreformVector& theta) const;

  /// Step 2: the finger rays on the virtual primitive. No allocation.
  /// @throws std::invalid_argument if theta.size() != num_params().
  void ComputeRays(const PreformVector& theta, PreformRays* rays) const;

  /// Steps 2-3: the rays and their first hits on `object` (ObjectModel::CastRay) with smooth
  /// inward normals. No allocation.
  /// @throws std::invalid_argument if theta.size() != num_params().
  PreformStatus ComputeContacts(const meshes::ObjectModel& object, const PreformVector& theta,
                                PreformContacts* contacts) const;

  /// @brief d p_contact / d theta of every contact (3 x num_params each), holding the hit on the
  /// plane of its triangle (analytic primitives: the tangent plane):
  ///   dp = (I - d n^T / (n.d)) (d origin + t d direction),
  /// with the ray derivatives by central differences of the analytic ray map (step 1e-7 of each
  /// parameter's range). `contacts` must come from ComputeContacts at the same theta with status
  /// kOk. No allocation.
  void ContactPointJacobians(const PreformVector& theta, const PreformContacts& contacts,
                             std::array<PreformJacobian, kMaxPreformContacts>* dp_dtheta) const;

  /// @brief Wrist-pose seed for inverse kinematics: the rotation and translation that best map
  /// the hand's nominal pads (`p_H_nominal`, hand frame, in ray order, plus the palm pad last)
  /// onto the contacts and the palm target p_O_palm (weighted Kabsch, proper rotation).
  static Eigen::Isometry3d SeedWristPose(const PreformContacts& contacts,
                                         const std::array<Eigen::Vector3d, 5>& p_H_nominal,
                                         int num_nominal);

 private:
  void RaysInP(const PreformVector& theta, PreformRays* rays) const;

  GraspType type_;
  int variant_;
  meshes::Primitive primitive_;
  HandLayout hand_;
  PreformOptions options_;
  int shape_index_ = 0;  // 0 box, 1 sphere, 2 cylinder, 3 cone
  double margin_ = 0;    // ray margin [m]
  double diameter_ = 0;  // 2 x circumradius [m]
  int num_contacts_ = 3;
  std::array<kinematics::PadId, kMaxPreformContacts> pads_{};
  std::vector<PreformParameter> params_;
  std::vector<std::pair<std::string, double>> variant_values_;
  // Variant geometry (frame P), set by the constructor.
  Eigen::Vector3d n_ = Eigen::Vector3d::UnitX();  // box: y_G (thumb side / thumb face normal)
  Eigen::Vector3d u_ = Eigen::Vector3d::UnitY();  // box: palm side (-z_G)
  double hn_ = 0, hu_ = 0, hb_ = 0;               // box: half extents along y_G/x_G, u, other
  double sign_ = 1;                               // round shapes: the variant's +1 / -1 choice
  bool caps_ = false;  // palm-supported pinch on a cylinder/cone: caps (true) or wrap
  double f1_ = -1;     // side of F1 along x_G: -1, or +1 for a mirrored hand
};

/// Every variant of every allowed type for `primitive` (types in `types` order, or
/// AllowedGraspTypes when empty).
std::vector<Preform> MakePreforms(const meshes::Primitive& primitive,
                                  const std::vector<GraspType>& types, const HandLayout& hand,
                                  const PreformOptions& options = {});

}  // namespace trigrasp::taxonomy
