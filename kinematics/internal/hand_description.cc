#include "kinematics/internal/hand_description.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "kinematics/hand_model.h"

namespace trigrasp::kinematics::internal {

namespace {

using nlohmann::json;

Eigen::Vector3d ReadVector3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) Fail(where, "expected an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) Fail(where, "expected an array of 3 numbers");
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i])) Fail(where, "non-finite number");
  }
  return v;
}

std::string ReadString(const json& obj, const char* key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end() || !it->is_string()) Fail(where + "." + key, "missing or not a string");
  return it->get<std::string>();
}

double ReadNumber(const json& j, const std::string& where) {
  if (!j.is_number()) Fail(where, "not a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(where, "non-finite number");
  return v;
}

std::vector<std::string> ReadNames(const json& j, const std::string& where) {
  if (!j.is_array() || j.empty()) Fail(where, "must be a non-empty array of names");
  std::vector<std::string> out;
  for (const auto& e : j) {
    if (!e.is_string()) Fail(where, "must hold names (strings)");
    out.push_back(e.get<std::string>());
  }
  return out;
}

PadSpec ReadPad(const json& j, const std::string& where, bool needs_name) {
  if (!j.is_object()) Fail(where, "must be an object");
  PadSpec pad;
  pad.where = where;
  if (j.contains("name")) pad.name = ReadString(j, "name", where);
  if (needs_name && pad.name.empty()) Fail(where + ".name", "missing (further pads need a name)");
  if (j.contains("link")) pad.link = ReadString(j, "link", where);
  if (j.contains("point")) {
    pad.point = ReadVector3(j["point"], where + ".point");
    if (!j.contains("normal")) Fail(where + ".normal", "required with point");
    pad.normal = ReadVector3(j["normal"], where + ".normal");
    if (!(pad.normal->norm() > 1e-9)) Fail(where + ".normal", "zero vector");
    return pad;
  }
  if (!j.contains("direction")) Fail(where, "needs point+normal or direction");
  if (j["direction"].is_string()) {
    if (j["direction"].get<std::string>() != "closing") {
      Fail(where + ".direction", "must be [x,y,z] or \"closing\"");
    }
    pad.closing = true;
  } else {
    pad.direction = ReadVector3(j["direction"], where + ".direction");
    if (!(pad.direction->norm() > 1e-12)) Fail(where + ".direction", "zero direction");
  }
  if (j.contains("region")) {
    const auto& r = j["region"];
    if (!r.is_object() || !r.contains("center") || !r.contains("radius") ||
        !r["radius"].is_number() || !(r["radius"].get<double>() > 0)) {
      Fail(where + ".region", "must be {\"center\": [x,y,z], \"radius\": r > 0}");
    }
    pad.region_center = ReadVector3(r["center"], where + ".region.center");
    pad.region_radius = r["radius"].get<double>();
  }
  return pad;
}

FingerSpec ReadFinger(const json& jf, const std::string& w) {
  if (!jf.is_object()) Fail(w, "must be an object");
  FingerSpec f;
  f.where = w;
  f.name = ReadString(jf, "name", w);
  if (f.name.empty() || f.name == "palm") Fail(w + ".name", "must be non-empty and not \"palm\"");
  if (!jf.contains("links")) Fail(w + ".links", "must be a non-empty array of link names");
  f.links = ReadNames(jf["links"], w + ".links");
  if (jf.contains("spread_joint")) {
    f.spread_given = true;
    if (!jf["spread_joint"].is_null()) f.spread = ReadString(jf, "spread_joint", w);
  }
  if (jf.contains("flex_joints")) {
    if (jf.contains("proximal_joint") || jf.contains("distal_joint")) {
      Fail(w + ".flex_joints", "give flex_joints or proximal_joint/distal_joint, not both");
    }
    f.flex = ReadNames(jf["flex_joints"], w + ".flex_joints");
  } else if (jf.contains("proximal_joint") && !jf["proximal_joint"].is_null()) {
    f.flex.push_back(ReadString(jf, "proximal_joint", w));
    if (jf.contains("distal_joint") && !jf["distal_joint"].is_null()) {
      const std::string distal = ReadString(jf, "distal_joint", w);
      if (distal != f.flex.front()) f.flex.push_back(distal);
    }
  }
  if (static_cast<int>(f.flex.size()) > kMaxFlexJoints) {
    Fail(w + ".flex_joints", "at most " + std::to_string(kMaxFlexJoints) + " flex joints");
  }
  if (jf.contains("closing")) {
    const auto& c = jf["closing"];
    if (!c.is_array() || c.empty()) Fail(w + ".closing", "must be an array of +1 / -1");
    for (const auto& s : c) {
      if (!s.is_number_integer() || (s.get<int>() != 1 && s.get<int>() != -1)) {
        Fail(w + ".closing", "must be an array of +1 / -1 (one per flex joint)");
      }
      f.closing.push_back(s.get<int>());
    }
  }
  if (jf.contains("tip_pad")) f.tip_pad = ReadPad(jf["tip_pad"], w + ".tip_pad", false);
  if (jf.contains("inner_pad")) f.inner_pad = ReadPad(jf["inner_pad"], w + ".inner_pad", false);
  if (jf.contains("pads")) {
    if (!jf["pads"].is_array()) Fail(w + ".pads", "must be an array of pads");
    for (size_t k = 0; k < jf["pads"].size(); ++k) {
      f.pads.push_back(ReadPad(jf["pads"][k], w + ".pads[" + std::to_string(k) + "]", true));
    }
  }
  return f;
}

PreshapeSpec ReadPreshape(const json& j, const std::string& type, const std::string& w) {
  if (!j.is_object()) Fail(w, "must be an object");
  PreshapeSpec p;
  p.where = w;
  p.grasp_type = type;
  for (const auto& [key, value] : j.items()) {
    const std::string wk = w + "." + key;
    if (key == "enabled") {
      if (!value.is_boolean()) Fail(wk, "must be true or false");
      p.enabled = value.get<bool>();
    } else if (key == "joints") {
      if (!value.is_object()) Fail(wk, "must be an object {\"joint\": value}");
      for (const auto& [joint, v] : value.items()) {
        p.joints.emplace_back(joint, ReadNumber(v, wk + "." + joint));
      }
    } else if (key == "flex") {
      p.flex = ReadNumber(value, wk);
      if (!(*p.flex >= -1 && *p.flex <= 1)) Fail(wk, "must be in [-1, 1]");
    } else if (key == "spread_angle") {
      p.spread_angle = ReadNumber(value, wk);
      if (!(std::abs(*p.spread_angle) <= M_PI + 1e-9)) Fail(wk, "must be in [-pi, pi]");
    } else if (key.rfind("comment", 0) != 0) {
      Fail(wk, "unknown field (enabled, joints, flex, spread_angle)");
    }
  }
  return p;
}

}  // namespace

void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

HandDescription ReadHandDescription(const std::string& path) {
  namespace fs = std::filesystem;
  HandDescription d;
  d.path = fs::absolute(path).lexically_normal().string();
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open hand description");
  json desc;
  try {
    desc = json::parse(in);
  } catch (const json::exception& e) {
    Fail(path, std::string("invalid JSON: ") + e.what());
  }
  if (!desc.is_object()) Fail(path, "hand description must be a JSON object");
  d.name = ReadString(desc, "name", path);
  fs::path up(ReadString(desc, "urdf", path));
  if (up.is_relative()) up = fs::path(d.path).parent_path() / up;
  d.urdf_path = fs::absolute(up).lexically_normal().string();
  if (desc.contains("mimic")) {
    d.mimic_mode = ReadString(desc, "mimic", path);
    if (d.mimic_mode != "urdf" && d.mimic_mode != "independent") {
      Fail(path + ".mimic", "must be \"urdf\" or \"independent\"");
    }
  }
  if (desc.contains("sample_spacing")) {
    if (!desc["sample_spacing"].is_number() || !(desc["sample_spacing"].get<double>() > 0)) {
      Fail(path + ".sample_spacing", "must be a positive number (metres)");
    }
    d.sample_spacing = desc["sample_spacing"].get<double>();
  }
  if (desc.contains("couplings")) {
    const auto& cs = desc["couplings"];
    if (!cs.is_array()) Fail(path + ".couplings", "must be an array");
    for (size_t k = 0; k < cs.size(); ++k) {
      const std::string w = path + ".couplings[" + std::to_string(k) + "]";
      if (!cs[k].is_object()) Fail(w, "must be an object");
      CouplingSpec c;
      c.where = w;
      c.joint = ReadString(cs[k], "joint", w);
      c.follows = ReadString(cs[k], "follows", w);
      if (cs[k].contains("multiplier"))
        c.multiplier = ReadNumber(cs[k]["multiplier"], w + ".multiplier");
      if (cs[k].contains("offset")) c.offset = ReadNumber(cs[k]["offset"], w + ".offset");
      d.couplings.push_back(c);
    }
  }
  const std::string wf = path + ".fingers";
  if (!desc.contains("fingers") || !desc["fingers"].is_array() || desc["fingers"].size() != 3) {
    Fail(wf, "must be an array of 3 fingers");
  }
  for (int f = 0; f < 3; ++f) {
    d.fingers.push_back(ReadFinger(desc["fingers"][f], wf + "[" + std::to_string(f) + "]"));
    for (int g = 0; g < f; ++g) {
      if (d.fingers[g].name == d.fingers[f].name) {
        Fail(wf + "[" + std::to_string(f) + "].name", "duplicate finger name " + d.fingers[f].name);
      }
    }
  }
  if (!desc.contains("palm")) Fail(path + ".palm", "missing");
  const auto& palm = desc["palm"];
  if (palm.is_array()) {
    if (palm.empty()) Fail(path + ".palm", "must hold at least one pad");
    for (size_t k = 0; k < palm.size(); ++k) {
      d.palm.push_back(ReadPad(palm[k], path + ".palm[" + std::to_string(k) + "]", k > 0));
    }
  } else {
    d.palm.push_back(ReadPad(palm, path + ".palm", false));
  }
  for (const PadSpec& p : d.palm) {
    if (p.closing) Fail(p.where + ".direction", "\"closing\" is for finger pads");
  }
  if (desc.contains("thumb")) d.thumb = ReadString(desc, "thumb", path);
  if (desc.contains("preshapes")) {
    const auto& ps = desc["preshapes"];
    if (!ps.is_object()) Fail(path + ".preshapes", "must be an object {grasp type: preshape}");
    for (const auto& [type, value] : ps.items()) {
      bool known = type == "default";
      for (std::string_view t : kPreshapeGraspTypes) known = known || t == type;
      if (!known) {
        Fail(path + ".preshapes." + type,
             "unknown grasp type (pinch, thumb_supported_pinch, spherical, palm_supported_pinch, "
             "default)");
      }
      d.preshapes.push_back(ReadPreshape(value, type, path + ".preshapes." + type));
    }
  }
  d.legacy = !d.thumb && d.preshapes.empty();
  for (int f = 0; f < 3; ++f) {
    const json& jf = desc["fingers"][f];
    d.legacy = d.legacy && d.fingers[f].name == "F" + std::to_string(f + 1) &&
               !jf.contains("flex_joints") && !jf.contains("closing") && !jf.contains("pads");
  }
  return d;
}

}  // namespace trigrasp::kinematics::internal
