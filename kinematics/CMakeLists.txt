# trigrasp::kinematics — URDF hands, forward/inverse kinematics, link collision geometry.
set(TRIGRASP_KINEMATICS_SOURCES
  hand_model.cc
  hand_geometry.cc
  internal/hand_builder.cc
  internal/hand_description.cc
  internal/hand_fingers.cc
  internal/hand_preshapes.cc
  forward_kinematics.cc
  inverse_kinematics.cc
  hand_collision.cc
  internal/convex_hull.cc
  internal/link_shape.cc
)
trigrasp_library(kinematics
  SOURCES ${TRIGRASP_KINEMATICS_SOURCES}
  DEPS Eigen3::Eigen trigrasp::meshes
  PRIVATE_DEPS trigrasp::math urdfdom::urdfdom_model nlohmann_json::nlohmann_json fcl)
