#pragma once
// Helpers shared by the meshes tests: a private temp folder, random poses, files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace trigrasp::meshes::testing {

/// A folder private to one test, removed at scope exit.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::path(::testing::TempDir()) /
            ("trigrasp_meshes_" + tag + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// Uniformly random rotation (unit quaternion from 4 normals) and a translation in [-t, t]^3.
inline Eigen::Isometry3d RandomPose(std::mt19937_64& rng, double t = 0.1) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  std::uniform_real_distribution<double> u(-t, t);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

inline std::string YcbPath(const std::string& name) {
  return std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/" + name + ".obj";
}

}  // namespace trigrasp::meshes::testing
