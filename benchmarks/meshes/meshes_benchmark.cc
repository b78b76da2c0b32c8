// Ray casting and signed-distance throughput on the bundled YCB scans (one thread), and the
// cost of FitPrimitive. Run: build/benchmarks/meshes/meshes_benchmark
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "meshes/internal/embree_scene.h"
#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"

namespace trigrasp::meshes {
namespace {

std::vector<std::string> YcbNames() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(BundledYcbFolder())) {
    if (e.path().extension() == ".obj") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Rays from a sphere of radius 2 rho around the center, aimed at Gaussian points (sigma = rho/4
// per axis) around the center: most hit, like preform rays aimed at an object.
struct Rays {
  std::vector<Eigen::Vector3d> origin, dir;
};

Rays MakeRays(const ObjectModel& o, int n) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  Rays r;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d u = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d target =
        o.center() + 0.25 * o.torque_scale() * Eigen::Vector3d(g(rng), g(rng), g(rng));
    r.origin.push_back(o.center() + 2 * o.torque_scale() * u);
    r.dir.push_back(target - r.origin.back());
  }
  return r;
}

[[gnu::noinline]] bool Cast(const ObjectModel& o, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& d) {
  return o.CastRay(p, d).has_value();
}

void BM_CastRay(benchmark::State& state) {
  const std::string name = YcbNames()[state.range(0)];
  const ObjectModel o = LoadObject(name);
  const Rays rays = MakeRays(o, 4096);
  size_t i = 0;
  long hits = 0;
  for (auto _ : state) {
    hits += Cast(o, rays.origin[i], rays.dir[i]);
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(name + " hit " +
                 std::to_string(100 * hits / std::max<long>(1, state.iterations())) + "%");
}
BENCHMARK(BM_CastRay)->DenseRange(0, 23)->MinTime(0.2);

// The ceiling: Embree's rtcIntersect1 alone on the same rays and mesh (float rays prepared
// outside the loop, no refinement, no normals), in a scene built like MeshRayCaster's: arg 1 = 0
// default traversal (MeshRayCaster's first pass on closed meshes), 1 = RTC_SCENE_FLAG_ROBUST.
void BM_EmbreeIntersect1(benchmark::State& state) {
  const std::string name = YcbNames()[state.range(0)];
  const ObjectModel o = LoadObject(name);
  const TriangleMesh& mesh = o.mesh();
  const Rays rays = MakeRays(o, 4096);
  RTCDevice device = rtcNewDevice("threads=1");
  RTCScene scene = meshes::internal::BuildTriangleScene(
      device, mesh, state.range(1) ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE,
      RTC_BUILD_QUALITY_HIGH);
  std::vector<RTCRayHit> prepared(4096);
  for (int i = 0; i < 4096; ++i) {
    const Eigen::Vector3f p = rays.origin[i].cast<float>(),
                          d = rays.dir[i].normalized().cast<float>();
    RTCRayHit& rh = prepared[i];
    rh.ray = {p.x(),
              p.y(),
              p.z(),
              0.0f,
              d.x(),
              d.y(),
              d.z(),
              0.0f,
              std::numeric_limits<float>::infinity(),
              static_cast<unsigned>(-1),
              0,
              0};
    rh.hit.geomID = rh.hit.primID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  }
  size_t i = 0;
  long hits = 0;
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh = prepared[i];
    rtcIntersect1(scene, &context, &rh);
    hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    i = (i + 1) & 4095;
  }
  rtcReleaseScene(scene);
  rtcReleaseDevice(device);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(name + (state.range(1) ? " robust" : " default") + " hit " +
                 std::to_string(100 * hits / std::max<long>(1, state.iterations())) + "%");
}
BENCHMARK(BM_EmbreeIntersect1)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 23, 1), {0, 1}})
    ->MinTime(0.2);

void BM_CastRayPrimitive(benchmark::State& state) {
  const ObjectModel o = LoadObject("cylinder:0.03,0.12");
  const Rays rays = MakeRays(o, 4096);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Cast(o, rays.origin[i], rays.dir[i]));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CastRayPrimitive)->MinTime(0.2);

[[gnu::noinline]] double Sdf(const ObjectModel& o, const Eigen::Vector3d& p) {
  return o.SignedDistance(p).distance;
}

// Query points near the surface (within 1 cm), as for finger pads and link hull vertices.
void BM_SignedDistance(benchmark::State& state) {
  const char* names[] = {"013_apple", "025_mug", "003_cracker_box"};
  const ObjectModel o = LoadObject(names[state.range(0)]);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 0.005);
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 4096; ++k) {
    const int v = static_cast<int>(rng() % o.mesh().num_vertices());
    pts.push_back(Eigen::Vector3d(o.mesh().vertices.col(v)) +
                  Eigen::Vector3d(g(rng), g(rng), g(rng)));
  }
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Sdf(o, pts[i]));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(names[state.range(0)]);
}
BENCHMARK(BM_SignedDistance)->DenseRange(0, 2)->MinTime(0.2);

void BM_FitPrimitive(benchmark::State& state) {
  const char* names[] = {"005_tomato_soup_can", "003_cracker_box", "017_orange"};
  const TriangleMesh mesh = LoadMesh(BundledYcbFolder() + "/" + names[state.range(0)] + ".obj");
  for (auto _ : state) benchmark::DoNotOptimize(FitPrimitive(mesh).fit_score);
  state.SetLabel(names[state.range(0)]);
}
BENCHMARK(BM_FitPrimitive)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_LoadObject(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(LoadObject("013_apple").torque_scale());
}
BENCHMARK(BM_LoadObject)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace trigrasp::meshes
