// libFuzzer target: kinematics::LoadHand on a hand description JSON plus the URDF it names.
//
// Input layout: the description JSON, a line `@@URDF@@`, then the URDF text. Both are written to
// this process's scratch folder as hand.json and hand.urdf (the seeds name "urdf": "hand.urdf").
// The scratch folder links `meshes/` to the bundled Barrett meshes, so seeds may reference
// meshes/*.stl like the bundled URDFs do.
//
// Contract checked (kinematics/hand_model.h, forward_kinematics.h): bad input throws
// std::invalid_argument, nothing else; a loaded hand has 1..kMaxDofs dofs, at most kMaxJoints
// joints, limits lower <= upper, couplings of the documented size, pads with unit normals on
// existing links, fingers with 1..kMaxFlexJoints flex joints and a +1/-1 closing sign each, a
// thumb and a pair that are three distinct fingers, a reference pose and preshapes within the
// limits, and forward kinematics at the mid-range q gives finite poses and pads.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "tests/fuzz/fuzz_util.h"

namespace {

namespace kin = trigrasp::kinematics;

void LinkBundledMeshes() {
  static const bool done = [] {
    const auto link = trigrasp::fuzz::ScratchDir() / "meshes";
    std::error_code ec;
    std::filesystem::create_directory_symlink(
        std::filesystem::path(TRIGRASP_SOURCE_DIR) / "kinematics/hands/barrett_hand/meshes", link,
        ec);
    return true;
  }();
  (void)done;
}

void CheckHand(const kin::HandModel& hand) {
  const int nd = hand.num_dofs();
  const int nj = hand.num_joints();
  TRIGRASP_FUZZ_CHECK(nd >= 1 && nd <= kin::kMaxDofs);
  TRIGRASP_FUZZ_CHECK(nj >= nd && nj <= kin::kMaxJoints);
  TRIGRASP_FUZZ_CHECK(hand.num_links() >= 1);
  TRIGRASP_FUZZ_CHECK(hand.q_lower().size() == nd && hand.q_upper().size() == nd);
  TRIGRASP_FUZZ_CHECK(hand.coupling().rows() == nj && hand.coupling().cols() == nd);
  TRIGRASP_FUZZ_CHECK(hand.coupling().allFinite() && hand.coupling_offset().allFinite());
  Eigen::VectorXd q(nd);
  for (int i = 0; i < nd; ++i) {
    const double lo = hand.q_lower()[i], hi = hand.q_upper()[i];
    TRIGRASP_FUZZ_CHECK(!std::isnan(lo) && !std::isnan(hi) && lo <= hi);
    // Mid-range, or a finite point of a half-open / unbounded (continuous) range.
    q[i] = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi)
           : std::isfinite(lo)                    ? lo
           : std::isfinite(hi)                    ? hi
                                                  : 0.0;
  }
  const Eigen::VectorXd values = hand.JointValues(q);
  TRIGRASP_FUZZ_CHECK(values.size() == nj && values.allFinite());
  TRIGRASP_FUZZ_CHECK(hand.num_pads() >= kin::kNumPads);
  for (int p = 0; p < hand.num_pads(); ++p) {
    const kin::Pad& pad = hand.pad(p);
    TRIGRASP_FUZZ_CHECK(pad.link >= 0 && pad.link < hand.num_links());
    TRIGRASP_FUZZ_CHECK(pad.finger >= -1 && pad.finger < 3);
    TRIGRASP_FUZZ_CHECK(pad.p_LP.allFinite());
    TRIGRASP_FUZZ_CHECK(std::abs(pad.nhat_LP.norm() - 1) < 1e-9);
  }
  TRIGRASP_FUZZ_CHECK(hand.fingers().size() == 3);
  TRIGRASP_FUZZ_CHECK(hand.thumb() != hand.pair()[0] && hand.thumb() != hand.pair()[1] &&
                      hand.pair()[0] != hand.pair()[1]);
  for (const kin::Finger& f : hand.fingers()) {
    const int n = static_cast<int>(f.flex_joints.size());
    TRIGRASP_FUZZ_CHECK(n >= 1 && n <= kin::kMaxFlexJoints);
    TRIGRASP_FUZZ_CHECK(static_cast<int>(f.closing_signs.size()) == n);
    for (int s : f.closing_signs) TRIGRASP_FUZZ_CHECK(s == 1 || s == -1);
    TRIGRASP_FUZZ_CHECK(f.tip_pad >= 0 && f.inner_pad >= 0);
  }
  TRIGRASP_FUZZ_CHECK(std::abs(hand.approach().norm() - 1) < 1e-9);
  TRIGRASP_FUZZ_CHECK(hand.WithinLimits(hand.q_reference()));
  for (std::string_view type : kin::kPreshapeGraspTypes) {
    TRIGRASP_FUZZ_CHECK(hand.WithinLimits(hand.preshape(type).q));
  }
  kin::HandData data(hand);
  kin::ForwardKinematics(hand, q, &data);
  for (const auto& X : data.X_HL) TRIGRASP_FUZZ_CHECK(X.matrix().allFinite());
  for (const auto& pad : data.pads) {
    TRIGRASP_FUZZ_CHECK(pad.p_HP.allFinite() && pad.nhat_HP.allFinite());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  LinkBundledMeshes();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string separator = "\n@@URDF@@\n";
  const size_t at = text.find(separator);
  const std::string description = text.substr(0, at);
  const std::string urdf = at == std::string::npos ? "" : text.substr(at + separator.size());
  trigrasp::fuzz::WriteScratchFile("hand.urdf", urdf.data(), urdf.size());
  const std::string path =
      trigrasp::fuzz::WriteScratchFile("hand.json", description.data(), description.size());
  std::optional<kin::HandModel> hand;
  try {
    hand.emplace(kin::LoadHand(path));
  } catch (const std::invalid_argument&) {
    return 0;  // rejected with a message naming the file and field
  }
  CheckHand(*hand);
  return 0;
}
