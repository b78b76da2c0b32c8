#pragma once
/// @file
/// The grasp taxonomy of the paper (four grasp types) and its Table 2: which types each object
/// primitive allows, in a preference order.

#include <optional>
#include <string_view>
#include <vector>

#include "meshes/primitives.h"

namespace trigrasp::taxonomy {

/// The paper's four grasp types for a three-fingered (Barrett-like) hand.
enum class GraspType {
  kPinch,                ///< F1, F2 side by side opposing the thumb F3 across the object.
  kThumbSupportedPinch,  ///< F1, F2 oppose each other; the thumb presses a third face.
  kSpherical,           ///< Three fingertips spread about 120 degrees around the object at depth h.
  kPalmSupportedPinch,  ///< Fingers close on the object while the palm touches it (4 contacts).
};

/// Number of GraspType values.
inline constexpr int kNumGraspTypes = 4;

/// Every grasp type, in enum order.
const std::vector<GraspType>& AllGraspTypes();

/// The contract name: "pinch", "thumb_supported_pinch", "spherical", "palm_supported_pinch".
std::string_view GraspTypeName(GraspType type);

/// Inverse of GraspTypeName (exact match); std::nullopt for an unknown name. Use only at the
/// boundary (command line, JSON, Python).
std::optional<GraspType> ParseGraspType(std::string_view name);

/// @brief The grasp types of a comma-separated list of names, in order ("" gives none; a
/// trailing comma is ignored, an empty name between two commas is unknown).
/// @throws std::invalid_argument "unknown grasp type 'NAME' (pinch, thumb_supported_pinch,
///   spherical, palm_supported_pinch)" for a name ParseGraspType does not know.
std::vector<GraspType> ParseGraspTypeList(std::string_view names);

/// @brief Table 2 of the paper: the grasp types allowed for a primitive shape, most preferred
/// first.
///
/// box: pinch, thumb_supported_pinch; sphere: spherical, palm_supported_pinch;
/// cylinder: spherical, pinch, palm_supported_pinch, thumb_supported_pinch;
/// cone: spherical, palm_supported_pinch.
/// The order is this project's preference (the paper gives none): spherical first wherever it is
/// allowed (the paper calls it "the most general method in grasping a cylinder" and finds it, with
/// palm-supported pinch, the most robust on the cup), then pinch, then the supported pinches,
/// which the paper introduces for objects lying on a desk.
std::vector<GraspType> AllowedGraspTypes(const meshes::Shape& shape);

/// True when `type` is in AllowedGraspTypes(shape).
bool IsAllowed(GraspType type, const meshes::Shape& shape);

}  // namespace trigrasp::taxonomy
