#pragma once
// JSON for meshes results: primitives (contract §6), fit results, object statistics (`info`).

#include <nlohmann/json.hpp>

#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"
#include "meshes/primitives.h"

namespace trigrasp::json {

/// {"primitive": name, "dimensions": {...}, "pose": {"position": [3], "quaternion": [w,x,y,z]}}
/// with box `size` [3]; sphere `radius`; cylinder `radius`, `height`; cone `bottom_radius`,
/// `top_radius`, `height` (contract §6). The quaternion is unit with w >= 0.
nlohmann::json PrimitiveToJson(const meshes::Primitive& primitive);

/// Contract §6: PrimitiveToJson(best) + "fit_score" + "candidates": [{"primitive", "fit_score",
/// "dimensions", "pose", "volume_ratio", "rms_distance"}, ...] (box, sphere, cylinder, cone).
nlohmann::json FitResultToJson(const meshes::FitResult& fit);

/// `trigrasp info`: {"source", "triangles", "vertices", "watertight", "closed", "center",
/// "torque_scale", "bounds": {"min", "max"}, "volume", "surface_area", "principal_axes" (3 unit
/// columns as rows, ascending moment), "shells", "boundary_edges", "non_manifold_edges",
/// "inconsistent_edges", "self_intersections", "degenerate_dropped", "warnings": [...],
/// "analytic": primitive JSON or null}.
nlohmann::json ObjectInfoToJson(const meshes::ObjectModel& object);

}  // namespace trigrasp::json
