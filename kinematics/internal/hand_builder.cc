#include "kinematics/internal/hand_builder.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "kinematics/internal/convex_hull.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::kinematics::internal {

namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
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

std::string Num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

}  // namespace

HandModel HandModelBuilder::Build(const std::string& description_path) {
  HandModelBuilder b;
  b.desc_ = ReadHandDescription(description_path);
  b.m_.name_ = b.desc_.name;
  b.m_.description_path_ = b.desc_.path;
  b.m_.urdf_path_ = b.desc_.urdf_path;
  b.LoadUrdf();
  b.SetupCouplings();
  b.SetupReference();
  b.SetupCollision();
  b.SetupFingerJoints();
  b.SetupClosingSigns();
  b.SetupRoles();
  b.SetupPads();
  b.SetupDofRoles();
  b.SetupPreshapes();
  return std::move(b.m_);
}

void HandModelBuilder::LoadUrdf() {
  const std::string& path = m_.urdf_path_;
  if (!std::filesystem::exists(path)) Fail(desc_.path + ".urdf", "no such file " + path);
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
        if (uj.mimic && desc_.mimic_mode == "urdf") {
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
      Eigen::Matrix3Xd v;
      if (col->geometry->type == urdf::Geometry::MESH) {
        const auto& mesh = static_cast<const urdf::Mesh&>(*col->geometry);
        key << mesh.filename << ';' << mesh.scale.x << ',' << mesh.scale.y << ',' << mesh.scale.z;
        std::filesystem::path mp(mesh.filename);
        if (mp.is_relative()) mp = dir / mp;
        v = meshes::LoadMeshVertices(mp.string());
        const Eigen::Vector3d s(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        v = s.asDiagonal() * v;
      } else {
        key << "primitive@" << m_.links_.size();  // primitives are cheap: never shared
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
  for (const CouplingSpec& c : desc_.couplings) {
    const int j = m_.JointIndex(c.joint);
    if (j < 0) Fail(c.where + ".joint", "no movable joint " + c.joint);
    follows_[j] = Follow{c.follows, c.multiplier, c.offset};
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
  if (nd == 0) Fail(desc_.path, "every movable joint follows another: no independent joint");
  if (nd > kMaxDofs) {
    Fail(desc_.path, "more than " + std::to_string(kMaxDofs) + " independent joints");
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
    m_.joint_dof_[j] = dof_of_joint[cur];
    m_.joint_multiplier_[j] = mult;
    m_.coupling_(j, dof_of_joint[cur]) = mult;
    m_.coupling_offset_[j] = off;
  }
  // Dof limits: intersect every joint's limits mapped back through its coupling. A joint held
  // at a constant (multiplier 0) constrains no dof; its constant must lie within its limits.
  m_.q_lower_ = Eigen::VectorXd::Constant(nd, -std::numeric_limits<double>::infinity());
  m_.q_upper_ = Eigen::VectorXd::Constant(nd, std::numeric_limits<double>::infinity());
  for (int j = 0; j < nj; ++j) {
    const int d = m_.joint_dof_[j];
    const double m = m_.joint_multiplier_[j], c = m_.coupling_offset_[j];
    if (m == 0) {
      if (c < m_.joint_lower_[j] - 1e-9 || c > m_.joint_upper_[j] + 1e-9) {
        Fail(desc_.path, "joint " + m_.joint_names_[j] + " is held at " + Num(c) +
                             ", outside its limits [" + Num(m_.joint_lower_[j]) + ", " +
                             Num(m_.joint_upper_[j]) + "]");
      }
      continue;
    }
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

void HandModelBuilder::SetupReference() {
  const int nd = m_.num_dofs();
  m_.q_reference_ = Eigen::VectorXd::Zero(nd).cwiseMax(m_.q_lower_).cwiseMin(m_.q_upper_);
  for (int d = 0; d < nd; ++d) {
    if (m_.q_reference_[d] != 0) {
      m_.warnings_.push_back("joint " + m_.dof_names_[d] + ": q = 0 is outside its limits [" +
                             Num(m_.q_lower_[d]) + ", " + Num(m_.q_upper_[d]) +
                             "]; the reference pose uses " + Num(m_.q_reference_[d]));
    }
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
    m_.links_[i].hull = internal::BuildHull(collision_points_[i], desc_.sample_spacing,
                                            m_.urdf_path_ + ": link " + m_.links_[i].name);
    built.emplace(collision_keys_[i], static_cast<int>(i));
  }
}

Pad HandModelBuilder::ResolvePad(const PadSpec& spec, int finger) const {
  const std::string& where = spec.where;
  Pad pad;
  pad.name = spec.name;
  pad.finger = finger;
  pad.link_name = spec.link;
  pad.link = m_.LinkIndex(pad.link_name);
  if (pad.link < 0) Fail(where + ".link", "no link " + pad.link_name);
  if (spec.point) {
    pad.p_LP = *spec.point;
    pad.nhat_LP = spec.normal->normalized();
    return pad;
  }
  // Derived from the link's collision mesh: support band along a direction d.
  const Eigen::Matrix3Xd& P = collision_points_[pad.link];
  if (P.cols() == 0) Fail(where + ".link", "link " + pad.link_name + " has no collision mesh");
  Eigen::Vector3d d;
  if (spec.closing) {
    // Closing: the direction the link's farthest point (from its joint axis) moves when the
    // link's own joint closes (its closing sign; +1 for a joint outside the flex chain).
    const Link& l = m_.links_[pad.link];
    if (l.joint_type != JointType::kRevolute) {
      Fail(where + ".direction", "\"closing\" needs a revolute joint on link " + l.name);
    }
    int sign = 1;
    if (finger >= 0) {
      const Finger& f = m_.fingers_[finger];
      for (size_t k = 0; k < f.flex_joints.size(); ++k) {
        if (f.flex_joints[k] == l.joint) sign = f.closing_signs[k];
      }
    }
    // The farthest point is the centroid of the vertices tied for the largest distance (within
    // 1 nm): a box's four far corners, a cylinder's two, one vertex of a CAD mesh.
    const Eigen::Vector3d a = l.axis_J;
    double best = -1;
    for (int i = 0; i < P.cols(); ++i)
      best = std::max(best, (P.col(i) - a * a.dot(P.col(i))).norm());
    Eigen::Vector3d far = Eigen::Vector3d::Zero();
    int ties = 0;
    for (int i = 0; i < P.cols(); ++i) {
      if ((P.col(i) - a * a.dot(P.col(i))).norm() >= best - 1e-9) far += P.col(i), ++ties;
    }
    d = sign * a.cross(far / ties);
    if (!(d.norm() > 1e-12)) Fail(where + ".direction", "zero direction");
  } else {
    d = *spec.direction;
  }
  d.normalize();
  // Optional region: only vertices within `radius` of the line through `center` along d.
  auto in_region = [&](int i) {
    const Eigen::Vector3d v = P.col(i) - spec.region_center;
    return (v - d * d.dot(v)).norm() <= spec.region_radius;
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

}  // namespace trigrasp::kinematics::internal
