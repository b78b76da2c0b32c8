// Hot paths do not touch the heap: global operator new is counted around FK, pad Jacobians in
// the object frame and IK (a constant few allocations per solve, none per iteration).

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_model.h"
#include "kinematics/inverse_kinematics.h"

// The replacement pair is malloc/free on both sides; GCC 12 with -fsanitize=address cannot see
// that through inlining and warns (an error under -Werror), hence the pragma.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace trigrasp::kinematics {
namespace {

TEST(Allocation, ForwardKinematicsAndPadJacobiansDoNotAllocate) {
  const HandModel m = LoadHand("barrett8");
  HandData d(m);
  const Eigen::VectorXd q = 0.3 * (m.q_lower() + m.q_upper());
  const DofVector qf = q;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  PadInObject pad;
  const long before = g_allocations.load();
  for (int k = 0; k < 10; ++k) {
    ForwardKinematics(m, q, &d);
    ForwardKinematics(m, qf, &d);
    for (int p = 0; p < kNumPads; ++p) PadInObjectFrame(m, d, X, PadId(p), &pad);
    DofJacobian J;
    PointJacobian(m, d, 3, d.pads[0].p_HP, &J);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(Allocation, InverseKinematicsDoesNotAllocatePerIteration) {
  const HandModel m = LoadHand("barrett8");
  HandData d(m);
  Eigen::VectorXd q = 0.3 * (m.q_lower() + m.q_upper());
  ForwardKinematics(m, q, &d);
  std::vector<IkTarget> targets(3);
  for (int i = 0; i < 3; ++i) {
    targets[i].pad = PadId(i);
    targets[i].p_O = d.pads[i].p_HP;
  }
  // Far start (many iterations) and near start (few): same allocation count.
  long counts[2];
  int iterations[2];
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd q0 = q + Eigen::VectorXd::Constant(8, k == 0 ? 0.3 : 0.01);
    const long before = g_allocations.load();
    const IkResult r = SolveIk(m, targets, Eigen::Isometry3d::Identity(), q0, {}, &d);
    counts[k] = g_allocations.load() - before;
    iterations[k] = r.iterations;
  }
  EXPECT_GT(iterations[0], iterations[1]);
  EXPECT_EQ(counts[0], counts[1]);
  // A few per solve (the result's q and set-up), none per LM iteration.
  EXPECT_LE(counts[0], 4);
}

}  // namespace
}  // namespace trigrasp::kinematics
