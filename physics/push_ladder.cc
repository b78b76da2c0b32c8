#include "physics/push_ladder.h"

#include <algorithm>

namespace trigrasp::physics {
namespace {
constexpr double kG = 9.81;  // m/s^2 per g, as ValidationOptions::push_acceleration's default
}  // namespace

const std::vector<double>& PushLadderLevels() {
  static const std::vector<double> levels = {0.5, 1, 2, 3, 5, 8};
  return levels;
}

PushLadderResult RunPushLadder(const kinematics::HandModel& hand, const PhysicsObject& object,
                               const Eigen::Isometry3d& X_OH, const Eigen::VectorXd& joint_values,
                               const ValidationOptions& options) {
  PushLadderResult out;
  GraspReplay replay(hand, object, X_OH, joint_values, options);
  const ValidationResult verdict = replay.Push(options.push_acceleration);
  ++out.replays;
  out.held = verdict.held;
  out.failed_phase = verdict.failed_phase;
  const double protocol_g = options.push_acceleration / kG;
  auto holds = [&](double level_g) {
    ++out.replays;
    return replay.Push(level_g * kG).held;
  };
  // Bisection over the levels on the protocol's side: [lo, hi) are candidates, all below lo
  // are known held (or none), all from hi on known dropped.
  const std::vector<double>& levels = PushLadderLevels();
  size_t lo = 0, hi = levels.size();
  const size_t at = static_cast<size_t>(
      std::lower_bound(levels.begin(), levels.end(), protocol_g - 1e-12) - levels.begin());
  const bool protocol_is_level = at < levels.size() && std::abs(levels[at] - protocol_g) < 1e-9;
  if (verdict.held) {
    lo = protocol_is_level ? at + 1 : at;  // the protocol level itself is held
  } else {
    hi = at;  // the protocol level and everything above: dropped
  }
  size_t held_count = verdict.held && protocol_is_level ? at + 1 : lo;
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (holds(levels[mid])) {
      held_count = mid + 1;
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  out.max_push_held_g = held_count > 0 ? levels[held_count - 1] : 0.0;
  return out;
}

}  // namespace trigrasp::physics
