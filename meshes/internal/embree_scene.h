#pragma once
// One Embree scene holding a mesh as a single float triangle geometry (shared by the ray caster
// and the benchmark that times Embree's own call on the same scene).

#include <embree3/rtcore.h>

#include <vector>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// Builds and commits a scene of `mesh` on `device` with the given flags and build quality. The
/// caller owns the scene (rtcReleaseScene).
RTCScene BuildTriangleScene(RTCDevice device, const TriangleMesh& mesh, RTCSceneFlags flags,
                            RTCBuildQuality quality);

/// A mesh as Embree reads it: float vertices (padded by one float, as Embree's vector loads need)
/// and unsigned indices, to be shared by several scenes.
struct EmbreeBuffers {
  std::vector<float> vertices;
  std::vector<unsigned> indices;
  int num_vertices = 0;
  int num_triangles = 0;
};
EmbreeBuffers MakeEmbreeBuffers(const TriangleMesh& mesh);

/// Same as above on shared buffers, which must outlive the scene.
RTCScene BuildTriangleScene(RTCDevice device, const EmbreeBuffers& buffers, RTCSceneFlags flags,
                            RTCBuildQuality quality);

}  // namespace trigrasp::meshes::internal
