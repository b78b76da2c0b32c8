#pragma once
// One Embree scene holding a mesh as a single float triangle geometry (shared by the ray caster
// and the benchmark that times Embree's own call on the same scene).

#include <embree3/rtcore.h>

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// Builds and commits a scene of `mesh` on `device` with the given flags and build quality. The
/// caller owns the scene (rtcReleaseScene).
RTCScene BuildTriangleScene(RTCDevice device, const TriangleMesh& mesh, RTCSceneFlags flags,
                            RTCBuildQuality quality);

}  // namespace trigrasp::meshes::internal
