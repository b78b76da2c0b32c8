# trigrasp::meshes tests (one binary per source file of meshes/).
foreach(name triangle_mesh primitives ray_cast signed_distance object_model primitive_fit
        procedural collision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_test.cc)
    trigrasp_test(meshes_${name}_test SOURCES ${name}_test.cc DEPS trigrasp::meshes)
  endif()
endforeach()
