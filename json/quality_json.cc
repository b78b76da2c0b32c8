#include "json/quality_json.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include "json/output.h"

namespace trigrasp::json {

namespace {

using nlohmann::json;

Eigen::Vector3d ParseVector3(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) {
    throw std::invalid_argument(field + ": expected an array of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) throw std::invalid_argument(field + ": expected an array of 3 numbers");
    v[i] = j[i].get<double>();
  }
  return v;
}

double ParseNumber(const json& j, const std::string& field) {
  if (!j.is_number())
    throw std::invalid_argument(field + ": expected a number, got " + j.type_name());
  return j.get<double>();
}

int ParseInteger(const json& j, const std::string& field) {
  if (j.is_number_integer()) {
    const auto v = j.get<long long>();
    if (v < -1000000 || v > 1000000)
      throw std::invalid_argument(field + ": " + j.dump() + " is out of range");
    return static_cast<int>(v);
  }
  if (j.is_number_float()) {
    const double v = j.get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::abs(v) <= 1e6) return static_cast<int>(v);
  }
  throw std::invalid_argument(field + ": expected an integer, got " + j.dump());
}

}  // namespace

QualityRequest ParseQualityRequest(const json& j) {
  if (!j.is_object()) throw std::invalid_argument("expected a JSON object with \"contacts\"");
  static const std::set<std::string> kKnown = {"contacts",          "friction", "cone_edges",
                                               "contact_model",     "center",   "torque_scale",
                                               "torsional_friction"};
  for (const auto& item : j.items()) {
    if (kKnown.count(item.key()) == 0)
      throw std::invalid_argument("unknown field \"" + item.key() + "\"");
  }
  QualityRequest r;
  if (!j.contains("contacts")) throw std::invalid_argument("contacts: missing");
  const json& contacts = j.at("contacts");
  if (!contacts.is_array()) throw std::invalid_argument("contacts: expected an array");
  for (size_t i = 0; i < contacts.size(); ++i) {
    const std::string field = "contacts[" + std::to_string(i) + "]";
    const json& c = contacts[i];
    if (!c.is_object())
      throw std::invalid_argument(field + ": expected an object with point and normal");
    if (!c.contains("point")) throw std::invalid_argument(field + ".point: missing");
    if (!c.contains("normal")) throw std::invalid_argument(field + ".normal: missing");
    quality::Contact contact;
    contact.p_OC = ParseVector3(c.at("point"), field + ".point");
    contact.nhat_OC = ParseVector3(c.at("normal"), field + ".normal");
    r.contacts.push_back(contact);
  }
  if (j.contains("friction")) r.options.friction = ParseNumber(j.at("friction"), "friction");
  if (j.contains("cone_edges"))
    r.options.cone_edges = ParseInteger(j.at("cone_edges"), "cone_edges");
  if (j.contains("contact_model")) {
    const json& m = j.at("contact_model");
    if (!m.is_string()) throw std::invalid_argument("contact_model: expected a string");
    const auto model = quality::ParseContactModel(m.get<std::string>());
    if (!model) {
      throw std::invalid_argument("contact_model: unknown \"" + m.get<std::string>() +
                                  "\" (frictionless, point_with_friction, soft_finger)");
    }
    r.options.model = *model;
  }
  if (j.contains("torsional_friction")) {
    r.options.torsional_friction = ParseNumber(j.at("torsional_friction"), "torsional_friction");
  }
  if (j.contains("center")) r.frame.center = ParseVector3(j.at("center"), "center");
  if (j.contains("torque_scale")) {
    r.frame.torque_scale = ParseNumber(j.at("torque_scale"), "torque_scale");
  } else {
    r.frame.torque_scale = quality::DefaultTorqueScale(r.contacts, r.frame.center);
  }
  return r;
}

QualityRequest ParseQualityRequestText(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {  // parse_error; out_of_range (406) for 1e999
    throw std::invalid_argument(std::string("malformed JSON: ") + e.what());
  }
  return ParseQualityRequest(j);
}

json QualityToJson(const quality::GraspQuality& q) {
  json out;
  out["force_closure"] = q.force_closure;
  out["J"] = JsonNumber(q.J);
  out["J_normalized"] = JsonNumber(q.J_normalized);
  out["epsilon"] = JsonNumber(q.epsilon);
  out["volume"] = JsonNumber(q.volume);
  out["s"] = JsonNumber(q.s);
  out["d"] = JsonNumber(q.d);
  return out;
}

json EvaluateQualityRequest(const QualityRequest& request) {
  return QualityToJson(
      quality::EvaluateGraspQuality(request.contacts, request.options, request.frame));
}

}  // namespace trigrasp::json
