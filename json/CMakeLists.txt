# trigrasp::json — the contract documents (quality, meshes, kinematics, plan with its settings,
# physics), atomic file writing, and the grasp viewer page (json/viewer/). Shared by the CLI and
# the Python module.
trigrasp_library(json
  SOURCES
    dataset_json.cc
    hand_record.cc
    kinematics_json.cc
    meshes_json.cc
    output.cc
    physics_json.cc
    plan_json.cc
    quality_json.cc
    viewer_page.cc
  DEPS
    nlohmann_json::nlohmann_json
    trigrasp::dataset
    trigrasp::kinematics
    trigrasp::meshes
    trigrasp::physics
    trigrasp::planning
    trigrasp::quality
  PRIVATE_DEPS
    OpenSSL::Crypto
)
include(${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.cmake)
