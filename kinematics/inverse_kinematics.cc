#include "kinematics/inverse_kinematics.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "kinematics/forward_kinematics.h"

namespace trigrasp::kinematics {

namespace {

constexpr int kMaxVars = 6 + kMaxDofs;
constexpr int kMaxResiduals = 6 * kMaxIkTargets;
using JMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxResiduals, kMaxVars>;
using HMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxVars, kMaxVars>;
using XVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxVars, 1>;
using RVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxResiduals, 1>;

/// Fixed-capacity LM state (no heap).
struct Workspace {
  JMatrix J[2];  // current / trial, swapped by index on acceptance
  RVector r[2];
  HMatrix H, A;   // J^T J at the current point (kept while steps are rejected), damped system
  XVector g0, g;  // J^T r at the current point, and with the active set removed
  XVector dx;
  Eigen::LDLT<HMatrix> ldlt;
  PadInObject pad;
};

/// Residual (and, if J != nullptr, its Jacobian) of every target for the FK in `data` (with pad
/// Jacobians when J != nullptr, poses suffice otherwise). Returns the largest point residual;
/// *max_normal_rad gets the largest normal angle error.
double Evaluate(const HandModel& model, const HandData& data, const Eigen::Isometry3d& X_OH,
                const std::vector<IkTarget>& targets, const IkOptions& options, PadInObject* pad,
                RVector* r, JMatrix* J, double* max_normal_rad) {
  const int nd = model.num_dofs();
  double max_point = 0, max_normal = 0;
  int row = 0;
  for (const IkTarget& t : targets) {
    if (J) {
      PadInObjectFrame(model, data, X_OH, t.pad, pad);
    } else {
      // The same expressions as PadInObjectFrame, without its Jacobians.
      const PadKinematics& k = data.pads[static_cast<int>(t.pad)];
      pad->p_OP = X_OH * k.p_HP;
      pad->nhat_OP = X_OH.linear() * k.nhat_HP;
    }
    r->segment<3>(row) = pad->p_OP - t.p_O;
    max_point = std::max(max_point, r->segment<3>(row).norm());
    if (J) {
      J->block(row, 0, 3, 6) = pad->Jp_wrist;
      J->block(row, 6, 3, nd) = pad->Jp_q;
    }
    row += 3;
    if (t.n_O) {
      const double w = options.normal_weight_m;
      r->segment<3>(row) = w * (pad->nhat_OP - *t.n_O);
      const double c = std::clamp(pad->nhat_OP.dot(*t.n_O), -1.0, 1.0);
      max_normal = std::max(max_normal, std::acos(c));
      if (J) {
        J->block(row, 0, 3, 6) = w * pad->Jn_wrist;
        J->block(row, 6, 3, nd) = w * pad->Jn_q;
      }
      row += 3;
    }
  }
  *max_normal_rad = max_normal;
  return max_point;
}

struct StartResult {
  Eigen::Isometry3d X_OH;
  DofVector q;
  double max_point = std::numeric_limits<double>::infinity();
  double max_normal = 0;
  double cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
};

StartResult SolveFrom(const HandModel& model, const std::vector<IkTarget>& targets,
                      const Eigen::Isometry3d& X_init, const DofVector& q_init,
                      const IkOptions& options, int num_residuals, HandData* data, Workspace* ws) {
  const int nd = model.num_dofs();
  const int n = 6 + nd;
  const Eigen::VectorXd& lo = model.q_lower();
  const Eigen::VectorXd& hi = model.q_upper();
  StartResult s;
  s.X_OH = X_init;
  s.q = q_init;
  for (int i = 0; i < nd; ++i) s.q[i] = std::clamp(s.q[i], lo[i], hi[i]);

  int c = 0;  // index of the current point's J and r
  for (int k = 0; k < 2; ++k) {
    ws->J[k].setZero(num_residuals, n);
    ws->r[k].setZero(num_residuals);
  }
  ForwardKinematics(model, s.q, data);
  s.max_point = Evaluate(model, *data, s.X_OH, targets, options, &ws->pad, &ws->r[c], &ws->J[c],
                         &s.max_normal);
  s.cost = 0.5 * ws->r[c].squaredNorm();
  double lambda = -1;
  DofVector q_trial(nd);
  bool moved = true;  // the current point changed: J^T J and J^T r need recomputing
  std::array<double, kIkStallWindow> cost_before{};  // before each of the last taken steps, cyclic
  int taken = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (s.max_point <= options.tolerance_m &&
        s.max_normal * options.normal_weight_m <= options.tolerance_m) {
      break;
    }
    ++s.iterations;
    if (moved) {
      ws->H.noalias() = ws->J[c].transpose() * ws->J[c];
      ws->g0.noalias() = ws->J[c].transpose() * ws->r[c];
      moved = false;
    }
    ws->g = ws->g0;
    const double mean_diag = ws->H.diagonal().mean();
    if (!(mean_diag > 0)) break;  // no target depends on any variable
    if (lambda < 0) lambda = options.initial_damping;
    // Marquardt scaling, floored so variables no target depends on stay well posed.
    ws->A = ws->H;
    for (int i = 0; i < n; ++i) {
      ws->A(i, i) += lambda * std::max(ws->H(i, i), 1e-6 * mean_diag);
    }
    // Active set: joints at a limit whose descent direction points outside stay there; the wrist
    // is held fixed when not solved for.
    for (int i = 0; i < n; ++i) {
      bool fixed = i < 6 && !options.solve_wrist;
      if (i >= 6) {
        const int d = i - 6;
        fixed = (s.q[d] <= lo[d] && ws->g[i] > 0) || (s.q[d] >= hi[d] && ws->g[i] < 0) ||
                lo[d] == hi[d];
      }
      if (fixed) {
        ws->A.row(i).setZero();
        ws->A.col(i).setZero();
        ws->A(i, i) = 1;
        ws->g[i] = 0;
      }
    }
    ws->ldlt.compute(ws->A);
    ws->dx = ws->ldlt.solve(-ws->g);
    if (!ws->dx.allFinite()) break;
    // Trial step.
    const Eigen::Isometry3d X_trial = ApplyWristTwist(s.X_OH, ws->dx.head<6>().eval());
    for (int d = 0; d < nd; ++d) q_trial[d] = std::clamp(s.q[d] + ws->dx[6 + d], lo[d], hi[d]);
    // The trial's residual needs poses only; its Jacobian is computed once the step is taken.
    ForwardKinematics(model, q_trial, data, FkLevel::kPoses);
    double trial_normal = 0;
    const double trial_point = Evaluate(model, *data, X_trial, targets, options, &ws->pad,
                                        &ws->r[1 - c], nullptr, &trial_normal);
    const double trial_cost = 0.5 * ws->r[1 - c].squaredNorm();
    if (trial_cost < s.cost) {
      cost_before[taken % kIkStallWindow] = s.cost;
      ++taken;
      s.X_OH = X_trial;
      s.q = q_trial;
      s.cost = trial_cost;
      s.max_point = trial_point;
      s.max_normal = trial_normal;
      c = 1 - c;
      lambda = std::max(lambda / 3, 1e-12);
      // Stalled: the last kIkStallWindow taken steps together gained a negligible fraction.
      const double window_start = cost_before[taken % kIkStallWindow];
      if (options.stall_decrease > 0 && taken >= kIkStallWindow &&
          window_start - s.cost <= options.stall_decrease * window_start) {
        break;
      }
      PadJacobians(model, data);
      double unused = 0;
      Evaluate(model, *data, s.X_OH, targets, options, &ws->pad, &ws->r[c], &ws->J[c], &unused);
      moved = true;
    } else {
      lambda *= 4;
      if (lambda > 1e10) break;
    }
  }
  return s;
}

}  // namespace

bool IkOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* field) {
    if (error) *error = std::string("IkOptions.") + field;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations (must be >= 0)");
  if (!(normal_weight_m > 0) || !std::isfinite(normal_weight_m)) {
    return fail("normal_weight_m (must be > 0)");
  }
  if (!(tolerance_m > 0)) return fail("tolerance_m (must be > 0)");
  if (!(reach_tolerance_m > 0)) return fail("reach_tolerance_m (must be > 0)");
  if (!(normal_tolerance_rad > 0)) return fail("normal_tolerance_rad (must be > 0)");
  if (!(initial_damping > 0) || !std::isfinite(initial_damping)) {
    return fail("initial_damping (must be > 0)");
  }
  if (restarts < 0) return fail("restarts (must be >= 0)");
  if (!(stall_decrease >= 0 && stall_decrease < 1))
    return fail("stall_decrease (must be in [0, 1))");
  return true;
}

IkResult SolveIk(const HandModel& model, const std::vector<IkTarget>& targets,
                 const Eigen::Isometry3d& X_OH_init, const Eigen::VectorXd& q_init,
                 const IkOptions& options, HandData* data) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("SolveIk: bad option " + error);
  if (data == nullptr) throw std::invalid_argument("SolveIk: data is null");
  if (targets.empty() || static_cast<int>(targets.size()) > kMaxIkTargets) {
    throw std::invalid_argument("SolveIk: targets has " + std::to_string(targets.size()) +
                                " entries, expected 1.." + std::to_string(kMaxIkTargets));
  }
  if (q_init.size() != model.num_dofs()) {
    throw std::invalid_argument("SolveIk: q_init has size " + std::to_string(q_init.size()) +
                                ", expected " + std::to_string(model.num_dofs()));
  }
  if (!q_init.allFinite()) throw std::invalid_argument("SolveIk: q_init is not finite");
  if (!X_OH_init.matrix().allFinite()) {
    throw std::invalid_argument("SolveIk: X_OH_init is not finite");
  }
  int num_residuals = 0;
  for (size_t i = 0; i < targets.size(); ++i) {
    const std::string field = "SolveIk: targets[" + std::to_string(i) + "]";
    const int pad = static_cast<int>(targets[i].pad);
    if (pad < 0 || pad >= model.num_pads()) {
      throw std::invalid_argument(field + ".pad: no pad " + std::to_string(pad) + " (hand has " +
                                  std::to_string(model.num_pads()) + ")");
    }
    if (!targets[i].p_O.allFinite()) throw std::invalid_argument(field + ".p_O is not finite");
    num_residuals += 3;
    if (targets[i].n_O) {
      if (!targets[i].n_O->allFinite() || std::abs(targets[i].n_O->norm() - 1) > 1e-6) {
        throw std::invalid_argument(field + ".n_O is not a unit vector");
      }
      num_residuals += 3;
    }
  }
  Workspace ws;
  DofVector q0 = q_init;
  StartResult best = SolveFrom(model, targets, X_OH_init, q0, options, num_residuals, data, &ws);
  int iterations = best.iterations;
  auto reachable = [&](const StartResult& s) {
    return s.max_point <= options.reach_tolerance_m && s.max_normal <= options.normal_tolerance_rad;
  };
  std::mt19937_64 rng(options.seed);
  for (int k = 0; k < options.restarts && !reachable(best); ++k) {
    for (int d = 0; d < model.num_dofs(); ++d) {
      std::uniform_real_distribution<double> u(model.q_lower()[d], model.q_upper()[d]);
      q0[d] = u(rng);
    }
    StartResult s = SolveFrom(model, targets, X_OH_init, q0, options, num_residuals, data, &ws);
    iterations += s.iterations;
    if (s.cost < best.cost) best = s;
  }
  ForwardKinematics(model, best.q, data);
  IkResult result;
  result.X_OH = best.X_OH;
  result.q = best.q;
  result.max_residual_m = best.max_point;
  result.max_normal_error_rad = best.max_normal;
  result.reachable = reachable(best);
  result.iterations = iterations;
  return result;
}

}  // namespace trigrasp::kinematics
