// libFuzzer target: meshes::ParsePrimitiveSpec (contract §4 object specs such as
// `box:0.06,0.04,0.2`) and the primitive-backed object the planner builds from a valid spec.
//
// Contract checked (meshes/primitives.h, object_model.h): a bad spec throws std::invalid_argument,
// nothing else; a parsed shape is valid (IsValidShape), reads back bit-identically from
// PrimitiveSpec, and its tessellation and object have finite coordinates, center, torque scale,
// ray hits and signed distances.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "meshes/object_model.h"
#include "meshes/primitives.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

using trigrasp::meshes::Primitive;

bool SameShape(const trigrasp::meshes::Shape& a, const trigrasp::meshes::Shape& b) {
  return trigrasp::meshes::PrimitiveSpec(a) == trigrasp::meshes::PrimitiveSpec(b);
}

std::vector<double> Dimensions(const trigrasp::meshes::Shape& shape) {
  using namespace trigrasp::meshes;
  return std::visit(
      [](const auto& s) -> std::vector<double> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, Box>) return {s.size.x(), s.size.y(), s.size.z()};
        if constexpr (std::is_same_v<T, Sphere>) return {s.radius};
        if constexpr (std::is_same_v<T, Cylinder>) return {s.radius, s.height};
        if constexpr (std::is_same_v<T, Cone>) return {s.bottom_radius, s.top_radius, s.height};
      },
      shape);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string spec(reinterpret_cast<const char*>(data), size);
  const bool looks = trigrasp::meshes::LooksLikePrimitiveSpec(spec);
  Primitive primitive;
  try {
    primitive = trigrasp::meshes::ParsePrimitiveSpec(spec);
  } catch (const std::invalid_argument&) {
    return 0;  // rejected with a message
  }
  TRIGRASP_FUZZ_CHECK(looks);  // everything the parser accepts is recognised as a spec
  std::string error;
  TRIGRASP_FUZZ_CHECK(trigrasp::meshes::IsValidShape(primitive.shape, &error));
  // Round trip through the canonical spec string (17 significant digits: exact for doubles).
  const std::string canonical = trigrasp::meshes::PrimitiveSpec(primitive.shape);
  const Primitive again = trigrasp::meshes::ParsePrimitiveSpec(canonical);
  TRIGRASP_FUZZ_CHECK(SameShape(primitive.shape, again.shape));
  TRIGRASP_FUZZ_CHECK(primitive.X_OP.isApprox(Eigen::Isometry3d::Identity()));

  // Every accepted dimension is in the documented range (primitives.h: 1 um to 1 km; cone radii
  // may be 0).
  for (double v : Dimensions(primitive.shape)) {
    TRIGRASP_FUZZ_CHECK(v == 0 || (v >= trigrasp::meshes::kMinPrimitiveSize &&
                                   v <= trigrasp::meshes::kMaxPrimitiveSize));
  }
  // The object the planner would build (resolution 8 keeps each run cheap); it may be refused
  // with invalid_argument, and if accepted every derived quantity must be finite.
  try {
    const auto object = trigrasp::meshes::ObjectModel::FromPrimitive(primitive, spec, 8);
    TRIGRASP_FUZZ_CHECK(object.mesh().vertices.allFinite());
    TRIGRASP_FUZZ_CHECK(object.center().allFinite());
    TRIGRASP_FUZZ_CHECK(std::isfinite(object.torque_scale()) && object.torque_scale() > 0);
    const Eigen::AlignedBox3d box = object.bounds();
    TRIGRASP_FUZZ_CHECK(box.min().allFinite() && box.max().allFinite());
    const double reach = 2 * object.torque_scale();
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1),
                                     Eigen::Vector3d(1, 2, 3).normalized()}) {
      const auto hit = object.CastRay(object.center() + reach * d, -d);
      TRIGRASP_FUZZ_CHECK(hit.has_value());  // a ray aimed at the centre of a convex solid hits
      TRIGRASP_FUZZ_CHECK(hit->p_OH.allFinite() && std::isfinite(hit->t));
      TRIGRASP_FUZZ_CHECK(hit->smooth_normal.allFinite());
      const auto sd = object.SignedDistance(object.center() + 0.5 * reach * d);
      TRIGRASP_FUZZ_CHECK(std::isfinite(sd.distance) && sd.gradient.allFinite());
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
