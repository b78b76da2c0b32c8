# trigrasp::meshes — objects: loading, primitives, convex hulls, ray casting, signed distance, fitting.
trigrasp_library(meshes
  SOURCES
    triangle_mesh.cc
    mesh_io.cc
    data_directory.cc
    mesh_analysis.cc
    primitives.cc
    ray_cast.cc
    signed_distance.cc
    object_model.cc
    procedural.cc
    convex_hull.cc
    primitive_fit.cc
    internal/edges.cc
    internal/embree_scene.cc
    internal/geometry.cc
    internal/nearest_triangle.cc
    internal/normals.cc
    internal/ply_check.cc
    internal/revolution.cc
  DEPS
    Eigen3::Eigen
  PRIVATE_DEPS
    trigrasp::math
    assimp::assimp
    embree
    Qhull::qhullcpp
    Qhull::qhull_r
    Threads::Threads
    ${CMAKE_DL_LIBS}
)
# The installed data folder, the last place DataDirectory() looks (meshes/data_directory.h).
target_compile_definitions(trigrasp_meshes PRIVATE
  TRIGRASP_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/trigrasp")
