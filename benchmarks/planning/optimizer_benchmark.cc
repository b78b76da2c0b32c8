// The optimiser (planning::PlanOptimize) against the paper's random planner on the
// four primitives, the cup, the flask and the 24 bundled YCB scans; barrett8, μ = 0.5, one thread.
//
//   optimizer_benchmark                      Google Benchmark timings of PlanOptimize per object
//   optimizer_benchmark --table [--filter S] the comparison table (markdown) instead:
//     per object: optimiser status, time, J; the random planner with the same wall time (it keeps
//     sampling until the time is up, j_threshold = 1e9) and the random planner run to its own end
//     (defaults: first accepted grasp with J ≥ 0.1) with the time it needed.
//   optimizer_benchmark --compare-nlopt [--filter S]  θ stage with BOBYQA, COBYLA, SBPLX, SLSQP
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/optimizer.h"
#include "planning/plan_request.h"
#include "planning/random_planner.h"

namespace {

using namespace trigrasp;

std::vector<std::string> Objects() {
  std::vector<std::string> objects = {
      "sphere:0.04", "box:0.05,0.05,0.12", "cylinder:0.035,0.14", "cone:0.045,0.02,0.14", "cup",
      "flask"};
  const char* ycb[] = {
      "002_master_chef_can", "003_cracker_box",   "004_sugar_box",    "005_tomato_soup_can",
      "006_mustard_bottle",  "007_tuna_fish_can", "009_gelatin_box",  "011_banana",
      "013_apple",           "017_orange",        "019_pitcher_base", "021_bleach_cleanser",
      "022_windex_bottle",   "024_bowl",          "025_mug",          "035_power_drill",
      "036_wood_block",      "037_scissors",      "040_large_marker", "048_hammer",
      "054_softball",        "056_tennis_ball",   "058_golf_ball",    "061_foam_brick"};
  for (const char* name : ycb) {
    objects.push_back(std::string(TRIGRASP_SOURCE_DIR) + "/meshes/data/ycb/" + name + ".obj");
  }
  return objects;
}

std::string ShortName(const std::string& spec) {
  const size_t slash = spec.find_last_of('/');
  std::string s = slash == std::string::npos ? spec : spec.substr(slash + 1);
  if (s.size() > 4 && s.substr(s.size() - 4) == ".obj") s.resize(s.size() - 4);
  return s;
}

const kinematics::HandModel& Hand() {
  static const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  return hand;
}

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Non-inlined wrapper so the optimiser cannot drop the call.
__attribute__((noinline)) planning::OptimizerResult Plan(const planning::PlanRequest& request) {
  return planning::PlanOptimize(request);
}

void BM_PlanOptimize(benchmark::State& state, const std::string& spec) {
  const meshes::ObjectModel object = meshes::LoadObject(spec);
  // The fit is a property of the object (computed once, as a caller planning it would).
  const planning::PlanRequest request = planning::MakePlanRequest(object, Hand());
  double J = 0;
  int accepted = 0;
  for (auto _ : state) {
    const planning::OptimizerResult r = Plan(request);
    accepted = r.is_success();
    J = r.plan.grasp ? r.plan.grasp->quality.J : -1;
    benchmark::DoNotOptimize(J);
  }
  state.counters["accepted"] = accepted;
  state.counters["J"] = J;
}

double Percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0;
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = static_cast<size_t>(std::ceil(idx));
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

// CPU time of the calling thread [ms] (what the planner used, whatever the machine's load).
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// First time a trace reaches J to 0.1 % (J ≥ 0.999·J_target): on box faces both planners
// saturate at the same ceiling (J ≈ 2.98-3.00) and differ only in the fourth digit; +inf when
// it never does.
double TimeToReach(const std::vector<planning::PlanProgress>& trace, double J) {
  for (const planning::PlanProgress& p : trace) {
    if (p.J >= J * (1 - 1e-3)) return p.time_ms;
  }
  return INFINITY;
}

// The comparison table. Time per query is PlanOptimize of a request whose virtual primitive is
// already fitted (the fit is a property of the object and is timed separately, as for PlanRandom).
// Speed-ups are times to reach the random planner's final J, from both planners' anytime traces
// (on_progress): (a) against the random planner with its defaults (it stops at its first
// accepted grasp with J ≥ 0.1), (b) both planners given the same fixed budget (kRandomBudgetMs;
// random with j_threshold = 1e9 so it keeps sampling, the optimiser with a time limit so it
// keeps searching): random's final J is reached at the time of its last improvement, the
// optimiser's time to it is read off its own trace. 0 = the optimiser never reaches that J.
int Table(const std::string& filter) {
  constexpr double kRandomBudgetMs = 1000;
  std::printf(
      "| object | fit ms | opt status | opt ms | opt CPU ms | opt J | random J (same time) | J "
      "ratio | random J (defaults) | random ms | speed-up (a) | random J (1 s) | random ms to it | "
      "opt J (1 s) | opt ms to it | speed-up (b) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<double> times, cpu_times, ratios, speedups_a, speedups_b;
  int prim_ok = 0, prim_n = 0, ycb_ok = 0, ycb_n = 0;
  for (const std::string& spec : Objects()) {
    if (!filter.empty() && spec.find(filter) == std::string::npos) continue;
    const meshes::ObjectModel object = meshes::LoadObject(spec);
    auto t0 = std::chrono::steady_clock::now();
    const planning::PlanRequest request = planning::MakePlanRequest(object, Hand());
    const double t_fit = Ms(t0);
    std::vector<planning::PlanProgress> opt_trace;
    planning::PlanRequest oo = request;
    oo.on_progress = [&](const planning::PlanProgress& p) { opt_trace.push_back(p); };
    t0 = std::chrono::steady_clock::now();
    const double cpu0 = ThreadCpuMs();
    const planning::OptimizerResult r = planning::PlanOptimize(oo);
    const double t_opt = Ms(t0);
    const double cpu_opt = ThreadCpuMs() - cpu0;
    cpu_times.push_back(cpu_opt);
    const double J_opt = r.plan.grasp ? r.plan.grasp->quality.J : 0.0;
    times.push_back(t_opt);
    const bool is_ycb = spec.find("/ycb/") != std::string::npos;
    (is_ycb ? ycb_n : prim_n)++;
    if (r.is_success()) (is_ycb ? ycb_ok : prim_ok)++;
    // Random planner, same wall time, keeps the best accepted grasp until the time is up.
    planning::PlanRequest same_time = request;
    same_time.budget.time_limit_ms = t_opt;
    planning::RandomPlannerOptions ro;
    ro.j_threshold = 1e9;  // never "good enough": keep sampling until the time is up
    ro.max_rounds = 1000000;
    const planning::PlanResult same = planning::PlanRandom(same_time, ro);
    const double J_same = same.grasp ? same.grasp->quality.J : 0.0;
    const double ratio = J_same > 0 ? J_opt / J_same : (J_opt > 0 ? INFINITY : NAN);
    if (!std::isnan(ratio)) ratios.push_back(ratio);
    // (a) Random planner to its own end (defaults).
    t0 = std::chrono::steady_clock::now();
    const planning::PlanResult own = planning::PlanRandom(request);
    const double t_rand = Ms(t0);
    const double J_own = own.grasp ? own.grasp->quality.J : 0.0;
    const double t_opt_a = own.grasp ? TimeToReach(opt_trace, J_own) : INFINITY;
    const double speedup_a = std::isfinite(t_opt_a) ? t_rand / t_opt_a : 0.0;
    if (own.grasp) speedups_a.push_back(speedup_a);
    // (b) Random planner with a fixed budget, anytime trace.
    std::vector<planning::PlanProgress> rand_trace;
    planning::PlanRequest rb = request;
    rb.budget.time_limit_ms = kRandomBudgetMs;
    rb.on_progress = [&](const planning::PlanProgress& p) { rand_trace.push_back(p); };
    planning::PlanRandom(rb, ro);
    const double J_b = rand_trace.empty() ? 0.0 : rand_trace.back().J;
    const double t_rand_b = rand_trace.empty() ? INFINITY : rand_trace.back().time_ms;
    // The optimiser with the same budget (it then keeps searching until the time is up).
    std::vector<planning::PlanProgress> opt_trace_b;
    planning::PlanRequest ob = request;
    ob.budget.time_limit_ms = kRandomBudgetMs;
    ob.on_progress = [&](const planning::PlanProgress& p) { opt_trace_b.push_back(p); };
    const planning::OptimizerResult rb_opt = planning::PlanOptimize(ob);
    const double J_opt_b = rb_opt.plan.grasp ? rb_opt.plan.grasp->quality.J : 0.0;

    const double t_opt_b = rand_trace.empty() ? INFINITY : TimeToReach(opt_trace_b, J_b);
    const double speedup_b = std::isfinite(t_opt_b) ? t_rand_b / t_opt_b : 0.0;
    if (!rand_trace.empty()) speedups_b.push_back(speedup_b);
    std::printf(
        "| %s | %.1f | %s | %.1f | %.1f | %.3f | %.3f | %.2f | %.3f | %.1f | %.1f | %.3f | %.1f | "
        "%.3f | %.1f | %.1f |\n",
        ShortName(spec).c_str(), t_fit,
        std::string(planning::PlanStatusName(r.plan.status)).c_str(), t_opt, cpu_opt, J_opt, J_same,
        ratio, J_own, t_rand, speedup_a, J_b, t_rand_b, J_opt_b,
        std::isfinite(t_opt_b) ? t_opt_b : -1.0, speedup_b);
    std::fflush(stdout);
  }
  std::printf(
      "\naccepted: primitives+procedural %d/%d, YCB %d/%d; time per query median %.1f ms, "
      "p95 %.1f ms (CPU: median %.1f ms, p95 %.1f ms); median J ratio (equal time) %.2f; median "
      "speed-up to random's final J: "
      "(a) defaults %.1fx, (b) %.0f ms budget %.1fx (0 = not reached)\n",
      prim_ok, prim_n, ycb_ok, ycb_n, Percentile(times, 0.5), Percentile(times, 0.95),
      Percentile(cpu_times, 0.5), Percentile(cpu_times, 0.95), Percentile(ratios, 0.5),
      Percentile(speedups_a, 0.5), kRandomBudgetMs, Percentile(speedups_b, 0.5));
  return 0;
}

// θ stage only: which NLopt algorithm gives the best J_normalized per evaluation and time.
int CompareNlopt(const std::string& filter) {
  const opt::NloptAlgorithm algorithms[] = {
      opt::NloptAlgorithm::kBobyqa, opt::NloptAlgorithm::kCobyla, opt::NloptAlgorithm::kSbplx,
      opt::NloptAlgorithm::kSlsqp};
  std::printf(
      "| object | algorithm | best J_normalized | screened | evaluations | θ-stage ms "
      "|\n|---|---|---|---|---|---|\n");
  std::vector<std::vector<double>> gains(4), ms(4);
  for (const std::string& spec : Objects()) {
    if (!filter.empty() && spec.find(filter) == std::string::npos) continue;
    const meshes::ObjectModel object = meshes::LoadObject(spec);
    const planning::PlanRequest request = planning::MakePlanRequest(object, Hand());
    for (int a = 0; a < 4; ++a) {
      planning::OptimizerOptions o;
      o.nlopt_algorithm = algorithms[a];
      o.run_ipopt_stage = false;
      o.hand_stage_seeds = 1;
      const planning::OptimizerResult r = planning::PlanOptimize(request, o);
      double best = -2, screened = -2;
      for (const planning::SeedOutcome& s : r.seeds) {
        best = std::max(best, s.nlopt_J_normalized);
        screened = std::max(screened, s.screened_J_normalized);
      }
      gains[a].push_back(best - screened);
      ms[a].push_back(r.summary.nlopt_stage_ms);
      std::printf("| %s | %s | %.4f | %.4f | %ld | %.2f |\n", ShortName(spec).c_str(),
                  std::string(opt::NloptAlgorithmName(algorithms[a])).c_str(), best, screened,
                  r.summary.quality_evaluations, r.summary.nlopt_stage_ms);
    }
  }
  for (int a = 0; a < 4; ++a) {
    std::printf("%s: median gain over screening %.4f, median θ-stage %.2f ms\n",
                std::string(opt::NloptAlgorithmName(algorithms[a])).c_str(),
                Percentile(gains[a], 0.5), Percentile(ms[a], 0.5));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string filter;
  bool table = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--table") == 0) table = true;
    if (std::strcmp(argv[i], "--filter") == 0 && i + 1 < argc) filter = argv[++i];
  }
  if (table) return Table(filter);
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--compare-nlopt") == 0) return CompareNlopt(filter);
  }
  for (const std::string& spec : Objects()) {
    benchmark::RegisterBenchmark(("BM_PlanOptimize/" + ShortName(spec)).c_str(), BM_PlanOptimize,
                                 spec)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3)
        ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
