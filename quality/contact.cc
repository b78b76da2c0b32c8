#include "quality/contact.h"

#include <cmath>
#include <sstream>

namespace trigrasp::quality {

std::string_view ContactModelName(ContactModel model) {
  switch (model) {
    case ContactModel::kFrictionless:
      return "frictionless";
    case ContactModel::kPointWithFriction:
      return "point_with_friction";
    case ContactModel::kSoftFinger:
      return "soft_finger";
  }
  return "unknown";
}

std::optional<ContactModel> ParseContactModel(std::string_view name) {
  for (ContactModel m :
       {ContactModel::kFrictionless, ContactModel::kPointWithFriction, ContactModel::kSoftFinger}) {
    if (ContactModelName(m) == name) return m;
  }
  return std::nullopt;
}

bool QualityOptions::IsValid(std::string* error) const {
  const bool friction_ok = std::isfinite(friction) && friction >= 0.0;
  const bool edges_ok = cone_edges >= 3;
  const bool model_ok = model == ContactModel::kFrictionless ||
                        model == ContactModel::kPointWithFriction ||
                        model == ContactModel::kSoftFinger;
  const bool gamma_ok = std::isfinite(torsional_friction) && torsional_friction >= 0.0;
  if (friction_ok && edges_ok && model_ok && gamma_ok) return true;  // no formatting on success
  if (error != nullptr) {
    std::ostringstream msg;
    if (!friction_ok) {
      msg << "friction: " << friction << " is not a finite number >= 0";
    } else if (!edges_ok) {
      msg << "cone_edges: " << cone_edges << " is less than 3";
    } else if (!model_ok) {
      msg << "contact_model: value " << static_cast<int>(model) << " is not a ContactModel";
    } else {
      msg << "torsional_friction: " << torsional_friction << " is not a finite number >= 0";
    }
    *error = msg.str();
  }
  return false;
}

}  // namespace trigrasp::quality
