// optimizer_benchmark: the default best-grasp query (planning::PlanOptimize, no time or
// evaluation limit) on the primitives, the procedural objects and the 24 bundled YCB scans: wall
// and CPU time per query, status, J and ε, which stage produced the returned grasp, and the
// time spent per stage. One thread; the virtual-primitive fit is a property of the object and is
// done before the clock starts.
//
//   optimizer_benchmark [--hand barrett8] [--stages nlopt,ipopt] [--filter S] [--seeds N]
//                       [--out FILE.md]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/planning/bench_common.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/optimizer.h"
#include "planning/plan_request.h"

namespace trigrasp::benchmarks {
namespace {

// CPU time of the calling thread [ms] (what the planner used, whatever the machine's load).
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

int Main(int argc, char** argv) {
  std::string hand_name = "barrett8", stages = "nlopt,ipopt", filter, out;
  std::string formulation = "gauge", hessian = "gn", mu = "adaptive";
  int seeds = 1, iterations = 15;
  double tolerance = 1e-5;
  CLI::App app{"trigrasp optimizer benchmark: the default best-grasp query (no limit)"};
  app.add_option("--hand", hand_name, "Hand (barrett8)");
  app.add_option("--stages", stages, "Optimiser stages: nlopt,ipopt | nlopt | ipopt | none");
  app.add_option("--filter", filter, "Only objects whose name contains this");
  app.add_option("--seeds", seeds, "Seeds per object (1)");
  app.add_option("--out", out, "Also write the table here (markdown)");
  app.add_option("--formulation", formulation, "Ipopt NLP: gauge | envelope");
  app.add_option("--hessian", hessian, "Ipopt Hessian: gn | lbfgs");
  app.add_option("--mu", mu, "Ipopt mu strategy: adaptive | probing | loqo | monotone");
  app.add_option("--ipopt-iterations", iterations, "Ipopt max_iter per solve");
  app.add_option("--ipopt-tol", tolerance, "Ipopt tol");
  bool verbose = false;
  int explore = planning::OptimizerOptions{}.unlimited_evaluations;
  app.add_option("--explore", explore,
                 "Sampler evaluations after the first accepted grasp (no limit)");
  app.add_flag("--verbose", verbose, "Print every Ipopt polish to stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  planning::OptimizerOptions options;
  options.stages = planning::ParseStages(stages);
  options.ipopt_formulation = formulation == "envelope" ? opt::MarginFormulation::kEnvelope
                                                        : opt::MarginFormulation::kGauge;
  options.ipopt_hessian =
      hessian == "lbfgs" ? opt::MarginHessian::kLimitedMemory : opt::MarginHessian::kGaussNewton;
  options.ipopt_mu_strategy = mu == "monotone"  ? opt::MarginMuStrategy::kMonotone
                              : mu == "probing" ? opt::MarginMuStrategy::kAdaptiveProbing
                              : mu == "loqo"    ? opt::MarginMuStrategy::kAdaptiveLoqo
                                                : opt::MarginMuStrategy::kAdaptive;
  options.ipopt_max_iterations = iterations;
  options.unlimited_evaluations = explore;
  options.unlimited_max_evaluations = std::max(options.unlimited_max_evaluations, explore);
  options.ipopt_tolerance = tolerance;
  std::vector<double> gains, polish_ms, polish_iters;
  int polishes = 0, improved = 0;
  const kinematics::HandModel hand = kinematics::LoadHand(hand_name);
  std::ostringstream table;
  table << "| object | seed | status | wall ms | CPU ms | J | ε | origin | explore ms | nlopt ms | "
           "ipopt ms | evaluations | realisations | Ipopt polishes (improved) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> wall, cpu;
  int accepted = 0, runs = 0, from_ipopt = 0;
  for (const ObjectCase& oc : TrainingObjects()) {
    if (!filter.empty() && oc.name.find(filter) == std::string::npos) continue;
    const meshes::ObjectModel object = benchmarks::LoadObjectForPlanning(oc.source);
    const planning::PlanRequest base = planning::MakePlanRequest(object, hand);
    for (int seed = 1; seed <= seeds; ++seed) {
      planning::PlanRequest request = base;
      request.seed = static_cast<std::uint64_t>(seed);
      const auto t0 = std::chrono::steady_clock::now();
      const double c0 = ThreadCpuMs();
      const planning::OptimizerResult r = planning::PlanOptimize(request, options);
      const double c = ThreadCpuMs() - c0;
      const double w =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      wall.push_back(w);
      cpu.push_back(c);
      ++runs;
      accepted += r.is_success();
      const planning::OptimizerSummary& s = r.summary;
      if (s.origin == planning::GraspOrigin::kIpopt) ++from_ipopt;
      for (const planning::IpoptPolish& p : r.polishes) {
        if (verbose) {
          std::cerr << "  polish " << oc.name << ": " << p.start_J_normalized << " -> "
                    << p.result_J_normalized << ", " << p.iterations << " it, " << p.cpu_ms
                    << " ms CPU: " << p.note << "\n";
        }
        ++polishes;
        improved += p.improved;
        gains.push_back(std::max(0.0, p.result_J_normalized - p.start_J_normalized));
        polish_ms.push_back(p.cpu_ms);
        polish_iters.push_back(p.iterations);
      }
      char line[512];
      std::snprintf(
          line, sizeof(line),
          "| %s | %d | %s | %.1f | %.1f | %s | %s | %s | %.1f | %.1f | %.1f | %ld | %ld | "
          "%d (%d) |\n",
          oc.name.c_str(), seed, std::string(planning::PlanStatusName(r.plan.status)).c_str(), w, c,
          Num(r.plan.grasp ? r.plan.grasp->quality.J : NAN, 4).c_str(),
          Num(r.plan.grasp ? r.plan.grasp->quality.epsilon : NAN, 3).c_str(),
          s.origin ? std::string(planning::GraspOriginName(*s.origin)).c_str() : "", s.explore_ms,
          s.nlopt_ms, s.ipopt_ms, s.quality_evaluations, s.realizations, s.ipopt_polishes,
          s.ipopt_improved);
      table << line;
      std::cerr << line << std::flush;
    }
  }
  std::ostringstream summary;
  summary << "\n"
          << accepted << "/" << runs << " accepted; wall median " << Num(Percentile(wall, 0.5), 4)
          << " ms, p95 " << Num(Percentile(wall, 0.95), 4) << " ms; CPU median "
          << Num(Percentile(cpu, 0.5), 4) << " ms, p95 " << Num(Percentile(cpu, 0.95), 4)
          << " ms; returned grasp from the Ipopt stage: " << from_ipopt << "/" << accepted
          << "\nIpopt polishes: " << improved << "/" << polishes
          << " improved; J_normalized gain median " << Num(Median(gains), 3) << ", mean "
          << Num(Mean(gains), 3) << "; per polish median " << Num(Median(polish_ms), 3)
          << " ms CPU, " << Num(Median(polish_iters), 3) << " iterations\n";
  std::cout << table.str() << summary.str();
  if (!out.empty()) {
    std::ofstream f(out);
    f << "# Optimiser: the default best-grasp query\n\n"
      << RunHeader(argc, argv) << "\n"
      << table.str() << summary.str();
  }
  return 0;
}

}  // namespace
}  // namespace trigrasp::benchmarks

int main(int argc, char** argv) {
  try {
    return trigrasp::benchmarks::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "optimizer_benchmark: " << e.what() << '\n';
    return 2;
  }
}
