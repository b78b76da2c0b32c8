#pragma once
/// @file
/// Versions of trigrasp and the libraries it was built with, for the files it writes.

#include "dataset/grasp_file.h"

namespace trigrasp::dataset {

/// @brief trigrasp's version, its git commit when the build knew it ("<hash>" or
/// "<hash>-dirty"; omitted outside a git checkout), and the HDF5 (run time) and Eigen (build
/// time) versions, as string attributes in that order. Callers append the libraries they use.
Attributes BuildVersions();

}  // namespace trigrasp::dataset
