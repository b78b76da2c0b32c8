#include "planning/optimizer.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "kinematics/hand_collision.h"
#include "kinematics/hand_data.h"
#include "planning/grasp_set.h"
#include "planning/internal/hand_stage.h"
#include "planning/internal/nlp_polish.h"
#include "planning/internal/plan_messages.h"
#include "planning/internal/query_budget.h"
#include "planning/internal/sampler.h"
#include "quality/grasp_quality.h"
#include "quality/grasp_wrench_space.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning {
namespace {

using internal::HandEvaluation;
using Outcome = internal::HandEvaluation::Outcome;

// Largest linearised cone the optimiser takes (the ray-shooting workspaces and the NLP rows).
constexpr int kMaxConeEdges = 64;
// Consecutive ray misses after which the explorer gives up without a time limit (no contact set,
// so no evaluation is counted and the evaluation budget cannot end the search).
constexpr long kMaxConsecutiveMisses = 20000;
// Two grasps tie when their J agree to this relative tolerance (or both are infinite); ties are
// broken by ε.
constexpr double kTieTolerance = 1e-6;
// A tie's ε bound decides a comparison only when it lies this far below the other ε: far above
// the round-off of either side (wrench coordinates are of order 1: unit normal force, torque over
// the torque scale), so the answer is the one the two hulls would give.
constexpr double kEpsilonBoundMargin = 1e-9;
// Accepted grasps the optimiser keeps (best first): the improvers' starts and the fallbacks of
// the final exact re-check.
constexpr size_t kPoolSize = 8;
// Deterministic cost estimates [µs] for the schedule (what a sample, a realisation, an NLP
// evaluation and an ε evaluation take on a scan), so the answer does not depend on timing.
constexpr double kSampleCost = 3;
constexpr double kRealizationCost = 800;
constexpr double kNlpEvaluationCost = 1000;
constexpr double kEpsilonCost = 600;

// CPU time of the calling thread [ms].
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double MsSince(internal::QueryBudget::Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(internal::QueryBudget::Clock::now() - t0)
      .count();
}

// J of a grasp as a tie-aware comparable: +1 better, -1 worse, 0 tie.
int CompareJ(double a, double b) {
  if (std::isinf(a) && std::isinf(b)) return 0;
  if (std::abs(a - b) <= kTieTolerance * std::max(std::abs(a), std::abs(b))) return 0;
  return a > b ? 1 : -1;
}

// One accepted grasp the optimiser holds.
struct Candidate {
  const taxonomy::Preform* preform = nullptr;
  taxonomy::PreformVector theta;
  PlannedGrasp grasp;  // quality: J, J_normalized, s, d (ray shooting); ε when computed
  bool has_epsilon = false;
  // An upper bound of ε without the hull (OptimizerRun::EpsilonBound), computed at most once.
  std::optional<double> epsilon_bound;
  GraspOrigin origin = GraspOrigin::kSampler;
  double ipopt_start_J_normalized = 0;
  bool climbed = false;
  bool polished = false;
};

// One call of PlanOptimize.
class OptimizerRun {
 public:
  OptimizerRun(const PlanRequest& request, const OptimizerOptions& options,
               OptimizerResult* result);
  void Execute();

 private:
  bool Limited() { return budget_.has_time_limit() || budget_.has_evaluation_limit(); }
  bool ExploreDone();
  void ExploreOne();
  int NextImprovement(int pool_size);
  void Improve(int index);
  void Climb(int index);
  // Runs the Ipopt stage from pool_[index], with at most max_evaluations quality evaluations.
  void Polish(int index, long max_evaluations = std::numeric_limits<long>::max());
  // Keeps a rejected realisation among the closest ones (by merit) for Rescue.
  void OfferRejected(const taxonomy::Preform* preform, const taxonomy::PreformVector& theta,
                     const HandEvaluation& e);
  // With nothing accepted: polishes the next closest rejected realisation; false when none is
  // left.
  bool Rescue();
  // Bound for the hand stage: J_normalized a realisation must beat (ties included).
  double Bound() const;
  // Keeps an accepted grasp; true when it became the best.
  bool Offer(Candidate c);
  // True when a ranks above b: higher J, or a tie (CompareJ) and a larger ε.
  bool Ranks(Candidate* a, Candidate* b);
  double Epsilon(Candidate* c);
  // Upper bound of c's ε without its hull (quality::EpsilonUpperBound).
  double EpsilonBound(Candidate* c);
  // The hand stage's filter: true when a grasp on these contacts could not enter the full pool,
  // whether accepted or not (every member ranks above it: higher J, or a tie whose ε its bound
  // cannot reach), so realising it cannot change the plan.
  bool CannotEnterPool(const quality::RayShootingResult& rs,
                       const taxonomy::PreformContacts& contacts);
  void Finish();
  // The message of status unreachable: the closest rejected grasp, else the last failure.
  std::string UnreachableSentence() const {
    return closest_.empty() ? internal::UnreachableMessage(last_acceptance_failure_)
                            : internal::UnreachableMessage(closest_);
  }
  double ImproveWork() const { return climb_work_ + ipopt_work_; }
  double ExploreWork() const { return explore_work_; }

  const PlanRequest& request_;
  const OptimizerOptions& options_;
  OptimizerResult* result_;
  const meshes::ObjectModel& object_;
  const kinematics::HandModel& hand_;
  // First, so the plan's clock (time limit, stats, progress times) covers all of its set-up.
  internal::QueryBudget budget_;
  // Finger-finger and finger-palm pairs: acceptance and the NLP's self-collision rows.
  const kinematics::SelfCollisionChecker self_;
  AcceptanceOptions exact_acceptance_, search_acceptance_;
  std::vector<std::vector<taxonomy::Preform>> preforms_;
  kinematics::HandData data_;
  std::optional<internal::Sampler> sampler_;
  std::optional<internal::HandStage> hand_stage_;
  std::unique_ptr<internal::NlpPolisher> polisher_;
  std::vector<Candidate> pool_;  // best first
  // The wrench points spanning the nearest facet of the grasps whose ε was computed, each index
  // set once (EpsilonBound's hyperplanes).
  std::vector<std::vector<int>> epsilon_facets_;
  // The closest rejected realisations (merit, candidate), best first, and how many were polished.
  std::vector<std::pair<double, Candidate>> rejected_;
  size_t rescued_ = 0;
  long rescue_evaluations_ = 0;
  // K > 1: every accepted grasp of every stage also goes to the grasp set (the search is the
  // one of K = 1).
  std::optional<GraspCollector> set_;
  long explore_evaluations_ = 0;
  long consecutive_misses_ = 0;
  long closing_realizations_ = 0;  // explorer samples realised by closing
  // The cap on closing_realizations_ until the no-limit answer.
  int ClosingCap() const {
    if (!closing_only_) return options_.unlimited_closing_realizations;
    return pool_.empty() ? options_.unlimited_closing_only_max_realizations
                         : options_.unlimited_closing_only_realizations;
  }
  bool closing_only_ = true;  // every type tried is realised by closing
  bool phase3_ = false;       // exploring past the answer of a plan without a limit
  double explore_work_ = 0, climb_work_ = 0, ipopt_work_ = 0;
  bool any_force_closure_ = false;
  bool any_contacts_ = false;
  bool too_small_ = false;
  std::string too_small_reason_;         // why the object is below the acceptance tolerances
  std::string last_ray_failure_;         // why the last preform gave no contacts
  std::string last_acceptance_failure_;  // why the last realised grasp was rejected
  internal::ClosestRejection closest_;   // the rejected realisation nearest to acceptance
};

OptimizerRun::OptimizerRun(const PlanRequest& request, const OptimizerOptions& options,
                           OptimizerResult* result)
    : request_(request),
      options_(options),
      result_(result),
      object_(*request.object),
      hand_(*request.hand),
      budget_(request.budget),
      self_(MakeAcceptanceSelfChecker(*request.hand)),
      data_(*request.hand) {
  if (request.num_grasps > 1) set_.emplace(request.num_grasps, request.diversity);
  exact_acceptance_ = request.acceptance;
  exact_acceptance_.exact_penetration = true;  // the measures of a reported grasp are exact
  search_acceptance_ = exact_acceptance_;
  search_acceptance_.exact_penetration = false;  // verdicts stay exact (see AcceptanceOptions)
}

void OptimizerRun::Execute() {
  if (std::string why; TooSmallForAcceptance(object_, request_.acceptance, &why)) {
    too_small_reason_ = why;
    too_small_ = true;
    Finish();
    return;
  }
  const taxonomy::HandLayout layout = taxonomy::ComputeHandLayout(hand_);
  for (const taxonomy::GraspType type : request_.GraspTypesToTry()) {
    preforms_.push_back(taxonomy::MakePreforms(request_.virtual_primitive, {type}, layout));
    for (const taxonomy::Preform& p : preforms_.back()) {
      closing_only_ = closing_only_ && RealizesByClosing(hand_, p);
    }
  }
  sampler_.emplace(&preforms_, options_.trials_per_chain, options_.perturbation, request_.seed);
  RealizeOptions realize;
  // A realisation by closing takes many steps: it ends with the time limit, like the search.
  if (budget_.has_time_limit()) realize.stop = [this]() { return !budget_.TimeLeft(); };
  hand_stage_.emplace(object_, hand_, self_, request_.quality, search_acceptance_, realize,
                      &budget_, &data_);
  // A grasp set (K > 1) keeps every accepted grasp, so only a single best grasp can skip ties.
  if (!set_) {
    hand_stage_->set_filter(
        [this](const quality::RayShootingResult& rs, const taxonomy::PreformContacts& contacts) {
          return CannotEnterPool(rs, contacts);
        });
  }
  // Phase 1 (every plan): explore. Phase 2: improve the best unlimited_improvements grasps.
  // Phase 3 (only with a limit): the explorer and the improvers share the rest of the budget.
  while (budget_.Left()) {
    if (!phase3_) {
      if (!ExploreDone()) {
        ExploreOne();
        continue;
      }
      const int next = NextImprovement(options_.unlimited_improvements);
      if (next >= 0) {
        Improve(next);
        continue;
      }
      if (Rescue()) continue;
      if (!Limited()) break;
      phase3_ = true;
    }
    const int next = NextImprovement(options_.improve_pool);
    if (next >= 0 && ImproveWork() <= options_.improve_share * (ImproveWork() + ExploreWork())) {
      Improve(next);
      continue;
    }
    if (Rescue()) continue;
    if (consecutive_misses_ >= kMaxConsecutiveMisses && !budget_.has_time_limit()) break;
    ExploreOne();
  }
  Finish();
}

bool OptimizerRun::ExploreDone() {
  if (explore_evaluations_ >= options_.unlimited_max_evaluations) return true;
  if (closing_only_ && closing_realizations_ >= ClosingCap()) {
    return true;
  }
  if (consecutive_misses_ >= kMaxConsecutiveMisses) return true;
  return !pool_.empty() && explore_evaluations_ >= options_.unlimited_evaluations;
}

double OptimizerRun::Bound() const {
  if (pool_.empty()) return -std::numeric_limits<double>::infinity();
  const double J = pool_.front().grasp.quality.J;
  if (std::isinf(J)) return std::nextafter(1.0, 0.0);  // only J = ∞ (J_normalized 1) ties it
  const double Jt = J - kTieTolerance * std::abs(J);
  return std::nextafter(Jt / (1.0 + Jt), -1.0);  // J_normalized of a force-closure J
}

void OptimizerRun::ExploreOne() {
  const auto t0 = internal::QueryBudget::Clock::now();
  const internal::Sample s = sampler_->Next();
  const bool closing = RealizesByClosing(hand_, *s.preform);
  if (closing && !phase3_) {
    if (closing_realizations_ >= ClosingCap()) {
      sampler_->Report(-4.0);
      sampler_->EndChain();
      return;
    }
    ++closing_realizations_;
  }
  const long realizations = hand_stage_->realizations();
  const long evaluations = budget_.evaluations();
  const HandEvaluation e = hand_stage_->Evaluate(*s.preform, s.theta, Bound());
  sampler_->Report(e.merit);
  explore_evaluations_ += budget_.evaluations() - evaluations;
  consecutive_misses_ = e.outcome == Outcome::kRayMissed ? consecutive_misses_ + 1 : 0;
  if (e.outcome != Outcome::kRayMissed) any_contacts_ = true;
  if (e.outcome != Outcome::kRayMissed && e.outcome != Outcome::kNotForceClosure) {
    any_force_closure_ = true;
  }
  if (e.outcome == Outcome::kAccepted) {
    Candidate c;
    c.preform = s.preform;
    c.theta = s.theta;
    c.grasp = *e.grasp;
    c.climbed = c.polished = closing;  // the closing decides where it touches
    Offer(std::move(c));
  } else if (e.outcome == Outcome::kRayMissed) {
    last_ray_failure_ = e.reason;
  } else if (e.outcome == Outcome::kRejected) {
    last_acceptance_failure_ = e.reason;
    closest_.Offer(s.preform->type(), e.report, search_acceptance_, hand_, e.grasp->q);
    OfferRejected(s.preform, s.theta, e);
  }
  explore_work_ += kSampleCost + kRealizationCost * (hand_stage_->realizations() - realizations);
  result_->summary.explore_ms += MsSince(t0);
}

int OptimizerRun::NextImprovement(int pool_size) {
  const int pool = std::min<int>(static_cast<int>(pool_.size()), pool_size);
  for (int i = 0; i < pool; ++i) {
    const Candidate& c = pool_[i];
    const bool climb = options_.stages.nlopt && !c.climbed && c.preform->num_params() > 0;
    const bool polish = options_.stages.ipopt && !c.polished &&
                        request_.quality.model == quality::ContactModel::kPointWithFriction;
    if (climb || polish) return i;
  }
  return -1;
}

void OptimizerRun::Improve(int index) {
  if (options_.stages.nlopt && !pool_[index].climbed && pool_[index].preform->num_params() > 0) {
    Climb(index);
    return;  // the climb's best is the next candidate to polish
  }
  Polish(index);
}

void OptimizerRun::Climb(int index) {
  const auto t0 = internal::QueryBudget::Clock::now();
  pool_[index].climbed = true;
  const taxonomy::Preform& pf = *pool_[index].preform;
  const long realizations = hand_stage_->realizations();
  const long evaluations = budget_.evaluations();
  std::vector<Candidate> found;
  opt::NloptObjective f = [&](const Eigen::VectorXd& x, Eigen::VectorXd*, bool* stop) {
    const taxonomy::PreformVector theta(x);
    const HandEvaluation e = hand_stage_->Evaluate(pf, theta, Bound());
    if (e.outcome == Outcome::kAccepted) {
      Candidate c;
      c.preform = &pf;
      c.theta = theta;
      c.grasp = *e.grasp;
      c.origin = GraspOrigin::kNlopt;
      c.climbed = true;
      Offer(std::move(c));
    } else if (e.outcome == Outcome::kRejected) {
      closest_.Offer(pf.type(), e.report, search_acceptance_, hand_, e.grasp->q);
    }
    if (!budget_.Left()) *stop = true;
    return e.merit;
  };
  opt::NloptSettings ns;
  ns.algorithm = options_.nlopt_algorithm;
  ns.max_evaluations = options_.nlopt_evaluations;
  ns.initial_step_fraction = options_.nlopt_step_fraction;
  Eigen::VectorXd x = pool_[index].theta;
  const opt::NloptBackendDetails d = opt::NloptBackend::Maximize(
      f, Eigen::VectorXd(pf.lower()), Eigen::VectorXd(pf.upper()), ns, &x);
  result_->nlopt_details.push_back(d);
  ++result_->summary.nlopt_runs;
  result_->summary.nlopt_evaluations += d.evaluations;
  climb_work_ += kSampleCost * (budget_.evaluations() - evaluations) +
                 kRealizationCost * (hand_stage_->realizations() - realizations);
  result_->summary.nlopt_ms += MsSince(t0);
}

void OptimizerRun::Polish(int index, long max_evaluations) {
  const auto t0 = internal::QueryBudget::Clock::now();
  const double cpu0 = ThreadCpuMs();
  pool_[index].polished = true;
  // A grasp closed on the object has no pad-on-contact rows for the NLP to hold: the closing
  // realisation decides its joints.
  if (RealizesByClosing(hand_, *pool_[index].preform)) return;
  if (!polisher_) {
    internal::PolishSettings ps;
    ps.margin.formulation = options_.ipopt_formulation;
    ps.margin.max_iterations = options_.ipopt_max_iterations;
    ps.margin.tolerance = options_.ipopt_tolerance;
    ps.margin.hessian = options_.ipopt_hessian;
    ps.margin.mu_strategy = options_.ipopt_mu_strategy;
    ps.max_refinements = options_.ipopt_refinements;
    ps.nlp.penetration_allowance_m =
        options_.ipopt_penetration_fraction * request_.acceptance.max_penetration_m;
    ps.nlp.table_allowance_m =
        options_.ipopt_penetration_fraction * request_.acceptance.max_table_penetration_m;
    polisher_ = std::make_unique<internal::NlpPolisher>(
        object_, hand_, request_.quality, search_acceptance_, self_, ps, &budget_, &data_);
  }
  const Candidate start = pool_[index];
  const internal::PolishOutcome out = polisher_->Polish(
      *start.preform, start.theta, start.grasp, start.grasp.quality.J_normalized, max_evaluations);
  OptimizerSummary& s = result_->summary;
  ++s.ipopt_polishes;
  s.ipopt_solves += out.solves;
  s.ipopt_iterations += out.iterations;
  s.ipopt_evaluations += out.evaluations;
  for (const opt::IpoptBackendDetails& d : out.details) result_->ipopt_details.push_back(d);
  ipopt_work_ += kNlpEvaluationCost * static_cast<double>(out.evaluations);
  IpoptPolish record;
  record.start_J_normalized = out.start_J_normalized;
  record.result_J_normalized = out.end_J_normalized;
  record.solves = out.solves;
  record.iterations = out.iterations;
  record.evaluations = out.evaluations;
  record.ms = MsSince(t0);
  record.cpu_ms = ThreadCpuMs() - cpu0;
  record.note = out.note;
  if (out.grasp) {
    Candidate c;
    c.preform = start.preform;
    c.theta = out.theta;
    c.grasp = *out.grasp;
    c.origin = GraspOrigin::kIpopt;
    c.ipopt_start_J_normalized = start.grasp.quality.J_normalized;
    c.climbed = c.polished = true;
    // It improves when it ranks above its start (J, ties by ε).
    Candidate reference = start;
    record.improved = Ranks(&c, &reference);
    if (record.improved) {
      ++s.ipopt_improved;
      Offer(std::move(c));
    }
  }
  result_->polishes.push_back(std::move(record));
  s.ipopt_ms += MsSince(t0);
}

void OptimizerRun::OfferRejected(const taxonomy::Preform* preform,
                                 const taxonomy::PreformVector& theta, const HandEvaluation& e) {
  if (!options_.stages.ipopt || !e.grasp || RealizesByClosing(hand_, *preform)) return;
  // One start per preform variant (the closest), so the starts differ.
  const auto open = rejected_.begin() + static_cast<std::ptrdiff_t>(rescued_);
  const auto same = std::find_if(open, rejected_.end(),
                                 [&](const auto& r) { return r.second.preform == preform; });
  if (same != rejected_.end()) {
    if (same->first >= e.merit) return;
    rejected_.erase(same);
  }
  auto pos = std::find_if(rejected_.begin() + static_cast<std::ptrdiff_t>(rescued_),
                          rejected_.end(), [&](const auto& r) { return r.first < e.merit; });
  if (pos - rejected_.begin() >= options_.rescue_starts) return;
  Candidate c;
  c.preform = preform;
  c.theta = theta;
  c.grasp = *e.grasp;
  rejected_.insert(pos, {e.merit, std::move(c)});
  if (static_cast<int>(rejected_.size()) > options_.rescue_starts) rejected_.pop_back();
}

bool OptimizerRun::Rescue() {
  const long left = options_.rescue_max_evaluations - rescue_evaluations_;
  if (!pool_.empty() || rescued_ >= rejected_.size() || left < 2 ||
      request_.quality.model != quality::ContactModel::kPointWithFriction ||
      explore_evaluations_ < options_.unlimited_evaluations) {
    return false;
  }
  // A rejected start: any accepted force-closure solution counts (the start's J is no floor).
  Candidate start = rejected_[rescued_++].second;
  start.grasp.quality.J = 0;
  start.grasp.quality.J_normalized = 0;
  pool_.push_back(std::move(start));
  const long evaluations = budget_.evaluations();
  Polish(0, left);
  rescue_evaluations_ += budget_.evaluations() - evaluations;
  pool_.erase(std::remove_if(pool_.begin(), pool_.end(),
                             [](const Candidate& c) { return c.origin != GraspOrigin::kIpopt; }),
              pool_.end());
  for (Candidate& c : pool_) c.climbed = true;
  return true;
}

double OptimizerRun::Epsilon(Candidate* c) {
  if (!c->has_epsilon) {
    std::vector<int> facet;
    c->grasp.quality.epsilon = ReportedQuality(object_, c->grasp, request_.quality, &facet).epsilon;
    c->has_epsilon = true;
    if (!facet.empty() &&
        std::find(epsilon_facets_.begin(), epsilon_facets_.end(), facet) == epsilon_facets_.end()) {
      epsilon_facets_.push_back(facet);
    }
    explore_work_ += kEpsilonCost;
  }
  return c->grasp.quality.epsilon;
}

double OptimizerRun::EpsilonBound(Candidate* c) {
  if (!c->epsilon_bound) {
    // Ties of J on one object (box pinches on parallel faces) mostly share the contact edges
    // whose wrenches span their weakest facet: the same points of the new grasp give its ε, or
    // an upper bound when they span another hyperplane.
    c->epsilon_bound = quality::EpsilonUpperBound(
        ReportedWrenchPoints(object_, c->grasp, request_.quality), epsilon_facets_);
  }
  return *c->epsilon_bound;
}

bool OptimizerRun::CannotEnterPool(const quality::RayShootingResult& rs,
                                   const taxonomy::PreformContacts& contacts) {
  if (pool_.size() < kPoolSize || epsilon_facets_.empty()) return false;
  std::optional<double> bound;
  for (Candidate& m : pool_) {
    const int cmp = CompareJ(rs.J, m.grasp.quality.J);
    if (cmp > 0) return false;
    if (cmp < 0) continue;
    if (!bound) {
      // The contacts the realised grasp would keep.
      std::vector<quality::Contact> cs;
      for (int i = 0; i < contacts.count; ++i) cs.push_back(contacts.contacts[i].contact);
      try {
        bound = quality::EpsilonUpperBound(ReportedWrenchPoints(object_, cs, request_.quality),
                                           epsilon_facets_);
      } catch (const std::invalid_argument&) {
        return false;  // contacts the quality check refuses: realise, so the usual path reports
      }
    }
    if (!(*bound < Epsilon(&m) - kEpsilonBoundMargin)) return false;
  }
  return true;
}

bool OptimizerRun::Ranks(Candidate* a, Candidate* b) {
  const int cmp = CompareJ(a->grasp.quality.J, b->grasp.quality.J);
  if (cmp != 0) return cmp > 0;
  // A tie ranks by ε. When a's bound already lies below b's ε (by more than round-off), a cannot
  // rank above b and its hull (a 6-D Qhull, most of a box query's time) is not needed.
  const double eb = Epsilon(b);
  if (!a->has_epsilon && EpsilonBound(a) < eb - kEpsilonBoundMargin) return false;
  return Epsilon(a) > eb;
}

bool OptimizerRun::Offer(Candidate c) {
  if (set_) set_->Offer(c.grasp);
  // Position among the pool (best first): J, ties broken by ε.
  size_t pos = 0;
  while (pos < pool_.size() && !Ranks(&c, &pool_[pos])) ++pos;
  const bool best = pos == 0;
  const double previous_J =
      pool_.empty() ? -std::numeric_limits<double>::infinity() : pool_.front().grasp.quality.J;
  pool_.insert(pool_.begin() + static_cast<std::ptrdiff_t>(pos), std::move(c));
  if (pool_.size() > kPoolSize) pool_.pop_back();
  // The anytime trace: each time the best accepted J rises.
  if (best && request_.on_progress && pool_.front().grasp.quality.J > previous_J) {
    request_.on_progress(
        PlanProgress{budget_.ElapsedMs(), budget_.evaluations(), pool_.front().grasp.quality.J});
  }
  return best;
}

void OptimizerRun::Finish() {
  OptimizerSummary& s = result_->summary;
  PlanResult& plan = result_->plan;
  // The reported quality is the quality library's full evaluation of the final contacts (with ε
  // and the hull volume), never a solver's value; acceptance is re-checked with exact measures.
  for (Candidate& c : pool_) {
    AddTouchingContacts(object_, hand_, exact_acceptance_, &c.grasp, &data_);
    c.grasp.quality = ReportedQuality(object_, c.grasp, request_.quality);
    const AcceptanceReport rep =
        CheckAcceptance(object_, hand_, self_, c.grasp, exact_acceptance_, &data_);
    if (!rep.accepted) {
      last_acceptance_failure_ = rep.reason + ", in the exact re-check of the best grasp";
      closest_.Offer(c.grasp.type, rep, exact_acceptance_, hand_, c.grasp.q);
      continue;
    }
    StoreAcceptanceMeasures(rep, &c.grasp);
    plan.grasp = c.grasp;
    plan.grasps = {c.grasp};
    s.origin = c.origin;
    s.ipopt_start_J_normalized = c.ipopt_start_J_normalized;
    break;
  }
  if (set_ && plan.grasp) {
    plan.grasps = FinalizeGrasps(set_->Take(), object_, hand_, self_, request_.quality,
                                 request_.acceptance, &data_, &last_acceptance_failure_);
    // Best first as with K = 1: J, ties (kTieTolerance) broken by ε. The collector ranks by
    // J_normalized alone, so the grasp K = 1 returns leads the set, replacing any near it.
    const PlannedGrasp& best = *plan.grasp;
    plan.grasps.erase(
        std::remove_if(plan.grasps.begin(), plan.grasps.end(),
                       [&](const PlannedGrasp& g) {
                         return NearGrasps(g, best, request_.diversity) ||
                                (g.X_OH.matrix() == best.X_OH.matrix() && g.q == best.q);
                       }),
        plan.grasps.end());
    plan.grasps.insert(plan.grasps.begin(), best);
    if (static_cast<int>(plan.grasps.size()) > request_.num_grasps) {
      plan.grasps.resize(request_.num_grasps);
    }
    std::stable_sort(plan.grasps.begin() + 1, plan.grasps.end(),
                     [](const PlannedGrasp& a, const PlannedGrasp& b) {
                       const int cmp = CompareJ(a.quality.J, b.quality.J);
                       return cmp != 0 ? cmp > 0 : a.quality.epsilon > b.quality.epsilon;
                     });
  }
  if (sampler_) {
    s.samples = sampler_->samples();
    s.chains = sampler_->chains();
  }
  if (hand_stage_) {
    s.realizations = hand_stage_->realizations();
    s.ik_iterations = hand_stage_->ik_iterations();
  }
  s.quality_evaluations = budget_.evaluations();
  s.time_limit_hit = budget_.time_hit();
  s.evaluation_limit_hit = budget_.evaluation_hit();
  plan.stats.quality_evaluations = budget_.evaluations();
  plan.stats.solver_iterations = s.ik_iterations + s.nlopt_evaluations + s.ipopt_iterations;
  plan.stats.seeds_tried = s.chains;
  if (plan.grasp) {
    plan.status = PlanStatus::kSuccess;
    plan.message =
        internal::AcceptedMessage(plan.grasp->type, plan.grasp->quality.J, budget_.evaluations(),
                                  static_cast<int>(plan.grasps.size()));
  } else if (too_small_) {
    plan.status = PlanStatus::kUnreachable;
    plan.message = too_small_reason_;
  } else if (budget_.time_hit() && s.realizations > 0) {
    // The search went on until the limit and every grasp it realised was rejected.
    plan.status = PlanStatus::kUnreachable;
    plan.message = UnreachableSentence();
  } else if (budget_.time_hit()) {
    plan.status = PlanStatus::kTimeLimit;
    plan.message = "the time limit ran out before any grasp was accepted";
  } else if (!any_force_closure_) {
    plan.status = PlanStatus::kNoForceClosure;
    plan.message = internal::NoForceClosureMessage(any_contacts_, last_ray_failure_);
  } else {
    plan.status = PlanStatus::kUnreachable;
    plan.message = UnreachableSentence();
  }
  s.time_ms = budget_.ElapsedMs();
  plan.stats.time_ms = s.time_ms;
}

}  // namespace

std::string StagesName(const OptimizerStages& stages) {
  if (stages.nlopt && stages.ipopt) return "nlopt,ipopt";
  if (stages.nlopt) return "nlopt";
  if (stages.ipopt) return "ipopt";
  return "none";
}

OptimizerStages ParseStages(std::string_view list) {
  OptimizerStages s{false, false};
  size_t start = 0;
  while (start <= list.size()) {
    const size_t end = std::min(list.find(',', start), list.size());
    const std::string_view name = list.substr(start, end - start);
    if (name == "nlopt") {
      s.nlopt = true;
    } else if (name == "ipopt") {
      s.ipopt = true;
    } else if (name != "none" || list != "none") {
      throw std::invalid_argument("stages: unknown stage '" + std::string(name) +
                                  "' (nlopt, ipopt, none)");
    }
    start = end + 1;
  }
  return s;
}

std::string_view GraspOriginName(GraspOrigin origin) {
  switch (origin) {
    case GraspOrigin::kSampler:
      return "sampler";
    case GraspOrigin::kNlopt:
      return "nlopt";
    case GraspOrigin::kIpopt:
      return "ipopt";
  }
  return "sampler";
}

bool OptimizerOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  if (trials_per_chain < 1) return fail("trials_per_chain: must be >= 1");
  if (!(perturbation > 0 && perturbation <= 1)) return fail("perturbation: must be in (0, 1]");
  if (unlimited_evaluations < 1) return fail("unlimited_evaluations: must be >= 1");
  if (unlimited_max_evaluations < unlimited_evaluations) {
    return fail("unlimited_max_evaluations: must be >= unlimited_evaluations");
  }
  if (unlimited_improvements < 0) return fail("unlimited_improvements: must be >= 0");
  if (unlimited_closing_realizations < 0) {
    return fail("unlimited_closing_realizations: must be >= 0");
  }
  if (unlimited_closing_only_realizations < 0) {
    return fail("unlimited_closing_only_realizations: must be >= 0");
  }
  if (unlimited_closing_only_max_realizations < unlimited_closing_only_realizations) {
    return fail(
        "unlimited_closing_only_max_realizations: must be >= unlimited_closing_only_realizations");
  }
  if (rescue_starts < 0) return fail("rescue_starts: must be >= 0");
  if (rescue_max_evaluations < 0) return fail("rescue_max_evaluations: must be >= 0");
  if (!(improve_share >= 0 && improve_share <= 1)) return fail("improve_share: must be in [0, 1]");
  if (improve_pool < 1) return fail("improve_pool: must be >= 1");
  if (nlopt_evaluations < 1) return fail("nlopt_evaluations: must be >= 1");
  if (!(nlopt_step_fraction > 0 && nlopt_step_fraction <= 1)) {
    return fail("nlopt_step_fraction: must be in (0, 1]");
  }
  if (ipopt_max_iterations < 1) return fail("ipopt_max_iterations: must be >= 1");
  if (!(ipopt_tolerance > 0)) return fail("ipopt_tolerance: must be > 0");
  if (ipopt_refinements < 0) return fail("ipopt_refinements: must be >= 0");
  if (!(ipopt_penetration_fraction >= 0 && ipopt_penetration_fraction <= 1)) {
    return fail("ipopt_penetration_fraction: must be in [0, 1]");
  }
  return true;
}

std::string OptimizerSummary::BriefReport() const {
  std::ostringstream s;
  s << "time " << time_ms << " ms (explore " << explore_ms << ", nlopt " << nlopt_ms << ", ipopt "
    << ipopt_ms << "), " << quality_evaluations << " quality evaluations, " << samples
    << " samples in " << chains << " chains, " << realizations << " realisations, " << nlopt_runs
    << " NLopt runs (" << nlopt_evaluations << " evaluations), " << ipopt_polishes
    << " Ipopt polishes (" << ipopt_improved << " improved, " << ipopt_solves << " solves, "
    << ipopt_iterations << " iterations)"
    << (origin ? ", grasp from " + std::string(GraspOriginName(*origin)) : std::string())
    << (time_limit_hit ? ", time limit hit" : "")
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
  OptimizerResult result;
  OptimizerRun(request, options, &result).Execute();
  return result;
}

}  // namespace trigrasp::planning
