#include "opt/ipopt_backend.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "opt/internal/margin_core.h"
#include "opt/internal/nnls.h"

namespace trigrasp::opt {
namespace {

using Ipopt::Index;
using Ipopt::Number;

std::string StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown";
}

// The TNLP adapter around MarginCore: x = (z, λ, t), minimise −t.
class MarginTnlp : public Ipopt::TNLP {
 public:
  MarginTnlp(MarginProblem* problem, const MarginSettings& settings, const Eigen::VectorXd& z0,
             MarginSolution* out)
      : core_(problem, settings), settings_(settings), z0_(z0), out_(out) {
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(settings.time_limit_s));
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = core_.num_variables();
    m = core_.num_constraints();
    nnz_jac_g = core_.jacobian_nonzeros();
    nnz_h_lag = core_.hessian_nonzeros();
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const int nz = core_.num_params(), nw = core_.num_wrenches();
    Eigen::VectorXd zl(nz), zu(nz);
    core_.problem()->GetBounds(&zl, &zu);
    for (int j = 0; j < nz; ++j) {
      x_l[j] = zl[j];
      x_u[j] = zu[j];
    }
    const bool gauge = core_.gauge();
    for (int k = 0; k < nw; ++k) {
      x_l[nz + k] = 0.0;
      x_u[nz + k] = gauge ? 1e19 : 1.0;
    }
    const bool ray_parameter = !gauge && !core_.envelope();
    if (ray_parameter) {
      x_l[n - 1] = settings_.t_min;
      x_u[n - 1] = settings_.t_max;
    }
    const int r0 = core_.first_problem_row();
    for (int i = 0; i < r0; ++i) g_l[i] = g_u[i] = 0.0;
    if (ray_parameter) g_l[6] = g_u[6] = 1.0;
    const int ng = m - r0;
    Eigen::VectorXd gl(ng), gu(ng);
    core_.problem()->GetConstraintBounds(&gl, &gu);
    for (int i = 0; i < ng; ++i) {
      g_l[r0 + i] = gl[i];
      g_u[r0 + i] = gu[i];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool /*init_z*/, Number* /*z_L*/,
                          Number* /*z_U*/, Index /*m*/, bool /*init_lambda*/,
                          Number* /*lambda*/) override {
    if (!init_x) return false;
    const int nz = core_.num_params(), nw = core_.num_wrenches();
    for (int j = 0; j < nz; ++j) x[j] = z0_[j];
    if (core_.envelope()) return true;
    for (int k = 0; k < nw; ++k) x[nz + k] = 1.0 / nw;
    if (core_.gauge()) {
      // Any μ ≥ 0 with Σ μ_k (w_k − P) = −P (NNLS), shifted by ε·1 into the interior.
      if (settings_.warm_start_lp && core_.Update(x)) {
        const Eigen::Matrix<double, 6, Eigen::Dynamic>& W = core_.wrenches();
        const Eigen::Matrix<double, 6, 1> P = W.rowwise().mean();
        Eigen::VectorXd mu;
        internal::SolveNnls(Eigen::MatrixXd(W.colwise() - P), Eigen::VectorXd(-P), &mu);
        const double eps = std::max(1e-4, 0.05 * mu.sum()) / nw;
        for (int k = 0; k < nw; ++k) x[nz + k] = mu[k] + eps;
      }
      return true;
    }
    x[n - 1] = settings_.t_min;
    if (settings_.warm_start_lp && core_.Update(x)) {
      Eigen::VectorXd lambda;
      const double t0 = internal::RayShootingByNnls(core_.wrenches(), settings_.t_max, &lambda);
      if (0.9 * t0 > settings_.t_min) {
        for (int k = 0; k < nw; ++k) x[nz + k] = 0.9 * lambda[k] + 0.1 / nw;
        x[n - 1] = 0.9 * t0;
      }
    }
    return true;
  }

  bool eval_f(Index /*n*/, const Number* x, bool /*new_x*/, Number& obj_value) override {
    if (!core_.Update(x)) return false;
    obj_value = core_.Objective();
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool /*new_x*/, Number* grad_f) override {
    if (!core_.Update(x)) return false;
    (void)n;
    core_.ObjectiveGradient(grad_f);
    return true;
  }

  bool eval_g(Index n, const Number* x, bool /*new_x*/, Index m, Number* g) override {
    if (!core_.Update(x)) return false;
    core_.Constraints(g);
    TrackFeasible(n, x, m, g);
    return true;
  }

  bool eval_jac_g(Index /*n*/, const Number* x, bool /*new_x*/, Index /*m*/, Index /*nele*/,
                  Index* iRow, Index* jCol, Number* values) override {
    if (values == nullptr) {
      core_.JacobianStructure(iRow, jCol);
      return true;
    }
    if (!core_.Update(x)) return false;
    core_.JacobianValues(values);
    return true;
  }

  bool eval_h(Index /*n*/, const Number* x, bool /*new_x*/, Number obj_factor, Index /*m*/,
              const Number* lambda, bool /*new_lambda*/, Index /*nele*/, Index* iRow, Index* jCol,
              Number* values) override {
    if (values == nullptr) {
      core_.HessianStructure(iRow, jCol);
      return true;
    }
    if (!core_.Update(x)) return false;
    core_.HessianValues(obj_factor, lambda, values);
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode /*mode*/, Index /*iter*/, Number /*obj*/,
                             Number /*inf_pr*/, Number /*inf_du*/, Number /*mu*/, Number /*d_norm*/,
                             Number /*regularization_size*/, Number /*alpha_du*/,
                             Number /*alpha_pr*/, Index /*ls_trials*/,
                             const Ipopt::IpoptData* /*ip_data*/,
                             Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    if (settings_.stop && settings_.stop()) return false;
    return std::chrono::steady_clock::now() < deadline_;
  }

  // Keeps the feasible point with the lowest objective among those evaluated.
  void TrackFeasible(Index n, const Number* x, Index m, const Number* g) {
    if (static_cast<Index>(g_lower_.size()) != m) {
      g_lower_.resize(m);
      g_upper_.resize(m);
      std::vector<Number> xl(n), xu(n);
      get_bounds_info(n, xl.data(), xu.data(), m, g_lower_.data(), g_upper_.data());
    }
    double viol = 0;
    for (Index i = 0; i < m; ++i) viol = std::max({viol, g_lower_[i] - g[i], g[i] - g_upper_[i]});
    if (viol > settings_.feasibility_tolerance) return;
    const double f = core_.Objective();
    if (out_->best_feasible_z.size() > 0 && !(f < out_->best_feasible_objective)) return;
    out_->best_feasible_z = Eigen::Map<const Eigen::VectorXd>(x, core_.num_params());
    out_->best_feasible_objective = f;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Index /*n*/, const Number* x,
                         const Number* /*z_L*/, const Number* /*z_U*/, Index m, const Number* g,
                         const Number* /*lambda*/, Number /*obj_value*/,
                         const Ipopt::IpoptData* /*ip_data*/,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    const int nz = core_.num_params(), nw = core_.num_wrenches();
    out_->z = Eigen::Map<const Eigen::VectorXd>(x, nz);
    out_->lambda = Eigen::Map<const Eigen::VectorXd>(x + nz, nw);
    core_.Update(x);
    out_->t = core_.margin_t();
    const int r0 = core_.first_problem_row();
    const int ng = m - r0;
    Eigen::VectorXd gl(ng), gu(ng);
    core_.problem()->GetConstraintBounds(&gl, &gu);
    double viol = 0;
    for (int i = 0; i < ng; ++i) {
      viol = std::max({viol, gl[i] - g[r0 + i], g[r0 + i] - gu[i]});
    }
    out_->max_constraint_violation = viol;
    out_->solved = true;
  }

 private:
  internal::MarginCore core_;
  MarginSettings settings_;
  Eigen::VectorXd z0_;
  MarginSolution* out_;
  std::chrono::steady_clock::time_point deadline_;
  std::vector<Number> g_lower_, g_upper_;
};

// MUMPS (sequential) keeps Fortran SAVE state and is not re-entrant: one solve at a time.
std::mutex& MumpsMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

bool IpoptBackend::is_available() { return true; }

namespace {

// Runs one TNLP with the project's Ipopt settings; fills out->details.
void RunIpopt(const Ipopt::SmartPtr<Ipopt::TNLP>& tnlp, const MarginSettings& settings,
              MarginSolution* out) {
  // MUMPS is not re-entrant in any phase, its instance's teardown included: the lock is taken
  // before the application exists and released after it is destroyed.
  std::lock_guard<std::mutex> lock(MumpsMutex());
  try {
    // No console journal unless debugging: the library never prints.
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
        new Ipopt::IpoptApplication(settings.print_level > 0, false);
    Ipopt::SmartPtr<Ipopt::OptionsList> opts = app->Options();
    opts->SetIntegerValue("print_level", settings.print_level);
    opts->SetStringValue("sb", "yes");
    opts->SetIntegerValue("max_iter", settings.max_iterations);
    opts->SetNumericValue("tol", settings.tolerance);
    opts->SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
    // Stop at an acceptable point early: the acceptance check, not Ipopt's KKT error, decides.
    opts->SetNumericValue("acceptable_tol", settings.acceptable_tolerance);
    opts->SetIntegerValue("acceptable_iter", settings.acceptable_iterations);
    opts->SetNumericValue("acceptable_constr_viol_tol", 1e-5);
    opts->SetNumericValue("mu_init", settings.mu_init);
    opts->SetNumericValue("mu_max", settings.mu_max);
    switch (settings.mu_strategy) {
      case MarginMuStrategy::kAdaptive:
        opts->SetStringValue("mu_strategy", "adaptive");
        break;
      case MarginMuStrategy::kAdaptiveProbing:
        opts->SetStringValue("mu_strategy", "adaptive");
        opts->SetStringValue("mu_oracle", "probing");
        break;
      case MarginMuStrategy::kAdaptiveLoqo:
        opts->SetStringValue("mu_strategy", "adaptive");
        opts->SetStringValue("mu_oracle", "loqo");
        break;
      case MarginMuStrategy::kMonotone:
        opts->SetStringValue("mu_strategy", "monotone");
        break;
    }
    opts->SetNumericValue("bound_push", 1e-6);
    opts->SetNumericValue("bound_frac", 1e-6);
    opts->SetStringValue("hessian_approximation", settings.hessian == MarginHessian::kGaussNewton
                                                      ? "exact"
                                                      : "limited-memory");
    // A name that never exists, so an ipopt.opt in the working directory cannot interfere.
    const std::string no_file = "trigrasp-no-ipopt-options-file.opt.none";
    Ipopt::ApplicationReturnStatus status = app->Initialize(no_file);
    if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(tnlp);
    out->details.application_status = static_cast<int>(status);
    out->details.status_name = StatusName(status);
    if (Ipopt::IsValid(app->Statistics())) {
      out->details.iterations = app->Statistics()->IterationCount();
    }
  } catch (const std::exception& e) {
    out->solved = false;
    out->details.status_name = "NonIpopt_Exception_Thrown";
    out->details.application_status = static_cast<int>(Ipopt::NonIpopt_Exception_Thrown);
    out->details.message = e.what();
  } catch (const Ipopt::IpoptException& e) {
    out->solved = false;
    out->details.status_name = "Unrecoverable_Exception";
    out->details.application_status = static_cast<int>(Ipopt::Unrecoverable_Exception);
    out->details.message = e.Message();
  }
}

void CheckStart(MarginProblem* problem, const Eigen::VectorXd& z0, const char* who) {
  if (problem == nullptr) throw std::invalid_argument(std::string(who) + ": problem is null");
  if (z0.size() != problem->num_params()) {
    throw std::invalid_argument(std::string(who) + ": z0 has size " + std::to_string(z0.size()) +
                                ", expected num_params " + std::to_string(problem->num_params()));
  }
}

}  // namespace

MarginSolution IpoptBackend::Solve(MarginProblem* problem, const MarginSettings& settings,
                                   const Eigen::VectorXd& z0) {
  CheckStart(problem, z0, "IpoptBackend::Solve");
  MarginSolution out;
  out.z = z0;
  RunIpopt(new MarginTnlp(problem, settings, z0, &out), settings, &out);
  return out;
}

}  // namespace trigrasp::opt
