#pragma once
/// @file
/// The Coulomb friction cone as a value type, its contract tangent basis and linearisation.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace trigrasp::quality {

/// Orthonormal tangent basis of a contact normal (contract §2): t1 = normalize(n x e_k), with e_k
/// the coordinate axis of smallest |n_k| (lowest k on ties), t2 = n x t1.
struct TangentBasis {
  Eigen::Vector3d t1;
  Eigen::Vector3d t2;
  /// k, the axis used.
  int axis = 0;
};

/// @param[in] nhat unit normal (not checked; a zero vector gives NaNs).
/// @return the contract tangent basis. O(1).
TangentBasis ComputeTangentBasis(const Eigen::Vector3d& nhat);

/// Coulomb cone {f : |f - (f.n) n| <= mu (f.n)} around a unit normal n.
class FrictionCone {
 public:
  /// @throws std::invalid_argument naming "friction" when mu < 0 or not finite.
  explicit FrictionCone(double mu);

  double mu() const { return mu_; }

  /// @return true when f lies in the exact (circular) cone around `nhat`, allowing `prec` of
  /// slack on the tangential bound: |f_t| <= mu f_n + prec and f_n >= -prec.
  bool Contains(const Eigen::Vector3d& f, const Eigen::Vector3d& nhat, double prec = 0.0) const;

  /// Euclidean projection of f onto the exact cone around `nhat`.
  Eigen::Vector3d Project(const Eigen::Vector3d& f, const Eigen::Vector3d& nhat) const;

  /// Writes the m = edges.cols() linearised edges f_j = n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m)
  /// t2) (normal component 1, not re-normalised) into `edges`.
  void LinearizedEdges(const Eigen::Vector3d& nhat, Eigen::Ref<Eigen::Matrix3Xd> edges) const;

  /// Fixed-size version of LinearizedEdges() for a compile-time edge count.
  template <int kEdges>
  Eigen::Matrix<double, 3, kEdges> LinearizedEdges(const Eigen::Vector3d& nhat) const {
    static_assert(kEdges >= 3, "a linearised cone needs at least 3 edges");
    Eigen::Matrix<double, 3, kEdges> edges;
    LinearizedEdges(nhat, edges);
    return edges;
  }

 private:
  double mu_;
};

}  // namespace trigrasp::quality
