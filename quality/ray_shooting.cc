#include "quality/ray_shooting.h"

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "quality/friction_cone.h"
#include "quality/grasp_wrench_space.h"
#include "quality/internal/wrenches.h"
#include "quality/wrench_map.h"

namespace trigrasp::quality {

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

constexpr int kRows = 6;                 // equality constraints of the LP
constexpr double kRankTol = 1e-9;        // contract §3: singular values < 1e-9 x largest are zero
constexpr double kZeroDistance = 1e-12;  // contract §3: d <= 1e-12 means P = O
// Simplex tolerances. Wrenches have entries O(1) (normal force 1, torques divided by rho) and the
// right-hand side is a unit vector, so absolute tolerances are meaningful.
constexpr double kCostTol = 1e-12;          // a reduced cost below -kCostTol improves the objective
constexpr double kPivotTol = 1e-11;         // smallest pivot element accepted in the ratio test
constexpr int kDegenerateBeforeBland = 12;  // consecutive degenerate pivots before Bland's rule

}  // namespace

struct RayShootingWorkspace::Impl {
  int max_contacts;
  int max_cone_edges;
  int max_wrenches;
  int n_wrenches = 0;
  Eigen::Matrix<double, 6, Eigen::Dynamic> w;  // wrench points, 6 x max_wrenches
  Eigen::Matrix<double, 6, Eigen::Dynamic> v;  // w - P
  Eigen::MatrixXd qr;                          // (max_wrenches) x 6, v' for the rank QR
  Eigen::VectorXd qr_work;
  Eigen::VectorXd cos_table, sin_table;  // cone-edge angles for table_edges edges
  int table_edges = -1;
  RowMatrixXd tableau;  // 8 x (max_wrenches + 1): 6 rows, phase-2 costs, phase-1 costs
  int basis[kRows];

  Impl(int contacts, int edges)
      : max_contacts(contacts),
        max_cone_edges(edges),
        max_wrenches(contacts * 2 * edges),
        w(6, max_wrenches),
        v(6, max_wrenches),
        qr(std::max(max_wrenches, 6), 6),
        qr_work(8),
        cos_table(edges),
        sin_table(edges),
        tableau(kRows + 2, max_wrenches + 1) {}

  int AffineRankOfV(int n);
  // Solves min 1'mu s.t. V mu = u, mu >= 0. Returns false on iteration limit.
  bool Simplex(int n, const Vector6d& u, int* iterations);
  void Pivot(int rows, int width, int row, int col);
};

int RayShootingWorkspace::Impl::AffineRankOfV(int n) {
  // Householder QR of v' (rows zero-padded to at least 6), then the singular values of R, which
  // equal those of v. In place in preallocated storage: no allocation. Called only when the LP
  // basis does not certify full rank (see SolveFromWrenches).
  const int rows = std::max(n, 6);
  qr.topRows(rows).setZero();
  qr.topRows(n) = v.leftCols(n).transpose();
  for (int k = 0; k < 6; ++k) {
    double tau = 0.0, beta = 0.0;
    auto col = qr.col(k).segment(k, rows - k);
    col.makeHouseholderInPlace(tau, beta);
    if (k < 5) {
      qr.block(k, k + 1, rows - k, 5 - k)
          .applyHouseholderOnTheLeft(qr.col(k).segment(k + 1, rows - k - 1), tau, qr_work.data());
    }
    qr(k, k) = beta;
  }
  Matrix6d r = qr.topRows(6).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Matrix6d> svd(r);
  const Vector6d sv = svd.singularValues();
  if (!(sv[0] > 0.0)) return 0;
  int rank = 0;
  for (int i = 0; i < 6; ++i) {
    if (sv[i] >= kRankTol * sv[0]) ++rank;
  }
  return rank;
}

namespace {

// Index of the most negative entry of cost[0..n) below `threshold` (ties: the lowest index), or
// -1. Two branch-free passes: the minimum over four interleaved lanes (min instructions, no
// compare chain, no mispredicted branches), then the first index holding it.
int MostNegative(const double* cost, int n, double threshold) {
  double m[4] = {threshold, threshold, threshold, threshold};
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    for (int l = 0; l < 4; ++l) m[l] = std::min(m[l], cost[j + l]);
  }
  for (; j < n; ++j) m[0] = std::min(m[0], cost[j]);
  const double best = std::min(std::min(m[0], m[1]), std::min(m[2], m[3]));
  if (!(best < threshold)) return -1;
  for (j = 0; j < n; ++j) {
    if (cost[j] == best) return j;
  }
  return -1;
}

// Index of the first entry of cost[0..n) below `threshold` (Bland's rule), or -1.
int FirstNegative(const double* cost, int n, double threshold) {
  for (int j = 0; j < n; ++j) {
    if (cost[j] < threshold) return j;
  }
  return -1;
}

}  // namespace

void RayShootingWorkspace::Impl::Pivot(int rows, int width, int row, int col) {
  // Gauss-Jordan step on the first `rows` rows (constraints + live cost rows), raw loops over the
  // contiguous row-major tableau (columns 0..width-1).
  const int stride = static_cast<int>(tableau.cols());
  double* base = tableau.data();
  double* pr = base + row * stride;
  const double inv = 1.0 / pr[col];
  for (int j = 0; j < width; ++j) pr[j] *= inv;
  pr[col] = 1.0;
  for (int i = 0; i < rows; ++i) {
    if (i == row) continue;
    double* pi = base + i * stride;
    const double f = pi[col];
    if (f == 0.0) continue;
    for (int j = 0; j < width; ++j) pi[j] -= f * pr[j];
    pi[col] = 0.0;
  }
  basis[row] = col;
}

bool RayShootingWorkspace::Impl::Simplex(int n, const Vector6d& u, int* iterations) {
  // Tableau (row-major, stride max_wrenches + 1): rows 0..5 the constraints, row 6 the phase-2
  // reduced costs (cost 1 on every mu), row 7 the phase-1 reduced costs (cost 1 on the
  // artificials). Columns 0..n-1 hold mu, column n the right-hand side. Artificial columns are
  // not stored: an artificial that leaves the basis never re-enters, and B^-1 is not needed
  // (the final basis is re-solved from the data). basis[i] = -1 marks an artificial.
  const int rhs = n;
  const int width = n + 1;
  const int stride = static_cast<int>(tableau.cols());
  double* base = tableau.data();
  auto at = [&](int i, int j) -> double& { return base[i * stride + j]; };
  for (int i = 0; i < kRows; ++i) {
    const double sign = u[i] < 0.0 ? -1.0 : 1.0;  // b >= 0
    double* row = base + i * stride;
    for (int j = 0; j < n; ++j) row[j] = sign * v(i, j);
    row[rhs] = sign * u[i];
    basis[i] = -1;
  }
  // Costs: phase 2 d_j = 1 (artificials basic with cost 0); phase 1 d_j = -sum_i T(i, j), and the
  // objective rows hold -value in the rhs column.
  double* cost2 = base + kRows * stride;
  double* cost1 = base + (kRows + 1) * stride;
  for (int j = 0; j < width; ++j) {
    cost2[j] = j < n ? 1.0 : 0.0;
    double sum = 0.0;
    for (int i = 0; i < kRows; ++i) sum += at(i, j);
    cost1[j] = -sum;
  }

  const int max_iterations = 50 * (n + kRows);
  for (int phase = 1; phase <= 2; ++phase) {
    const double* cost = phase == 1 ? cost1 : cost2;
    const int live_rows = phase == 1 ? kRows + 2 : kRows + 1;  // phase-1 row dropped in phase 2
    int degenerate = 0;
    while (true) {
      if (phase == 1 && -cost1[rhs] <= 1e-14) break;  // feasible already
      // Entering column: most negative reduced cost (Dantzig), or the first (Bland) after a run
      // of degenerate pivots, which rules out cycling.
      const bool bland = degenerate >= kDegenerateBeforeBland;
      const int q = bland ? FirstNegative(cost, n, -kCostTol) : MostNegative(cost, n, -kCostTol);
      if (q < 0) break;  // optimal for this phase
      // Ratio test; ties broken by the larger pivot element (stability), or under Bland's rule
      // by the smaller basic index (artificials, -1, first).
      int r = -1;
      double ratio = std::numeric_limits<double>::infinity();
      for (int i = 0; i < kRows; ++i) {
        const double a = at(i, q);
        if (a <= kPivotTol) continue;
        const double ri = std::max(at(i, rhs), 0.0) / a;
        if (r < 0 || ri < ratio - 1e-15 ||
            (ri <= ratio + 1e-15 && (bland ? basis[i] < basis[r] : a > at(r, q)))) {
          r = i;
          ratio = ri;
        }
      }
      if (r < 0) {
        // Unbounded direction: impossible for phase 1 (objective >= 0) and for phase 2 (cost
        // 1'mu >= 0). Only reachable through round-off; stop with the current basis.
        return false;
      }
      degenerate = ratio <= 1e-15 ? degenerate + 1 : 0;
      Pivot(live_rows, width, r, q);
      if (++*iterations > max_iterations) return false;
    }
    if (phase == 1) {
      // Infeasible (u not in the cone of the v_k): only when the affine rank is below 6.
      if (-cost1[rhs] > 1e-9) return false;
      // Drive zero-valued artificials out of the basis (full affine rank: always possible).
      for (int i = 0; i < kRows; ++i) {
        if (basis[i] >= 0) continue;
        int q = -1;
        double best = 1e-9;
        for (int j = 0; j < n; ++j) {
          if (std::abs(at(i, j)) > best) {
            bool basic = false;
            for (int k = 0; k < kRows; ++k) basic = basic || basis[k] == j;
            if (basic) continue;
            best = std::abs(at(i, j));
            q = j;
          }
        }
        if (q < 0) return false;
        Pivot(kRows + 1, width, i, q);
        ++*iterations;
      }
    }
  }
  return true;
}

RayShootingWorkspace::RayShootingWorkspace(int max_contacts, int max_cone_edges) {
  if (max_contacts < 2 || max_contacts > kMaxContacts) {
    throw std::invalid_argument("max_contacts: " + std::to_string(max_contacts) +
                                " is not in [2, " + std::to_string(kMaxContacts) + "]");
  }
  if (max_cone_edges < 3) {
    throw std::invalid_argument("max_cone_edges: " + std::to_string(max_cone_edges) +
                                " is less than 3");
  }
  impl_ = new Impl(max_contacts, max_cone_edges);
}

RayShootingWorkspace::~RayShootingWorkspace() { delete impl_; }
RayShootingWorkspace::RayShootingWorkspace(RayShootingWorkspace&& other) noexcept
    : impl_(other.impl_) {
  other.impl_ = nullptr;
}
RayShootingWorkspace& RayShootingWorkspace::operator=(RayShootingWorkspace&& other) noexcept {
  if (this != &other) {
    delete impl_;
    impl_ = other.impl_;
    other.impl_ = nullptr;
  }
  return *this;
}
int RayShootingWorkspace::max_contacts() const { return impl_->max_contacts; }
int RayShootingWorkspace::max_cone_edges() const { return impl_->max_cone_edges; }
Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>> RayShootingWorkspace::wrenches() const {
  return impl_->w.leftCols(impl_->n_wrenches);
}

namespace {

// Adds to grad (column: [d/dp; d/dn]) the gradient of sum_j a_j' w_j over the wrenches of one
// contact, where a_j are 6-vectors (columns of `a`), following the wrench map of ContactWrenches.
void AccumulateContactGradient(const Contact& c, const QualityOptions& options,
                               const WrenchFrame& frame,
                               const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& a,
                               const double* cos_table, const double* sin_table,
                               Eigen::Ref<Vector6d> grad) {
  const Eigen::Vector3d& n = c.nhat_OC;
  const Eigen::Vector3d r = c.p_OC - frame.center;
  const double inv_rho = 1.0 / frame.torque_scale;
  Eigen::Vector3d g_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d g_n = Eigen::Vector3d::Zero();
  if (options.model == ContactModel::kFrictionless) {
    // w = [n; r x n / rho]: a'dw = a_f.dn + a_t.(dp x n + r x dn)/rho.
    const Eigen::Vector3d a_f = a.col(0).head<3>(), a_t = a.col(0).tail<3>();
    g_p = n.cross(a_t) * inv_rho;
    g_n = a_f + a_t.cross(r) * inv_rho;
    grad.head<3>() += g_p;
    grad.tail<3>() += g_n;
    return;
  }
  const TangentBasis basis = ComputeTangentBasis(n);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(basis.axis);
  const Eigen::Vector3d raw = n.cross(e);
  const double raw_norm = raw.norm();
  const int m = options.cone_edges;
  const double mu = options.friction;
  const bool soft = options.model == ContactModel::kSoftFinger;
  // Coefficients of dn, dt1, dt2 in sum_j b_j . df_j with b_j = a_f + (a_t x r) / rho.
  Eigen::Vector3d b0 = Eigen::Vector3d::Zero(), b1 = Eigen::Vector3d::Zero(),
                  b2 = Eigen::Vector3d::Zero();
  for (int j = 0; j < m; ++j) {
    const double cj = cos_table[j], sj = sin_table[j];
    const Eigen::Vector3d f = n + mu * (cj * basis.t1 + sj * basis.t2);
    const int cols = soft ? 2 : 1;
    for (int k = 0; k < cols; ++k) {
      const int col = soft ? 2 * j + k : j;
      const Eigen::Vector3d a_f = a.col(col).head<3>(), a_t = a.col(col).tail<3>();
      g_p += f.cross(a_t) * inv_rho;  // a_t.(dp x f) = dp.(f x a_t)
      const Eigen::Vector3d b = a_f + a_t.cross(r) * inv_rho;
      b0 += b;
      b1 += mu * cj * b;
      b2 += mu * sj * b;
      if (soft) {  // torque +-gamma n / rho
        const double sigma = k == 0 ? 1.0 : -1.0;
        g_n += sigma * options.torsional_friction * inv_rho * a_t;
      }
    }
  }
  // df = dn + mu (c dt1 + s dt2); dt2 = dn x t1 + n x dt1; dt1 = (I - t1 t1') (dn x e) / |n x e|.
  const Eigen::Vector3d c1 = b1 + b2.cross(n);
  const Eigen::Vector3d p1c1 = (c1 - basis.t1 * basis.t1.dot(c1)) / raw_norm;
  g_n += b0 + basis.t1.cross(b2) + e.cross(p1c1);
  grad.head<3>() += g_p;
  grad.tail<3>() += g_n;
}

}  // namespace

namespace {

// What the gradient needs from the LP solve.
struct LpSolution {
  bool basis_ok = false;
  double phi_hat = 0.0;  // phi(u_hat) = 1 / s
  Vector6d y = Vector6d::Zero();
  Vector6d mu_b = Vector6d::Zero();
};

// Ray shooting on ws.w.leftCols(nw) (already filled): P, rank, LP, s, d, J.
RayShootingResult SolveFromWrenches(RayShootingWorkspace::Impl& ws, int nw, LpSolution* lp) {
  ws.n_wrenches = nw;
  const Vector6d p = ws.w.leftCols(nw).rowwise().mean();
  ws.v.leftCols(nw) = ws.w.leftCols(nw).colwise() - p;

  RayShootingResult result;
  result.d = p.norm();
  auto rank_deficient = [&](int rank) {
    // Not force closure, s = 0, so J = J_normalized = -1 (also when d = 0, e.g. two antipodal
    // frictionless contacts, where (s - d)/d is 0/0: the contract's verdict comes first).
    RayShootingResult r;
    r.d = result.d;
    r.affine_rank = rank;
    r.iterations = result.iterations;
    r.status = RayShootingStatus::kRankDeficient;
    lp->basis_ok = false;
    return r;
  };
  if (nw < 7) return rank_deficient(ws.AffineRankOfV(nw));  // N points: affine rank <= N - 1

  // Direction u_hat of the ray P -> O (an arbitrary fixed direction when P = O exactly). The
  // gauge is positively homogeneous, so s = 1 / phi(u_hat) directly.
  const Vector6d u_hat = result.d > 0.0 ? Vector6d(-p / result.d) : Vector6d(Vector6d::Unit(0));
  const bool solved = ws.Simplex(nw, u_hat, &result.iterations);

  // The final basis B (6 columns of v) certifies the affine rank: v v' >= B B', so
  // sigma_min(v) >= sigma_min(B) >= 1 / |B^-1|_F, and sigma_max(v) <= |v|_F. When that lower
  // bound on sigma_min / sigma_max is >= 1e-6 the rank is 6 (the LU of B is then accurate to far
  // better than the factor 1000 between 1e-6 and the contract's 1e-9). Otherwise, or when the
  // simplex failed, the rank comes from the SVD.
  Matrix6d basis_matrix;
  lp->basis_ok = solved;
  for (int i = 0; i < kRows && lp->basis_ok; ++i) {
    if (ws.basis[i] < 0) {
      lp->basis_ok = false;
    } else {
      basis_matrix.col(i) = ws.v.col(ws.basis[i]);
    }
  }
  bool certified = false;
  Matrix6d b_inv;
  if (lp->basis_ok) {
    const Eigen::PartialPivLU<Matrix6d> lu(basis_matrix);
    b_inv = lu.inverse();
    const double bound = 1.0 / (b_inv.norm() * ws.v.leftCols(nw).norm());
    certified = std::isfinite(bound) && bound >= 1e-6;
  }
  if (!certified) {
    const int rank = ws.AffineRankOfV(nw);
    if (rank < 6) return rank_deficient(rank);
  }
  result.affine_rank = 6;
  result.status = solved ? RayShootingStatus::kSolved : RayShootingStatus::kIterationLimit;

  // Re-solve from the final basis with the original data (removes tableau round-off):
  // mu_B = B^-1 u_hat, y = B^-T 1.
  if (lp->basis_ok) {
    lp->mu_b = b_inv * u_hat;
    lp->y = b_inv.transpose() * Vector6d::Ones();
    lp->phi_hat = lp->mu_b.sum();
    // A numerically singular final basis (possible only for wrench sets barely above the rank
    // threshold): keep the tableau's value instead of propagating inf/NaN.
    if (!std::isfinite(lp->phi_hat) || !lp->y.allFinite() || lp->phi_hat <= 0.0) {
      lp->basis_ok = false;
      lp->y.setZero();
    }
  }
  if (!lp->basis_ok) {
    lp->phi_hat = std::max(-ws.tableau(kRows, nw), 0.0);
  }
  result.exit_facet_normal = lp->y;
  result.s = lp->phi_hat > 0.0 ? 1.0 / lp->phi_hat : std::numeric_limits<double>::infinity();
  const double d = result.d;
  const double s = result.s;
  result.force_closure = s > d;
  if (d <= kZeroDistance) {
    result.J = std::numeric_limits<double>::infinity();
    result.t = std::numeric_limits<double>::infinity();
    result.J_normalized = 1.0;
  } else {
    result.t = s / d;
    result.J = (s - d) / d;
    result.J_normalized = (s - d) / std::max(s, d);
  }
  return result;
}

void CheckFrame(const WrenchFrame& frame) {
  if (!(frame.torque_scale > 0.0) || !std::isfinite(frame.torque_scale)) {
    throw std::invalid_argument("torque_scale: " + std::to_string(frame.torque_scale) +
                                " is not a finite number > 0");
  }
  if (!frame.center.allFinite()) throw std::invalid_argument("center: not finite");
}

}  // namespace

RayShootingResult RayShootWrenches(
    const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& wrenches,
    RayShootingWorkspace* workspace) {
  if (workspace == nullptr) throw std::invalid_argument("workspace: null");
  RayShootingWorkspace::Impl& ws = *workspace->impl_;
  const int nw = static_cast<int>(wrenches.cols());
  if (nw > ws.max_wrenches) {
    throw std::invalid_argument("wrenches: " + std::to_string(nw) +
                                " columns exceed the workspace capacity " +
                                std::to_string(ws.max_wrenches));
  }
  if (nw < 2) throw std::invalid_argument("wrenches: fewer than 2 columns");
  if (!wrenches.allFinite()) throw std::invalid_argument("wrenches: not finite");
  ws.w.leftCols(nw) = wrenches;
  LpSolution lp;
  return SolveFromWrenches(ws, nw, &lp);
}

RayShootingResult RayShoot(const Contact* contacts, int n, const QualityOptions& options,
                           const WrenchFrame& frame, RayShootingWorkspace* workspace,
                           bool with_gradient) {
  if (workspace == nullptr) throw std::invalid_argument("workspace: null");
  RayShootingWorkspace::Impl& ws = *workspace->impl_;
  if (contacts == nullptr || n < 2) {
    throw std::invalid_argument("contacts: " + std::to_string(n) + " given, at least 2 are needed");
  }
  if (n > ws.max_contacts) {
    throw std::invalid_argument("contacts: " + std::to_string(n) +
                                " exceed the workspace's max_contacts " +
                                std::to_string(ws.max_contacts));
  }
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (options.model != ContactModel::kFrictionless && options.cone_edges > ws.max_cone_edges) {
    throw std::invalid_argument("cone_edges: " + std::to_string(options.cone_edges) +
                                " exceed the workspace's max_cone_edges " +
                                std::to_string(ws.max_cone_edges));
  }
  CheckFrame(frame);

  const int per = WrenchesPerContact(options);
  const int nw = per * n;
  for (int i = 0; i < n; ++i) {
    if (!contacts[i].p_OC.allFinite() || !contacts[i].nhat_OC.allFinite() ||
        contacts[i].nhat_OC.squaredNorm() == 0.0) {
      throw std::invalid_argument("contacts[" + std::to_string(i) +
                                  "]: point or normal is not finite or the normal is zero");
    }
    if (options.model != ContactModel::kFrictionless && ws.table_edges != options.cone_edges) {
      ConeAngleTable(options.cone_edges, ws.cos_table.data(), ws.sin_table.data());
      ws.table_edges = options.cone_edges;
    }
    internal::ContactWrenchesWithTable(contacts[i], options, frame, ws.cos_table.data(),
                                       ws.sin_table.data(), ws.w.middleCols(per * i, per));
  }
  LpSolution lp;
  RayShootingResult result = SolveFromWrenches(ws, nw, &lp);

  if (with_gradient) {
    result.dJn_dcontact.setZero(6, n);
    result.dphi_dcontact.setZero(6, n);
  }
  if (with_gradient && result.affine_rank == 6 && lp.basis_ok) {
    // phi(u) = d phi(u_hat) = 1/t, mu(u) = d mu(u_hat). Envelope theorem on
    // phi = min 1'mu s.t. sum_k mu_k (w_k - P) = -P, P = mean_j w_j, at the dual optimum y:
    //   dphi = y'(-dP) - sum_k mu_k y'(dw_k - dP) = sum_j [(phi - 1)/N - mu_j] y'dw_j.
    const double d = result.d;
    const double phi = d * lp.phi_hat;
    // J_normalized = 1 - phi for phi <= 1 (s >= d), 1/phi - 1 otherwise.
    const double dJn_dphi = phi <= 1.0 ? -1.0 : -1.0 / (phi * phi);
    Eigen::Matrix<double, 6, Eigen::Dynamic>& a = ws.v;  // reuse as scratch (6 x nw)
    const double common = (phi - 1.0) / nw;
    for (int k = 0; k < nw; ++k) a.col(k) = common * lp.y;
    for (int i = 0; i < kRows; ++i) a.col(ws.basis[i]) -= d * lp.mu_b[i] * lp.y;
    for (int i = 0; i < n; ++i) {
      AccumulateContactGradient(contacts[i], options, frame, a.middleCols(per * i, per),
                                ws.cos_table.data(), ws.sin_table.data(),
                                result.dphi_dcontact.col(i));
    }
    result.dJn_dcontact = dJn_dphi * result.dphi_dcontact;
  }
  return result;
}

}  // namespace trigrasp::quality
