#include "kinematics/hand_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "kinematics/internal/convex_hull.h"
#include "meshes/data_directory.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::kinematics {

namespace {

constexpr std::array<std::string_view, kNumPads> kPadNames = {
    "F1_tip", "F2_tip", "F3_tip", "F1_inner", "F2_inner", "F3_inner", "palm"};

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

Eigen::Vector3d ReadVector3(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) Fail(where, "expected an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) Fail(where, "expected an array of 3 numbers");
    v[i] = j[i].get<double>();
    if (!std::isfinite(v[i])) Fail(where, "non-finite number");
  }
  return v;
}

std::string ReadString(const nlohmann::json& obj, const char* key, const std::string& where) {
  auto it = obj.find(key);
  if (it == obj.end() || !it->is_string()) {
    Fail(where + "." + key, "missing or not a string");
  }
  return it->get<std::string>();
}

/// Vertices of a URDF primitive collision geometry (box, sphere, cylinder), in its own frame.
Eigen::Matrix3Xd PrimitivePoints(const urdf::Geometry& g) {
  constexpr int kRing = 24;  // polygon used for round shapes (hull error <= r(1-cos(pi/24)))
  if (g.type == urdf::Geometry::BOX) {
    const auto& b = static_cast<const urdf::Box&>(g);
    Eigen::Matrix3Xd v(3, 8);
    for (int i = 0; i < 8; ++i) {
      v.col(i) = Eigen::Vector3d((i & 1 ? 0.5 : -0.5) * b.dim.x, (i & 2 ? 0.5 : -0.5) * b.dim.y,
                                 (i & 4 ? 0.5 : -0.5) * b.dim.z);
    }
    return v;
  }
  if (g.type == urdf::Geometry::CYLINDER) {
    const auto& c = static_cast<const urdf::Cylinder&>(g);
    Eigen::Matrix3Xd v(3, 2 * kRing);
    for (int i = 0; i < kRing; ++i) {
      const double a = 2 * M_PI * i / kRing;
      for (int s = 0; s < 2; ++s) {
        v.col(2 * i + s) = Eigen::Vector3d(c.radius * std::cos(a), c.radius * std::sin(a),
                                           (s ? 0.5 : -0.5) * c.length);
      }
    }
    return v;
  }
  // Sphere: latitude/longitude points.
  const auto& s = static_cast<const urdf::Sphere&>(g);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= kRing / 2; ++i) {
    const double th = M_PI * i / (kRing / 2);
    for (int k = 0; k < kRing; ++k) {
      const double ph = 2 * M_PI * k / kRing;
      pts.emplace_back(s.radius * std::sin(th) * std::cos(ph),
                       s.radius * std::sin(th) * std::sin(ph), s.radius * std::cos(th));
      if (i == 0 || i == kRing / 2) break;
    }
  }
  Eigen::Matrix3Xd v(3, pts.size());
  for (size_t i = 0; i < pts.size(); ++i) v.col(i) = pts[i];
  return v;
}

/// Captures urdfdom's console_bridge messages while a URDF is parsed, so the library prints
/// nothing and the first error can go into the exception. console_bridge's handler is
/// process-wide: the previous handler is restored on exit (parse hands from one thread at a time
/// if another thread also relies on console_bridge output).
class UrdfLogCapture : public console_bridge::OutputHandler {
 public:
  UrdfLogCapture() { console_bridge::useOutputHandler(this); }
  ~UrdfLogCapture() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfLogCapture(const UrdfLogCapture&) = delete;
  UrdfLogCapture& operator=(const UrdfLogCapture&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (first_error.empty() && level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      first_error = text;
    }
  }
  std::string first_error;
};

}  // namespace

std::string_view PadName(PadId pad) { return kPadNames[static_cast<int>(pad)]; }

std::optional<PadId> PadFromName(std::string_view name) {
  for (int i = 0; i < kNumPads; ++i) {
    if (kPadNames[i] == name) return static_cast<PadId>(i);
  }
  return std::nullopt;
}

std::string_view PadFinger(PadId pad) {
  switch (PadFingerIndex(pad)) {
    case 0:
      return "F1";
    case 1:
      return "F2";
    case 2:
      return "F3";
    default:
      return "palm";
  }
}

int PadFingerIndex(PadId pad) {
  const int i = static_cast<int>(pad);
  return i < 6 ? i % 3 : -1;
}

namespace internal {

/// Builds a HandModel from a description file (the only writer of HandModel's members).
class HandModelBuilder {
 public:
  static HandModel Build(const std::string& description_path);

 private:
  void LoadDescription(const std::string& path);
  void LoadUrdf();
  void SetupCouplings();
  void SetupFingers();
  void SetupCollision();
  void SetupPads();
  Pad ReadPad(const nlohmann::json& j, const std::string& where) const;

  HandModel m_;
  std::string desc_path_;
  nlohmann::json desc_;
  std::string mimic_mode_ = "urdf";
  double sample_spacing_ = 0.006;
  // Per link: raw collision-mesh points in the link frame (for pad derivation and hulls).
  std::vector<Eigen::Matrix3Xd> collision_points_;
  std::vector<std::string> collision_keys_;  // per link: origin + geometry of its collisions
  // Per movable joint: master joint name from URDF mimic (or description), multiplier, offset.
  struct Follow {
    std::string master;
    double multiplier = 1;
    double offset = 0;
  };
  std::vector<std::optional<Follow>> follows_;
};

HandModel HandModelBuilder::Build(const std::string& description_path) {
  HandModelBuilder b;
  b.LoadDescription(description_path);
  b.LoadUrdf();
  b.SetupCouplings();
  b.SetupFingers();
  b.SetupCollision();
  b.SetupPads();
  return std::move(b.m_);
}

void HandModelBuilder::LoadDescription(const std::string& path) {
  desc_path_ = path;
  std::ifstream in(path);
  if (!in) Fail(path, "cannot open hand description");
  try {
    desc_ = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    Fail(path, std::string("invalid JSON: ") + e.what());
  }
  if (!desc_.is_object()) Fail(path, "hand description must be a JSON object");
  m_.name_ = ReadString(desc_, "name", path);
  const std::string urdf = ReadString(desc_, "urdf", path);
  namespace fs = std::filesystem;
  fs::path up(urdf);
  if (up.is_relative()) up = fs::path(path).parent_path() / up;
  m_.urdf_path_ = fs::absolute(up).lexically_normal().string();
  m_.description_path_ = fs::absolute(path).lexically_normal().string();
  if (desc_.contains("mimic")) {
    mimic_mode_ = ReadString(desc_, "mimic", path);
    if (mimic_mode_ != "urdf" && mimic_mode_ != "independent") {
      Fail(path + ".mimic", "must be \"urdf\" or \"independent\"");
    }
  }
  if (desc_.contains("sample_spacing")) {
    if (!desc_["sample_spacing"].is_number() || desc_["sample_spacing"].get<double>() <= 0) {
      Fail(path + ".sample_spacing", "must be a positive number (metres)");
    }
    sample_spacing_ = desc_["sample_spacing"].get<double>();
  }
}

void HandModelBuilder::LoadUrdf() {
  const std::string& path = m_.urdf_path_;
  if (!std::filesystem::exists(path)) Fail(desc_path_ + ".urdf", "no such file " + path);
  urdf::ModelInterfaceSharedPtr urdf;
  std::string parse_error;
  {
    UrdfLogCapture capture;
    urdf = urdf::parseURDFFile(path);
    parse_error = capture.first_error;
  }
  if (!urdf) {
    Fail(path, "cannot parse URDF" + (parse_error.empty() ? "" : " (" + parse_error + ")"));
  }
  urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) Fail(path, "URDF has no root link");
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();

  // Depth-first, parents first; children in urdfdom order (by joint name).
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack = {{root, -1}};
  while (!stack.empty()) {
    auto [ul, parent] = stack.back();
    stack.pop_back();
    Link link;
    link.name = ul->name;
    link.parent = parent;
    if (ul->parent_joint) {
      const urdf::Joint& uj = *ul->parent_joint;
      link.joint_name = uj.name;
      link.X_PJ = ToIsometry(uj.parent_to_joint_origin_transform);
      switch (uj.type) {
        case urdf::Joint::FIXED:
          link.joint_type = JointType::kFixed;
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          link.joint_type = JointType::kRevolute;
          break;
        case urdf::Joint::PRISMATIC:
          link.joint_type = JointType::kPrismatic;
          break;
        default:
          Fail(path, "joint " + uj.name + ": floating/planar joints are not supported");
      }
      if (link.joint_type != JointType::kFixed) {
        Eigen::Vector3d a(uj.axis.x, uj.axis.y, uj.axis.z);
        if (!(a.norm() > 1e-12)) Fail(path, "joint " + uj.name + ": zero axis");
        link.axis_J = a.normalized();
        link.joint = static_cast<int>(m_.joint_names_.size());
        m_.joint_names_.push_back(uj.name);
        double lo = -M_PI, hi = M_PI;  // continuous joints: one turn
        if (uj.type != urdf::Joint::CONTINUOUS) {
          if (!uj.limits) Fail(path, "joint " + uj.name + ": missing <limit>");
          lo = uj.limits->lower;
          hi = uj.limits->upper;
          if (!(lo <= hi)) Fail(path, "joint " + uj.name + ": lower limit above upper");
        }
        const int n = link.joint + 1;
        m_.joint_lower_.conservativeResize(n);
        m_.joint_upper_.conservativeResize(n);
        m_.joint_lower_[n - 1] = lo;
        m_.joint_upper_[n - 1] = hi;
        std::optional<Follow> follow;
        if (uj.mimic && mimic_mode_ == "urdf") {
          follow = Follow{uj.mimic->joint_name, uj.mimic->multiplier, uj.mimic->offset};
        }
        follows_.push_back(follow);
        m_.joint_link_.push_back(static_cast<int>(m_.links_.size()));
      }
    }
    // Visual mesh.
    if (ul->visual && ul->visual->geometry && ul->visual->geometry->type == urdf::Geometry::MESH) {
      const auto& mesh = static_cast<const urdf::Mesh&>(*ul->visual->geometry);
      std::filesystem::path mp(mesh.filename);
      if (mp.is_relative()) mp = dir / mp;
      link.visual_mesh = std::filesystem::absolute(mp).lexically_normal().string();
      link.X_LV = ToIsometry(ul->visual->origin);
      link.visual_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
    }
    // Collision points (all collision elements, origin and scale applied).
    std::vector<Eigen::Vector3d> pts;
    std::ostringstream key;  // identifies identical collision geometry (hulls are shared)
    key.precision(17);
    for (const auto& col : ul->collision_array) {
      if (!col || !col->geometry) continue;
      const Eigen::Isometry3d X_LC = ToIsometry(col->origin);
      key << X_LC.matrix().reshaped().transpose() << ';' << col->geometry->type << ';';
      if (col->geometry->type == urdf::Geometry::MESH) {
        const auto& mesh = static_cast<const urdf::Mesh&>(*col->geometry);
        key << mesh.filename << ';' << mesh.scale.x << ',' << mesh.scale.y << ',' << mesh.scale.z;
      } else {
        key << "primitive@" << m_.links_.size();  // primitives are cheap: never shared
      }
      Eigen::Matrix3Xd v;
      if (col->geometry->type == urdf::Geometry::MESH) {
        const auto& mesh = static_cast<const urdf::Mesh&>(*col->geometry);
        std::filesystem::path mp(mesh.filename);
        if (mp.is_relative()) mp = dir / mp;
        v = meshes::LoadMeshVertices(mp.string());
        const Eigen::Vector3d s(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        v = s.asDiagonal() * v;
      } else {
        v = PrimitivePoints(*col->geometry);
      }
      for (int i = 0; i < v.cols(); ++i) pts.push_back(X_LC * v.col(i));
    }
    Eigen::Matrix3Xd P(3, pts.size());
    for (size_t i = 0; i < pts.size(); ++i) P.col(i) = pts[i];
    collision_points_.push_back(std::move(P));
    collision_keys_.push_back(key.str());

    const int self = static_cast<int>(m_.links_.size());
    m_.links_.push_back(std::move(link));
    for (auto it = ul->child_links.rbegin(); it != ul->child_links.rend(); ++it) {
      stack.push_back({*it, self});
    }
  }
  if (m_.joint_names_.empty()) Fail(path, "URDF has no movable joint");
  if (static_cast<int>(m_.joint_names_.size()) > kMaxJoints) {
    Fail(path, "more than " + std::to_string(kMaxJoints) + " movable joints");
  }
  // Ancestor joints of every link (root side first, own joint included).
  m_.ancestor_joints_.resize(m_.links_.size());
  for (size_t i = 0; i < m_.links_.size(); ++i) {
    const Link& l = m_.links_[i];
    if (l.parent >= 0) m_.ancestor_joints_[i] = m_.ancestor_joints_[l.parent];
    if (l.joint >= 0) m_.ancestor_joints_[i].push_back(l.joint);
  }
}

void HandModelBuilder::SetupCouplings() {
  const int nj = m_.num_joints();
  // Extra couplings from the description override URDF mimic.
  if (desc_.contains("couplings")) {
    const auto& cs = desc_["couplings"];
    if (!cs.is_array()) Fail(desc_path_ + ".couplings", "must be an array");
    for (size_t k = 0; k < cs.size(); ++k) {
      const std::string where = desc_path_ + ".couplings[" + std::to_string(k) + "]";
      if (!cs[k].is_object()) Fail(where, "must be an object");
      const std::string joint = ReadString(cs[k], "joint", where);
      const std::string master = ReadString(cs[k], "follows", where);
      const int j = m_.JointIndex(joint);
      if (j < 0) Fail(where + ".joint", "no movable joint " + joint);
      Follow f{master, 1.0, 0.0};
      if (cs[k].contains("multiplier")) {
        if (!cs[k]["multiplier"].is_number()) Fail(where + ".multiplier", "not a number");
        f.multiplier = cs[k]["multiplier"].get<double>();
      }
      if (cs[k].contains("offset")) {
        if (!cs[k]["offset"].is_number()) Fail(where + ".offset", "not a number");
        f.offset = cs[k]["offset"].get<double>();
      }
      follows_[j] = f;
    }
  }
  // Resolve chains: each joint ends at a joint that follows nobody (a dof).
  std::vector<int> dof_of_joint(nj, -1);
  for (int j = 0; j < nj; ++j) {
    if (!follows_[j]) {
      dof_of_joint[j] = static_cast<int>(m_.dof_names_.size());
      m_.dof_names_.push_back(m_.joint_names_[j]);
    }
  }
  const int nd = m_.num_dofs();
  if (nd > kMaxDofs) {
    Fail(desc_path_, "more than " + std::to_string(kMaxDofs) + " independent joints");
  }
  m_.coupling_ = Eigen::MatrixXd::Zero(nj, nd);
  m_.coupling_offset_ = Eigen::VectorXd::Zero(nj);
  m_.joint_dof_.assign(nj, -1);
  m_.joint_multiplier_.assign(nj, 1.0);
  for (int j = 0; j < nj; ++j) {
    double mult = 1, off = 0;
    int cur = j;
    for (int depth = 0; follows_[cur]; ++depth) {
      if (depth > nj) Fail(m_.urdf_path_, "mimic cycle at joint " + m_.joint_names_[j]);
      const int next = m_.JointIndex(follows_[cur]->master);
      if (next < 0) {
        Fail(m_.urdf_path_,
             "joint " + m_.joint_names_[cur] + " mimics unknown joint " + follows_[cur]->master);
      }
      off = off + mult * follows_[cur]->offset;
      mult *= follows_[cur]->multiplier;
      cur = next;
    }
    if (mult == 0) Fail(m_.urdf_path_, "joint " + m_.joint_names_[j] + ": zero multiplier");
    m_.joint_dof_[j] = dof_of_joint[cur];
    m_.joint_multiplier_[j] = mult;
    m_.coupling_(j, dof_of_joint[cur]) = mult;
    m_.coupling_offset_[j] = off;
  }
  // Dof limits: intersect every joint's limits mapped back through its coupling.
  m_.q_lower_ = Eigen::VectorXd::Constant(nd, -std::numeric_limits<double>::infinity());
  m_.q_upper_ = Eigen::VectorXd::Constant(nd, std::numeric_limits<double>::infinity());
  for (int j = 0; j < nj; ++j) {
    const int d = m_.joint_dof_[j];
    const double m = m_.joint_multiplier_[j], c = m_.coupling_offset_[j];
    double a = (m_.joint_lower_[j] - c) / m, b = (m_.joint_upper_[j] - c) / m;
    if (a > b) std::swap(a, b);
    // Mimic multipliers are often rounded (0.84/2.44 written as 0.3443): keep 1e-9 slack so the
    // master's full range stays usable.
    m_.q_lower_[d] = std::max(m_.q_lower_[d], a - 1e-9);
    m_.q_upper_[d] = std::min(m_.q_upper_[d], b + 1e-9);
  }
  for (int d = 0; d < nd; ++d) {
    const int j = m_.JointIndex(m_.dof_names_[d]);
    m_.q_lower_[d] = std::max(m_.q_lower_[d], m_.joint_lower_[j]);
    m_.q_upper_[d] = std::min(m_.q_upper_[d], m_.joint_upper_[j]);
    if (!(m_.q_lower_[d] <= m_.q_upper_[d])) {
      Fail(m_.urdf_path_, "couplings leave joint " + m_.dof_names_[d] + " no feasible range");
    }
  }
}

void HandModelBuilder::SetupFingers() {
  const std::string where = desc_path_ + ".fingers";
  if (!desc_.contains("fingers") || !desc_["fingers"].is_array() || desc_["fingers"].size() != 3) {
    Fail(where, "must be an array of 3 fingers (F1, F2, F3)");
  }
  for (int f = 0; f < 3; ++f) {
    const auto& jf = desc_["fingers"][f];
    const std::string w = where + "[" + std::to_string(f) + "]";
    if (!jf.is_object()) Fail(w, "must be an object");
    Finger finger;
    finger.name = ReadString(jf, "name", w);
    const std::string expected = "F" + std::to_string(f + 1);
    if (finger.name != expected) Fail(w + ".name", "expected " + expected);
    if (!jf.contains("links") || !jf["links"].is_array() || jf["links"].empty()) {
      Fail(w + ".links", "must be a non-empty array of link names");
    }
    for (const auto& jl : jf["links"]) {
      if (!jl.is_string()) Fail(w + ".links", "must hold link names");
      const int l = m_.LinkIndex(jl.get<std::string>());
      if (l < 0) Fail(w + ".links", "no link " + jl.get<std::string>());
      if (m_.links_[l].finger >= 0) Fail(w + ".links", "link in two fingers: " + m_.links_[l].name);
      m_.links_[l].finger = f;
      finger.links.push_back(l);
      const int j = m_.links_[l].joint;
      if (j >= 0) {
        const int d = m_.joint_dof_[j];
        if (std::find(finger.dofs.begin(), finger.dofs.end(), d) == finger.dofs.end()) {
          finger.dofs.push_back(d);
        }
      }
    }
    auto role = [&](const char* key) {
      if (!jf.contains(key) || jf[key].is_null()) return -1;
      const std::string name = ReadString(jf, key, w);
      const int j = m_.JointIndex(name);
      if (j < 0) Fail(w + "." + key, "no movable joint " + name);
      return m_.joint_dof_[j];
    };
    finger.spread_dof = role("spread_joint");
    finger.proximal_dof = role("proximal_joint");
    finger.distal_dof = role("distal_joint");
    m_.fingers_.push_back(std::move(finger));
  }
}

void HandModelBuilder::SetupCollision() {
  // Links with identical collision geometry (the Barrett fingers share three meshes) share one
  // Qhull run.
  std::map<std::string, int> built;
  for (size_t i = 0; i < m_.links_.size(); ++i) {
    if (collision_points_[i].cols() == 0) continue;
    const auto it = built.find(collision_keys_[i]);
    if (it != built.end()) {
      m_.links_[i].hull = m_.links_[it->second].hull;
      continue;
    }
    m_.links_[i].hull = internal::BuildHull(collision_points_[i], sample_spacing_,
                                            m_.urdf_path_ + ": link " + m_.links_[i].name);
    built.emplace(collision_keys_[i], static_cast<int>(i));
  }
}

Pad HandModelBuilder::ReadPad(const nlohmann::json& j, const std::string& where) const {
  if (!j.is_object()) Fail(where, "must be an object");
  Pad pad;
  pad.link_name = ReadString(j, "link", where);
  pad.link = m_.LinkIndex(pad.link_name);
  if (pad.link < 0) Fail(where + ".link", "no link " + pad.link_name);
  if (j.contains("point")) {
    pad.p_LP = ReadVector3(j["point"], where + ".point");
    if (!j.contains("normal")) Fail(where + ".normal", "required with point");
    const Eigen::Vector3d n = ReadVector3(j["normal"], where + ".normal");
    if (!(n.norm() > 1e-9)) Fail(where + ".normal", "zero vector");
    pad.nhat_LP = n.normalized();
    return pad;
  }
  // Derived from the link's collision mesh: support band along a direction d.
  if (!j.contains("direction")) Fail(where, "needs point+normal or direction");
  const Eigen::Matrix3Xd& P = collision_points_[pad.link];
  if (P.cols() == 0) Fail(where + ".link", "link " + pad.link_name + " has no collision mesh");
  Eigen::Vector3d d;
  if (j["direction"].is_string()) {
    if (j["direction"].get<std::string>() != "closing") {
      Fail(where + ".direction", "must be [x,y,z] or \"closing\"");
    }
    // Closing: the direction the link's farthest point (from its joint axis) moves when the
    // link's own joint increases.
    const Link& l = m_.links_[pad.link];
    if (l.joint_type != JointType::kRevolute) {
      Fail(where + ".direction", "\"closing\" needs a revolute joint on link " + l.name);
    }
    const Eigen::Vector3d a = l.axis_J;
    int far = 0;
    double best = -1;
    for (int i = 0; i < P.cols(); ++i) {
      const double r = (P.col(i) - a * a.dot(P.col(i))).norm();
      if (r > best) best = r, far = i;
    }
    d = a.cross(P.col(far));
  } else {
    d = ReadVector3(j["direction"], where + ".direction");
  }
  if (!(d.norm() > 1e-12)) Fail(where + ".direction", "zero direction");
  d.normalize();
  // Optional region: only vertices within `radius` of the line through `center` along d.
  Eigen::Vector3d region_center = Eigen::Vector3d::Zero();
  double region_radius = std::numeric_limits<double>::infinity();
  if (j.contains("region")) {
    const auto& r = j["region"];
    if (!r.is_object() || !r.contains("center") || !r.contains("radius") ||
        !r["radius"].is_number() || !(r["radius"].get<double>() > 0)) {
      Fail(where + ".region", "must be {\"center\": [x,y,z], \"radius\": r > 0}");
    }
    region_center = ReadVector3(r["center"], where + ".region.center");
    region_radius = r["radius"].get<double>();
  }
  auto in_region = [&](int i) {
    const Eigen::Vector3d v = P.col(i) - region_center;
    return (v - d * d.dot(v)).norm() <= region_radius;
  };
  constexpr double kBand = 5e-4;  // vertices within 0.5 mm of the support plane form the pad
  double smax = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < P.cols(); ++i) {
    if (in_region(i)) smax = std::max(smax, d.dot(P.col(i)));
  }
  if (!std::isfinite(smax)) Fail(where + ".region", "contains no mesh vertex");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  int n = 0;
  for (int i = 0; i < P.cols(); ++i) {
    if (in_region(i) && d.dot(P.col(i)) >= smax - kBand) c += P.col(i), ++n;
  }
  c /= n;
  pad.p_LP = c + (smax - d.dot(c)) * d;  // centroid of the band, moved onto the support plane
  pad.nhat_LP = d;
  return pad;
}

void HandModelBuilder::SetupPads() {
  m_.pads_.resize(kNumPads);
  for (int f = 0; f < 3; ++f) {
    const auto& jf = desc_["fingers"][f];
    const std::string w = desc_path_ + ".fingers[" + std::to_string(f) + "]";
    if (!jf.contains("tip_pad")) Fail(w + ".tip_pad", "missing");
    if (!jf.contains("inner_pad")) Fail(w + ".inner_pad", "missing");
    m_.pads_[f] = ReadPad(jf["tip_pad"], w + ".tip_pad");
    m_.pads_[3 + f] = ReadPad(jf["inner_pad"], w + ".inner_pad");
  }
  if (!desc_.contains("palm")) Fail(desc_path_ + ".palm", "missing");
  m_.pads_[static_cast<int>(PadId::kPalm)] = ReadPad(desc_["palm"], desc_path_ + ".palm");
}

}  // namespace internal

HandModel HandModel::FromDescriptionFile(const std::string& path) {
  return internal::HandModelBuilder::Build(path);
}

int HandModel::JointIndex(std::string_view name) const {
  for (size_t j = 0; j < joint_names_.size(); ++j) {
    if (joint_names_[j] == name) return static_cast<int>(j);
  }
  return -1;
}

int HandModel::LinkIndex(std::string_view name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

Eigen::VectorXd HandModel::JointValues(const Eigen::VectorXd& q) const {
  if (q.size() != num_dofs()) {
    throw std::invalid_argument("JointValues: q has size " + std::to_string(q.size()) +
                                ", expected " + std::to_string(num_dofs()));
  }
  return coupling_ * q + coupling_offset_;
}

bool HandModel::DofsFromJointValues(const Eigen::VectorXd& joint_values, Eigen::VectorXd* q,
                                    std::string* error, double tolerance) const {
  if (joint_values.size() != num_joints()) {
    throw std::invalid_argument("DofsFromJointValues: joint_values has size " +
                                std::to_string(joint_values.size()) + ", expected " +
                                std::to_string(num_joints()));
  }
  Eigen::VectorXd out(num_dofs());
  for (int d = 0; d < num_dofs(); ++d) out[d] = joint_values[JointIndex(dof_names_[d])];
  const Eigen::VectorXd back = coupling_ * out + coupling_offset_;
  for (int j = 0; j < num_joints(); ++j) {
    if (std::abs(back[j] - joint_values[j]) > tolerance) {
      if (error) {
        std::ostringstream os;
        os << "joint " << joint_names_[j] << " = " << joint_values[j]
           << " contradicts its coupling to " << dof_names_[joint_dof_[j]] << " ("
           << joint_multiplier_[j] << " x " << dof_names_[joint_dof_[j]] << " + "
           << coupling_offset_[j] << " = " << back[j] << ")";
        *error = os.str();
      }
      return false;
    }
  }
  if (q) *q = out;
  return true;
}

bool HandModel::WithinLimits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != num_dofs()) return false;
  for (int d = 0; d < num_dofs(); ++d) {
    if (!(q[d] >= q_lower_[d] - tol && q[d] <= q_upper_[d] + tol)) return false;
  }
  return true;
}

std::vector<std::string> BundledHandNames() { return {"barrett8", "bh282", "bh280"}; }

HandModel LoadHand(const std::string& name_or_path) {
  for (const auto& name : BundledHandNames()) {
    if (name == name_or_path) {
      return HandModel::FromDescriptionFile(meshes::DataDirectory() + "/kinematics/hands/" + name +
                                            ".json");
    }
  }
  if (!std::filesystem::exists(name_or_path)) {
    throw std::invalid_argument("hand: " + name_or_path +
                                " is neither a bundled hand (barrett8, bh282, bh280) nor a file");
  }
  return HandModel::FromDescriptionFile(name_or_path);
}

}  // namespace trigrasp::kinematics
