// The README's C++ example, compiled and run as a test (cli_readme_example): plan a grasp of a
// cylinder with the BarrettHand and print its quality. Exit 0 = an accepted grasp.
#include <iostream>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/planner.h"

int main() {
  using namespace trigrasp;
  auto object = meshes::LoadObject("cylinder:0.03,0.12");  // radius, height [m]
  auto hand = kinematics::LoadHand("barrett8");
  planning::PlanRequest request = planning::MakePlanRequest(object, hand);  // fits the cylinder
  request.quality.friction = 0.5;                                           // 8 cone edges, seed 1
  planning::PlannerOptions options;
  options.planner = planning::PlannerKind::kRandom;  // the paper's random re-sampling
  const planning::PlanResult result = planning::Plan(request, options);
  if (result.status != planning::PlanStatus::kSuccess) return 1;
  std::cout << result.message << ": J = " << result.grasp->quality.J
            << ", epsilon = " << result.grasp->quality.epsilon << '\n';
}
