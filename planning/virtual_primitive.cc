#include "planning/virtual_primitive.h"

#include "meshes/primitive_fit.h"

namespace trigrasp::planning {

VirtualPrimitiveFit FitVirtualPrimitive(const meshes::ObjectModel& object) {
  if (object.analytic()) return {*object.analytic(), 1.0};
  const meshes::FitResult fit = meshes::FitPrimitive(object);
  return {fit.best, fit.fit_score};
}

meshes::Primitive VirtualPrimitive(const meshes::ObjectModel& object) {
  return FitVirtualPrimitive(object).primitive;
}

}  // namespace trigrasp::planning
