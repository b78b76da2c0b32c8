// HandModelBuilder: the preshapes per grasp type, from the description's joint values and rules,
// and from the geometry where it says nothing.

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_geometry.h"
#include "kinematics/internal/hand_builder.h"

namespace trigrasp::kinematics::internal {

namespace {

// Default pair spread angle per grasp type (kPreshapeGraspTypes order; PairFingerSpreadAngle's
// convention): pinch and palm-supported pinch side by side opposite the thumb, the
// thumb-supported pinch's pair opposing each other, spherical evenly spread.
constexpr std::array<double, 4> kDefaultSpreadAngle = {0.0, M_PI / 2, M_PI / 3, 0.0};

// Largest closing fraction of the default preshape.
constexpr double kMaxDefaultFlex = 0.5;

// Finite search range of a dof (continuous joints have +-pi already).
std::pair<double, double> Range(const HandModel& m, int d) {
  return {std::max(m.q_lower()[d], -M_PI), std::min(m.q_upper()[d], M_PI)};
}

}  // namespace

Eigen::VectorXd HandModelBuilder::DerivedFlex(const Eigen::VectorXd& q0,
                                              std::optional<double> fraction) const {
  Eigen::VectorXd q = q0;
  HandData data(m_);
  for (const Finger& f : m_.fingers_) {
    std::vector<int> dofs;  // the finger's flex dofs
    for (int j : f.flex_joints) {
      const int d = m_.joint_dof_[j];
      if (m_.joint_multiplier_[j] != 0 && !m_.is_spread_dof(d) &&
          std::find(dofs.begin(), dofs.end(), d) == dofs.end()) {
        dofs.push_back(d);
      }
    }
    // Fraction s of each dof's travel from the reference towards closed (s > 0) or open (s < 0).
    auto apply = [&](double s, Eigen::VectorXd* out) {
      for (int d : dofs) {
        const double ref = m_.q_reference_[d];
        const bool up = (m_.dof_closing_sign(d) >= 0) == (s >= 0);
        const double end = up ? m_.q_upper_[d] : m_.q_lower_[d];
        (*out)[d] = std::isfinite(end) ? ref + std::abs(s) * (end - ref) : ref;
      }
    };
    if (fraction) {
      apply(*fraction, &q);
      continue;
    }
    // Default: the fraction that turns the tip pad's normal perpendicular to the approach (the
    // pads face across the hand), the one nearest the reference pose, else the most
    // perpendicular one; at most half-way closed (fingers whose pads face across only when
    // nearly closed start half-way, with room to close on the object).
    auto tilt = [&](double s) {
      Eigen::VectorXd x = q;
      apply(s, &x);
      ForwardKinematics(m_, x, &data, FkLevel::kPoses);
      return data.pads[f.tip_pad].nhat_HP.dot(m_.approach_);
    };
    constexpr int kSteps = 20;  // per direction; fraction step 0.05
    const double t0 = tilt(0);
    double best = 0, best_tilt = std::abs(t0);
    std::array<double, 2> prev = {0, 0}, prev_tilt = {t0, t0};  // towards closed, open
    bool found = t0 == 0;
    for (int k = 1; k <= kSteps && !found; ++k) {
      for (int side = 0; side < 2 && !found; ++side) {
        const double s = (side == 0 ? 1.0 : -1.0) * k / kSteps;
        const double ts = tilt(s);
        if (std::abs(ts) < best_tilt) best_tilt = std::abs(ts), best = s;
        if ((ts > 0) != (prev_tilt[side] > 0)) {
          double a = prev[side], ta = prev_tilt[side], b = s;  // bisection on the sign change
          for (int it = 0; it < 40; ++it) {
            const double mid = 0.5 * (a + b), tm = tilt(mid);
            if ((tm > 0) == (ta > 0)) {
              a = mid, ta = tm;
            } else {
              b = mid;
            }
          }
          best = 0.5 * (a + b);
          found = true;
        }
        prev[side] = s, prev_tilt[side] = ts;
      }
    }
    apply(std::min(best, kMaxDefaultFlex), &q);
  }
  return q;
}

void HandModelBuilder::SolveSpread(double angle, Eigen::VectorXd* q) const {
  HandData data(m_);
  std::vector<int> done;
  for (int f : m_.pair_) {
    const int d = m_.fingers_[f].spread_dof;
    if (d < 0 || std::find(done.begin(), done.end(), d) != done.end()) continue;
    done.push_back(d);
    auto cost = [&](double v) {
      (*q)[d] = v;
      ForwardKinematics(m_, *q, &data, FkLevel::kPoses);
      double c = 0;
      for (int g : m_.pair_) {
        if (m_.fingers_[g].spread_dof != d) continue;
        const double e = PairFingerSpreadAngle(m_, data, g) - angle;
        c += e * e;
      }
      return c;
    };
    const auto [lo, hi] = Range(m_, d);
    constexpr int kGrid = 64;
    double best = lo, best_cost = cost(lo);
    for (int k = 1; k <= kGrid; ++k) {
      const double v = lo + (hi - lo) * k / kGrid;
      const double c = cost(v);
      if (c < best_cost) best_cost = c, best = v;
    }
    // Golden-section refinement within one grid cell either side.
    double a = std::max(lo, best - (hi - lo) / kGrid), b = std::min(hi, best + (hi - lo) / kGrid);
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    for (int it = 0; it < 40; ++it) {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      if (cost(x1) < cost(x2)) {
        b = x2;
      } else {
        a = x1;
      }
    }
    const double refined = 0.5 * (a + b);
    (*q)[d] = cost(refined) <= best_cost ? refined : best;
  }
}

void HandModelBuilder::SetupPreshapes() {
  const int nd = m_.num_dofs();
  auto find = [&](std::string_view type) -> const PreshapeSpec* {
    for (const PreshapeSpec& p : desc_.preshapes) {
      if (p.grasp_type == type) return &p;
    }
    return nullptr;
  };
  std::vector<char> finger_dof(nd, 0);
  for (const Finger& f : m_.fingers_) {
    for (int d : f.dofs) finger_dof[d] = 1;
  }
  const PreshapeSpec* fallback = find("default");
  for (size_t t = 0; t < kPreshapeGraspTypes.size(); ++t) {
    const std::string_view type = kPreshapeGraspTypes[t];
    // The type's entry, its missing fields taken from "default".
    PreshapeSpec spec;
    if (fallback != nullptr) spec = *fallback;
    if (const PreshapeSpec* own = find(type)) {
      spec.where = own->where;
      if (own->enabled) spec.enabled = own->enabled;
      if (own->flex) spec.flex = own->flex;
      if (own->spread_angle) spec.spread_angle = own->spread_angle;
      spec.joints.insert(spec.joints.end(), own->joints.begin(), own->joints.end());
    }
    Preshape p;
    p.grasp_type = std::string(type);
    p.enabled = spec.enabled.value_or(true);
    Eigen::VectorXd q = DerivedFlex(m_.q_reference_, spec.flex);
    SolveSpread(spec.spread_angle.value_or(kDefaultSpreadAngle[t]), &q);
    std::vector<char> given(nd, 0);
    for (const auto& [name, value] : spec.joints) {
      const std::string w = spec.where + ".joints." + name;
      const int j = m_.JointIndex(name);
      if (j < 0) Fail(w, "no movable joint " + name);
      const double mult = m_.joint_multiplier_[j], off = m_.coupling_offset_[j];
      if (mult == 0) Fail(w, "joint " + name + " is held at a constant by its coupling");
      const int d = m_.joint_dof_[j];
      const double v = (value - off) / mult;
      if (!(v >= m_.q_lower_[d] - 1e-9 && v <= m_.q_upper_[d] + 1e-9)) {
        std::ostringstream os;
        os << name << " = " << value << " puts " << m_.dof_names_[d] << " at " << v
           << ", outside its limits [" << m_.q_lower_[d] << ", " << m_.q_upper_[d] << "]";
        Fail(w, os.str());
      }
      q[d] = v;
      given[d] = 1;
    }
    p.explicit_values = true;
    for (int d = 0; d < nd; ++d)
      p.explicit_values = p.explicit_values && (given[d] || !finger_dof[d]);
    p.q = q.cwiseMax(m_.q_lower_).cwiseMin(m_.q_upper_);
    m_.preshapes_.push_back(std::move(p));
  }
}

}  // namespace trigrasp::kinematics::internal
