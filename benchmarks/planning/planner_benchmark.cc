// planner_benchmark: the optimiser (planning::PlanOptimize) against the paper's random re-sampling
// (planning::PlanRandom) on primitives, procedural objects and the bundled YCB scans, at equal
// time budgets and at equal numbers of quality evaluations, with every accepted grasp replayed
// in MuJoCo (physics/). Writes runs.csv, summary.md and gnuplot data files into the
// results folder. See scripts/benchmark (full run + plots) and --smoke (CTest).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/planning/bench_common.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "physics/grasp_validation.h"
#include "physics/physics_object.h"
#include "physics/push_ladder.h"
#include "planning/plan_request.h"
#include "planning/planner.h"

namespace trigrasp::benchmarks {
namespace {

namespace fs = std::filesystem;

struct Config {
  bool smoke = false;
  std::string out_dir = "results/planner";
  std::string hand = "barrett8";
  int seeds = 3;
  double time_ms = 1000;   // equal time budget (and the largest rung of the ladder)
  long evaluations = 300;  // equal evaluation budget
  // J-vs-time budgets [ms], read off the equal-time run's trace (free, so dense).
  std::vector<double> ladder = {2, 5, 10, 25, 50, 100, 250, 500, 1000};
  bool physics = true;
  std::string only;     // substring filter on object names
  std::string classes;  // comma list of object classes, "" = all
  // Physics replay settings (defaults: the validation protocol of physics/); stress runs raise
  // the load.
  double push_g = 1.0;  // push force in units of the object's weight
  double sliding_friction = 0.6;
  std::string planners = "optimize,random";
};

struct Run {
  std::string object, klass, planner, budget;  // budget: "time" | "evals" | "ladder"
  double budget_value = 0;
  int seed = 0;
  std::string status, type;
  bool accepted = false;
  double J = std::numeric_limits<double>::quiet_NaN();
  double J_normalized = std::numeric_limits<double>::quiet_NaN();
  double epsilon = std::numeric_limits<double>::quiet_NaN();
  double time_ms = 0;
  long evaluations = 0, iterations = 0;
  int seeds_tried = 0;
  double time_to_first_ms = std::numeric_limits<double>::quiet_NaN();
  bool validated = false, held = false;
  std::string failed_phase;
  double max_push_held_g = std::numeric_limits<double>::quiet_NaN();  // push ladder
  int replays = 0;
  double physics_ms = 0;
};

std::vector<ObjectCase> AllObjects(const Config& cfg) {
  if (!cfg.smoke) return TrainingObjects();
  return {{"sphere:0.04", "sphere_0.04", "sphere"},
          {"box:0.06,0.04,0.2", "box_0.06x0.04x0.2", "box"}};
}

// The protocol's verdict at cfg.push_g and the push ladder's largest push held in every
// direction (physics::RunPushLadder).
void Validate(const Config& cfg, const kinematics::HandModel& hand,
              const physics::PhysicsObject& object, const planning::PlannedGrasp& grasp, Run* r) {
  const auto t0 = std::chrono::steady_clock::now();
  physics::ValidationOptions options;
  options.push_acceleration = 9.81 * cfg.push_g;
  options.sliding_friction = cfg.sliding_friction;
  const physics::PushLadderResult v =
      physics::RunPushLadder(hand, object, grasp.X_OH, hand.JointValues(grasp.q), options);
  r->physics_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  r->validated = true;
  r->held = v.held;
  r->failed_phase = v.held ? "" : std::string(physics::PhaseName(v.failed_phase));
  r->max_push_held_g = v.max_push_held_g;
  r->replays = v.replays;
}

// One planner call: the row for the CSV and the grasp (for the physics replay).
struct PlanWithGrasp {
  Run run;
  std::optional<planning::PlannedGrasp> grasp;
};

PlanWithGrasp Plan(const std::string& planner, const planning::PlanRequest& base, double time_ms,
                   long evaluations, int seed,
                   std::vector<planning::PlanProgress>* trace = nullptr) {
  planning::PlanRequest request = base;
  request.budget.time_limit_ms = time_ms;
  request.budget.max_evaluations = evaluations;
  request.seed = static_cast<std::uint64_t>(seed);
  request.on_progress = [trace](const planning::PlanProgress& p) {
    if (trace != nullptr) trace->push_back(p);
  };
  planning::PlannerOptions options;
  options.planner = planning::PlannerKindFromName(planner);
  options.random.max_rounds = 1000000;
  // Equal budgets: the random planner keeps sampling instead of stopping at J >= 0.1.
  options.random.j_threshold = 1e9;
  PlanWithGrasp out;
  const planning::PlanResult result = planning::Plan(request, options);
  Run& r = out.run;
  r.planner = planner;
  r.seed = seed;
  r.status = std::string(planning::PlanStatusName(result.status));
  r.accepted = result.status == planning::PlanStatus::kSuccess && result.grasp.has_value();
  r.time_ms = result.stats.time_ms;
  r.evaluations = result.stats.quality_evaluations;
  r.iterations = result.stats.solver_iterations;
  r.seeds_tried = result.stats.seeds_tried;
  if (r.accepted) {
    out.grasp = *result.grasp;
    r.type = std::string(taxonomy::GraspTypeName(out.grasp->type));
    r.J = out.grasp->quality.J;
    r.J_normalized = out.grasp->quality.J_normalized;
    r.epsilon = out.grasp->quality.epsilon;
  }
  return out;
}

void WriteCsv(const std::string& path, const std::vector<Run>& runs) {
  std::ofstream f(path);
  f << "object,class,planner,budget,budget_value,seed,status,accepted,type,J,J_normalized,"
       "epsilon,time_ms,evaluations,iterations,seeds_tried,time_to_first_ms,validated,held,"
       "failed_phase,max_push_held_g,physics_replays,physics_ms\n";
  // Object names may hold commas (primitive specs): quote that field (RFC 4180).
  for (const Run& r : runs) {
    f << '"' << r.object << '"' << ',' << r.klass << ',' << r.planner << ',' << r.budget << ','
      << Num(r.budget_value, 8) << ',' << r.seed << ',' << r.status << ',' << r.accepted << ','
      << r.type << ',' << Num(r.J, 8) << ',' << Num(r.J_normalized, 8) << ',' << Num(r.epsilon, 8)
      << ',' << Num(r.time_ms, 6) << ',' << r.evaluations << ',' << r.iterations << ','
      << r.seeds_tried << ',' << Num(r.time_to_first_ms, 6) << ',' << r.validated << ',' << r.held
      << ',' << r.failed_phase << ',' << Num(r.max_push_held_g, 3) << ',' << r.replays << ','
      << Num(r.physics_ms, 6) << '\n';
  }
}

struct Agg {
  int runs = 0, accepted = 0, validated = 0, held = 0, held_3g = 0;
  std::vector<double> J, eps, time, evals, first, push;
};

void Add(Agg* a, const Run& r) {
  ++a->runs;
  a->time.push_back(r.time_ms);
  a->evals.push_back(static_cast<double>(r.evaluations));
  if (!std::isnan(r.time_to_first_ms)) a->first.push_back(r.time_to_first_ms);
  if (r.accepted) {
    ++a->accepted;
    a->J.push_back(r.J);
    a->eps.push_back(r.epsilon);
  }
  if (r.validated) {
    ++a->validated;
    a->held += r.held;
    a->held_3g += r.max_push_held_g >= 3.0;
    a->push.push_back(r.max_push_held_g);
  }
}

std::string Pct(int k, int n) {
  if (n == 0) return "–";
  std::ostringstream s;
  s << k << "/" << n << " (" << std::lround(100.0 * k / n) << " %)";
  return s.str();
}

void WriteSummary(const Config& cfg, const std::string& dir, const std::vector<Run>& runs,
                  double wall_s, const std::string& header) {
  std::ofstream f(dir + "/summary.md");
  f << "# Planner benchmark\n\n" << header << "\n";
  f << "Hand `" << cfg.hand << "`, " << cfg.seeds << " seed(s) per object, equal time budget "
    << cfg.time_ms << " ms, equal evaluation budget " << cfg.evaluations
    << " quality evaluations (time cap 30 s)" << (cfg.smoke ? ", **smoke mode**" : "")
    << ". Accepted grasps are replayed in MuJoCo (" << cfg.push_g
    << " g pushes along ±x, ±y, ±z, sliding friction " << cfg.sliding_friction
    << ", held if the object moves < 2 cm and turns < 15°), then the push ladder finds the largest "
       "of 0.5, 1, 2, 3, 5, 8 g held in every direction. Wall time "
    << Num(wall_s, 3) << " s.\n\n";
  f << "J: median over accepted grasps (contract §3; `inf` when d = 0). Time to first: when the "
       "equal-time run's anytime trace (both planners' `on_progress`) first held an accepted "
       "grasp. J vs time: the best J of that trace within each of ";
  for (size_t i = 0; i < cfg.ladder.size(); ++i) f << (i ? ", " : "") << cfg.ladder[i];
  f << " ms.\n\n";

  for (const char* budget : {"time", "evals"}) {
    f << "## Per object class, equal " << (std::string(budget) == "time" ? "time" : "evaluations")
      << " budget\n\n";
    f << "| class | planner | accepted | median J | median ε | median time [ms] | median "
         "evaluations | median time to first [ms] | physics hold | median push held [g] | "
         "holds 3 g |\n";
    f << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::map<std::pair<std::string, std::string>, Agg> by_class;
    for (const Run& r : runs) {
      if (r.budget != budget) continue;
      Add(&by_class[{r.klass, r.planner}], r);
    }
    for (const auto& [key, a] : by_class) {
      f << "| " << key.first << " | " << key.second << " | " << Pct(a.accepted, a.runs) << " | "
        << Num(Median(a.J), 3) << " | " << Num(Median(a.eps), 3) << " | " << Num(Median(a.time), 4)
        << " | " << Num(Median(a.evals), 4) << " | " << Num(Median(a.first), 4) << " | "
        << Pct(a.held, a.validated) << " | " << Num(Median(a.push), 3) << " | "
        << Pct(a.held_3g, a.validated) << " |\n";
    }
    f << "\n";
  }

  f << "## Per object (equal time budget)\n\n";
  f << "| object | class | planner | accepted | median J | median ε | median time [ms] | hold "
       "| median push held [g] |\n|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::tuple<std::string, std::string, std::string>, Agg> by_object;
  std::vector<std::tuple<std::string, std::string, std::string>> order;
  for (const Run& r : runs) {
    if (r.budget != "time") continue;
    auto key = std::make_tuple(r.object, r.klass, r.planner);
    if (!by_object.count(key)) order.push_back(key);
    Add(&by_object[key], r);
  }
  for (const auto& key : order) {
    const Agg& a = by_object[key];
    f << "| " << std::get<0>(key) << " | " << std::get<1>(key) << " | " << std::get<2>(key) << " | "
      << Pct(a.accepted, a.runs) << " | " << Num(Median(a.J), 3) << " | " << Num(Median(a.eps), 3)
      << " | " << Num(Median(a.time), 4) << " | " << Pct(a.held, a.validated) << " | "
      << Num(Median(a.push), 3) << " |\n";
  }
  f << "\n## Physics failures (equal time budget)\n\n";
  std::map<std::pair<std::string, std::string>, int> failures;
  for (const Run& r : runs) {
    if (r.budget == "time" && r.validated && !r.held) ++failures[{r.planner, r.failed_phase}];
  }
  if (failures.empty()) f << "none\n";
  for (const auto& [key, n] : failures) {
    f << "- " << key.first << ": " << n << " failed in `" << key.second << "`\n";
  }
}

// gnuplot data: J vs time (ladder) per planner, success rate per class and planner.
void WritePlotData(const std::string& dir, const std::vector<Run>& runs,
                   const std::vector<double>& ladder) {
  for (const char* planner : {"optimize", "random"}) {
    std::ofstream f(dir + "/j_vs_time_" + planner + ".dat");
    f << "# budget_ms median_time_ms median_J_normalized success_rate (failed runs count as "
         "J_normalized = 0)\n";
    for (double b : ladder) {
      std::vector<double> jn, t;
      int ok = 0, n = 0;
      for (const Run& r : runs) {
        if (r.planner != planner || r.budget != "ladder" || r.budget_value != b) continue;
        ++n;
        ok += r.accepted;
        jn.push_back(r.accepted ? r.J_normalized : 0.0);
        t.push_back(r.time_ms);
      }
      if (n == 0) continue;
      f << b << ' ' << Num(Median(t), 6) << ' ' << Num(Median(jn), 6) << ' '
        << Num(static_cast<double>(ok) / n, 4) << '\n';
    }
  }
  std::ofstream f(dir + "/success_by_class.dat");
  f << "# class optimize_success random_success optimize_hold random_hold (equal time budget)\n";
  std::map<std::string, std::map<std::string, Agg>> agg;
  for (const Run& r : runs) {
    if (r.budget == "time") Add(&agg[r.klass][r.planner], r);
  }
  for (const auto& [klass, m] : agg) {
    f << klass;
    for (const char* p : {"optimize", "random"}) {
      auto it = m.find(p);
      f << ' '
        << (it == m.end() || it->second.runs == 0
                ? std::string("0")
                : Num(static_cast<double>(it->second.accepted) / it->second.runs, 4));
    }
    for (const char* p : {"optimize", "random"}) {
      auto it = m.find(p);
      f << ' '
        << (it == m.end() || it->second.validated == 0
                ? std::string("0")
                : Num(static_cast<double>(it->second.held) / it->second.validated, 4));
    }
    f << '\n';
  }
}

int Main(int argc, char** argv) {
  Config cfg;
  CLI::App app{"trigrasp planner benchmark: optimiser vs random re-sampling, physics replay"};
  app.add_flag(
      "--smoke", cfg.smoke,
      "Two objects, one seed, short budgets, physics for the equal-time runs only (CTest)");
  app.add_option("--out", cfg.out_dir, "Results folder (created)");
  app.add_option("--hand", cfg.hand, "Hand (barrett8)");
  app.add_option("--seeds", cfg.seeds, "Seeds per object and planner (3)");
  app.add_option("--time-ms", cfg.time_ms, "Equal time budget per plan [ms] (1000)");
  app.add_option("--evaluations", cfg.evaluations, "Equal quality-evaluation budget (300)");
  app.add_option("--ladder", cfg.ladder,
                 "Budgets [ms] at which the J-vs-time ladder reads the time run's trace");
  app.add_option("--only", cfg.only, "Only objects whose name contains this");
  app.add_option("--planners", cfg.planners, "Comma list: optimize,random");
  app.add_option("--classes", cfg.classes,
                 "Comma list of object classes (box,sphere,cylinder,cone,procedural,ycb); all");
  app.add_option("--push-g", cfg.push_g,
                 "Physics: push force in object weights (1; stress runs raise it)")
      ->check(CLI::PositiveNumber);
  app.add_option("--friction", cfg.sliding_friction, "Physics: sliding friction (0.6)")
      ->check(CLI::PositiveNumber);
  bool no_physics = false;
  app.add_flag("--no-physics", no_physics, "Skip the MuJoCo replay");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  cfg.physics = !no_physics;
  if (cfg.smoke) {
    cfg.seeds = 1;
    cfg.time_ms = 300;
    cfg.evaluations = 60;
    cfg.ladder = {10, 100, 300};
  }
  std::vector<std::string> planners;
  {
    std::stringstream ss(cfg.planners);
    std::string p;
    while (std::getline(ss, p, ',')) {
      if (p != "optimize" && p != "random") {
        std::cerr << "planner_benchmark: unknown planner '" << p << "'\n";
        return 2;
      }
      planners.push_back(p);
    }
  }
  fs::create_directories(cfg.out_dir);
  const auto wall0 = std::chrono::steady_clock::now();
  const kinematics::HandModel hand = kinematics::LoadHand(cfg.hand);
  std::vector<Run> runs;
  for (const ObjectCase& oc : AllObjects(cfg)) {
    if (!cfg.only.empty() && oc.name.find(cfg.only) == std::string::npos) continue;
    if (!cfg.classes.empty() &&
        ("," + cfg.classes + ",").find("," + oc.klass + ",") == std::string::npos) {
      continue;
    }
    const meshes::ObjectModel object = benchmarks::LoadObjectForPlanning(oc.source);
    const planning::PlanRequest request = planning::MakePlanRequest(object, hand);
    std::optional<physics::PhysicsObject> phys;
    if (cfg.physics) phys = physics::MakePhysicsObject(object);
    std::cerr << "[" << oc.name << "]" << std::flush;
    for (const std::string& planner : planners) {
      for (int seed = 1; seed <= cfg.seeds; ++seed) {
        // Equal time budget (validated), with the planner's anytime trace (on_progress):
        // the time to the first accepted grasp and the J-vs-time ladder are read off it (the
        // best J reached within each rung's budget), not re-planned per rung.
        std::vector<planning::PlanProgress> trace;
        PlanWithGrasp t = Plan(planner, request, cfg.time_ms, 0, seed, &trace);
        for (double b : cfg.ladder) {
          Run r;
          r.object = oc.name;
          r.klass = oc.klass;
          r.planner = planner;
          r.seed = seed;
          r.budget = "ladder";
          r.budget_value = b;
          r.time_ms = b;
          for (const planning::PlanProgress& p : trace) {
            if (p.time_ms > b) break;
            r.accepted = true;
            r.J = p.J;
            // Contract §3: J = t − 1 and, for force closure (t > 1), J_normalized = (s − d)/s
            // = J / (1 + J); 1 when d = 0 (J = ∞).
            r.J_normalized = std::isinf(p.J) ? 1.0 : p.J / (1.0 + p.J);
            r.evaluations = p.evaluations;
          }
          r.status = r.accepted ? "success" : "no grasp yet";
          runs.push_back(r);
        }
        t.run.object = oc.name;
        t.run.klass = oc.klass;
        t.run.budget = "time";
        t.run.budget_value = cfg.time_ms;
        t.run.time_to_first_ms =
            trace.empty() ? std::numeric_limits<double>::quiet_NaN() : trace.front().time_ms;
        if (phys && t.grasp) Validate(cfg, hand, *phys, *t.grasp, &t.run);
        runs.push_back(t.run);
        // Equal evaluation budget (validated; 30 s time cap as a safety net).
        PlanWithGrasp e = Plan(planner, request, 30000, cfg.evaluations, seed);
        e.run.object = oc.name;
        e.run.klass = oc.klass;
        e.run.budget = "evals";
        e.run.budget_value = static_cast<double>(cfg.evaluations);
        // Smoke runs replay only the equal-time grasps (a ladder is up to four replays).
        if (phys && e.grasp && !cfg.smoke) Validate(cfg, hand, *phys, *e.grasp, &e.run);
        runs.push_back(e.run);
        std::cerr << ' ' << planner[0] << seed << (t.run.accepted ? '+' : '-')
                  << (t.run.validated ? (t.run.held ? 'H' : 'D') : '.') << std::flush;
      }
    }
    std::cerr << '\n';
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (runs.empty()) {
    std::cerr << "planner_benchmark: no object matched; nothing written\n";
    return 1;
  }
  WriteCsv(cfg.out_dir + "/runs.csv", runs);
  WriteSummary(cfg, cfg.out_dir, runs, wall_s, RunHeader(argc, argv));
  WritePlotData(cfg.out_dir, runs, cfg.ladder);
  std::cerr << "planner_benchmark: " << runs.size() << " runs in " << Num(wall_s, 3)
            << " s; results in " << cfg.out_dir << "\n";
  return 0;
}

}  // namespace
}  // namespace trigrasp::benchmarks

int main(int argc, char** argv) {
  try {
    return trigrasp::benchmarks::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "planner_benchmark: " << e.what() << '\n';
    return 2;
  }
}
