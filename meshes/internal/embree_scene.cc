#include "meshes/internal/embree_scene.h"

namespace trigrasp::meshes::internal {

namespace {

// Commits `geom` into a new scene with the given flags and build quality.
RTCScene CommitScene(RTCDevice device, RTCGeometry geom, RTCSceneFlags flags,
                     RTCBuildQuality quality) {
  rtcCommitGeometry(geom);
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, flags);
  rtcSetSceneBuildQuality(scene, quality);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  return scene;
}

}  // namespace

RTCScene BuildTriangleScene(RTCDevice device, const TriangleMesh& mesh, RTCSceneFlags flags,
                            RTCBuildQuality quality) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.num_vertices()));
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(mesh.vertices(k, i));
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.num_triangles()));
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    for (int k = 0; k < 3; ++k) idx[3 * t + k] = static_cast<unsigned>(mesh.triangles(k, t));
  }
  return CommitScene(device, geom, flags, quality);
}

EmbreeBuffers MakeEmbreeBuffers(const TriangleMesh& mesh) {
  EmbreeBuffers b;
  b.num_vertices = mesh.num_vertices();
  b.num_triangles = mesh.num_triangles();
  b.vertices.resize(3 * static_cast<size_t>(b.num_vertices) + 1, 0.0f);
  for (int i = 0; i < b.num_vertices; ++i) {
    for (int k = 0; k < 3; ++k) b.vertices[3 * i + k] = static_cast<float>(mesh.vertices(k, i));
  }
  b.indices.resize(3 * static_cast<size_t>(b.num_triangles));
  for (int t = 0; t < b.num_triangles; ++t) {
    for (int k = 0; k < 3; ++k) b.indices[3 * t + k] = static_cast<unsigned>(mesh.triangles(k, t));
  }
  return b;
}

RTCScene BuildTriangleScene(RTCDevice device, const EmbreeBuffers& buffers, RTCSceneFlags flags,
                            RTCBuildQuality quality) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                             buffers.vertices.data(), 0, 3 * sizeof(float),
                             static_cast<size_t>(buffers.num_vertices));
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                             buffers.indices.data(), 0, 3 * sizeof(unsigned),
                             static_cast<size_t>(buffers.num_triangles));
  return CommitScene(device, geom, flags, quality);
}

}  // namespace trigrasp::meshes::internal
