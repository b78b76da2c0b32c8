#pragma once
/// @file
/// The virtual primitive of an object (paper Step 1): the box, sphere, cylinder or cone the
/// preforms place their finger rays on.

#include "meshes/object_model.h"
#include "meshes/primitives.h"

namespace trigrasp::planning {

/// A virtual primitive with its fit score.
struct VirtualPrimitiveFit {
  meshes::Primitive primitive;  ///< Object frame.
  double fit_score = 1.0;       ///< meshes::FitResult::fit_score; 1 for an analytic object.
};

/// @brief The object's analytic primitive (fit score 1), or else the best enclosing fit
/// (meshes::FitPrimitive).
/// @throws std::invalid_argument when the mesh cannot be fitted (e.g. it is flat).
VirtualPrimitiveFit FitVirtualPrimitive(const meshes::ObjectModel& object);

/// FitVirtualPrimitive(object).primitive.
meshes::Primitive VirtualPrimitive(const meshes::ObjectModel& object);

}  // namespace trigrasp::planning
