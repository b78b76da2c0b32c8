// One grasp-quality evaluation: LP fast path (RayShoot) vs Qhull reference (QhullRayShoot), for
// 3 and 4 contacts with 8-edge cones (24 and 32 wrenches). Each benchmark cycles through the same
// 64 random grasps on a sphere (inward normals tilted up to 0.5 rad: a mix of force-closure and
// not), so both paths see identical inputs.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "quality/grasp_wrench_space.h"
#include "quality/qhull_reference.h"
#include "quality/ray_shooting.h"
#include "tests/quality/test_grasps.h"

namespace trigrasp::quality {
namespace {

constexpr int kGrasps = 64;

std::vector<std::vector<Contact>> MakeGrasps(int n) {
  std::mt19937_64 rng(7);
  std::vector<std::vector<Contact>> grasps;
  for (int i = 0; i < kGrasps; ++i) grasps.push_back(testing::RandomSphereGrasp(rng, n, 0.5));
  return grasps;
}

// Non-inlined wrappers so the optimiser cannot fold the call into the loop.
__attribute__((noinline)) RayShootingResult FastEval(const std::vector<Contact>& c,
                                                     const QualityOptions& o, const WrenchFrame& f,
                                                     RayShootingWorkspace* ws, bool gradient) {
  return RayShoot(c.data(), static_cast<int>(c.size()), o, f, ws, gradient);
}

__attribute__((noinline)) HullQuality HullEval(const std::vector<Contact>& c,
                                               const QualityOptions& o, const WrenchFrame& f) {
  return QhullRayShoot(c, o, f);
}

void BM_RayShoot(benchmark::State& state) {
  const auto grasps = MakeGrasps(static_cast<int>(state.range(0)));
  const QualityOptions options;  // point contact with friction, mu = 0.5, m = 8
  const WrenchFrame frame;
  RayShootingWorkspace ws(static_cast<int>(state.range(0)), 8);
  const bool gradient = state.range(1) != 0;
  int i = 0;
  long pivots = 0, force_closure = 0;
  for (auto _ : state) {
    const RayShootingResult r = FastEval(grasps[i], options, frame, &ws, gradient);
    benchmark::DoNotOptimize(r);
    pivots += r.iterations;
    force_closure += r.force_closure;
    i = (i + 1) % kGrasps;
  }
  state.counters["pivots"] =
      benchmark::Counter(static_cast<double>(pivots), benchmark::Counter::kAvgIterations);
  state.counters["fc"] =
      benchmark::Counter(static_cast<double>(force_closure), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_RayShoot)
    ->ArgNames({"contacts", "gradient"})
    ->Args({3, 0})
    ->Args({4, 0})
    ->Args({3, 1})
    ->Args({4, 1});

void BM_QhullReference(benchmark::State& state) {
  const auto grasps = MakeGrasps(static_cast<int>(state.range(0)));
  const QualityOptions options;
  const WrenchFrame frame;
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(HullEval(grasps[i], options, frame));
    i = (i + 1) % kGrasps;
  }
}
BENCHMARK(BM_QhullReference)->ArgNames({"contacts"})->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace trigrasp::quality
