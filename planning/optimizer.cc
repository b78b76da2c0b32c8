#include "planning/optimizer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/inverse_kinematics.h"
#include "opt/internal/hand_margin_problem.h"
#include "planning/grasp_set.h"
#include "planning/random_planner.h"
#include "planning/realize.h"
#include "quality/grasp_quality.h"
#include "quality/ray_shooting.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning {
namespace {

using Clock = std::chrono::steady_clock;

// Largest linearised cone the optimiser takes (its θ-stage workspace and the Ipopt rows).
constexpr int kMaxConeEdges = 64;
using taxonomy::PreformContacts;
using taxonomy::PreformStatus;
using taxonomy::PreformVector;

// J_normalized given to θ whose rays miss the object (below every real value, ≥ −1).
constexpr double kRayFailureValue = -2.0;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// What one query has spent of its wall-clock and evaluation budget.
struct BudgetTracker {
  Clock::time_point start;
  Clock::time_point deadline;
  long max_evaluations = 0;  // 0 = unlimited
  long evaluations = 0;
  bool time_hit = false;
  bool evaluation_hit = false;
  bool TimeLeft() {
    if (Clock::now() >= deadline) time_hit = true;
    return !time_hit;
  }
  bool EvaluationsLeft() {
    if (max_evaluations > 0 && evaluations >= max_evaluations) evaluation_hit = true;
    return !evaluation_hit;
  }
  double RemainingSeconds() const {
    return std::chrono::duration<double>(deadline - Clock::now()).count();
  }
};

// J_normalized of a preform's contacts at θ, with its gradient for SLSQP.
class ThetaObjective {
 public:
  ThetaObjective(const meshes::ObjectModel& object, const taxonomy::Preform& preform,
                 const quality::QualityOptions& qopt, const quality::WrenchFrame& frame,
                 quality::RayShootingWorkspace* ws, BudgetTracker* budget)
      : object_(object), preform_(preform), qopt_(qopt), frame_(frame), ws_(ws), budget_(budget) {}

  double Value(const PreformVector& theta, Eigen::VectorXd* grad) {
    ++budget_->evaluations;
    const PreformStatus st = preform_.ComputeContacts(object_, theta, &contacts_);
    const int np = preform_.num_params();
    if (grad != nullptr) grad->setZero(np);
    if (st != PreformStatus::kOk) return kRayFailureValue;
    const int n = contacts_.count;
    for (int i = 0; i < n; ++i) cs_[i] = contacts_.contacts[i].contact;
    const quality::RayShootingResult r =
        quality::RayShoot(cs_.data(), n, qopt_, frame_, ws_, grad != nullptr);
    if (grad != nullptr && r.status == quality::RayShootingStatus::kSolved) {
      // dJn/dθ = Σ_i ∂Jn/∂p_i dp_i/dθ + ∂Jn/∂n_i dn_i/dθ: dp/dθ from the preform (hit held on
      // its triangle's plane), dn/dθ by central differences of the smooth normals.
      preform_.ContactPointJacobians(theta, contacts_, &dp_);
      const PreformVector lo = preform_.lower(), hi = preform_.upper();
      std::array<Eigen::Matrix<double, 3, taxonomy::kMaxPreformParams>, 4> dn;
      for (int j = 0; j < np; ++j) {
        const double h = std::max(1e-7, 1e-6 * (hi[j] - lo[j]));
        PreformVector tp = theta, tm = theta;
        tp[j] += h;
        tm[j] -= h;
        const bool ok_p = preform_.ComputeContacts(object_, tp, &fd_p_) == PreformStatus::kOk;
        const bool ok_m = preform_.ComputeContacts(object_, tm, &fd_m_) == PreformStatus::kOk;
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector3d n0 = contacts_.contacts[i].contact.nhat_OC;
          const Eigen::Vector3d np_ = ok_p ? fd_p_.contacts[i].contact.nhat_OC : n0;
          const Eigen::Vector3d nm_ = ok_m ? fd_m_.contacts[i].contact.nhat_OC : n0;
          const double span = (ok_p ? h : 0.0) + (ok_m ? h : 0.0);
          dn[i].col(j) = span > 0 ? Eigen::Vector3d((np_ - nm_) / span) : Eigen::Vector3d::Zero();
        }
      }
      for (int i = 0; i < n; ++i) {
        const Eigen::Matrix<double, 6, 1> g = r.dJn_dcontact.col(i);
        for (int j = 0; j < np; ++j) {
          (*grad)[j] += g.head<3>().dot(dp_[i].col(j)) + g.tail<3>().dot(dn[i].col(j));
        }
      }
    }
    return r.J_normalized;
  }

  const PreformContacts& last_contacts() const { return contacts_; }

 private:
  const meshes::ObjectModel& object_;
  const taxonomy::Preform& preform_;
  quality::QualityOptions qopt_;
  quality::WrenchFrame frame_;
  quality::RayShootingWorkspace* ws_;
  BudgetTracker* budget_;
  PreformContacts contacts_, fd_p_, fd_m_;
  std::array<quality::Contact, taxonomy::kMaxPreformContacts> cs_;
  std::array<taxonomy::PreformJacobian, taxonomy::kMaxPreformContacts> dp_;
};

// Merit of θ on the realised grasp, for the hand-aware search: contacts by ray casting, force
// closure and J by ray shooting, then the random planner's IK realisation and the shared
// acceptance check. Ordered so that any accepted grasp (merit = J_normalized ∈ (0, 1]) beats any
// rejected one (≤ −1), a force-closure grasp nearer acceptance beats a farther one (the merit
// falls with the summed relative violation of the acceptance limits, which keeps it continuous
// for BOBYQA), and force closure beats none. Keeps the best accepted grasp it saw.
class RealizedObjective {
 public:
  RealizedObjective(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                    const taxonomy::Preform& preform, const quality::QualityOptions& qopt,
                    const quality::WrenchFrame& frame, const AcceptanceOptions& aopt,
                    quality::RayShootingWorkspace* ws, kinematics::HandData* data,
                    BudgetTracker* budget)
      : object_(object),
        hand_(hand),
        preform_(preform),
        qopt_(qopt),
        frame_(frame),
        aopt_(aopt),
        ws_(ws),
        data_(data),
        budget_(budget) {}

  double Value(const PreformVector& theta) {
    ++budget_->evaluations;
    if (preform_.ComputeContacts(object_, theta, &contacts_) != PreformStatus::kOk) {
      last_rejection_ = std::string("ray ") + std::string(PreformStatusName(contacts_.status));
      return kRayFailureValue - 2.0;
    }
    const int n = contacts_.count;
    for (int i = 0; i < n; ++i) cs_[i] = contacts_.contacts[i].contact;
    const quality::RayShootingResult rs = quality::RayShoot(cs_.data(), n, qopt_, frame_, ws_);
    if (!rs.force_closure) {
      last_rejection_ = "contacts not force closure";
      return -3.0 + 0.5 * (rs.J_normalized + 1.0);  // [-3, -2]
    }
    kinematics::IkResult ik;
    PlannedGrasp g = RealizeGrasp(hand_, preform_, theta, contacts_, {}, data_, &ik);
    if (realizations_ == 0) first_ik_residual_m_ = ik.max_residual_m;
    ++realizations_;
    ik_iterations_ += ik.iterations;
    g.quality.force_closure = true;
    g.quality.J = rs.J;
    g.quality.J_normalized = rs.J_normalized;
    g.quality.s = rs.s;
    g.quality.d = rs.d;
    const AcceptanceReport rep = CheckAcceptance(object_, hand_, g, aopt_, data_);
    if (rep.accepted) {
      if (!best_ || rs.J_normalized > best_jn_) {
        StoreAcceptanceMeasures(rep, &g);
        best_ = std::move(g);
        best_jn_ = rs.J_normalized;
        best_theta_ = theta;
        if (on_best_) on_best_(*best_, best_jn_);
      }
      return rs.J_normalized;
    }
    last_rejection_ = rep.reason;
    const double v = Violation(rep);
    return -2.0 + 0.9 / (1.0 + v) + 0.1 * rs.J_normalized;  // (-2, -1]
  }

  const std::optional<PlannedGrasp>& best() const { return best_; }
  double best_jn() const { return best_jn_; }
  const PreformVector& best_theta() const { return best_theta_; }
  double first_ik_residual_m() const { return first_ik_residual_m_; }
  long ik_iterations() const { return ik_iterations_; }
  long realizations() const { return realizations_; }
  const std::string& last_rejection() const { return last_rejection_; }
  /// Called with each new best accepted grasp as soon as it is found (the anytime trace).
  void set_on_best(std::function<void(const PlannedGrasp&, double)> f) { on_best_ = std::move(f); }

 private:
  // Σ over the acceptance limits of max(0, measured / limit − 1) (+1 for joints off limits).
  double Violation(const AcceptanceReport& rep) const {
    auto excess = [](double measured, double limit) {
      return std::max(0.0, measured / std::max(limit, 1e-6) - 1.0);
    };
    double v = excess(rep.max_reach_error_m, aopt_.max_reach_error_m) +
               excess(rep.max_surface_distance_m, aopt_.max_surface_distance_m) +
               excess(rep.max_penetration_m, aopt_.max_penetration_m);
    if (aopt_.table) v += excess(-rep.min_table_clearance_m, aopt_.max_table_penetration_m);
    if (!rep.limits_ok) v += 1.0;
    return v;
  }

  const meshes::ObjectModel& object_;
  const kinematics::HandModel& hand_;
  const taxonomy::Preform& preform_;
  quality::QualityOptions qopt_;
  quality::WrenchFrame frame_;
  AcceptanceOptions aopt_;
  quality::RayShootingWorkspace* ws_;
  kinematics::HandData* data_;
  BudgetTracker* budget_;
  PreformContacts contacts_;
  std::array<quality::Contact, taxonomy::kMaxPreformContacts> cs_;
  std::optional<PlannedGrasp> best_;
  double best_jn_ = -1;
  PreformVector best_theta_;
  double first_ik_residual_m_ = std::numeric_limits<double>::infinity();
  long ik_iterations_ = 0;
  long realizations_ = 0;
  std::string last_rejection_ = "not evaluated";
  std::function<void(const PlannedGrasp&, double)> on_best_;
};

struct Seed {
  int preform = 0;
  PreformVector theta;
  double jn = kRayFailureValue;
  int outcome = 0;  // index into result.seeds
};

// Grasp of a hand configuration whose pads touch the object: contacts are the pads' nearest
// surface points with the inward surface normal there.
PlannedGrasp GraspFromConfiguration(const meshes::ObjectModel& object,
                                    const kinematics::HandModel& hand,
                                    const taxonomy::Preform& preform, const PreformVector& theta,
                                    const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& q,
                                    kinematics::HandData* data) {
  PlannedGrasp g;
  g.type = preform.type();
  g.preform = preform.Describe(theta);
  g.X_OH = X_OH;
  g.q = q;
  kinematics::ForwardKinematics(hand, q, data, kinematics::FkLevel::kPoses);
  for (int i = 0; i < preform.num_contacts(); ++i) {
    const kinematics::PadId pad = preform.pad(i);
    const Eigen::Vector3d p_O = X_OH * data->pads[static_cast<int>(pad)].p_HP;
    const meshes::SignedDistanceResult sd = object.SignedDistance(p_O);
    GraspContact c;
    c.pad = pad;
    c.finger = std::string(kinematics::PadFinger(pad));
    c.link = hand.pad(pad).link_name;
    c.p_OC = sd.closest_point;
    c.nhat_OC = -sd.gradient.normalized();
    g.contacts.push_back(c);
  }
  return g;
}

}  // namespace

bool OptimizerOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  if (screening_samples < 0) return fail("screening_samples: must be >= 0");
  if (nlopt_seeds < 0) return fail("nlopt_seeds: must be >= 0");
  if (nlopt_evaluations_per_seed < 1) return fail("nlopt_evaluations_per_seed: must be >= 1");
  if (hand_stage_seeds < 1) return fail("hand_stage_seeds: must be >= 1");
  if (hand_probe_seeds < 1) return fail("hand_probe_seeds: must be >= 1");
  if (hand_search_evaluations < 0) return fail("hand_search_evaluations: must be >= 0");
  if (hand_improve_evaluations < 0) return fail("hand_improve_evaluations: must be >= 0");
  if (!(hand_search_step_fraction > 0 && hand_search_step_fraction <= 1)) {
    return fail("hand_search_step_fraction: must be in (0, 1]");
  }
  if (ipopt_max_iterations < 1) return fail("ipopt_max_iterations: must be >= 1");
  if (!(ipopt_penetration_allowance_m >= 0)) {
    return fail("ipopt_penetration_allowance_m: must be >= 0");
  }
  return true;
}

std::string OptimizerSummary::BriefReport() const {
  std::ostringstream s;
  s << "time " << time_ms << " ms (θ stage " << nlopt_stage_ms << ", hand stage " << hand_stage_ms
    << "), " << quality_evaluations << " quality evaluations, " << seeds_total << " seeds ("
    << seeds_optimized << " optimised), " << nlopt_evaluations << " NLopt evaluations, "
    << ipopt_solves << " Ipopt solves (" << ipopt_iterations << " iterations), " << ik_iterations
    << " IK iterations" << (time_limit_hit ? ", time limit hit" : "")
    << (evaluation_limit_hit ? ", evaluation limit hit" : "");
  return s.str();
}

OptimizerResult PlanOptimize(const PlanRequest& request, const OptimizerOptions& options) {
  std::string error;
  if (!request.IsValid(&error)) throw std::invalid_argument(error);
  if (!options.IsValid(&error)) throw std::invalid_argument("optimizer: " + error);
  if (request.quality.cone_edges > kMaxConeEdges) {
    throw std::invalid_argument("optimizer: cone_edges: must be in 3.." +
                                std::to_string(kMaxConeEdges));
  }
  if (options.run_ipopt_stage &&
      request.quality.model != quality::ContactModel::kPointWithFriction) {
    throw std::invalid_argument(
        "optimizer: run_ipopt_stage: the Ipopt rows support only the point_with_friction model");
  }
  const meshes::ObjectModel& object = *request.object;
  const kinematics::HandModel& hand = *request.hand;
  const Budget& limits = request.budget;
  OptimizerResult result;
  BudgetTracker budget;
  budget.start = Clock::now();
  // No limit (0): a deadline a day away.
  const double limit_ms = limits.time_limit_ms > 0 ? limits.time_limit_ms : 86400e3;
  budget.deadline = budget.start + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double, std::milli>(limit_ms));
  budget.max_evaluations = limits.max_evaluations;
  auto finish = [&](PlanStatus status, std::string message) {
    result.plan.status = status;
    result.plan.message = std::move(message);
    result.summary.time_ms = MsSince(budget.start);
    result.summary.quality_evaluations = budget.evaluations;
    result.summary.time_limit_hit = budget.time_hit;
    result.summary.evaluation_limit_hit = budget.evaluation_hit;
    result.plan.stats.time_ms = result.summary.time_ms;
    result.plan.stats.quality_evaluations = budget.evaluations;
    result.plan.stats.solver_iterations = result.summary.nlopt_evaluations +
                                          result.summary.ipopt_iterations +
                                          result.summary.ik_iterations;
    result.plan.stats.seeds_tried = result.summary.seeds_total;
    return result;
  };

  if (std::string why; TooSmallForAcceptance(object, request.acceptance, &why)) {
    return finish(PlanStatus::kUnreachable, why);
  }
  // The grasp types the virtual primitive allows (Table 2), or the requested ones.
  const meshes::Primitive& primitive = request.virtual_primitive;
  const std::vector<taxonomy::GraspType> types = request.GraspTypesToTry();
  const taxonomy::HandLayout layout = taxonomy::ComputeHandLayout(hand);
  const std::vector<taxonomy::Preform> preforms = taxonomy::MakePreforms(primitive, types, layout);

  const quality::QualityOptions& qopt = request.quality;
  quality::WrenchFrame frame;
  frame.center = object.center();
  frame.torque_scale = object.torque_scale();
  quality::RayShootingWorkspace ws(taxonomy::kMaxPreformContacts, qopt.cone_edges);

  // ---- 1. Screening: central θ plus uniform samples, per seed ----
  // The θ stage may use at most half of the time budget; the rest is kept for the hand stage.
  const Clock::time_point theta_deadline = budget.start + (budget.deadline - budget.start) / 2;
  // Likewise at most half of an evaluation budget.
  auto theta_time_left = [&]() {
    return Clock::now() < theta_deadline && budget.TimeLeft() &&
           (limits.max_evaluations == 0 || 2 * budget.evaluations < limits.max_evaluations);
  };
  std::vector<Seed> seeds;
  for (size_t k = 0; k < preforms.size(); ++k) {
    const taxonomy::Preform& pf = preforms[k];
    std::mt19937_64 rng(request.seed * 0x9E3779B97F4A7C15ULL + k);
    ThetaObjective objective(object, pf, qopt, frame, &ws, &budget);
    Seed seed;
    seed.preform = static_cast<int>(k);
    SeedOutcome outcome;
    outcome.type = pf.type();
    outcome.variant = pf.variant();
    const PreformVector lo = pf.lower(), hi = pf.upper();
    for (int s = 0; s <= options.screening_samples; ++s) {
      if (!theta_time_left() || !budget.EvaluationsLeft()) break;
      PreformVector theta = pf.central();
      if (s > 0) {
        for (int j = 0; j < pf.num_params(); ++j) {
          theta[j] = std::uniform_real_distribution<double>(lo[j], hi[j])(rng);
        }
      }
      const double v = objective.Value(theta, nullptr);
      if (s == 0 || v > seed.jn) {
        seed.jn = v;
        seed.theta = theta;
      }
    }
    if (seed.theta.size() == 0) seed.theta = pf.central();
    outcome.screened_J_normalized = seed.jn;
    outcome.nlopt_J_normalized = seed.jn;
    outcome.preform = pf.Describe(seed.theta);
    seed.outcome = static_cast<int>(result.seeds.size());
    result.seeds.push_back(outcome);
    seeds.push_back(seed);
  }
  result.summary.seeds_total = static_cast<int>(seeds.size());
  std::stable_sort(seeds.begin(), seeds.end(),
                   [](const Seed& a, const Seed& b) { return a.jn > b.jn; });

  // ---- 2. NLopt stage: maximise J_normalized over θ for the best screened seeds ----
  if (options.run_nlopt_stage) {
    const int n_opt = std::min<int>(options.nlopt_seeds, static_cast<int>(seeds.size()));
    for (int i = 0; i < n_opt; ++i) {
      Seed& seed = seeds[i];
      if (seed.jn <= kRayFailureValue) continue;
      if (!theta_time_left() || !budget.EvaluationsLeft()) break;
      const taxonomy::Preform& pf = preforms[seed.preform];
      ThetaObjective objective(object, pf, qopt, frame, &ws, &budget);
      opt::NloptObjective f = [&](const Eigen::VectorXd& x, Eigen::VectorXd* grad, bool* stop) {
        const double v = objective.Value(PreformVector(x), grad);
        if (!theta_time_left() || !budget.EvaluationsLeft()) *stop = true;
        return v;
      };
      opt::NloptSettings ns;
      ns.algorithm = options.nlopt_algorithm;
      ns.max_evaluations = options.nlopt_evaluations_per_seed;
      Eigen::VectorXd x = seed.theta;
      const opt::NloptBackendDetails d = opt::NloptBackend::Maximize(
          f, Eigen::VectorXd(pf.lower()), Eigen::VectorXd(pf.upper()), ns, &x);
      result.nlopt_details.push_back(d);
      result.summary.nlopt_evaluations += d.evaluations;
      ++result.summary.seeds_optimized;
      SeedOutcome& out = result.seeds[seed.outcome];
      out.optimized = true;
      out.nlopt = d;
      if (d.best_value > seed.jn) {
        seed.jn = d.best_value;
        seed.theta = PreformVector(x);
      }
      out.nlopt_J_normalized = seed.jn;
      out.preform = pf.Describe(seed.theta);
    }
    std::stable_sort(seeds.begin(), seeds.end(),
                     [](const Seed& a, const Seed& b) { return a.jn > b.jn; });
  }
  result.summary.nlopt_stage_ms = MsSince(budget.start);
  const bool any_force_closure = !seeds.empty() && seeds.front().jn > 0;

  // ---- 3. Hand stage: the hand-aware θ search, then (optionally) Ipopt ----
  const Clock::time_point hand_start = Clock::now();
  kinematics::HandData data(hand);
  AcceptanceOptions aopt = request.acceptance;
  aopt.exact_penetration = true;  // the measures of a reported grasp are exact
  AcceptanceOptions search_aopt = aopt;
  search_aopt.exact_penetration = false;  // the final check below reports exact measures
  const double reserve_s = limits.time_limit_ms > 0 ? 0.1e-3 * limits.time_limit_ms : 0.0;
  auto hand_time_left = [&]() {
    return budget.TimeLeft() && budget.RemainingSeconds() >= reserve_s;
  };
  std::optional<PlannedGrasp> best;
  double best_jn = -1;
  std::string last_reason = "no seed reached the hand stage";
  // Every improvement of the best accepted grasp, for the anytime trace.
  // With K > 1 every accepted grasp the stages report also goes to the grasp set (the search
  // itself is not extended for K).
  GraspCollector set(request.num_grasps, request.diversity);
  auto improved = [&](const PlannedGrasp& g, double jn) {
    if (request.num_grasps > 1) set.Offer(g);
    if (best && jn <= best_jn) return;
    best = g;
    best_jn = jn;
    if (request.on_progress) {
      request.on_progress(PlanProgress{MsSince(budget.start), budget.evaluations, g.quality.J});
    }
  };
  // Optional Ipopt stage from the normal-matched IK solution at θ*: feasibility restoration
  // (nearest configuration meeting reach, facing, collision, table), then the margin NLP.
  auto IpoptStage = [&](const Seed& seed, const taxonomy::Preform& pf, SeedOutcome* out_ptr) {
    SeedOutcome& out = *out_ptr;
    PreformContacts contacts;
    if (!hand_time_left() ||
        pf.ComputeContacts(object, seed.theta, &contacts) != PreformStatus::kOk) {
      return;
    }
    kinematics::IkResult ik;
    RealizeOptions ropt;
    ropt.match_normals = true;
    const PlannedGrasp g0 = RealizeGrasp(hand, pf, seed.theta, contacts, ropt, &data, &ik);
    result.summary.ik_iterations += ik.iterations;
    if (ik.max_residual_m >= 0.05) return;
    opt::internal::HandProblemSettings hs;
    hs.penetration_allowance_m = options.ipopt_penetration_allowance_m;
    hs.table = aopt.table;
    hs.z_table = aopt.z_table;
    std::vector<kinematics::PadId> pads;
    for (int c = 0; c < pf.num_contacts(); ++c) pads.push_back(pf.pad(c));
    opt::internal::HandMarginProblem problem(object, hand, pads, g0.X_OH, hs);
    opt::MarginSettings ms;
    ms.wrench.friction = qopt.friction;
    ms.wrench.cone_edges = qopt.cone_edges;
    ms.wrench.center = frame.center;
    ms.wrench.torque_scale = frame.torque_scale;
    ms.max_iterations = options.ipopt_max_iterations;
    ms.tolerance = 1e-5;  // a feasible, locally optimal point is all the acceptance check needs
    const Eigen::VectorXd q0 = g0.q.cwiseMax(hand.q_lower()).cwiseMin(hand.q_upper());
    Eigen::VectorXd z = problem.ParamsFromPose(g0.X_OH, q0);
    Eigen::VectorXd scale(z.size());
    scale.head<3>().setConstant(0.01);          // m
    scale.tail(z.size() - 3).setConstant(0.1);  // rad
    std::string reason;
    auto run = [&](bool feasibility) {
      ms.time_limit_s = std::max(0.0, budget.RemainingSeconds() - reserve_s);
      const opt::MarginSolution sol =
          feasibility ? opt::IpoptBackend::SolveFeasibility(&problem, ms, z, scale)
                      : opt::IpoptBackend::Solve(&problem, ms, z);
      ++result.summary.ipopt_solves;
      result.summary.ipopt_iterations += sol.details.iterations;
      result.ipopt_details.push_back(sol.details);
      out.ipopt_run = true;
      out.ipopt = sol.details;
      // Only a point meeting its rows (pads on the surface within the acceptance tolerance)
      // gives a grasp: the contacts are the pads' nearest surface points.
      if (!sol.solved || !sol.z.allFinite()) return false;
      if (sol.max_constraint_violation > 0.5 * aopt.max_surface_distance_m) return false;
      PlannedGrasp g = GraspFromConfiguration(
          object, hand, pf, seed.theta, problem.WristPose(sol.z),
          problem.Joints(sol.z).cwiseMax(hand.q_lower()).cwiseMin(hand.q_upper()), &data);
      g.quality = ReportedQuality(object, g, qopt);
      const AcceptanceReport rep = CheckAcceptance(object, hand, g, aopt, &data);
      StoreAcceptanceMeasures(rep, &g);
      if (rep.accepted) {
        out.accepted = true;
        out.final_J = g.quality.J;
        out.reason = feasibility ? "accepted (Ipopt feasibility)" : "accepted (Ipopt margin)";
        improved(g, g.quality.J_normalized);
      } else {
        reason += (feasibility ? "; feasibility: " : "; margin: ") + rep.reason;
      }
      z = sol.z;
      return sol.max_constraint_violation < 1e-4;
    };
    const bool feasible = run(true);
    if (feasible && options.run_ipopt_margin && hand_time_left()) run(false);
    if (!out.accepted) {
      out.reason += reason;
      last_reason = out.reason;
    }
  };
  // A seed whose search holds an accepted grasp: record it in its outcome and the best so far.
  auto take_accepted = [&](const RealizedObjective& objective, SeedOutcome* out) {
    out->preform = objective.best()->preform;
    out->accepted = true;
    out->final_J = objective.best()->quality.J;
    out->reason = "accepted";
    improved(*objective.best(), objective.best_jn());
  };
  // One BOBYQA run of the hand-aware search on `objective` from `start`.
  auto search = [&](RealizedObjective* objective, const taxonomy::Preform& pf, SeedOutcome* out,
                    const PreformVector& start, int evaluations) {
    if (evaluations <= 0 || pf.num_params() == 0 || !hand_time_left() ||
        !budget.EvaluationsLeft()) {
      return;
    }
    opt::NloptObjective f = [&](const Eigen::VectorXd& x, Eigen::VectorXd*, bool* stop) {
      const double v = objective->Value(PreformVector(x));
      if (!hand_time_left() || !budget.EvaluationsLeft()) *stop = true;
      return v;
    };
    opt::NloptSettings ns;
    ns.algorithm = opt::NloptAlgorithm::kBobyqa;
    ns.max_evaluations = evaluations;
    ns.initial_step_fraction = options.hand_search_step_fraction;
    Eigen::VectorXd x = start;
    const opt::NloptBackendDetails d = opt::NloptBackend::Maximize(
        f, Eigen::VectorXd(pf.lower()), Eigen::VectorXd(pf.upper()), ns, &x);
    result.nlopt_details.push_back(d);
    result.summary.nlopt_evaluations += d.evaluations;
    out->hand_search.evaluations += d.evaluations;
    out->hand_search.result_code = d.result_code;
    out->hand_search.result_name = d.result_name;
    out->hand_search.best_value = std::max(out->hand_search.best_value, d.best_value);
    out->hand_search.message += d.message;
  };
  // Seeds go to the hand stage in waves of hand_probe_seeds, in θ-stage order, until a grasp is
  // accepted. Each seed of a wave is probed first (θ* realised: one IK + acceptance). Then:
  //  - accepted probes, best J first: a short climb of J among accepted grasps around θ*, for at
  //    most hand_stage_seeds of them;
  //  - if none was accepted, the rejected probes, nearest acceptance first: the hand-aware
  //    search from θ* (the contact-only optimum is rarely reachable as it stands on small or
  //    round objects: spread contacts the fingers cannot span), and the climb from the first
  //    accepted point it finds; the wave ends at the first seed that gets accepted.
  const int num_usable =
      static_cast<int>(std::find_if(seeds.begin(), seeds.end(),
                                    [](const Seed& sd) { return sd.jn <= kRayFailureValue; }) -
                       seeds.begin());
  std::vector<std::unique_ptr<RealizedObjective>> objectives(seeds.size());
  for (int wave = 0; wave < num_usable && !best; wave += options.hand_probe_seeds) {
    if (!hand_time_left() || !budget.EvaluationsLeft()) break;
    const int wave_end = std::min(num_usable, wave + options.hand_probe_seeds);
    std::vector<std::pair<double, int>> order;  // (probe merit, seed index)
    for (int i = wave; i < wave_end && hand_time_left() && budget.EvaluationsLeft(); ++i) {
      const Seed& seed = seeds[i];
      SeedOutcome& out = result.seeds[seed.outcome];
      out.hand_stage = true;
      out.hand_search.best_value = -std::numeric_limits<double>::infinity();
      objectives[i] = std::make_unique<RealizedObjective>(
          object, hand, preforms[seed.preform], qopt, frame, search_aopt, &ws, &data, &budget);
      objectives[i]->set_on_best(improved);
      const double merit = objectives[i]->Value(seed.theta);
      out.ik_max_residual_m = objectives[i]->first_ik_residual_m();
      out.ik_reachable = out.ik_max_residual_m <= aopt.max_reach_error_m;
      order.emplace_back(merit, i);
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
    int climbs = 0;
    for (const auto& [merit, i] : order) {
      const Seed& seed = seeds[i];
      const taxonomy::Preform& pf = preforms[seed.preform];
      SeedOutcome& out = result.seeds[seed.outcome];
      RealizedObjective& objective = *objectives[i];
      if (objective.best()) {
        if (climbs < options.hand_stage_seeds) {
          ++climbs;
          search(&objective, pf, &out, seed.theta, options.hand_improve_evaluations);
        }
      } else if (!best) {
        search(&objective, pf, &out, seed.theta, options.hand_search_evaluations);
        if (objective.best()) {
          search(&objective, pf, &out, objective.best_theta(), options.hand_improve_evaluations);
        }
      }
      if (objective.best()) {
        take_accepted(objective, &out);
        continue;
      }
      out.reason = objective.last_rejection();
      last_reason = out.reason;
      if (options.run_ipopt_stage) IpoptStage(seed, pf, &out);
    }
  }
  // Anytime continuation, only with a time limit (the budget is the caller's to spend): local
  // searches from new starts, round-robin over all seeds until the time is up — a
  // Gaussian step (σ = 10 % of each range) from the seed's best accepted θ, or a uniform θ for a
  // seed without one. Without a limit the result does not depend on the machine's speed.
  // Seeds whose screening rays all missed get uniform starts here too.
  const int num_seeds = static_cast<int>(seeds.size());
  if (limits.time_limit_ms > 0 && num_seeds > 0 &&
      options.hand_search_evaluations + options.hand_improve_evaluations > 0) {
    std::mt19937_64 rng(request.seed * 0xD1B54A32D192ED03ULL + 17);
    std::normal_distribution<double> gauss(0.0, 1.0);
    for (long round = 0; hand_time_left() && budget.EvaluationsLeft(); ++round) {
      const int i = static_cast<int>(round % num_seeds);
      const Seed& seed = seeds[i];
      const taxonomy::Preform& pf = preforms[seed.preform];
      if (pf.num_params() == 0) {
        if (round >= num_seeds) break;  // nothing to vary anywhere
        continue;
      }
      SeedOutcome& out = result.seeds[seed.outcome];
      if (!objectives[i]) {
        objectives[i] = std::make_unique<RealizedObjective>(object, hand, pf, qopt, frame,
                                                            search_aopt, &ws, &data, &budget);
        objectives[i]->set_on_best(improved);
        out.hand_stage = true;
        out.hand_search.best_value = -std::numeric_limits<double>::infinity();
      }
      RealizedObjective& objective = *objectives[i];
      const PreformVector lo = pf.lower(), hi = pf.upper();
      PreformVector start(pf.num_params());
      for (int j = 0; j < pf.num_params(); ++j) {
        start[j] = objective.best() ? objective.best_theta()[j] + 0.1 * (hi[j] - lo[j]) * gauss(rng)
                                    : std::uniform_real_distribution<double>(lo[j], hi[j])(rng);
      }
      start = pf.Clamp(start);
      const bool had_best = objective.best().has_value();
      search(&objective, pf, &out, start,
             had_best ? options.hand_improve_evaluations : options.hand_search_evaluations);
      if (!had_best && objective.best()) {
        search(&objective, pf, &out, objective.best_theta(), options.hand_improve_evaluations);
      }
      if (objective.best()) take_accepted(objective, &out);
    }
  }
  for (const auto& objective : objectives) {
    if (!objective) continue;
    result.summary.ik_iterations += objective->ik_iterations();
    result.summary.realizations += objective->realizations();
  }
  // The reported quality is the quality library's full evaluation of the final contacts (with ε
  // and the hull volume), never a solver's internal value; acceptance is re-checked with it.
  if (best) {
    best->quality = ReportedQuality(object, *best, qopt);
    const AcceptanceReport rep = CheckAcceptance(object, hand, *best, aopt, &data);
    StoreAcceptanceMeasures(rep, &*best);
    if (!rep.accepted) {
      last_reason = "final check: " + rep.reason;
      best.reset();
    }
  }
  result.summary.hand_stage_ms = MsSince(hand_start);

  if (best && request.num_grasps > 1) {
    result.plan.grasps =
        FinalizeGrasps(set.Take(), object, hand, qopt, request.acceptance, &data, &last_reason);
    if (result.plan.grasps.empty()) best.reset();  // (the best one is in the set)
  } else if (best) {
    result.plan.grasps = {*best};
  }
  if (best) {
    result.plan.grasp = result.plan.grasps.front();
    std::ostringstream msg;
    msg << taxonomy::GraspTypeName(best->type) << " grasp, J = " << best->quality.J;
    return finish(PlanStatus::kSuccess, msg.str());
  }
  if (budget.time_hit)
    return finish(PlanStatus::kTimeLimit, "time limit reached before any grasp was accepted");
  if (!any_force_closure) {
    return finish(PlanStatus::kNoForceClosure, "no force-closure contact set found");
  }
  return finish(PlanStatus::kUnreachable, "no grasp passed acceptance: " + last_reason);
}

}  // namespace trigrasp::planning
