#pragma once
// Wrench construction with precomputed cone-edge angles (shared by the public ContactWrenches
// and the fast path, which caches the table in its workspace): ForEachContactWrench in double.

#include <Eigen/Core>

#include "quality/contact.h"

namespace trigrasp::quality::internal {

/// ContactWrenches() with the angle table of options.cone_edges given.
void ContactWrenchesWithTable(const Contact& contact, const QualityOptions& options,
                              const WrenchFrame& frame, const double* cos_table,
                              const double* sin_table,
                              Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> out);

}  // namespace trigrasp::quality::internal
