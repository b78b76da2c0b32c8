#include "quality/friction_cone.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "quality/wrench_map.h"

namespace trigrasp::quality {

TangentBasis ComputeTangentBasis(const Eigen::Vector3d& nhat) {
  TangentBasis basis;
  TangentBasisOf(nhat, &basis.t1, &basis.t2, &basis.axis);
  return basis;
}

FrictionCone::FrictionCone(double mu) : mu_(mu) {
  if (!std::isfinite(mu) || mu < 0.0) {
    throw std::invalid_argument("friction: " + std::to_string(mu) + " is not a finite number >= 0");
  }
}

bool FrictionCone::Contains(const Eigen::Vector3d& f, const Eigen::Vector3d& nhat,
                            double prec) const {
  const double fn = f.dot(nhat);
  const double ft = (f - fn * nhat).norm();
  return fn >= -prec && ft <= mu_ * fn + prec;
}

Eigen::Vector3d FrictionCone::Project(const Eigen::Vector3d& f, const Eigen::Vector3d& nhat) const {
  const double fn = f.dot(nhat);
  const Eigen::Vector3d f_t = f - fn * nhat;
  const double r = f_t.norm();
  if (r <= mu_ * fn) return f;                         // inside
  if (mu_ * r <= -fn) return Eigen::Vector3d::Zero();  // inside the polar cone
  // Onto the boundary ray b ~ n + mu e, e = f_t / r: (f.b) b with |n + mu e|^2 = 1 + mu^2.
  const double alpha = (fn + mu_ * r) / (1.0 + mu_ * mu_);
  return alpha * (nhat + mu_ * f_t / r);
}

void FrictionCone::LinearizedEdges(const Eigen::Vector3d& nhat,
                                   Eigen::Ref<Eigen::Matrix3Xd> edges) const {
  const int m = static_cast<int>(edges.cols());
  const TangentBasis basis = ComputeTangentBasis(nhat);
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  for (int j = 0; j < m; ++j) {
    const double a = kTwoPi * j / m;
    edges.col(j) = nhat + mu_ * (std::cos(a) * basis.t1 + std::sin(a) * basis.t2);
  }
}

}  // namespace trigrasp::quality
