#include "planning/plan_request.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "planning/virtual_primitive.h"

namespace trigrasp::planning {
namespace {

// "" when every type is allowed for the shape, else the message naming the first that is not.
std::string DisallowedGraspType(const std::vector<taxonomy::GraspType>& types,
                                const meshes::Shape& shape) {
  for (taxonomy::GraspType t : types) {
    if (!taxonomy::IsAllowed(t, shape)) {
      return "grasp_types: " + std::string(taxonomy::GraspTypeName(t)) +
             " is not allowed for the object's primitive (" + meshes::PrimitiveName(shape) +
             ", paper Table 2)";
    }
  }
  return "";
}

}  // namespace

bool Budget::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  if (!(time_limit_ms >= 0 && std::isfinite(time_limit_ms))) {
    return fail("time_limit_ms: must be >= 0 (0 = no limit)");
  }
  if (max_evaluations < 0) return fail("max_evaluations: must be >= 0 (0 = no limit)");
  if (!(spent_ms >= 0 && std::isfinite(spent_ms))) return fail("spent_ms: must be finite and >= 0");
  return true;
}

bool PlanRequest::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  if (object == nullptr) return fail("object: missing");
  if (hand == nullptr) return fail("hand: missing");
  if (!std::isfinite(fit_score)) return fail("fit_score: must be finite");
  std::string sub;
  if (!quality.IsValid(&sub)) return fail(sub);
  if (!acceptance.IsValid(&sub)) return fail("acceptance." + sub);
  if (!budget.IsValid(&sub)) return fail(sub);
  if (num_grasps < 1) return fail("num_grasps: " + std::to_string(num_grasps) + " is less than 1");
  if (!diversity.IsValid(&sub)) return fail("diversity." + sub);
  if (std::string why = DisallowedGraspType(grasp_types, virtual_primitive.shape); !why.empty()) {
    return fail(why);
  }
  return true;
}

std::vector<taxonomy::GraspType> PlanRequest::GraspTypesToTry() const {
  return grasp_types.empty() ? taxonomy::AllowedGraspTypes(virtual_primitive.shape) : grasp_types;
}

PlanRequest MakePlanRequest(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                            std::vector<taxonomy::GraspType> grasp_types) {
  PlanRequest request;
  request.object = &object;
  request.hand = &hand;
  try {
    const VirtualPrimitiveFit fit = FitVirtualPrimitive(object);
    request.virtual_primitive = fit.primitive;
    request.fit_score = fit.fit_score;
  } catch (const std::invalid_argument& e) {  // e.g. a flat mesh: name the object
    throw std::invalid_argument("object '" + object.source() + "': " + e.what());
  }
  if (std::string why = DisallowedGraspType(grasp_types, request.virtual_primitive.shape);
      !why.empty()) {
    throw std::invalid_argument(why);
  }
  request.grasp_types = std::move(grasp_types);
  request.acceptance.z_table = object.bounds().min().z();
  return request;
}

}  // namespace trigrasp::planning
