// Every bundled hand (or the hands given) over the bundled YCB scans, the analytic primitives and
// the procedural objects: one optimiser plan per (hand, object) through the front door, every
// accepted grasp replayed in MuJoCo (`trigrasp validate`'s protocol), and a Markdown summary per
// hand: accepted scans / primitives / procedural objects, physics hold rate, planning time and
// its ratio to barrett8's on the same objects.
//
//   hands_benchmark [--hands barrett8,sdh,...] [--record=benchmarks/results/hands.md]
//                   [--csv hands.csv] [--time-limit-ms 0] [--seed 1] [--no-physics] [--smoke]

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/planning/bench_common.h"
#include "json/output.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "physics/grasp_validation.h"
#include "physics/physics_object.h"
#include "planning/planner.h"

namespace trigrasp {
namespace {

using benchmarks::Median;
using benchmarks::ObjectCase;

struct Run {
  std::string hand, object, klass, status, type, message;
  double J = std::numeric_limits<double>::quiet_NaN();
  double time_ms = 0, first_ms = std::numeric_limits<double>::quiet_NaN();
  bool accepted = false, validated = false, held = false;
  std::string failed_phase;
};

std::string Num(double x) { return benchmarks::Num(x, 3); }

// The planners' training objects, with boxes, spheres, cylinders and cones counted together as
// "primitive".
std::vector<ObjectCase> Objects(bool smoke) {
  if (smoke) {
    return {{"box:0.06,0.04,0.2", "box:0.06,0.04,0.2", "primitive"},
            {"sphere:0.04", "sphere:0.04", "primitive"}};
  }
  std::vector<ObjectCase> v = benchmarks::TrainingObjects();
  for (ObjectCase& c : v) {
    if (c.klass != "procedural" && c.klass != "ycb") c.klass = "primitive";
  }
  return v;
}

Run PlanOne(const kinematics::HandModel& hand, const ObjectCase& c, double time_limit_ms,
            std::uint64_t seed, bool physics) {
  Run r;
  r.hand = hand.name();
  r.object = c.name;
  r.klass = c.klass;
  const meshes::ObjectModel object = benchmarks::LoadObjectForPlanning(c.source);
  planning::PlanRequest request = planning::MakePlanRequest(object, hand);
  request.budget.time_limit_ms = time_limit_ms;
  request.seed = seed;
  request.on_progress = [&r](const planning::PlanProgress& p) {
    if (std::isnan(r.first_ms)) r.first_ms = p.time_ms;
  };
  const planning::PlanResult result = planning::Plan(request);
  r.status = std::string(planning::PlanStatusName(result.status));
  r.message = result.message;
  r.time_ms = result.stats.time_ms;
  r.accepted = result.grasp.has_value();
  if (!r.accepted) return r;
  r.type = std::string(taxonomy::GraspTypeName(result.grasp->type));
  r.J = result.grasp->quality.J;
  if (!physics) return r;
  const physics::PhysicsObject body = physics::MakePhysicsObject(object);
  const physics::ValidationResult v =
      physics::ValidateGrasp(hand, body, result.grasp->X_OH, hand.JointValues(result.grasp->q), {});
  r.validated = true;
  r.held = v.held;
  if (!v.held) r.failed_phase = std::string(physics::PhaseName(v.failed_phase));
  return r;
}

std::string Summary(const std::vector<std::string>& hands, const std::vector<Run>& runs,
                    const std::string& header) {
  std::ostringstream md;
  md << "# Hands benchmark\n\n"
     << header << "- finished: " << benchmarks::LoadAverage() << "\n\n"
     << "One optimiser plan per (hand, object), default settings; every accepted grasp replayed "
        "in MuJoCo (the `trigrasp validate` protocol: 1 g pushes in six directions). Time = the "
        "plan's wall time; ratio = median over the objects both hands accepted of this hand's "
        "time / barrett8's.\n\n"
     << "| hand | YCB accepted | primitives accepted | procedural accepted | physics hold | "
        "median time [ms] | median time to first [ms] | time / barrett8 (median) |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, double> barrett_time;
  for (const Run& r : runs) {
    if (r.hand == "barrett8" && r.accepted) barrett_time[r.object] = r.time_ms;
  }
  for (const std::string& h : hands) {
    std::map<std::string, std::pair<int, int>> by_class;
    int validated = 0, held = 0;
    std::vector<double> times, firsts, ratios;
    for (const Run& r : runs) {
      if (r.hand != h) continue;
      auto& [acc, all] = by_class[r.klass];
      ++all;
      acc += r.accepted;
      validated += r.validated;
      held += r.held;
      times.push_back(r.time_ms);
      firsts.push_back(r.first_ms);
      const auto b = barrett_time.find(r.object);
      if (r.accepted && b != barrett_time.end() && b->second > 0) {
        ratios.push_back(r.time_ms / b->second);
      }
    }
    auto frac = [&](const char* k) {
      const auto [acc, all] = by_class[k];
      return std::to_string(acc) + "/" + std::to_string(all);
    };
    md << "| " << h << " | " << frac("ycb") << " | " << frac("primitive") << " | "
       << frac("procedural") << " | " << held << "/" << validated << " ("
       << Num(validated ? 100.0 * held / validated : std::nan("")) << " %) | " << Num(Median(times))
       << " | " << Num(Median(firsts)) << " | " << Num(Median(ratios)) << " |\n";
  }
  md << "\n## Per object\n\n| hand | object | status | type | J | time [ms] | first [ms] | "
        "physics | message |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const Run& r : runs) {
    std::string message = r.accepted ? "" : r.message;
    std::replace(message.begin(), message.end(), '|', '/');
    md << "| " << r.hand << " | " << r.object << " | " << r.status << " | " << r.type << " | "
       << Num(r.J) << " | " << Num(r.time_ms) << " | " << Num(r.first_ms) << " | "
       << (r.validated ? (r.held ? "held" : "dropped (" + r.failed_phase + ")") : "") << " | "
       << message << " |\n";
  }
  return md.str();
}

int Main(int argc, char** argv) {
  CLI::App app{"Every hand over the bundled objects: accepted grasps, physics, time"};
  std::string hand_list, out, csv;
  double time_limit_ms = 0;
  std::uint64_t seed = 1;
  bool no_physics = false, smoke = false;
  app.add_option("--hands", hand_list, "Comma list of hands (names or paths); all bundled");
  app.add_option("--record,--out", out, "Markdown summary file (written atomically)");
  app.add_option("--csv", csv, "One row per plan (written atomically)");
  app.add_option("--time-limit-ms", time_limit_ms, "Budget per plan, 0 = the planner's own stop");
  app.add_option("--seed", seed, "Planner seed");
  app.add_flag("--no-physics", no_physics, "Skip the MuJoCo replay");
  app.add_flag("--smoke", smoke, "Two objects only");
  CLI11_PARSE(app, argc, argv);
  std::vector<std::string> hands;
  if (hand_list.empty()) {
    hands = kinematics::BundledHandNames();
  } else {
    std::stringstream s(hand_list);
    for (std::string h; std::getline(s, h, ',');) hands.push_back(h);
  }
  const std::string header = benchmarks::RunHeader(argc, argv);
  std::vector<Run> runs;
  std::vector<std::string> names;
  for (const std::string& h : hands) {
    const kinematics::HandModel hand = kinematics::LoadHand(h);
    names.push_back(hand.name());
    for (const ObjectCase& c : Objects(smoke)) {
      runs.push_back(PlanOne(hand, c, time_limit_ms, seed, !no_physics));
      const Run& r = runs.back();
      std::cerr << r.hand << " " << r.object << ": " << r.status << " " << Num(r.time_ms) << " ms"
                << (r.validated ? (r.held ? " held" : " dropped") : "") << "\n";
    }
  }
  const std::string md = Summary(names, runs, header);
  if (out.empty()) {
    std::cout << md;
  } else {
    json::WriteFileAtomically(out, md);
  }
  if (!csv.empty()) {
    std::ostringstream s;
    s << "hand,object,class,status,type,J,time_ms,first_ms,validated,held,failed_phase\n";
    for (const Run& r : runs) {
      s << r.hand << "," << r.object << "," << r.klass << "," << r.status << "," << r.type << ","
        << benchmarks::Num(r.J, 6) << "," << benchmarks::Num(r.time_ms, 6) << ","
        << benchmarks::Num(r.first_ms, 6) << "," << r.validated << "," << r.held << ","
        << r.failed_phase << "\n";
    }
    json::WriteFileAtomically(csv, s.str());
  }
  return 0;
}

}  // namespace
}  // namespace trigrasp

int main(int argc, char** argv) { return trigrasp::Main(argc, argv); }
