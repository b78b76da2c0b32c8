// budget_benchmark: the optimiser (one row per --stages variant) against the paper's random
// re-sampling at equal wall-time budgets and at an equal number of quality evaluations, on the
// primitives, the procedural objects and the 24 bundled YCB scans, several seeds, one thread.
// Per budget and object class: accepted runs, median J_normalized (a failed run counts 0) and
// median ε of the accepted grasps; on the YCB scans the paired win rate on J against random (per
// object and seed; ties count half); the median time to the first accepted grasp (the 1 s run's
// anytime trace); how often the returned grasp came out of the Ipopt stage and its J_normalized
// gain over the grasp that polish started from. Writes the markdown itself (command, commit,
// machine, load).
//
//   budget_benchmark [--hand barrett8] [--variants "nlopt,ipopt;nlopt"] [--times 10,25,...]
//                    [--evaluations 300] [--seeds 3] [--filter S] [--out FILE.md]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/planning/bench_common.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/optimizer.h"
#include "planning/plan_request.h"
#include "planning/random_planner.h"

namespace trigrasp::benchmarks {
namespace {

struct Outcome {
  bool accepted = false;
  double J = -1, Jn = 0, eps = NAN, first_ms = NAN;
  bool from_ipopt = false;
  double ipopt_gain = NAN;
};

// Planner name: "random" or "optimize:<stages>".
Outcome RunOne(const std::string& planner, const planning::PlanRequest& base, double time_ms,
               long evaluations, int seed) {
  planning::PlanRequest request = base;
  request.budget.time_limit_ms = time_ms;
  request.budget.max_evaluations = evaluations;
  request.seed = static_cast<std::uint64_t>(seed);
  Outcome o;
  request.on_progress = [&o](const planning::PlanProgress& p) {
    if (std::isnan(o.first_ms)) o.first_ms = p.time_ms;
  };
  planning::PlanResult plan;
  if (planner == "random") {
    planning::RandomPlannerOptions ro;
    ro.max_rounds = 1000000;  // equal budgets: keep sampling until the budget ends
    ro.j_threshold = 1e9;
    plan = planning::PlanRandom(request, ro);
  } else {
    planning::OptimizerOptions oo;
    oo.stages = planning::ParseStages(planner.substr(planner.find(':') + 1));
    const planning::OptimizerResult r = planning::PlanOptimize(request, oo);
    plan = r.plan;
    o.from_ipopt = r.summary.origin == planning::GraspOrigin::kIpopt;
    if (o.from_ipopt && plan.grasp) {
      o.ipopt_gain = plan.grasp->quality.J_normalized - r.summary.ipopt_start_J_normalized;
    }
  }
  o.accepted = plan.status == planning::PlanStatus::kSuccess && plan.grasp.has_value();
  if (o.accepted) {
    o.J = plan.grasp->quality.J;
    o.Jn = plan.grasp->quality.J_normalized;
    o.eps = plan.grasp->quality.epsilon;
  }
  return o;
}

struct Key {
  std::string budget, klass, planner;
  bool operator<(const Key& k) const {
    return std::tie(budget, klass, planner) < std::tie(k.budget, k.klass, k.planner);
  }
};

int Main(int argc, char** argv) {
  std::string hand_name = "barrett8", variants = "nlopt,ipopt;nlopt", filter, out;
  std::vector<double> times = {10, 25, 50, 100, 250, 1000};
  long evaluations = 300;
  int seeds = 3;
  CLI::App app{"trigrasp budget benchmark: optimiser vs random at equal budgets"};
  app.add_option("--hand", hand_name, "Hand (barrett8)");
  app.add_option("--variants", variants, "Optimiser stage lists, ';'-separated");
  app.add_option("--times", times, "Equal wall-time budgets [ms]")->delimiter(',');
  app.add_option("--evaluations", evaluations, "Equal quality-evaluation budget (0 = skip)");
  app.add_option("--seeds", seeds, "Seeds per object (3)");
  app.add_option("--filter", filter, "Only objects whose name contains this");
  app.add_option("--out", out, "Also write the report here (markdown)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  std::vector<std::string> planners = {"random"};
  std::stringstream vs(variants);
  for (std::string v; std::getline(vs, v, ';');) planners.push_back("optimize:" + v);
  std::vector<std::pair<std::string, double>> budgets;  // ("time", ms) / ("evals", n)
  for (double t : times) budgets.emplace_back("time", t);
  if (evaluations > 0) budgets.emplace_back("evals", static_cast<double>(evaluations));
  auto budget_name = [](const std::pair<std::string, double>& b) {
    std::ostringstream s;
    s << (b.first == "time" ? "" : "evals ") << b.second << (b.first == "time" ? " ms" : "");
    return s.str();
  };

  const kinematics::HandModel hand = kinematics::LoadHand(hand_name);
  std::map<Key, std::vector<Outcome>> results;
  // (budget, planner) -> per (object, seed) J, for the paired YCB comparison.
  std::map<std::pair<std::string, std::string>, std::vector<double>> ycb_J;
  for (const ObjectCase& oc : TrainingObjects()) {
    if (!filter.empty() && oc.name.find(filter) == std::string::npos) continue;
    const meshes::ObjectModel object = benchmarks::LoadObjectForPlanning(oc.source);
    const planning::PlanRequest base = planning::MakePlanRequest(object, hand);
    for (const auto& b : budgets) {
      const double t = b.first == "time" ? b.second : 30000;  // evals: the time never binds
      const long n = b.first == "time" ? 0 : static_cast<long>(b.second);
      for (const std::string& p : planners) {
        for (int seed = 1; seed <= seeds; ++seed) {
          const Outcome o = RunOne(p, base, t, n, seed);
          results[{budget_name(b), oc.klass, p}].push_back(o);
          if (oc.klass == "ycb") ycb_J[{budget_name(b), p}].push_back(o.accepted ? o.J : -1);
        }
      }
      std::cerr << oc.name << " " << budget_name(b) << " done\n";
    }
  }

  std::ostringstream md;
  md << "# Optimiser vs random re-sampling at equal budgets\n\n" << RunHeader(argc, argv) << "\n";
  md << "Hand `" << hand_name << "`, " << seeds
     << " seed(s) per object, one thread. J_normalized: median over all runs (a run without an "
        "accepted grasp counts 0); ε: median over accepted grasps; YCB win rate: per object and "
        "seed, the variant's J above random's (ties half). Time to first: first point of the "
        "anytime trace of the largest time budget.\n\n";
  for (const auto& b : budgets) {
    const std::string bn = budget_name(b);
    md << "## " << bn
       << "\n\n| class | planner | accepted | median J_normalized | median ε | "
          "YCB win rate vs random | grasp from Ipopt (median J_n gain) |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const auto& [key, v] : results) {
      if (key.budget != bn) continue;
      std::vector<double> jn, eps, gain;
      int acc = 0, ipopt = 0;
      for (const Outcome& o : v) {
        jn.push_back(o.Jn);
        if (o.accepted) {
          ++acc;
          eps.push_back(o.eps);
        }
        if (o.from_ipopt) {
          ++ipopt;
          gain.push_back(o.ipopt_gain);
        }
      }
      std::string win;
      if (key.klass == "ycb" && key.planner != "random") {
        const std::vector<double>& a = ycb_J[{bn, key.planner}];
        const std::vector<double>& r = ycb_J[{bn, "random"}];
        double w = 0;
        for (size_t i = 0; i < a.size() && i < r.size(); ++i) {
          const bool tie = a[i] == r[i] || std::abs(a[i] - r[i]) <= 1e-6 * std::abs(r[i]);
          w += tie ? 0.5 : (a[i] > r[i] ? 1.0 : 0.0);
        }
        win = Num(100.0 * w / static_cast<double>(std::max<size_t>(1, a.size())), 3) + " %";
      }
      md << "| " << key.klass << " | " << key.planner << " | " << acc << "/" << v.size() << " | "
         << Num(Median(jn), 3) << " | " << Num(Median(eps), 3) << " | " << win << " | "
         << (key.planner == "random" ? std::string()
                                     : std::to_string(ipopt) + "/" + std::to_string(v.size()) +
                                           " (" + Num(Median(gain), 3) + ")")
         << " |\n";
    }
    md << "\n";
  }
  if (!times.empty()) {
    const std::string bn = budget_name({"time", *std::max_element(times.begin(), times.end())});
    md << "## Time to the first accepted grasp (" << bn << " runs)\n\n| class | planner | median "
       << "[ms] |\n|---|---|---|\n";
    for (const auto& [key, v] : results) {
      if (key.budget != bn) continue;
      std::vector<double> f;
      for (const Outcome& o : v) f.push_back(o.first_ms);
      md << "| " << key.klass << " | " << key.planner << " | " << Num(Median(f), 3) << " |\n";
    }
  }
  md << "\nLoad at the end: " << LoadAverage() << "\n";
  std::cout << md.str();
  if (!out.empty()) std::ofstream(out) << md.str();
  return 0;
}

}  // namespace
}  // namespace trigrasp::benchmarks

int main(int argc, char** argv) {
  try {
    return trigrasp::benchmarks::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "budget_benchmark: " << e.what() << '\n';
    return 2;
  }
}
