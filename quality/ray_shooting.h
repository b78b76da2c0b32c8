#pragma once
/// @file
/// Fast ray-shooting force-closure test and measure J (contract §3) for optimiser inner loops:
/// a small dense simplex LP, no convex hull, no allocation per call.
///
/// With v_k = w_k - P and u = O - P = -P, the ray P + t u leaves W = conv{w_k} at
///   t* = 1 / phi,  phi = min { 1'mu : sum_k mu_k v_k = u, mu >= 0 }
/// (the gauge of conv{v_k} at u; substitute mu = lambda / t in the LP of design.md). Then
/// s = t* d, d = |P|, force closure <=> t* > 1, J = t* - 1, J_normalized = (s - d) / max(s, d).
/// The dual max { u'y : v_k'y <= 1 } gives the exit facet {x : (x - P)'y = 1} and the gradients.

#include <Eigen/Core>

#include "quality/contact.h"

namespace trigrasp::quality {

/// Largest number of contacts the fast path (and its gradients) supports.
inline constexpr int kMaxContacts = 16;

/// Outcome of the LP solve.
enum class RayShootingStatus {
  kSolved,          ///< full affine rank; the LP was solved.
  kRankDeficient,   ///< affine rank < 6: not force closure, s = 0 (contract §3).
  kIterationLimit,  ///< the simplex stopped without an optimal basis (iteration cap or round-off
                    ///< on a barely full-rank set; not seen in tests): s from the last tableau.
};

/// Per-contact gradient block: column i = [d/d p_OC (3); d/d nhat_OC (3)] of contact i.
using ContactGradient = Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::ColMajor, 6, kMaxContacts>;

/// Result of RayShoot().
struct RayShootingResult {
  bool force_closure = false;  ///< s > d.
  double s = 0.0;              ///< |PQ|, Q where the ray from P through O leaves W.
  double d = 0.0;              ///< |PO|.
  double J = -1.0;             ///< (s - d) / d; +inf when d <= 1e-12.
  double J_normalized = -1.0;  ///< (s - d) / max(s, d), in [-1, 1].
  double t = 0.0;              ///< s / d (+inf when d = 0): the LP ray parameter.
  int affine_rank = 0;         ///< rank of {w_k - P} (singular values >= 1e-9 x the largest).
  int iterations = 0;          ///< simplex pivots (both phases).
  RayShootingStatus status = RayShootingStatus::kRankDeficient;
  /// Exit-facet normal y in wrench space (dual solution): the facet is {x : (x - P)'y = 1}.
  Eigen::Matrix<double, 6, 1> exit_facet_normal = Eigen::Matrix<double, 6, 1>::Zero();
  /// Filled when RayShoot() is called with `with_gradient`: gradients of J_normalized and of
  /// phi = 1/t = d/s (finite everywhere, unlike t; dt = -dphi / phi^2) with respect to each
  /// contact's point and normal (normal taken as given, not re-normalised: project onto the
  /// tangent plane if the normal is constrained to unit length). Zero when rank deficient
  /// (J_normalized = -1 is then locally constant). Valid where the exit facet is unique.
  ContactGradient dJn_dcontact;
  ContactGradient dphi_dcontact;
};

/// Preallocated scratch of RayShoot(): wrenches, simplex tableau, SVD. Construct once per thread.
class RayShootingWorkspace {
 public:
  /// @param max_contacts 2..kMaxContacts.
  /// @param max_cone_edges >= 3 (soft finger uses 2 x max_cone_edges wrenches per contact).
  /// @throws std::invalid_argument naming the bad parameter.
  explicit RayShootingWorkspace(int max_contacts = kMaxContacts, int max_cone_edges = 16);
  ~RayShootingWorkspace();
  RayShootingWorkspace(RayShootingWorkspace&&) noexcept;
  RayShootingWorkspace& operator=(RayShootingWorkspace&&) noexcept;
  RayShootingWorkspace(const RayShootingWorkspace&) = delete;
  RayShootingWorkspace& operator=(const RayShootingWorkspace&) = delete;

  int max_contacts() const;
  int max_cone_edges() const;
  /// The wrench points of the last call (6 x N, N = n x WrenchesPerContact).
  Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>> wrenches() const;

  struct Impl;

 private:
  friend RayShootingResult RayShoot(const Contact*, int, const QualityOptions&, const WrenchFrame&,
                                    RayShootingWorkspace*, bool);
  friend RayShootingResult RayShootWrenches(
      const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>&, RayShootingWorkspace*);
  Impl* impl_;
};

/// Ray-shooting evaluation of one grasp (contract §3), no allocation.
/// Contacts are used as given: normals are assumed unit (EvaluateGraspQuality() validates and
/// normalises; call ValidateContacts() from grasp_quality.h if unsure).
/// @param[in] contacts array of n contacts.
/// @param[in] n number of contacts, 2..workspace->max_contacts().
/// @param[in,out] workspace scratch sized for n contacts and options.cone_edges.
/// @param[in] with_gradient also fill dJn_dcontact and dphi_dcontact (costs one 6x6 solve more).
/// @throws std::invalid_argument naming the field for bad n, options, frame, a workspace too
/// small, or non-finite contact data.
/// Complexity: O(N) per simplex pivot, N = number of wrenches; typically 10-30 pivots.
RayShootingResult RayShoot(const Contact* contacts, int n, const QualityOptions& options,
                           const WrenchFrame& frame, RayShootingWorkspace* workspace,
                           bool with_gradient = false);

/// Ray shooting on given wrench points (columns of `wrenches`, 6 x N, N <= the workspace's
/// capacity max_contacts x 2 x max_cone_edges): the same LP without contacts, so no gradients.
/// @throws std::invalid_argument for N too large or non-finite entries.
RayShootingResult RayShootWrenches(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches,
    RayShootingWorkspace* workspace);

}  // namespace trigrasp::quality
