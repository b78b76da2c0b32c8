// Scaling of the planners' inner query (Google Benchmark, report medians with
// --benchmark_repetitions): one "contact query" = cast three finger rays onto the object
// (Embree, smooth normals) + one ray-shooting force-closure test (quality::RayShoot) — what both
// planners do per evaluated theta.
//  - BM_ContactQuery_MeshSize/T: sphere tessellations of about T = 1k ... 200k triangles.
//  - BM_RayShoot_ConeEdges/m: three fixed contacts, m = 4 ... 16 cone edges.
//  - BM_ContactQuery_Threads: throughput with 1 and 2 threads (real time), 10k triangles.
// With --scans (scan_scaling.h): loading, analysis, fitting and whole-process info / plan on
// full-resolution meshes, written to benchmarks/results/scaling/scans.md.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "benchmarks/planner/scan_scaling.h"
#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "quality/contact.h"
#include "quality/ray_shooting.h"

namespace trigrasp::benchmarks {
namespace {

constexpr double kRadius = 0.04;

// Sphere tessellation with about `triangles` triangles: resolution r gives r longitudes and r/2
// latitude bands, i.e. about r^2 triangles.
const meshes::ObjectModel& SphereMesh(int triangles) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<meshes::ObjectModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[triangles];
  if (!slot) {
    meshes::Primitive p{meshes::Sphere{kRadius}, Eigen::Isometry3d::Identity()};
    const int resolution = std::max(8, static_cast<int>(std::lround(std::sqrt(triangles))));
    slot = std::make_unique<meshes::ObjectModel>(
        meshes::ObjectModel::FromMesh(meshes::Tessellate(p, resolution), "sphere_mesh"));
  }
  return *slot;
}

// Three rays from 120-degree positions (slightly tilted, varying with k) towards the centre.
bool ContactQuery(const meshes::ObjectModel& object, int k, quality::RayShootingWorkspace* ws,
                  const quality::QualityOptions& options, double* J) {
  quality::Contact contacts[3];
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3 + 0.01 * (k % 17);
    const Eigen::Vector3d origin(0.1 * std::cos(a), 0.1 * std::sin(a), 0.01 * ((k + i) % 5 - 2));
    const auto hit = object.CastRay(origin, -origin);
    if (!hit) return false;
    contacts[i].p_OC = hit->p_OH;
    contacts[i].nhat_OC = -hit->smooth_normal;
  }
  const quality::WrenchFrame frame{object.center(), object.torque_scale()};
  *J = quality::RayShoot(contacts, 3, options, frame, ws).J_normalized;
  return true;
}

void BM_ContactQuery_MeshSize(benchmark::State& state) {
  const meshes::ObjectModel& object = SphereMesh(static_cast<int>(state.range(0)));
  quality::RayShootingWorkspace ws(3, 16);
  const quality::QualityOptions options;
  double J = 0;
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ContactQuery(object, k++, &ws, options, &J));
    benchmark::DoNotOptimize(J);
  }
  state.counters["triangles"] = object.mesh().num_triangles();
}
BENCHMARK(BM_ContactQuery_MeshSize)->Arg(1000)->Arg(10000)->Arg(50000)->Arg(200000);

void BM_RayShoot_ConeEdges(benchmark::State& state) {
  quality::QualityOptions options;
  options.cone_edges = static_cast<int>(state.range(0));
  quality::RayShootingWorkspace ws(3, 16);
  quality::Contact contacts[3];
  for (int i = 0; i < 3; ++i) {
    const double a = 2 * M_PI * i / 3;
    contacts[i].p_OC = kRadius * Eigen::Vector3d(std::cos(a), std::sin(a), 0.2 * (i - 1));
    contacts[i].p_OC *= kRadius / contacts[i].p_OC.norm();
    contacts[i].nhat_OC = -contacts[i].p_OC.normalized();
  }
  const quality::WrenchFrame frame{Eigen::Vector3d::Zero(), kRadius};
  for (auto _ : state) {
    benchmark::DoNotOptimize(quality::RayShoot(contacts, 3, options, frame, &ws).J);
  }
}
BENCHMARK(BM_RayShoot_ConeEdges)->Arg(4)->Arg(6)->Arg(8)->Arg(12)->Arg(16);

void BM_ContactQuery_Threads(benchmark::State& state) {
  const meshes::ObjectModel& object = SphereMesh(10000);
  quality::RayShootingWorkspace ws(3, 16);  // one workspace per thread
  const quality::QualityOptions options;
  double J = 0;
  int k = state.thread_index();
  for (auto _ : state) {
    benchmark::DoNotOptimize(ContactQuery(object, k++, &ws, options, &J));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ContactQuery_Threads)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
}  // namespace trigrasp::benchmarks

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--scans") {
    try {
      return trigrasp::benchmarks::RunScanScaling(argc - 1, argv + 1);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "scaling_benchmark: %s\n", e.what());
      return 2;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
