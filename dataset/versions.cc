#include "dataset/versions.h"

#include <hdf5.h>

#include <Eigen/Core>
#include <string>

#include "dataset/git_commit.h"  // generated at build time (cmake/git_commit.cmake)

namespace trigrasp::dataset {

Attributes BuildVersions() {
  Attributes v;
  v.emplace_back("trigrasp", std::string(TRIGRASP_VERSION));
  if (const std::string commit = TRIGRASP_GIT_COMMIT; !commit.empty()) {
    v.emplace_back("git_commit", commit);
  }
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  v.emplace_back(
      "hdf5", std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release));
  v.emplace_back("eigen", std::to_string(EIGEN_WORLD_VERSION) + "." +
                              std::to_string(EIGEN_MAJOR_VERSION) + "." +
                              std::to_string(EIGEN_MINOR_VERSION));
  return v;
}

}  // namespace trigrasp::dataset
