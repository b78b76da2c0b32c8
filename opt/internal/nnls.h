#pragma once
// Lawson–Hanson non-negative least squares, and the ray-shooting warm start built on it.

#include <Eigen/Core>

namespace trigrasp::opt::internal {

/// min |A x − b| subject to x ≥ 0 (Lawson & Hanson 1974, active set). Returns the residual norm.
/// Sizes: A is m × n, b has m rows; x is resized to n.
double SolveNnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, Eigen::VectorXd* x,
                 int max_iterations = 200);

/// Largest t in [0, t_max] (to `relative_tolerance`) for which (1 − t) P lies in conv{w_k}
/// (P the mean of the columns of W, 6 × N), with its convex weights λ: the ray-shooting LP of
/// contract §3 solved by bisection on NNLS feasibility. Used to warm-start the margin NLP.
/// Returns the t found (0 when only t = 0 is feasible, i.e. λ uniform).
double RayShootingByNnls(const Eigen::Matrix<double, 6, Eigen::Dynamic>& W, double t_max,
                         Eigen::VectorXd* lambda, int bisection_steps = 30);

}  // namespace trigrasp::opt::internal
