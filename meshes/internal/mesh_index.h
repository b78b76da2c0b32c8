#pragma once
// Private: what the analysis of a mesh builds and the query structures reuse, so that a loaded
// object groups its edges and builds its triangle AABB tree once, not once per structure.

#include <memory>
#include <string>

#include "meshes/internal/edges.h"
#include "meshes/internal/geometry.h"
#include "meshes/object_model.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes::internal {

/// The edge groups (GroupEdges) and the triangle AABB tree (over TriangleBoxes) of one mesh.
/// The tree depends only on the triangles' vertex positions, so it also holds for the mesh with
/// every triangle flipped; the edge groups (slots follow the corner order) do not.
struct MeshIndex {
  EdgeGroups edges;
  AabbTree triangle_tree;
};

/// AnalyzeMesh(mesh), also keeping its edge groups and triangle tree in *index (when not null).
MeshLoadReport AnalyzeMesh(const TriangleMesh& mesh, MeshIndex* index);

/// LoadMesh(path, options, report); with `index` (and `report`), *index receives the analysis'
/// structures when they hold for the returned mesh (no degenerate triangle dropped, no scale),
/// else it is reset to null.
TriangleMesh LoadMesh(const std::string& path, const MeshLoadOptions& options,
                      MeshLoadReport* report, std::unique_ptr<MeshIndex>* index);

/// ObjectModel::FromMesh(mesh, source, report) reusing `index` (the analysis of this mesh, may be
/// null) when its ray caster and distance field are built.
ObjectModel ObjectFromAnalysedMesh(TriangleMesh mesh, std::string source, MeshLoadReport report,
                                   std::unique_ptr<MeshIndex> index);

}  // namespace trigrasp::meshes::internal
