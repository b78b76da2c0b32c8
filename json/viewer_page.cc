// The grasp viewer page writer (see viewer_json.h). The page template and the three.js bundle
// come from viewer_assets.cc, generated at build time by json/viewer/build.mjs.

#include "json/viewer_page.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "json/hand_record.h"
#include "json/output.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "meshes/triangle_mesh.h"
#include "quality/friction_cone.h"

namespace trigrasp::json {

namespace internal {
// Defined in the generated viewer_assets.cc.
std::string ViewerPageTemplate();
std::string ViewerScript();
std::string ViewerThreeVersion();
}  // namespace internal

namespace {

using nlohmann::json;

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string Base64(const std::vector<unsigned char>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    uint32_t v = (uint32_t{bytes[i]} << 16) | (uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    for (int k = 3; k >= 0; --k) out += kBase64[(v >> (6 * k)) & 63];
  }
  if (i + 1 == bytes.size()) {
    uint32_t v = uint32_t{bytes[i]} << 16;
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    uint32_t v = (uint32_t{bytes[i]} << 16) | (uint32_t{bytes[i + 1]} << 8);
    out += kBase64[(v >> 18) & 63];
    out += kBase64[(v >> 12) & 63];
    out += kBase64[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// Appends the little-endian bytes of a 4-byte value.
template <typename T>
void AppendLittleEndian(T value, std::vector<unsigned char>* out) {
  static_assert(sizeof(T) == 4, "4-byte values only");
  uint32_t bits;
  std::memcpy(&bits, &value, 4);
  for (int k = 0; k < 4; ++k) out->push_back(static_cast<unsigned char>((bits >> (8 * k)) & 255));
}

// {"positions": base64 float32 xyz, "indices": base64 uint32}, vertices mapped by X (and scale).
json MeshJson(const meshes::TriangleMesh& mesh,
              const Eigen::Vector3d& scale = Eigen::Vector3d::Ones()) {
  std::vector<unsigned char> positions;
  positions.reserve(12 * mesh.vertices.cols());
  for (Eigen::Index v = 0; v < mesh.vertices.cols(); ++v) {
    for (int k = 0; k < 3; ++k) {
      AppendLittleEndian(static_cast<float>(mesh.vertices(k, v) * scale[k]), &positions);
    }
  }
  std::vector<unsigned char> indices;
  indices.reserve(12 * mesh.triangles.cols());
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
    for (int k = 0; k < 3; ++k) {
      AppendLittleEndian(static_cast<uint32_t>(mesh.triangles(k, t)), &indices);
    }
  }
  return {{"positions", Base64(positions)},
          {"indices", Base64(indices)},
          {"vertices", mesh.vertices.cols()},
          {"triangles", mesh.triangles.cols()}};
}

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json PoseJson(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return {{"position", Vec(X.translation())},
          {"quaternion", json::array({q.w(), q.x(), q.y(), q.z()})}};
}

const json* Find(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  if (it == j.end() || it->is_null()) return nullptr;
  return &*it;
}

double NumberField(const json& j, const char* key, const std::string& where, double fallback) {
  const json* v = Find(j, key);
  if (v == nullptr) return fallback;
  if (!v->is_number()) throw std::invalid_argument(where + "." + key + ": not a number");
  return v->get<double>();
}

Eigen::Vector3d Vector3Field(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) {
    throw std::invalid_argument(where + ": expected an array of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) throw std::invalid_argument(where + ": expected an array of 3 numbers");
    v[k] = j[k].get<double>();
    if (!std::isfinite(v[k])) throw std::invalid_argument(where + ": not finite");
  }
  return v;
}

Eigen::Isometry3d PoseField(const json& pose, const std::string& where) {
  if (!pose.is_object()) throw std::invalid_argument(where + ": expected {position, quaternion}");
  const json* p = Find(pose, "position");
  const json* q = Find(pose, "quaternion");
  if (p == nullptr || q == nullptr) {
    throw std::invalid_argument(where + ": needs \"position\" and \"quaternion\"");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Vector3Field(*p, where + ".position");
  if (!q->is_array() || q->size() != 4) {
    throw std::invalid_argument(where + ".quaternion: expected [w, x, y, z]");
  }
  double c[4];
  for (int k = 0; k < 4; ++k) {
    if (!(*q)[k].is_number()) throw std::invalid_argument(where + ".quaternion: not a number");
    c[k] = (*q)[k].get<double>();
  }
  Eigen::Quaterniond quat(c[0], c[1], c[2], c[3]);
  double n = quat.norm();
  // Printed quaternions carry ~1e-12 rounding; anything far from unit is a malformed file.
  if (!std::isfinite(n) || std::abs(n - 1) > 1e-6) {
    throw std::invalid_argument(where + ".quaternion: not of unit length");
  }
  X.linear() = quat.normalized().toRotationMatrix();
  return X;
}

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON that is safe inside <script>: '<' only occurs inside strings, where \u003c is the same.
std::string ScriptSafeJson(const json& j) {
  std::string s = j.dump();
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

// Replaces each @@NAME@@ of `tmpl` in one pass (inserted text is not scanned again).
std::string FillTemplate(const std::string& tmpl, const std::map<std::string, std::string>& vars) {
  std::string out;
  size_t pos = 0;
  while (true) {
    size_t a = tmpl.find("@@", pos);
    if (a == std::string::npos) break;
    size_t b = tmpl.find("@@", a + 2);
    if (b == std::string::npos) break;
    auto it = vars.find(tmpl.substr(a + 2, b - a - 2));
    if (it == vars.end()) {
      out.append(tmpl, pos, a + 2 - pos);
      pos = a + 2;
      continue;
    }
    out.append(tmpl, pos, a - pos);
    out += it->second;
    pos = b + 2;
  }
  out.append(tmpl, pos, std::string::npos);
  return out;
}

}  // namespace

std::vector<Eigen::Isometry3d> PlannedLinkPoses(const kinematics::HandModel& hand,
                                                const Eigen::Isometry3d& X_OH,
                                                const nlohmann::json& joints) {
  Eigen::VectorXd values = Eigen::VectorXd::Zero(hand.num_joints());
  if (!joints.is_null()) {
    if (!joints.is_object()) throw std::invalid_argument("grasp.joints: expected {name: value}");
    for (auto it = joints.begin(); it != joints.end(); ++it) {
      int j = hand.JointIndex(it.key());
      if (j < 0) {
        throw std::invalid_argument("grasp.joints: hand '" + hand.name() + "' has no joint '" +
                                    it.key() + "'");
      }
      if (!it->is_number()) {
        throw std::invalid_argument("grasp.joints." + it.key() + ": not a number");
      }
      values[j] = it->get<double>();
    }
  }
  Eigen::VectorXd q;
  std::string error;
  // Plans print joints to ~1e-15; 1e-6 rad still flags a file written for another coupling.
  if (!hand.DofsFromJointValues(values, &q, &error, 1e-6)) {
    throw std::invalid_argument("grasp.joints: " + error);
  }
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(hand.num_links());
  for (int i = 0; i < hand.num_links(); ++i) poses.push_back(X_OH * data.X_HL[i]);
  return poses;
}

namespace {

// The hand in its open pose (every joint at 0, clamped into its limits) above the object, for a
// plan without a grasp: the approach axis (+z of H) pointing down (-z of O), centred over the
// object's centre, the lowest hull point 2 cm above the object's top.
std::vector<Eigen::Isometry3d> OpenHandLinkPoses(const kinematics::HandModel& hand,
                                                 const meshes::ObjectModel& object) {
  const Eigen::VectorXd q =
      Eigen::VectorXd::Zero(hand.num_dofs()).cwiseMax(hand.q_lower()).cwiseMin(hand.q_upper());
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  double lowest = 0;  // min over the hand of z in O, before the translation
  for (int i = 0; i < hand.num_links(); ++i) {
    const Eigen::Isometry3d X_OL = X_OH * data.X_HL[i];
    lowest = std::min(lowest, X_OL.translation().z());
    const Eigen::Matrix3Xd& v = hand.link(i).hull.vertices;
    for (Eigen::Index k = 0; k < v.cols(); ++k) lowest = std::min(lowest, (X_OL * v.col(k)).z());
  }
  X_OH.translation() = Eigen::Vector3d(object.center().x(), object.center().y(),
                                       object.bounds().max().z() + 0.02 - lowest);
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(hand.num_links());
  for (int i = 0; i < hand.num_links(); ++i) poses.push_back(X_OH * data.X_HL[i]);
  return poses;
}

// Friction-cone drawing settings of a plan.
struct Cones {
  double mu = 0.5;
  int edges = 8;
  bool frictionless = false;
};

// Hand link meshes already in the scene: (file, scale) -> index into hand.meshes.
using MeshIndex = std::map<std::pair<std::string, std::vector<double>>, int>;

// Each link's visual mesh at X_OL * X_LV (meshes shared between links with the same file and
// scale, appended to *meshes_json); links named in `contact_links` are marked.
json PosedLinks(const kinematics::HandModel& hand, const std::vector<Eigen::Isometry3d>& X_OL,
                const std::vector<std::string>& contact_links, json* meshes_json,
                MeshIndex* mesh_index) {
  json links = json::array();
  for (int i = 0; i < hand.num_links(); ++i) {
    const kinematics::Link& link = hand.link(i);
    if (link.visual_mesh.empty()) continue;
    std::vector<double> scale(link.visual_scale.data(), link.visual_scale.data() + 3);
    auto key = std::make_pair(link.visual_mesh, scale);
    auto it = mesh_index->find(key);
    if (it == mesh_index->end()) {
      meshes::MeshLoadOptions load;
      load.scale = 1.0;  // URDF meshes are in metres; the scale is applied per axis below.
      meshes::TriangleMesh mesh = meshes::LoadMesh(link.visual_mesh, load);
      it = mesh_index->emplace(key, static_cast<int>(meshes_json->size())).first;
      meshes_json->push_back(MeshJson(mesh, link.visual_scale));
    }
    bool in_contact = false;
    for (const std::string& name : contact_links) in_contact = in_contact || name == link.name;
    links.push_back({{"name", link.name},
                     {"mesh", it->second},
                     {"pose", PoseJson(X_OL[i] * link.X_LV)},
                     {"in_contact", in_contact}});
  }
  return links;
}

// One grasp as the page draws it: {"grasp_type", "quality", "contacts" (with cone edges),
// "links" (posed link meshes, null without a hand)}. `where` names the grasp in messages; new
// link meshes are appended to *meshes_json.
json DrawGrasp(const json& grasp, const std::string& where, const kinematics::HandModel* hand,
               const Cones& cones, json* meshes_json, MeshIndex* mesh_index) {
  json out = {{"grasp_type", nullptr},
              {"quality", nullptr},
              {"contacts", json::array()},
              {"links", nullptr}};
  if (grasp.is_null()) return out;
  if (!grasp.is_object()) throw std::invalid_argument(where + ": expected a JSON object");
  if (const json* t = Find(grasp, "type"); t != nullptr && t->is_string()) out["grasp_type"] = *t;
  if (const json* q = Find(grasp, "quality")) {
    if (!q->is_object()) throw std::invalid_argument(where + ".quality: expected an object");
    out["quality"] = *q;
  }
  std::vector<std::string> contact_links;
  if (const json* contacts = Find(grasp, "contacts")) {
    if (!contacts->is_array()) throw std::invalid_argument(where + ".contacts: expected an array");
    quality::FrictionCone cone(cones.mu);
    Eigen::Matrix3Xd edges(3, cones.edges);
    for (size_t i = 0; i < contacts->size(); ++i) {
      const json& c = (*contacts)[i];
      const std::string at = where + ".contacts[" + std::to_string(i) + "]";
      if (!c.is_object() || Find(c, "point") == nullptr || Find(c, "normal") == nullptr) {
        throw std::invalid_argument(at + ": needs \"point\" and \"normal\"");
      }
      Eigen::Vector3d p = Vector3Field(c["point"], at + ".point");
      Eigen::Vector3d n = Vector3Field(c["normal"], at + ".normal");
      if (n.norm() < 1e-9) throw std::invalid_argument(at + ".normal: zero vector");
      n.normalize();
      if (cones.frictionless) {
        edges.col(0) = n;
      } else {
        cone.LinearizedEdges(n, edges);
      }
      json e = json::array();
      for (Eigen::Index k = 0; k < edges.cols(); ++k) e.push_back(Vec(edges.col(k)));
      json drawn = {{"point", Vec(p)}, {"normal", Vec(n)}, {"cone_edges", e}};
      for (const char* key : {"finger", "link"}) {
        if (const json* v = Find(c, key); v != nullptr && v->is_string()) drawn[key] = *v;
      }
      if (const json* l = Find(c, "link"); l != nullptr && l->is_string()) {
        contact_links.push_back(l->get<std::string>());
      }
      out["contacts"].push_back(drawn);
    }
  }
  if (hand == nullptr) return out;
  const json* wrist = Find(grasp, "wrist_pose");
  if (wrist == nullptr) throw std::invalid_argument(where + ".wrist_pose: missing");
  const Eigen::Isometry3d X_OH = PoseField(*wrist, where + ".wrist_pose");
  const json* joints = Find(grasp, "joints");
  const std::vector<Eigen::Isometry3d> X_OL =
      PlannedLinkPoses(*hand, X_OH, joints != nullptr ? *joints : json());
  out["links"] = PosedLinks(*hand, X_OL, contact_links, meshes_json, mesh_index);
  return out;
}

}  // namespace

nlohmann::json GraspSceneJson(const nlohmann::json& plan, const meshes::ObjectModel& object,
                              const kinematics::HandModel* hand, const GraspPageOptions& options) {
  if (!plan.is_object()) throw std::invalid_argument("plan: expected a JSON object");
  json scene;
  const json* status = Find(plan, "status");
  scene["status"] = status != nullptr && status->is_string() ? status->get<std::string>()
                                                             : std::string("unknown");
  const json* message = Find(plan, "message");
  scene["message"] =
      message != nullptr && message->is_string() ? message->get<std::string>() : std::string();
  const json* settings = Find(plan, "settings");
  json no_settings = json::object();
  if (settings == nullptr) settings = &no_settings;
  double mu = NumberField(*settings, "friction", "settings", 0.5);
  int m = static_cast<int>(NumberField(*settings, "cone_edges", "settings", 8));
  bool frictionless = false;
  if (const json* model = Find(*settings, "contact_model")) {
    frictionless = model->is_string() && model->get<std::string>() == "frictionless";
  }
  if (!frictionless && (mu < 0 || m < 3)) {
    throw std::invalid_argument("settings: friction must be >= 0 and cone_edges >= 3");
  }
  scene["friction"] = frictionless ? 0.0 : mu;
  scene["cone_edges"] = frictionless ? 1 : m;

  // Object.
  std::string source = object.source();
  if (const json* o = Find(plan, "object")) {
    if (const json* s = Find(*o, "source"); s != nullptr && s->is_string()) {
      source = s->get<std::string>();
    }
    if (const json* prim = Find(*o, "primitive")) {
      if (!prim->is_object() || Find(*prim, "primitive") == nullptr ||
          Find(*prim, "dimensions") == nullptr) {
        throw std::invalid_argument("object.primitive: expected {primitive, dimensions, pose}");
      }
      json p = *prim;
      json pose = PoseJson(Find(*prim, "pose") != nullptr
                               ? PoseField((*prim)["pose"], "object.primitive.pose")
                               : Eigen::Isometry3d::Identity());
      p["pose"] = pose;
      p.erase("candidates");
      scene["primitive"] = p;
    }
  }
  if (!scene.contains("primitive")) scene["primitive"] = nullptr;
  scene["object"] = {{"source", source},
                     {"center", Vec(object.center())},
                     {"torque_scale", object.torque_scale()},
                     {"mesh", MeshJson(object.mesh())}};

  // Grasp: type, quality, contacts with cone edges, posed hand; with a grasp set, each grasp's
  // own (the hand's meshes are shared).
  const Cones cones{frictionless ? 0.0 : mu, frictionless ? 1 : m, frictionless};
  json meshes_json = json::array();
  MeshIndex mesh_index;
  const json* grasp = Find(plan, "grasp");
  const json drawn = grasp != nullptr
                         ? DrawGrasp(*grasp, "grasp", hand, cones, &meshes_json, &mesh_index)
                         : DrawGrasp(json(), "grasp", nullptr, cones, nullptr, nullptr);
  scene["grasp_type"] = drawn["grasp_type"];
  scene["quality"] = drawn["quality"];
  scene["contacts"] = drawn["contacts"];
  scene["hand"] = nullptr;
  if (grasp != nullptr && hand != nullptr) {
    scene["hand"] = {{"name", hand->name()},
                     {"pose", "planned"},
                     {"meshes", meshes_json},
                     {"links", drawn["links"]}};
  } else if (hand != nullptr) {
    // No grasp: the hand open above the object.
    json links = PosedLinks(*hand, OpenHandLinkPoses(*hand, object), {}, &meshes_json, &mesh_index);
    scene["hand"] = {
        {"name", hand->name()}, {"pose", "open"}, {"meshes", meshes_json}, {"links", links}};
  }
  if (const json* set = Find(plan, "grasps");
      set != nullptr && set->is_array() && set->size() > 1) {
    scene["set"] = json::array();
    for (size_t i = 0; i < set->size(); ++i) {
      scene["set"].push_back(DrawGrasp((*set)[i], "grasps[" + std::to_string(i) + "]", hand, cones,
                                       &meshes_json, &mesh_index));
    }
    if (hand != nullptr && scene["hand"].is_object()) scene["hand"]["meshes"] = meshes_json;
  }
  scene["cone_length"] =
      options.cone_length > 0 ? options.cone_length : 0.3 * object.torque_scale();
  return scene;
}

std::string GraspPageHtml(const nlohmann::json& plan, const meshes::ObjectModel& object,
                          const kinematics::HandModel* hand, const GraspPageOptions& options) {
  std::string tmpl = internal::ViewerPageTemplate();
  std::string script = internal::ViewerScript();
  if (tmpl.empty() || script.empty()) {
    throw std::runtime_error(
        "the viewer page was not built (node and json/viewer/node_modules are needed at build "
        "time: run scripts/setup, then rebuild)");
  }
  json scene = GraspSceneJson(plan, object, hand, options);
  std::string title = options.title;
  if (title.empty()) {
    std::string source = scene["object"]["source"].get<std::string>();
    std::string name = std::filesystem::path(source).filename().string();
    title = "trigrasp: " + (name.empty() ? source : name);
  }
  return FillTemplate(tmpl, {{"TITLE", HtmlEscape(title)},
                             {"VERSION", HtmlEscape("three.js " + internal::ViewerThreeVersion())},
                             {"SCENE", ScriptSafeJson(scene)},
                             {"SCRIPT", script}});
}

void WriteGraspPage(const std::string& html_path, const nlohmann::json& plan,
                    const meshes::ObjectModel& object, const kinematics::HandModel* hand,
                    const GraspPageOptions& options) {
  WriteFileAtomically(html_path, GraspPageHtml(plan, object, hand, options));
}

std::string GraspPageHtml(const nlohmann::json& plan, const std::string& base_dir,
                          const GraspPageOptions& options) {
  const json* o = Find(plan, "object");
  const json* s = o != nullptr ? Find(*o, "source") : nullptr;
  if (s == nullptr || !s->is_string()) {
    throw std::invalid_argument("object.source: missing (the plan names no object)");
  }
  std::string source = s->get<std::string>();
  namespace fs = std::filesystem;
  if (!base_dir.empty() && fs::path(source).is_relative() && !fs::exists(source) &&
      fs::exists(fs::path(base_dir) / source)) {
    source = (fs::path(base_dir) / source).string();
  }
  meshes::ObjectModel object = meshes::LoadObject(source);
  std::optional<kinematics::HandModel> hand;
  if (Find(plan, "hand") != nullptr) hand.emplace(LoadPlanHand(plan, base_dir));
  return GraspPageHtml(plan, object, hand ? &*hand : nullptr, options);
}

void WriteGraspPage(const std::string& html_path, const nlohmann::json& plan,
                    const std::string& base_dir, const GraspPageOptions& options) {
  WriteFileAtomically(html_path, GraspPageHtml(plan, base_dir, options));
}

std::string ViewerThreeVersion() { return internal::ViewerThreeVersion(); }

}  // namespace trigrasp::json
