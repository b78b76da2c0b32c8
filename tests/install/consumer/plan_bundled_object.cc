// Plans a grasp of a bundled object, named like the command line names it, with an installed
// trigrasp: prints the status and J; exit 0 for an accepted grasp.
#include <iostream>
#include <string>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/planner.h"

int main(int argc, char** argv) {
  using namespace trigrasp;
  const std::string name = argc > 1 ? argv[1] : "005_tomato_soup_can";
  const meshes::ObjectModel object = meshes::LoadObject(name);
  const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
  planning::PlanRequest request = planning::MakePlanRequest(object, hand);
  request.budget.max_evaluations = 400;
  const planning::PlanResult result = planning::Plan(request);
  std::cout << object.source() << ": " << planning::PlanStatusName(result.status) << ", "
            << result.message << '\n';
  return result.status == planning::PlanStatus::kSuccess ? 0 : 1;
}
