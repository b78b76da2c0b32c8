#include "physics/grasp_validation.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "physics/internal/mjcf_names.h"
#include "physics/internal/mujoco_messages.h"

namespace trigrasp::physics {
namespace {

// Joint values may exceed their limits by this much (round-off of planners and JSON).
constexpr double kLimitTolerance = 1e-6;
// Name of the in-memory model file.
constexpr char kModelFile[] = "trigrasp_validation.xml";

// Deleters for MuJoCo's C objects.
struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

ModelPtr CompileMjcf(const std::string& xml) {
  // mjVFS is ~2 MB: heap. MuJoCo 2.2.2 has no mj_loadXMLString; the XML goes into a VFS file.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(xml.size());
  if (mj_makeEmptyFileVFS(vfs.get(), kModelFile, size) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  }
  const int index = mj_findFileVFS(vfs.get(), kModelFile);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  std::array<char, 1024> error{};
  mjModel* m = mj_loadXML(kModelFile, vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) {
    throw std::runtime_error(std::string("MuJoCo could not compile the validation model: ") +
                             error.data());
  }
  return ModelPtr(m);
}

double RotationAngle(const mjtNum* q_now, const Eigen::Quaterniond& q_ref) {
  const Eigen::Quaterniond q(q_now[0], q_now[1], q_now[2], q_now[3]);
  return q_ref.normalized().angularDistance(q.normalized());
}

// Hand-object contacts in d and the deepest penetration among them.
void HandObjectContacts(const mjModel* m, const mjData* d, int object_body, int* count,
                        double* deepest) {
  *count = 0;
  *deepest = 0;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const bool a = m->geom_bodyid[c.geom1] == object_body;
    const bool b = m->geom_bodyid[c.geom2] == object_body;
    if (a == b) continue;
    ++*count;
    *deepest = std::max(*deepest, -static_cast<double>(c.dist));
  }
}

}  // namespace

bool MujocoAvailable() { return true; }

struct GraspReplay::Impl {
  ValidationOptions options;
  ModelPtr model;
  DataPtr settled;  // state at the end of the settle stage
  DataPtr work;     // a push replay's state
  int object_body = -1;
  std::vector<int> hand_dofs;  // qvel addresses of the hand joints
  // Initial-penetration and settle stages; the pushes are run only when `pushes` is true.
  ValidationResult base;
  bool pushes = false;
  Eigen::Vector3d p_ref = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_ref = Eigen::Quaterniond::Identity();

  Eigen::Vector3d Com(const mjData* d) const {
    const mjtNum* p = d->xipos + 3 * object_body;
    return Eigen::Vector3d(p[0], p[1], p[2]);
  }
  Eigen::Quaterniond Quat(const mjData* d) const {
    const mjtNum* q = d->xquat + 4 * object_body;
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  // Largest hand joint speed in d.
  double HandSpeed(const mjData* d) const {
    double v = 0;
    for (int a : hand_dofs) v = std::max(v, std::abs(static_cast<double>(d->qvel[a])));
    return v;
  }

  // Runs `duration` seconds of d; `control(t)` sets d->ctrl / xfrc before each step. Appends
  // the stage to `result`; false when the object leaves the tolerance or MuJoCo warns. With
  // `may_rest`, options.rest_stop ends the stage early (ValidationOptions::rest_stop).
  template <typename Control>
  bool RunStage(mjData* d, Phase phase, double duration, const Eigen::Vector3d& ref_p,
                const Eigen::Quaterniond& ref_q, bool may_rest,
                const internal::MujocoMessageScope& messages, const Control& control,
                ValidationResult* result) const {
    const mjModel* m = model.get();
    const double dt = options.timestep;
    PhaseResult pr;
    pr.phase = phase;
    const int steps = static_cast<int>(std::ceil(duration / dt - 1e-9));
    const bool rest = may_rest && options.rest_stop;
    const int rest_steps = static_cast<int>(std::ceil(options.rest_window / dt - 1e-9));
    int quiet = 0;  // consecutive steps below the rest speeds
    Eigen::Vector3d p_prev = Com(d);
    Eigen::Quaterniond q_prev = Quat(d);
    bool ok = true;
    for (int k = 0; k < steps && ok; ++k) {
      control(k * dt);
      mj_step(m, d);
      const Eigen::Vector3d p = Com(d);
      const double disp = (p - ref_p).norm();
      const double rot = RotationAngle(d->xquat + 4 * object_body, ref_q);
      pr.max_displacement_m = std::max(pr.max_displacement_m, disp);
      pr.max_rotation_rad = std::max(pr.max_rotation_rad, rot);
      if (!std::isfinite(disp) || !std::isfinite(rot) || disp >= options.max_displacement ||
          rot >= options.max_rotation || !messages.warnings().empty()) {
        ok = false;
        break;
      }
      if (!rest) continue;
      const Eigen::Quaterniond q = Quat(d);
      const bool still =
          (p - p_prev).norm() < options.rest_speed * dt &&
          q_prev.normalized().angularDistance(q.normalized()) < options.rest_angular_speed * dt &&
          HandSpeed(d) < options.rest_angular_speed;
      quiet = still ? quiet + 1 : 0;
      p_prev = p;
      q_prev = q;
      const double remaining = (steps - 1 - k) * dt;
      if (quiet >= rest_steps && disp + options.rest_speed * remaining < options.max_displacement &&
          rot + options.rest_angular_speed * remaining < options.max_rotation) {
        break;
      }
    }
    pr.final_displacement_m = (Com(d) - ref_p).norm();
    double unused = 0;
    HandObjectContacts(m, d, object_body, &pr.final_contacts, &unused);
    pr.held = ok;
    result->phases.push_back(pr);
    return ok;
  }
};

GraspReplay::GraspReplay(const kinematics::HandModel& hand, const PhysicsObject& object,
                         const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joint_values,
                         const ValidationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (joint_values.size() != hand.num_joints()) {
    throw std::invalid_argument("joint_values has " + std::to_string(joint_values.size()) +
                                " entries, hand '" + hand.name() + "' has " +
                                std::to_string(hand.num_joints()) + " movable joints");
  }
  for (int j = 0; j < hand.num_joints(); ++j) {
    const double v = joint_values(j);
    if (!std::isfinite(v) || v < hand.joint_lower()(j) - kLimitTolerance ||
        v > hand.joint_upper()(j) + kLimitTolerance) {
      std::ostringstream msg;
      msg << "joint " << hand.joint_names()[j] << " = " << v << " is outside its limits ["
          << hand.joint_lower()(j) << ", " << hand.joint_upper()(j) << "]";
      throw std::invalid_argument(msg.str());
    }
  }
  const std::string xml = BuildMjcf(hand, object, X_OH, options);

  Impl& s = *impl_;
  s.options = options;
  internal::MujocoMessageScope messages;
  s.model = CompileMjcf(xml);
  mjModel* m = s.model.get();
  s.settled.reset(mj_makeData(m));
  s.work.reset(mj_makeData(m));
  if (s.settled == nullptr || s.work == nullptr) {
    throw std::runtime_error("MuJoCo could not allocate mjData");
  }
  mjData* d = s.settled.get();

  s.object_body = mj_name2id(m, mjOBJ_BODY, internal::kObjectBody);
  // Hand joints to the plan (mimic ones included); object at rest at the identity pose.
  for (int j = 0; j < hand.num_joints(); ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, hand.joint_names()[j].c_str());
    const double v = std::clamp(joint_values(j), hand.joint_lower()(j), hand.joint_upper()(j));
    d->qpos[m->jnt_qposadr[id]] = v;
    s.hand_dofs.push_back(m->jnt_dofadr[id]);
  }
  // Actuator targets: plan, and plan squeezed further in each flex dof's closing direction (the
  // hand description's closing signs; spread dofs and joints outside the fingers stay).
  std::vector<double> target_plan(hand.num_dofs()), target_squeeze(hand.num_dofs());
  for (int dd = 0; dd < hand.num_dofs(); ++dd) {
    const int j = hand.JointIndex(hand.dof_names()[dd]);
    const double plan = std::clamp(joint_values(j), hand.joint_lower()(j), hand.joint_upper()(j));
    target_plan[dd] = plan;
    target_squeeze[dd] = std::clamp(plan + hand.dof_closing_sign(dd) * options.squeeze,
                                    hand.joint_lower()(j), hand.joint_upper()(j));
    d->ctrl[dd] = plan;
  }

  ValidationResult& result = s.base;
  mj_forward(m, d);
  HandObjectContacts(m, d, s.object_body, &result.initial_contacts, &result.initial_penetration_m);
  if (result.initial_penetration_m > options.max_initial_penetration) {
    result.held = false;
    result.failed_phase = Phase::kInitialPenetration;
  } else {
    // Squeeze + settle: reference is the planned (initial) pose.
    const double ramp = options.close_time;
    const bool settled = s.RunStage(
        d, Phase::kSettle, options.close_time + options.settle_time, s.Com(d), s.Quat(d), false,
        messages,
        [&](double t) {
          const double a = ramp > 0 ? std::min(1.0, t / ramp) : 1.0;
          for (int dd = 0; dd < hand.num_dofs(); ++dd) {
            d->ctrl[dd] = (1 - a) * target_plan[dd] + a * target_squeeze[dd];
          }
        },
        &result);
    if (!settled) {
      result.failed_phase = Phase::kSettle;
    } else {
      s.pushes = true;
      s.p_ref = s.Com(d);
      s.q_ref = s.Quat(d);
    }
  }
  result.simulated_time_s = d->time;
  result.warnings = messages.TakeWarnings();
}

GraspReplay::~GraspReplay() = default;

ValidationResult GraspReplay::Push(double push_acceleration) {
  if (!std::isfinite(push_acceleration) || push_acceleration < 0) {
    throw std::invalid_argument("push_acceleration must be >= 0");
  }
  Impl& s = *impl_;
  ValidationResult result = s.base;
  if (!s.pushes) return result;
  internal::MujocoMessageScope messages;
  const mjModel* m = s.model.get();
  mjData* d = s.work.get();
  mj_copyData(d, m, s.settled.get());
  const double force = s.options.object_mass * push_acceleration;
  const std::array<Eigen::Vector3d, 6> directions = {
      Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
      -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};
  result.held = true;
  for (int k = 0; k < 6; ++k) {
    const Phase phase = static_cast<Phase>(static_cast<int>(Phase::kPushPosX) + k);
    const Eigen::Vector3d f = force * directions[k];
    const bool ok = s.RunStage(
        d, phase, s.options.push_time, s.p_ref, s.q_ref, true, messages,
        [&](double) {
          mjtNum* xfrc = d->xfrc_applied + 6 * s.object_body;
          for (int c = 0; c < 3; ++c) {
            xfrc[c] = f(c);
            xfrc[3 + c] = 0;
          }
        },
        &result);
    if (!ok) {
      result.held = false;
      result.failed_phase = phase;
      break;
    }
  }
  result.simulated_time_s = d->time;
  std::vector<std::string> warnings = messages.TakeWarnings();
  result.warnings.insert(result.warnings.end(), warnings.begin(), warnings.end());
  return result;
}

ValidationResult ValidateGrasp(const kinematics::HandModel& hand, const PhysicsObject& object,
                               const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joint_values,
                               const ValidationOptions& options) {
  GraspReplay replay(hand, object, X_OH, joint_values, options);
  return replay.Push(options.push_acceleration);
}

}  // namespace trigrasp::physics
