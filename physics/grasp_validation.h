#pragma once
// Physics validation of a planned grasp: a MuJoCo 2.2.2 replay with the hand fixed at the wrist
// pose, the fingers position-controlled to the planned joints and squeezed, the object free, and
// an external load of 1 g in six directions.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "kinematics/hand_model.h"
#include "physics/physics_object.h"

namespace trigrasp::physics {

/// Stages of the replay, in order. A grasp fails in the first stage whose test it misses.
enum class Phase {
  kInitialPenetration = 0,  ///< The planned configuration penetrates the object too deeply.
  kSettle = 1,              ///< Squeeze and settle, no external load.
  kPushPosX = 2,            ///< External force +x (object frame), then -x, +y, -y, +z, -z.
  kPushNegX = 3,
  kPushPosY = 4,
  kPushNegY = 5,
  kPushPosZ = 6,
  kPushNegZ = 7,
};
/// Number of Phase values.
inline constexpr int kNumPhases = 8;

/// "initial_penetration", "settle", "+x", "-x", "+y", "-y", "+z", "-z".
std::string_view PhaseName(Phase phase);

/// Replay settings. Defaults are the project's validation protocol (README, physics validation).
struct ValidationOptions {
  double object_mass = 0.1;          ///< kg.
  double sliding_friction = 0.6;     ///< Coulomb coefficient, hand and object geoms.
  double torsional_friction = 0.02;  ///< MuJoCo torsional coefficient [m] (condim 4).
  double timestep = 0.002;           ///< s.
  double impratio = 10;              ///< MuJoCo impratio (elliptic cones).
  /// MuJoCo noslip solver iterations (0 = off). MuJoCo's soft contacts let a squeezed object
  /// creep through static friction whatever mu is (measured on the test's three-finger sphere
  /// grasp with no load: 10 mm over 12.8 s without noslip, 0.1 mm with 10 iterations), which
  /// would fail sound grasps by drift; the noslip pass enforces the friction cones strictly.
  int noslip_iterations = 10;
  /// Contact solref time constant [s] (MuJoCo default 0.02; >= 2 timesteps for stability).
  double contact_timeconst = 0.02;
  double kp = 5.0;             ///< Position-actuator gain [N m / rad] per independent dof.
  double joint_damping = 0.2;  ///< Joint damping [N m s / rad].
  double link_mass = 0.1;  ///< Mass of every moving hand link [kg] (URDF values are placeholders).
  /// Added along its closing sign to the planned value of every flexion dof (not the spread dofs)
  /// as the actuator target, clamped to the joint limits: with kp = 5 a blocked finger presses
  /// with about 5 * 0.1 = 0.5 N m.
  double squeeze = 0.1;      ///< rad.
  double close_time = 0.3;   ///< s to ramp the targets from the plan to plan + squeeze.
  double settle_time = 0.5;  ///< s held at plan + squeeze before the first push.
  double push_time = 2.0;    ///< s per push direction.
  /// Push force magnitude = object_mass * push_acceleration (1 g by default: 0.981 N for 100 g),
  /// applied at the object's centre of mass through xfrc_applied.
  double push_acceleration = 9.81;  ///< m/s^2.
  /// Gravity is off by default: the six pushes are the load (any gravity direction relative to
  /// the object is one of them). When true, gravity -z (object frame) acts in every stage too.
  bool gravity = false;
  double max_displacement = 0.02;            ///< m, held if the centre of mass moves less.
  double max_rotation = 0.2617993877991494;  ///< rad (15 deg), held if the object turns less.
  double max_initial_penetration = 0.01;     ///< m, deeper initial penetration fails.
  /// Rest stop of a push stage (off by default): the stage ends, held, once for `rest_window`
  /// seconds the object's centre of mass has moved slower than `rest_speed`, it has turned
  /// slower than `rest_angular_speed` and every hand joint has moved slower than
  /// `rest_angular_speed` (rad/s, or m/s for a slide joint), and creeping at those speeds for
  /// the rest of the stage could not reach max_displacement or max_rotation. The next stage
  /// starts from that state (ValidationResult::simulated_time_s counts only the steps run).
  bool rest_stop = false;
  double rest_speed = 1e-3;          ///< m/s.
  double rest_angular_speed = 1e-2;  ///< rad/s.
  double rest_window = 0.1;          ///< s.

  /// False (with `*error` naming the field) when a value is non-finite or out of range.
  bool IsValid(std::string* error) const;
};

/// What happened in one stage. Displacement and rotation are the largest ones seen during the
/// stage, measured from the pose at the start of the squeeze (settle) or at the end of the
/// settle (every push, so drift accumulates over the pushes).
struct PhaseResult {
  Phase phase = Phase::kSettle;
  bool held = false;
  double max_displacement_m = 0;    ///< Of the centre of mass (MuJoCo xipos).
  double max_rotation_rad = 0;      ///< Angle of the relative rotation (MuJoCo xquat).
  double final_displacement_m = 0;  ///< At the end of the stage.
  int final_contacts = 0;           ///< Hand-object contacts at the end of the stage.
};

/// Outcome of a replay.
struct ValidationResult {
  bool held = false;
  /// First failing stage; meaningful only when !held.
  Phase failed_phase = Phase::kInitialPenetration;
  /// Deepest hand-object penetration in the planned configuration (MuJoCo contact distance of
  /// the convex collision shapes; >= 0) [m].
  double initial_penetration_m = 0;
  int initial_contacts = 0;  ///< Hand-object contacts in the planned configuration.
  /// Stages run, in order (settle first; the replay stops after the first failing stage).
  std::vector<PhaseResult> phases;
  double simulated_time_s = 0;
  /// MuJoCo warnings raised during the replay (e.g. "Nan, Inf or huge value in QACC"); a replay
  /// with a warning is reported as not held (failed in the stage where it occurred).
  std::vector<std::string> warnings;
};

/// Whether this build replays grasps: false when it was configured without MuJoCo (then
/// ValidateGrasp throws std::runtime_error saying so; the rest of this library works).
bool MujocoAvailable();

/// @brief Replays a grasp in MuJoCo.
///
/// The model: the object frame O is the world; the hand root link is welded at X_OH; every link
/// of `hand` becomes a body with its convex collision hull (HandModel::Link::hull) as a mesh geom,
/// a hinge/slide joint with the URDF limits, and an inertial of `link_mass` at the hull centre;
/// each independent dof gets a position actuator (kp) on its defining joint; every other movable
/// joint follows its dof through an equality constraint (coupling multiplier and offset).
/// Contacts only between hand and object (finger-finger and finger-palm contacts are off);
/// friction (sliding, torsional, 1e-4 rolling), condim 4, elliptic cones, no contact margin.
///
/// The replay: joints start at `joint_values`, the object at rest at the identity pose; stage
/// kInitialPenetration; then the targets of flexion dofs ramp to plan + squeeze and settle
/// (kSettle); then the six pushes. Held when every stage keeps the centre of mass within
/// max_displacement and the rotation within max_rotation.
///
/// Thread-safe: each call builds its own mjModel/mjData; MuJoCo's global message hooks are
/// handled by an internal reference-counted, mutex-guarded installer (see mujoco_messages.h).
/// Cost: about (close + settle + 6 push) / timestep = 6400 steps.
/// @param[in] joint_values every movable joint of `hand` (num_joints, HandModel::joint_names()
///   order), within the joint limits (1e-6 rad tolerance).
/// @throws std::invalid_argument naming the field on bad options, wrong sizes, values out of
///   limits, non-finite pose, an object without shapes; std::runtime_error when MuJoCo fails
///   to compile the model (message included), or when trigrasp was built without MuJoCo
///   (MujocoAvailable() is false).
ValidationResult ValidateGrasp(const kinematics::HandModel& hand, const PhysicsObject& object,
                               const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joint_values,
                               const ValidationOptions& options = {});

/// @brief One grasp's replay model, compiled once, with its squeeze-and-settle stage run once:
/// the push stages at several loads all start from copies of the same settled state
/// (mj_copyData), so Push(a) equals ValidateGrasp with push_acceleration = a, every field.
///
/// Not thread-safe (Push reuses one work mjData); different objects on different threads are.
class GraspReplay {
 public:
  /// Compiles the model and runs the initial-penetration and settle stages. Arguments and
  /// exceptions: ValidateGrasp's.
  GraspReplay(const kinematics::HandModel& hand, const PhysicsObject& object,
              const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joint_values,
              const ValidationOptions& options = {});
  ~GraspReplay();
  GraspReplay(const GraspReplay&) = delete;
  GraspReplay& operator=(const GraspReplay&) = delete;

  /// @brief The replay's result with push force object_mass x `push_acceleration` [m/s^2]
  /// (options.push_acceleration ignored); a grasp that failed before the pushes returns that
  /// result without simulating.
  /// @throws std::invalid_argument when push_acceleration is negative or not finite.
  ValidationResult Push(double push_acceleration);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief The MJCF text ValidateGrasp compiles (for inspection and tests). Same arguments.
std::string BuildMjcf(const kinematics::HandModel& hand, const PhysicsObject& object,
                      const Eigen::Isometry3d& X_OH, const ValidationOptions& options);

}  // namespace trigrasp::physics
