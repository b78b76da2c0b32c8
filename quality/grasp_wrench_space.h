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

/// Number of singular values of {w_k - P} (P their mean) at least 1e-9 times the largest
/// (contract §3): the affine rank of the wrench points (JacobiSVD; allocates).
int AffineRank(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches);

}  // namespace trigrasp::quality
