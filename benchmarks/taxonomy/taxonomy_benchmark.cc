// Cost of the preform map theta -> contacts (the optimiser's inner loop).

#include <benchmark/benchmark.h>

#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"
#include "taxonomy/preform.h"

namespace trigrasp::taxonomy {
namespace {

// theta -> rays -> ray casts -> contacts; `spec` selects the object (analytic or mesh).
void ContactsOn(benchmark::State& state, const char* spec, GraspType type) {
  const meshes::ObjectModel object = meshes::LoadObject(spec);
  const meshes::Primitive prim =
      object.analytic() ? *object.analytic() : meshes::FitPrimitive(object).best;
  const Preform preform(type, prim, 0);
  PreformVector theta = preform.central();
  PreformContacts contacts;
  int k = 0;
  for (auto _ : state) {
    theta[0] = preform.lower()[0] + 1e-3 * (k++ % 1000) * (preform.upper()[0] - preform.lower()[0]);
    benchmark::DoNotOptimize(preform.ComputeContacts(object, theta, &contacts));
  }
}
void BM_ContactsSphereAnalytic(benchmark::State& s) {
  ContactsOn(s, "sphere:0.035", GraspType::kSpherical);
}
void BM_ContactsFlaskMesh(benchmark::State& s) { ContactsOn(s, "flask", GraspType::kSpherical); }
BENCHMARK(BM_ContactsSphereAnalytic);
BENCHMARK(BM_ContactsFlaskMesh);

}  // namespace
}  // namespace trigrasp::taxonomy
