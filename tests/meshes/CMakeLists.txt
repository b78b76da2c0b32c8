# trigrasp::meshes tests (one binary per source file of meshes/).
foreach(name triangle_mesh mesh_analysis primitives ray_cast signed_distance object_model
        primitive_fit procedural convex_hull ply_check geometry edges)
  trigrasp_test(meshes_${name}_test SOURCES ${name}_test.cc DEPS trigrasp::meshes)
endforeach()
