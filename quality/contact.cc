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
  std::ostringstream msg;
  if (!std::isfinite(friction) || friction < 0.0) {
    msg << "friction: " << friction << " is not a finite number >= 0";
  } else if (cone_edges < 3) {
    msg << "cone_edges: " << cone_edges << " is less than 3";
  } else if (model != ContactModel::kFrictionless && model != ContactModel::kPointWithFriction &&
             model != ContactModel::kSoftFinger) {
    msg << "contact_model: value " << static_cast<int>(model) << " is not a ContactModel";
  } else if (!std::isfinite(torsional_friction) || torsional_friction < 0.0) {
    msg << "torsional_friction: " << torsional_friction << " is not a finite number >= 0";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

}  // namespace trigrasp::quality
