#include "taxonomy/grasp_type.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

namespace trigrasp::taxonomy {

const std::vector<GraspType>& AllGraspTypes() {
  static const std::vector<GraspType> kAll = {GraspType::kPinch, GraspType::kThumbSupportedPinch,
                                              GraspType::kSpherical,
                                              GraspType::kPalmSupportedPinch};
  return kAll;
}

std::string_view GraspTypeName(GraspType type) {
  switch (type) {
    case GraspType::kPinch:
      return "pinch";
    case GraspType::kThumbSupportedPinch:
      return "thumb_supported_pinch";
    case GraspType::kSpherical:
      return "spherical";
    case GraspType::kPalmSupportedPinch:
      return "palm_supported_pinch";
  }
  return "unknown";
}

std::optional<GraspType> ParseGraspType(std::string_view name) {
  for (GraspType type : AllGraspTypes()) {
    if (GraspTypeName(type) == name) return type;
  }
  return std::nullopt;
}

std::vector<GraspType> ParseGraspTypeList(std::string_view names) {
  std::vector<GraspType> types;
  std::size_t start = 0;
  while (start < names.size()) {
    std::size_t comma = names.find(',', start);
    if (comma == std::string_view::npos) comma = names.size();
    const std::string_view name = names.substr(start, comma - start);
    const std::optional<GraspType> type = ParseGraspType(name);
    if (!type) {
      std::string known;
      for (GraspType t : AllGraspTypes()) {
        known += (known.empty() ? "" : ", ") + std::string(GraspTypeName(t));
      }
      throw std::invalid_argument("unknown grasp type '" + std::string(name) + "' (" + known + ")");
    }
    types.push_back(*type);
    start = comma + 1;
  }
  return types;
}

std::vector<GraspType> AllowedGraspTypes(const meshes::Shape& shape) {
  return std::visit(
      [](const auto& s) -> std::vector<GraspType> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, meshes::Box>) {
          return {GraspType::kPinch, GraspType::kThumbSupportedPinch};
        } else if constexpr (std::is_same_v<T, meshes::Sphere>) {
          return {GraspType::kSpherical, GraspType::kPalmSupportedPinch};
        } else if constexpr (std::is_same_v<T, meshes::Cylinder>) {
          return {GraspType::kSpherical, GraspType::kPinch, GraspType::kPalmSupportedPinch,
                  GraspType::kThumbSupportedPinch};
        } else {
          return {GraspType::kSpherical, GraspType::kPalmSupportedPinch};
        }
      },
      shape);
}

bool IsAllowed(GraspType type, const meshes::Shape& shape) {
  const std::vector<GraspType> allowed = AllowedGraspTypes(shape);
  return std::find(allowed.begin(), allowed.end(), type) != allowed.end();
}

}  // namespace trigrasp::taxonomy
