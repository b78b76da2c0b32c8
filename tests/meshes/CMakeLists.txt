# trigrasp::meshes tests (one binary per source file of meshes/).
foreach(name triangle_mesh primitives ray_cast signed_distance object_model primitive_fit
        procedural collision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    trigrasp_test(meshes_${name}_test SOURCES ${name}_test.cc DEPS trigrasp::meshes)
  endif()
endforeach()
# Work budget of the self-intersection check (issue 9, reliability).
trigrasp_test(meshes_self_intersection_budget_reliability_test
  SOURCES self_intersection_budget_reliability_test.cc DEPS trigrasp::meshes)
trigrasp_test(meshes_ply_body_reliability_test SOURCES ply_body_reliability_test.cc
  DEPS trigrasp::meshes)
