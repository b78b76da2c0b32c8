#pragma once
/// @file
/// The grasp viewer page: one self-contained HTML file (three.js bundled in) showing the object,
/// the posed hand, the contacts with their friction cones, the virtual primitive, and the grasp
/// type, J, epsilon and status of a plan (contract §7 JSON). Used by `trigrasp view` and
/// `trigrasp plan --html`, and by the Python module.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/object_model.h"

namespace trigrasp::json {

/// Options of the page writer.
struct GraspPageOptions {
  /// Page heading; "" = "trigrasp: <object file name>".
  std::string title;
  /// Length of the drawn friction cones [m]; 0 = 0.3 x the object's torque scale.
  double cone_length = 0;
};

/// @brief Link poses of a planned hand in the object frame: X_OL = X_OH * X_HL(q), with q read
/// from `joints` (a JSON object {joint name: value}, contract §7 `grasp.joints`; joints not
/// given are 0, mimic joints must agree with their couplings within 1e-6).
/// @return one pose per link of `hand` (HandModel::links() order).
/// @throws std::invalid_argument naming "grasp.joints" for an unknown joint, a non-number or
///   values that contradict the hand's couplings.
std::vector<Eigen::Isometry3d> PlannedLinkPoses(const kinematics::HandModel& hand,
                                                const Eigen::Isometry3d& X_OH,
                                                const nlohmann::json& joints);

/// @brief The scene the page draws, as JSON (object mesh, posed link meshes, contacts with
/// their linearised cone edges f_j, primitive, status, message and quality), all in the object
/// frame. The hand is drawn at the grasp (`hand.pose` "planned"), or, for a plan without a
/// grasp, open (every joint at 0 within its limits) above the object, approaching along -z
/// (`hand.pose` "open"), so the page of a failed plan still shows which hand it was.
/// Meshes are base64 little-endian float32 positions / uint32 indices.
/// @param[in] plan a plan JSON (contract §7); `grasp` may be null or absent (no grasp found).
/// @param[in] object the object `plan.object.source` names.
/// @param[in] hand the hand `plan.hand` names, or null to draw no hand.
/// @throws std::invalid_argument naming the bad field of `plan`.
nlohmann::json GraspSceneJson(const nlohmann::json& plan, const meshes::ObjectModel& object,
                              const kinematics::HandModel* hand,
                              const GraspPageOptions& options = {});

/// @brief The whole HTML page for `plan` (see GraspSceneJson). Opening it fetches nothing.
/// @throws std::runtime_error when the viewer bundle was not built (no node/npm at build time).
std::string GraspPageHtml(const nlohmann::json& plan, const meshes::ObjectModel& object,
                          const kinematics::HandModel* hand, const GraspPageOptions& options = {});

/// @brief Writes the page for `plan` to `html_path` atomically (WriteFileAtomically), with the
/// object and hand given.
void WriteGraspPage(const std::string& html_path, const nlohmann::json& plan,
                    const meshes::ObjectModel& object, const kinematics::HandModel* hand,
                    const GraspPageOptions& options = {});

/// @brief The page for `plan`, loading the object from `plan.object.source` (meshes::LoadObject;
/// a relative path that does not exist is also tried relative to `base_dir` when not empty) and
/// the hand from `plan.hand` (kinematics::LoadHand; no hand drawn when the field is absent).
/// @throws std::invalid_argument naming the field or file that could not be used.
std::string GraspPageHtml(const nlohmann::json& plan, const std::string& base_dir,
                          const GraspPageOptions& options = {});

/// @brief Writes that page to `html_path` atomically.
void WriteGraspPage(const std::string& html_path, const nlohmann::json& plan,
                    const std::string& base_dir = "", const GraspPageOptions& options = {});

/// Version of the bundled three.js ("" when the viewer bundle was not built).
std::string ViewerThreeVersion();

}  // namespace trigrasp::json
