#pragma once
/// @file
/// Contact wrenches and the grasp wrench space points W (contract §2).

#include <Eigen/Core>
#include <vector>

#include "quality/contact.h"

namespace trigrasp::quality {

/// Wrench [f; tau] in R^6.
using Wrench = Eigen::Matrix<double, 6, 1>;

/// Number of wrenches one contact contributes: 1 (frictionless), m (point with friction) or 2m
/// (soft finger). Options are not validated.
int WrenchesPerContact(const QualityOptions& options);

/// Writes the wrenches of one contact, w = [f; ((p - c) x f + sigma gamma n) / rho] (sigma = +-1
/// for the soft finger, 0 otherwise), into the first WrenchesPerContact(options) columns of `out`.
/// Soft-finger order: edge j gives columns 2j (+gamma) and 2j+1 (-gamma).
/// The normal is used as given (not re-normalised). Options and frame are not validated.
void ContactWrenches(const Contact& contact, const QualityOptions& options,
                     const WrenchFrame& frame,
                     Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> out);

/// All wrench points of a grasp, contact by contact (allocates; for reference paths and tests).
Eigen::Matrix<double, 6, Eigen::Dynamic> GraspWrenchPoints(const std::vector<Contact>& contacts,
                                                           const QualityOptions& options,
                                                           const WrenchFrame& frame);

/// An upper bound of the epsilon of the wrench points W (columns of `wrenches`) without a hull.
/// The ball of radius epsilon about O lies in conv W, so W's support max_k w_k . u is at least
/// epsilon along every unit u. Each of `facets` (column indices of at least six points) gives one
/// u: the normal of the hyperplane nearest those points (least squares), facing away from the
/// points' mean. The bound is the least support over them (+inf when none spans a hyperplane);
/// it equals epsilon when one of them holds the points of the facet nearest O
/// (EvaluateGraspQuality's epsilon_facet). A small SVD and 6 N flops per index set.
/// @throws std::invalid_argument when an index is outside [0, wrenches.cols()).
double EpsilonUpperBound(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches,
                         const std::vector<std::vector<int>>& facets);

/// Number of singular values of {w_k - P} (P their mean) at least 1e-9 times the largest
/// (contract §3): the affine rank of the wrench points (JacobiSVD; allocates).
int AffineRank(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches);

}  // namespace trigrasp::quality
