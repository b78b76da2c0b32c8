#include "opt/margin_nlp.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "opt/internal/margin_core.h"

namespace trigrasp::opt {
namespace internal {

MarginCore::MarginCore(MarginProblem* problem, const MarginSettings& settings)
    : problem_(problem), settings_(settings) {
  if (problem == nullptr) throw std::invalid_argument("MarginCore: problem is null");
  nz_ = problem->num_params();
  nc_ = problem->num_contacts();
  ng_ = problem->num_constraints();
  m_ = settings.wrench.cone_edges;
  if (nz_ < 0 || nc_ <= 0 || ng_ < 0 || m_ < 1) {
    throw std::invalid_argument("MarginCore: problem sizes (num_params, num_contacts, cone_edges)");
  }
  nw_ = nc_ * m_;
  gauge_ = settings.formulation == MarginFormulation::kGauge;
  envelope_ = settings.formulation == MarginFormulation::kEnvelope;
  if (envelope_) {
    workspace_ = std::make_unique<quality::RayShootingWorkspace>(std::max(nc_, 2), std::max(m_, 3));
    qcontacts_.resize(nc_);
    dJn_dz_.setZero(nz_);
  }
  coef_.setZero(nw_);
  x_cache_.assign(num_variables(), 0.0);
  contacts_.resize(nc_);
  for (ContactJet& c : contacts_) {
    c.dp_dz.setZero(3, nz_);
    c.dn_dz.setZero(3, nz_);
  }
  jets_.resize(m_);
  w_.setZero(6, nw_);
  dw_dz_.assign(nw_, Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nz_));
  dP_dz_.setZero(6, nz_);
  z_.setZero(nz_);
  lambda_.setZero(nw_);
  g_.setZero(ng_);
  dg_dz_.setZero(ng_, nz_);
}

bool MarginCore::Update(const double* x) {
  const int n = num_variables();
  if (cache_valid_ && std::memcmp(x, x_cache_.data(), sizeof(double) * n) == 0) return cache_ok_;
  std::copy(x, x + n, x_cache_.begin());
  cache_valid_ = true;
  z_ = Eigen::Map<const Eigen::VectorXd>(x, nz_);
  cache_ok_ = problem_->Evaluate(z_, &contacts_, &g_, &dg_dz_);
  if (!cache_ok_) return false;
  if (envelope_) return UpdateEnvelope();
  lambda_ = Eigen::Map<const Eigen::VectorXd>(x + nz_, nw_);
  t_ = gauge_ ? 0.0 : x[nz_ + nw_];
  dP_dz_.setZero();
  for (int c = 0; c < nc_; ++c) {
    const ContactJet& cj = contacts_[c];
    ContactWrenchJets(cj.p_OC, cj.nhat_OC, settings_.wrench, &jets_);
    for (int j = 0; j < m_; ++j) {
      const int k = c * m_ + j;
      w_.col(k) = jets_[j].w;
      dw_dz_[k].noalias() = jets_[j].dw_dp * cj.dp_dz;
      dw_dz_[k].noalias() += jets_[j].dw_dn * cj.dn_dz;
      dP_dz_ += dw_dz_[k];
    }
  }
  dP_dz_ /= nw_;
  // The ray rows are Σ_k c_k w_k = 0 with
  //   ray parameter: c_k = λ_k − (1 − t)/N   (Σ λ_k w_k = P + t (O − P)),
  //   gauge:         c_k = μ_k + (1 − Σμ)/N  (Σ μ_k (w_k − P) = O − P).
  const double base = gauge_ ? (1.0 - lambda_.sum()) / nw_ : -(1.0 - t_) / nw_;
  coef_ = lambda_.array() + base;
  return true;
}

bool MarginCore::UpdateEnvelope() {
  quality::QualityOptions q;
  q.friction = settings_.wrench.friction;
  q.cone_edges = m_;
  quality::WrenchFrame frame;
  frame.center = settings_.wrench.center;
  frame.torque_scale = settings_.wrench.torque_scale;
  for (int c = 0; c < nc_; ++c) qcontacts_[c] = {contacts_[c].p_OC, contacts_[c].nhat_OC};
  shot_ = quality::RayShoot(qcontacts_.data(), nc_, q, frame, workspace_.get(), true);
  dJn_dz_.setZero();
  for (int c = 0; c < nc_; ++c) {
    const Eigen::Matrix<double, 6, 1> gc = shot_.dJn_dcontact.col(c);
    dJn_dz_.noalias() += contacts_[c].dp_dz.transpose() * gc.head<3>();
    dJn_dz_.noalias() += contacts_[c].dn_dz.transpose() * gc.tail<3>();
  }
  cache_ok_ = std::isfinite(shot_.J_normalized);
  return cache_ok_;
}

double MarginCore::Objective() const {
  if (envelope_) return -shot_.J_normalized;
  if (gauge_) return lambda_.sum();  // φ = Σ μ = d/s = 1/t
  return settings_.log_objective ? -std::log(std::max(t_, 1e-300)) : -t_;
}

double MarginCore::margin_t() const {
  if (envelope_) return shot_.t;
  if (!gauge_) return t_;
  const double phi = lambda_.sum();
  return phi > 0 ? 1.0 / phi : std::numeric_limits<double>::infinity();
}

void MarginCore::ObjectiveGradient(double* grad) const {
  const int n = num_variables();
  std::fill(grad, grad + n, 0.0);
  if (envelope_) {
    for (int j = 0; j < nz_; ++j) grad[j] = -dJn_dz_[j];
  } else if (gauge_) {
    for (int k = 0; k < nw_; ++k) grad[nz_ + k] = 1.0;
  } else {
    grad[n - 1] = settings_.log_objective ? -1.0 / t_ : -1.0;
  }
}

void MarginCore::Constraints(double* g) const {
  if (envelope_) {
    for (int i = 0; i < ng_; ++i) g[i] = g_[i];
    return;
  }
  Eigen::Matrix<double, 6, 1> ray = w_ * coef_;
  for (int i = 0; i < 6; ++i) g[i] = ray[i];
  int r = 6;
  if (!gauge_) g[r++] = lambda_.sum();
  for (int i = 0; i < ng_; ++i) g[r + i] = g_[i];
}

void MarginCore::JacobianStructure(int* rows, int* cols) const {
  int e = 0;
  const int n = num_variables();
  if (envelope_) {
    for (int i = 0; i < ng_; ++i) {
      for (int j = 0; j < nz_; ++j, ++e) {
        rows[e] = i;
        cols[e] = j;
      }
    }
    return;
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < n; ++j, ++e) {
      rows[e] = i;
      cols[e] = j;
    }
  }
  int r = 6;
  if (!gauge_) {
    for (int k = 0; k < nw_; ++k, ++e) {
      rows[e] = r;
      cols[e] = nz_ + k;
    }
    ++r;
  }
  for (int i = 0; i < ng_; ++i) {
    for (int j = 0; j < nz_; ++j, ++e) {
      rows[e] = r + i;
      cols[e] = j;
    }
  }
}

void MarginCore::JacobianValues(double* values) const {
  if (envelope_) {
    int e = 0;
    for (int i = 0; i < ng_; ++i) {
      for (int j = 0; j < nz_; ++j, ++e) values[e] = dg_dz_(i, j);
    }
    return;
  }
  Eigen::Matrix<double, 6, Eigen::Dynamic> d_dz =
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nz_);
  for (int k = 0; k < nw_; ++k) d_dz += coef_[k] * dw_dz_[k];
  const Eigen::Matrix<double, 6, 1> P = w_.rowwise().mean();
  const int n = num_variables();
  int e = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < nz_; ++j) values[e + j] = d_dz(i, j);
    for (int k = 0; k < nw_; ++k) values[e + nz_ + k] = gauge_ ? w_(i, k) - P[i] : w_(i, k);
    if (!gauge_) values[e + nz_ + nw_] = P[i];  // d/dt of (t/N) Σ w_k
    e += n;
  }
  if (!gauge_) {
    for (int k = 0; k < nw_; ++k, ++e) values[e] = 1.0;
  }
  for (int i = 0; i < ng_; ++i) {
    for (int j = 0; j < nz_; ++j, ++e) values[e] = dg_dz_(i, j);
  }
}

void MarginCore::HessianStructure(int* rows, int* cols) const {
  int e = 0;
  for (int j = 0; j < nz_; ++j, ++e) {
    rows[e] = j;
    cols[e] = j;
  }
  if (envelope_) return;
  for (int k = 0; k < nw_; ++k) {
    for (int j = 0; j < nz_; ++j, ++e) {
      rows[e] = nz_ + k;
      cols[e] = j;
    }
  }
  if (!gauge_) {
    for (int j = 0; j < nz_; ++j, ++e) {
      rows[e] = nz_ + nw_;
      cols[e] = j;
    }
    rows[e] = cols[e] = nz_ + nw_;
  } else {
    for (int k = 0; k < nw_; ++k, ++e) rows[e] = cols[e] = nz_ + k;
  }
}

void MarginCore::HessianValues(double sigma, const double* y, double* values) const {
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> y_ray(y);
  int e = 0;
  for (int j = 0; j < nz_; ++j, ++e) values[e] = settings_.proximal_weight;
  if (envelope_) return;  // the LP's curvature is not formed
  // ray parameter: ∂²(yᵀG)/∂λ_k∂z = yᵀ ∂w_k/∂z, ∂²(yᵀG)/∂t∂z = yᵀ ∂P/∂z;
  // gauge:         ∂²(yᵀG)/∂μ_k∂z = yᵀ (∂w_k/∂z − ∂P/∂z).
  const Eigen::RowVectorXd row_t = y_ray.transpose() * dP_dz_;
  for (int k = 0; k < nw_; ++k) {
    Eigen::RowVectorXd row = y_ray.transpose() * dw_dz_[k];
    if (gauge_) row -= row_t;
    for (int j = 0; j < nz_; ++j, ++e) values[e] = row[j];
  }
  if (!gauge_) {
    for (int j = 0; j < nz_; ++j, ++e) values[e] = row_t[j];
    values[e] = settings_.log_objective ? sigma / (t_ * t_) : 0.0;
  } else {
    for (int k = 0; k < nw_; ++k, ++e) values[e] = settings_.proximal_weight_mu;
  }
}

}  // namespace internal

bool EvaluateMarginNlp(MarginProblem* problem, const MarginSettings& settings,
                       const Eigen::VectorXd& x, MarginEvaluation* out) {
  internal::MarginCore core(problem, settings);
  if (x.size() != core.num_variables()) {
    throw std::invalid_argument("EvaluateMarginNlp: x has the wrong size");
  }
  if (!core.Update(x.data())) return false;
  out->constraints.resize(core.num_constraints());
  core.Constraints(out->constraints.data());
  std::vector<int> rows(core.jacobian_nonzeros()), cols(core.jacobian_nonzeros());
  std::vector<double> values(core.jacobian_nonzeros());
  core.JacobianStructure(rows.data(), cols.data());
  core.JacobianValues(values.data());
  out->jacobian.setZero(core.num_constraints(), core.num_variables());
  for (size_t e = 0; e < values.size(); ++e) out->jacobian(rows[e], cols[e]) += values[e];
  out->objective = core.Objective();
  out->objective_gradient.resize(core.num_variables());
  core.ObjectiveGradient(out->objective_gradient.data());
  return true;
}

}  // namespace trigrasp::opt
