#include "opt/internal/nnls.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace trigrasp::opt::internal {

double SolveNnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd* x_out,
                 int max_iterations) {
  const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(n, false);
  const double tol = 1e-12 * std::max(1.0, A.cwiseAbs().maxCoeff()) * std::max(1.0, b.norm());
  Eigen::VectorXd w = A.transpose() * (b - A * x);
  std::vector<int> idx;
  Eigen::VectorXd s(n);
  for (int outer = 0; outer < max_iterations; ++outer) {
    int j = -1;
    double best = tol;
    for (int i = 0; i < n; ++i) {
      if (!passive[i] && w[i] > best) {
        best = w[i];
        j = i;
      }
    }
    if (j < 0) break;
    passive[j] = true;
    for (int inner = 0; inner < max_iterations; ++inner) {
      idx.clear();
      for (int i = 0; i < n; ++i) {
        if (passive[i]) idx.push_back(i);
      }
      Eigen::MatrixXd Ap(m, static_cast<int>(idx.size()));
      for (size_t k = 0; k < idx.size(); ++k) Ap.col(k) = A.col(idx[k]);
      const Eigen::VectorXd sp = Ap.colPivHouseholderQr().solve(b);
      s.setZero();
      for (size_t k = 0; k < idx.size(); ++k) s[idx[k]] = sp[k];
      double alpha = std::numeric_limits<double>::infinity();
      for (int i : idx) {
        if (s[i] <= 0) alpha = std::min(alpha, x[i] / (x[i] - s[i]));
      }
      if (!std::isfinite(alpha)) break;  // every passive entry positive
      x += alpha * (s - x);
      for (int i : idx) {
        if (x[i] <= 1e-15) {
          passive[i] = false;
          x[i] = 0;
        }
      }
    }
    x = s;
    w = A.transpose() * (b - A * x);
  }
  *x_out = x;
  return (A * x - b).norm();
}

double RayShootingByNnls(const Eigen::Matrix<double, 6, Eigen::Dynamic>& W, double t_max,
                         Eigen::VectorXd* lambda, int bisection_steps) {
  const int n = static_cast<int>(W.cols());
  const Eigen::Matrix<double, 6, 1> P = W.rowwise().mean();
  // Rows: Σ λ_k w_k = (1 − t) P and (scaled) Σ λ_k = 1.
  const double scale = std::max(1e-9, W.cwiseAbs().maxCoeff());
  Eigen::MatrixXd A(7, n);
  A.topRows<6>() = W;
  A.row(6).setConstant(scale);
  Eigen::VectorXd b(7), x;
  const double tol = 1e-9 * scale;
  auto feasible = [&](double t, Eigen::VectorXd* out) {
    b.head<6>() = (1.0 - t) * P;
    b[6] = scale;
    return SolveNnls(A, b, out) <= tol;
  };
  lambda->setConstant(n, 1.0 / n);
  double lo = 0, hi = t_max;
  Eigen::VectorXd best = *lambda;
  if (feasible(hi, &x)) {
    *lambda = x;
    return hi;
  }
  for (int it = 0; it < bisection_steps; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (feasible(mid, &x)) {
      lo = mid;
      best = x;
    } else {
      hi = mid;
    }
  }
  *lambda = best;
  return lo;
}

}  // namespace trigrasp::opt::internal
