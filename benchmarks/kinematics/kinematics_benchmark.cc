// Forward kinematics (+ pad Jacobians), inverse kinematics and collision queries per call.
// Run: build/benchmarks/kinematics/kinematics_benchmark --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_collision.h"
#include "kinematics/hand_model.h"
#include "kinematics/inverse_kinematics.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"

namespace trigrasp::kinematics {
namespace {

const HandModel& Hand(int which) {
  static const HandModel* hands[3] = {new HandModel(LoadHand("barrett8")),
                                      new HandModel(LoadHand("bh282")),
                                      new HandModel(LoadHand("bh280"))};
  return *hands[which];
}
const char* kNames[3] = {"barrett8", "bh282", "bh280"};

std::vector<Eigen::VectorXd> RandomQs(const HandModel& m, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd q(m.num_dofs());
    for (int i = 0; i < q.size(); ++i) {
      q[i] = std::uniform_real_distribution<double>(m.q_lower()[i], m.q_upper()[i])(rng);
    }
    qs.push_back(q);
  }
  return qs;
}

// Non-inlined wrappers so the compiler cannot hoist the work out of the loop.
__attribute__((noinline)) void Fk(const HandModel& m, const Eigen::VectorXd& q, HandData* d,
                                  FkLevel level) {
  ForwardKinematics(m, q, d, level);
}

void BM_Fk(benchmark::State& state, FkLevel level) {
  const HandModel& m = Hand(state.range(0));
  HandData d(m);
  const auto qs = RandomQs(m, 64, 1);
  size_t k = 0;
  for (auto _ : state) {
    Fk(m, qs[k++ & 63], &d, level);
    benchmark::DoNotOptimize(d.pads[0].p_HP.data());
  }
  state.SetLabel(kNames[state.range(0)]);
}
void BM_FkPoses(benchmark::State& s) { BM_Fk(s, FkLevel::kPoses); }
void BM_FkPadJacobians(benchmark::State& s) { BM_Fk(s, FkLevel::kPadJacobians); }
BENCHMARK(BM_FkPoses)->DenseRange(0, 2);
BENCHMARK(BM_FkPadJacobians)->DenseRange(0, 2);

// FK with Jacobians plus every pad in the object frame with its q and wrist Jacobians (what an
// optimiser evaluates per iterate).
void BM_FkPadsInObjectFrame(benchmark::State& state) {
  const HandModel& m = Hand(state.range(0));
  HandData d(m);
  const auto qs = RandomQs(m, 64, 2);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 0.01, 0.02, 0.1;
  PadInObject pads[kNumPads];
  size_t k = 0;
  for (auto _ : state) {
    Fk(m, qs[k++ & 63], &d, FkLevel::kPadJacobians);
    for (int p = 0; p < kNumPads; ++p) PadInObjectFrame(m, d, X, PadId(p), &pads[p]);
    benchmark::DoNotOptimize(pads[kNumPads - 1].Jp_wrist.data());
  }
  state.SetLabel(kNames[state.range(0)]);
}
BENCHMARK(BM_FkPadsInObjectFrame)->DenseRange(0, 2);

// IK round-trip problems as in the tests: random q, random wrist pose, start perturbed by up to
// 1 cm / 0.1 rad (wrist) and 0.1 rad (joints).
struct IkProblem {
  std::vector<IkTarget> targets;
  Eigen::Isometry3d X0;
  Eigen::VectorXd q0;
};

std::vector<IkProblem> IkProblems(const HandModel& m, const std::vector<PadId>& pads, bool normals,
                                  int n) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::normal_distribution<double> g;
  HandData d(m);
  std::vector<IkProblem> problems;
  for (const auto& q : RandomQs(m, n, 4)) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().matrix();
    X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    ForwardKinematics(m, q, &d);
    IkProblem p;
    for (PadId pad : pads) {
      IkTarget t;
      t.pad = pad;
      t.p_O = X * d.pads[int(pad)].p_HP;
      if (normals) t.n_O = X.linear() * d.pads[int(pad)].nhat_HP;
      p.targets.push_back(t);
    }
    Eigen::Matrix<double, 6, 1> xi;
    xi << 0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng), 0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng);
    p.X0 = ApplyWristTwist(X, xi / std::sqrt(3.0));
    p.q0 = q;
    for (int i = 0; i < q.size(); ++i) p.q0[i] += 0.1 * u(rng);
    problems.push_back(p);
  }
  return problems;
}

void BM_Ik(benchmark::State& state, const std::vector<PadId>& pads, bool normals) {
  const HandModel& m = Hand(state.range(0));
  HandData d(m);
  const auto problems = IkProblems(m, pads, normals, 64);
  const IkOptions options;
  size_t k = 0;
  long iterations = 0, solved = 0, calls = 0;
  for (auto _ : state) {
    const IkProblem& p = problems[k++ & 63];
    const IkResult r = SolveIk(m, p.targets, p.X0, p.q0, options, &d);
    iterations += r.iterations;
    solved += r.reachable;
    ++calls;
    benchmark::DoNotOptimize(r.max_residual_m);
  }
  state.counters["lm_iterations"] = double(iterations) / calls;
  state.counters["reachable"] = double(solved) / calls;
  state.SetLabel(kNames[state.range(0)]);
}
void BM_IkThreeTips(benchmark::State& s) {
  BM_Ik(s, {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}, false);
}
void BM_IkThreeTipsWithNormals(benchmark::State& s) {
  BM_Ik(s, {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip}, true);
}
void BM_IkTipsAndPalm(benchmark::State& s) {
  BM_Ik(s, {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip, PadId::kPalm}, false);
}
BENCHMARK(BM_IkThreeTips)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkThreeTipsWithNormals)->DenseRange(0, 1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IkTipsAndPalm)->Arg(0)->Unit(benchmark::kMicrosecond);

// Collision: every link against a 4 cm sphere held in a spherical-ish grasp pose (all links
// within the cutoff: the worst case), table plane, and finger-finger.
void BM_HandObjectDistances(benchmark::State& state) {
  const HandModel& m = Hand(0);
  HandData d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  for (const char* j : {"bh_j12_joint", "bh_j22_joint", "bh_j32_joint"}) q[m.JointIndex(j)] = 1.2;
  ForwardKinematics(m, q, &d);
  const meshes::ObjectModel sphere = meshes::ObjectModel::FromPrimitive(
      meshes::Primitive{meshes::Sphere{0.04}, Eigen::Isometry3d::Identity()}, "sphere");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 0, 0, -0.13;
  HandObjectOptions options;
  options.cutoff_m = state.range(0) ? 1.0 : 0.02;
  std::vector<LinkDistance> out;
  out.reserve(m.num_links());
  for (auto _ : state) {
    HandObjectDistances(m, d, X, sphere, options, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(state.range(0) ? "barrett8, sphere, every link sampled"
                                : "barrett8, sphere, cutoff 2 cm");
}
BENCHMARK(BM_HandObjectDistances)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Same against a YCB scan (16k triangles; mesh signed distance through the AABB tree), the hand
// closed around the can's middle.
void BM_HandObjectDistancesYcb(benchmark::State& state) {
  const HandModel& m = Hand(0);
  HandData d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  for (const char* j : {"bh_j12_joint", "bh_j22_joint", "bh_j32_joint"}) q[m.JointIndex(j)] = 1.0;
  ForwardKinematics(m, q, &d);
  const meshes::ObjectModel can = meshes::LoadObject(std::string(TRIGRASP_SOURCE_DIR) +
                                                     "/meshes/data/ycb/005_tomato_soup_can.obj");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = can.center() - Eigen::Vector3d(0, 0, 0.13);
  HandObjectOptions options;
  options.cutoff_m = state.range(0) ? 1.0 : 0.02;
  std::vector<LinkDistance> out;
  out.reserve(m.num_links());
  for (auto _ : state) {
    HandObjectDistances(m, d, X, can, options, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetLabel(state.range(0) ? "barrett8, 005_tomato_soup_can, every link sampled"
                                : "barrett8, 005_tomato_soup_can, cutoff 2 cm");
}
BENCHMARK(BM_HandObjectDistancesYcb)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_HandTableDistances(benchmark::State& state) {
  const HandModel& m = Hand(0);
  HandData d(m);
  ForwardKinematics(m, Eigen::VectorXd::Constant(8, 0.5), &d);
  std::vector<LinkDistance> out;
  out.reserve(m.num_links());
  for (auto _ : state) {
    HandTableDistances(m, d, Eigen::Isometry3d::Identity(), -0.1, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_HandTableDistances)->Unit(benchmark::kMicrosecond);

void BM_SelfCollision(benchmark::State& state) {
  const HandModel& m = Hand(0);
  const SelfCollisionChecker checker(m, false, 0.01);
  HandData d(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  for (const char* j : {"bh_j12_joint", "bh_j22_joint", "bh_j32_joint"}) q[m.JointIndex(j)] = 2.2;
  ForwardKinematics(m, q, &d);
  std::vector<LinkDistance> out;
  out.reserve(checker.pairs().size());
  for (auto _ : state) {
    checker.Distances(d, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["close_pairs"] = static_cast<double>(out.size());
}
BENCHMARK(BM_SelfCollision)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace trigrasp::kinematics
