#pragma once
// Procedural objects built in code: a cup with a handle and a flask.

#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

/// Cup: a closed cylindrical body (solid, no cavity) standing on z = 0, axis z, with a
/// half-torus handle on the +x side whose capped ends touch the wall.
struct CupOptions {
  double radius = 0.04;          ///< body radius (m).
  double height = 0.10;          ///< body height (m).
  double handle_radius = 0.028;  ///< distance from handle ring centre to its tube centre (m).
  double handle_tube = 0.007;    ///< handle tube radius (m).
  int resolution = 64;           ///< segments around (>= 8).
};

/// Flask (Erlenmeyer-like): cylinder base, frustum shoulder, cylindrical neck, standing on z = 0,
/// axis z; one closed surface of revolution.
struct FlaskOptions {
  double base_radius = 0.045;     ///< m.
  double base_height = 0.05;      ///< m.
  double shoulder_height = 0.07;  ///< frustum height, from base_radius to neck_radius (m).
  double neck_radius = 0.015;     ///< m.
  double neck_height = 0.04;      ///< m.
  int resolution = 64;            ///< segments around (>= 8).
};

/// @brief Closed, consistently oriented cup mesh: body and handle are two closed shells that
/// touch (tangent planes, no overlap, no self-intersection), so volume and centroid are exact.
/// @throws std::invalid_argument naming a bad field.
TriangleMesh MakeCup(const CupOptions& options = {});

/// @brief Closed, watertight surface of revolution (single shell).
/// @throws std::invalid_argument naming a bad field.
TriangleMesh MakeFlask(const FlaskOptions& options = {});

}  // namespace trigrasp::meshes
