#pragma once
/// @file
/// How a plan records its hand so that it can be validated and viewed anywhere: `hand` is the
/// bundled name or the description's absolute path, and `hand_files` holds the absolute paths of
/// the description and URDF with a SHA-256 of their contents, checked when the plan is read.

#include <nlohmann/json.hpp>
#include <string>

#include "kinematics/hand_model.h"

namespace trigrasp::json {

/// @brief SHA-256 (lower-case hex) of the description file's bytes, one NUL byte, then the URDF
/// file's bytes.
/// @throws std::invalid_argument naming a file that cannot be read.
std::string HandFilesSha256(const std::string& description_path, const std::string& urdf_path);

/// @brief What a plan's `hand` says: `given` when it is a bundled hand's name, else the
/// absolute path of the description the hand came from (`given`, or the hand's name, when the
/// hand was not loaded from a file).
std::string PlanHandName(const std::string& given, const kinematics::HandModel& hand);

/// @brief The plan's `hand_files` block: {"description": absolute path, "urdf": absolute path,
/// "sha256": HandFilesSha256}; null for a hand not loaded from a file.
nlohmann::json HandFilesJson(const kinematics::HandModel& hand);

/// @brief Loads the hand a plan names (plan `hand`: a bundled name or a description path; a
/// relative path that does not exist is also tried relative to `base_dir` when not empty). When
/// the plan has `hand_files`, the hand's description and URDF must still have that SHA-256.
/// @throws std::invalid_argument "hand: ..." when the field is missing or not a string, the hand
///   cannot be loaded, or its files changed since the plan was made.
kinematics::HandModel LoadPlanHand(const nlohmann::json& plan, const std::string& base_dir = "");

}  // namespace trigrasp::json
