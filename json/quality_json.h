#pragma once
/// @file
/// JSON form of the `quality` command (contract §5), shared by the CLI and the Python module.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "quality/contact.h"
#include "quality/grasp_quality.h"

namespace trigrasp::json {

/// A parsed `quality` request: contacts, options and wrench frame with the contract's defaults.
struct QualityRequest {
  std::vector<quality::Contact> contacts;
  quality::QualityOptions options;
  quality::WrenchFrame frame;
};

/// Parses contract §5 input. Defaults: friction 0.5, cone_edges 8, contact_model
/// "point_with_friction", torsional_friction 0, center [0,0,0], torque_scale max |p_i - c|.
/// Contacts may carry extra keys (e.g. "finger", "link" of a plan's contacts); unknown top-level
/// keys are errors (they are usually typos). Values are not range-checked here (see
/// quality::ValidateContacts).
/// @throws std::invalid_argument naming the field ("contacts[1].normal: expected an array of 3
/// numbers").
QualityRequest ParseQualityRequest(const nlohmann::json& j);

/// Parses text; a malformed document is std::invalid_argument "malformed JSON: ...".
QualityRequest ParseQualityRequestText(const std::string& text);

/// {"force_closure", "J" (null when +inf), "J_normalized", "epsilon", "volume", "s", "d"}.
nlohmann::json QualityToJson(const quality::GraspQuality& q);

/// Evaluates a request (quality::EvaluateGraspQuality) and converts the result.
/// @throws std::invalid_argument from the library for out-of-range values.
nlohmann::json EvaluateQualityRequest(const QualityRequest& request);

}  // namespace trigrasp::json
