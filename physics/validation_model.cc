#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "physics/grasp_validation.h"
#include "physics/internal/mjcf_names.h"

namespace trigrasp::physics {
namespace {

// Locale-independent, round-trip formatting of numbers for the XML.
class Xml {
 public:
  Xml() { out_.precision(17); }
  template <typename T>
  Xml& operator<<(const T& v) {
    out_ << v;
    return *this;
  }
  Xml& Vec(const Eigen::Vector3d& v) {
    out_ << v.x() << ' ' << v.y() << ' ' << v.z();
    return *this;
  }
  // MuJoCo quaternions are w x y z.
  Xml& Quat(const Eigen::Matrix3d& R) {
    Eigen::Quaterniond q(R);
    q.normalize();
    out_ << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
    return *this;
  }
  Xml& Pose(const Eigen::Isometry3d& X) {
    out_ << " pos=\"";
    Vec(X.translation());
    out_ << "\" quat=\"";
    Quat(X.rotation());
    out_ << '"';
    return *this;
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

std::string MeshVertexList(const Eigen::Matrix3Xd& vertices) {
  std::ostringstream s;
  s.precision(9);
  for (int i = 0; i < vertices.cols(); ++i) {
    s << (i ? " " : "") << vertices(0, i) << ' ' << vertices(1, i) << ' ' << vertices(2, i);
  }
  return s.str();
}

void CheckFinite(double v, const char* field) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string("ValidationOptions.") + field + " is not finite");
  }
}

}  // namespace

std::string_view PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kInitialPenetration:
      return "initial_penetration";
    case Phase::kSettle:
      return "settle";
    case Phase::kPushPosX:
      return "+x";
    case Phase::kPushNegX:
      return "-x";
    case Phase::kPushPosY:
      return "+y";
    case Phase::kPushNegY:
      return "-y";
    case Phase::kPushPosZ:
      return "+z";
    case Phase::kPushNegZ:
      return "-z";
  }
  return "unknown";
}

bool ValidationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error) *error = "ValidationOptions." + msg;
    return false;
  };
  struct Positive {
    const char* name;
    double value;
  };
  for (const Positive& p :
       {Positive{"object_mass", object_mass}, Positive{"timestep", timestep},
        Positive{"impratio", impratio}, Positive{"kp", kp}, Positive{"link_mass", link_mass},
        Positive{"push_time", push_time}, Positive{"max_displacement", max_displacement},
        Positive{"max_rotation", max_rotation},
        Positive{"max_initial_penetration", max_initial_penetration},
        Positive{"rest_speed", rest_speed}, Positive{"rest_angular_speed", rest_angular_speed},
        Positive{"rest_window", rest_window}}) {
    if (!std::isfinite(p.value) || p.value <= 0) return fail(std::string(p.name) + " must be > 0");
  }
  struct NonNegative {
    const char* name;
    double value;
  };
  for (const NonNegative& p :
       {NonNegative{"sliding_friction", sliding_friction},
        NonNegative{"torsional_friction", torsional_friction},
        NonNegative{"joint_damping", joint_damping}, NonNegative{"squeeze", squeeze},
        NonNegative{"close_time", close_time}, NonNegative{"settle_time", settle_time},
        NonNegative{"push_acceleration", push_acceleration}}) {
    if (!std::isfinite(p.value) || p.value < 0) return fail(std::string(p.name) + " must be >= 0");
  }
  if (timestep > 0.05) return fail("timestep must be <= 0.05 s");
  if (impratio < 1) return fail("impratio must be >= 1");
  return true;
}

std::string BuildMjcf(const kinematics::HandModel& hand, const PhysicsObject& object,
                      const Eigen::Isometry3d& X_OH, const ValidationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (!X_OH.matrix().allFinite()) throw std::invalid_argument("wrist pose X_OH is not finite");
  if (object.shapes.empty()) {
    throw std::invalid_argument("PhysicsObject.shapes of '" + object.source + "' is empty");
  }
  CheckFinite(object.com_O.norm(), "object com");

  Xml x;
  x << "<mujoco model=\"trigrasp_validation\">\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x << "  <option timestep=\"" << options.timestep << "\" gravity=\"0 0 "
    << (options.gravity ? -9.81 : 0.0) << "\" cone=\"elliptic\" impratio=\"" << options.impratio
    << "\" noslip_iterations=\"" << options.noslip_iterations << "\"/>\n";
  x << "  <size njmax=\"1000\" nconmax=\"200\"/>\n";
  // Hand geoms: contype 2 / conaffinity 1; object geoms: contype 1 / conaffinity 2. A pair
  // collides when (contype_a & conaffinity_b) || (contype_b & conaffinity_a): hand-object only.
  x << "  <default>\n";
  x << "    <geom condim=\"4\" margin=\"0\" solref=\"" << options.contact_timeconst
    << " 1\" friction=\"" << options.sliding_friction << ' ' << options.torsional_friction
    << " 0.0001\"/>\n";
  x << "    <default class=\"hand\"><geom contype=\"2\" conaffinity=\"1\" rgba=\"0.3 0.3 0.8 1\"/>"
    << "</default>\n";
  x << "    <default class=\"object\"><geom contype=\"1\" conaffinity=\"2\" rgba=\"0.8 0.5 0.2 "
       "1\"/></default>\n";
  x << "  </default>\n";

  // Assets: link hulls and convex object pieces as vertex-only meshes (MuJoCo builds the hull).
  x << "  <asset>\n";
  for (int i = 0; i < hand.num_links(); ++i) {
    const kinematics::Link& link = hand.link(i);
    if (link.hull.empty()) continue;
    x << "    <mesh name=\"hull_" << i << "\" vertex=\"" << MeshVertexList(link.hull.vertices)
      << "\"/>\n";
  }
  for (size_t s = 0; s < object.shapes.size(); ++s) {
    if (object.shapes[s].kind != ObjectShape::Kind::kConvex) continue;
    if (object.shapes[s].vertices.cols() < 4) {
      throw std::invalid_argument("PhysicsObject.shapes[" + std::to_string(s) +
                                  "] has fewer than 4 vertices");
    }
    x << "    <mesh name=\"piece_" << s << "\" vertex=\""
      << MeshVertexList(object.shapes[s].vertices) << "\"/>\n";
  }
  x << "  </asset>\n";

  x << "  <worldbody>\n";
  // Object: free body whose frame is O (the world frame at the start).
  const Eigen::Matrix3d I = options.object_mass * object.inertia_per_kg;
  x << "    <body name=\"" << internal::kObjectBody << "\" pos=\"0 0 0\">\n";
  x << "      <freejoint name=\"object_free\"/>\n";
  x << "      <inertial pos=\"";
  x.Vec(object.com_O);
  x << "\" mass=\"" << options.object_mass << "\" fullinertia=\"" << I(0, 0) << ' ' << I(1, 1)
    << ' ' << I(2, 2) << ' ' << I(0, 1) << ' ' << I(0, 2) << ' ' << I(1, 2) << "\"/>\n";
  for (size_t s = 0; s < object.shapes.size(); ++s) {
    const ObjectShape& shape = object.shapes[s];
    x << "      <geom class=\"object\"";
    switch (shape.kind) {
      case ObjectShape::Kind::kSphere:
        x << " type=\"sphere\" size=\"" << shape.size.x() << "\"";
        x.Pose(shape.X_OS);
        break;
      case ObjectShape::Kind::kBox:
        x << " type=\"box\" size=\"" << 0.5 * shape.size.x() << ' ' << 0.5 * shape.size.y() << ' '
          << 0.5 * shape.size.z() << "\"";
        x.Pose(shape.X_OS);
        break;
      case ObjectShape::Kind::kCylinder:
        x << " type=\"cylinder\" size=\"" << shape.size.x() << ' ' << 0.5 * shape.size.y() << "\"";
        x.Pose(shape.X_OS);
        break;
      case ObjectShape::Kind::kConvex:
        x << " type=\"mesh\" mesh=\"piece_" << s << "\"";
        break;
    }
    x << "/>\n";
  }
  x << "    </body>\n";

  // Hand: bodies nested along the kinematic tree (links are stored parents first).
  std::vector<std::vector<int>> children(hand.num_links());
  for (int i = 1; i < hand.num_links(); ++i) {
    if (hand.link(i).parent < 0 || hand.link(i).parent >= i) {
      throw std::invalid_argument("hand '" + hand.name() + "': link " + hand.link(i).name +
                                  " is not stored after its parent");
    }
    children[hand.link(i).parent].push_back(i);
  }
  // Depth-first emission with an explicit stack of (link, closing?) entries.
  std::vector<std::pair<int, bool>> stack = {{0, false}};
  while (!stack.empty()) {
    const auto [i, closing] = stack.back();
    stack.pop_back();
    if (closing) {
      x << "    </body>\n";
      continue;
    }
    const kinematics::Link& link = hand.link(i);
    x << "    <body name=\"" << link.name << "\"";
    x.Pose(i == 0 ? X_OH : link.X_PJ);
    x << ">\n";
    if (i != 0 && link.joint_type != kinematics::JointType::kFixed) {
      const int j = link.joint;
      x << "      <joint name=\"" << link.joint_name << "\" type=\""
        << (link.joint_type == kinematics::JointType::kRevolute ? "hinge" : "slide")
        << "\" axis=\"";
      x.Vec(link.axis_J);
      x << "\" limited=\"true\" range=\"" << hand.joint_lower()(j) << ' ' << hand.joint_upper()(j)
        << "\" damping=\"" << options.joint_damping << "\" armature=\"0.001\"/>\n";
    }
    if (i != 0) {
      // Moving links: placeholder-free inertial at the hull centre (URDF inertials of the
      // bundled hands are placeholders); radius of gyration 2 cm.
      const double rg2 = 0.02 * 0.02;
      x << "      <inertial pos=\"";
      x.Vec(link.hull.empty() ? Eigen::Vector3d::Zero() : link.hull.center);
      x << "\" mass=\"" << options.link_mass << "\" diaginertia=\"" << options.link_mass * rg2
        << ' ' << options.link_mass * rg2 << ' ' << options.link_mass * rg2 << "\"/>\n";
    }
    if (!link.hull.empty()) {
      x << "      <geom class=\"hand\" type=\"mesh\" mesh=\"hull_" << i << "\"/>\n";
    }
    stack.push_back({i, true});
    for (auto it = children[i].rbegin(); it != children[i].rend(); ++it) {
      stack.push_back({*it, false});
    }
  }
  x << "  </worldbody>\n";

  // Couplings: every movable joint that is not its dof's defining joint follows it.
  const auto& dof_names = hand.dof_names();
  std::ostringstream eq;
  eq.precision(17);
  for (int j = 0; j < hand.num_joints(); ++j) {
    const int dof = hand.joint_dof()[j];
    if (dof < 0 || dof >= hand.num_dofs()) {
      throw std::invalid_argument("hand '" + hand.name() + "': joint " + hand.joint_names()[j] +
                                  " follows no dof");
    }
    if (hand.joint_names()[j] == dof_names[dof]) continue;
    eq << "    <joint joint1=\"" << hand.joint_names()[j] << "\" joint2=\"" << dof_names[dof]
       << "\" polycoef=\"" << hand.coupling_offset()(j) << ' ' << hand.joint_multiplier()[j]
       << " 0 0 0\"/>\n";
  }
  if (!eq.str().empty()) x << "  <equality>\n" << eq.str() << "  </equality>\n";

  x << "  <actuator>\n";
  for (int d = 0; d < hand.num_dofs(); ++d) {
    const int j = hand.JointIndex(dof_names[d]);
    x << "    <position name=\"act_" << dof_names[d] << "\" joint=\"" << dof_names[d] << "\" kp=\""
      << options.kp << "\" ctrllimited=\"true\" ctrlrange=\"" << hand.joint_lower()(j) << ' '
      << hand.joint_upper()(j) << "\"/>\n";
  }
  x << "  </actuator>\n";
  x << "</mujoco>\n";
  return x.str();
}

}  // namespace trigrasp::physics
