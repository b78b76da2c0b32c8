// Costs of realising a preform with the hand (IK + touch refinement) and of one random-planner
// query.

#include <benchmark/benchmark.h>

#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_request.h"
#include "planning/random_planner.h"
#include "planning/realize.h"
#include "planning/virtual_primitive.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning {
namespace {

using taxonomy::ComputeHandLayout;
using taxonomy::GraspType;
using taxonomy::Preform;
using taxonomy::PreformContacts;

void BM_RealizeGraspCylinderPinch(benchmark::State& state) {
  const meshes::ObjectModel object = meshes::LoadObject("cylinder:0.03,0.12");
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  const Preform preform(GraspType::kPinch, VirtualPrimitive(object), 0, ComputeHandLayout(hand));
  PreformContacts contacts;
  preform.ComputeContacts(object, preform.central(), &contacts);
  kinematics::HandData data(hand);
  RealizeOptions options;
  kinematics::IkResult ik;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        RealizeGrasp(hand, preform, preform.central(), contacts, options, &data, &ik));
  }
  state.counters["ik_iterations"] = ik.iterations;
}
BENCHMARK(BM_RealizeGraspCylinderPinch)->Unit(benchmark::kMicrosecond);

void BM_PlanRandomBox(benchmark::State& state) {
  const meshes::ObjectModel object = meshes::LoadObject("box:0.06,0.04,0.2");
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  const PlanRequest request = MakePlanRequest(object, hand);  // the fit, once per object
  long evaluations = 0;
  for (auto _ : state) {
    const PlanResult r = PlanRandom(request);
    evaluations = r.stats.quality_evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_PlanRandomBox)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trigrasp::planning
