#pragma once
// Analytic primitives: box, sphere, cylinder, cone/frustum; specs, exact rays, tessellation.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <variant>

#include "meshes/ray_cast.h"
#include "meshes/signed_distance.h"
#include "meshes/triangle_mesh.h"

namespace trigrasp::meshes {

/// Box with edge lengths `size` along the local x, y, z axes, centred at the origin.
struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};
/// Sphere centred at the origin.
struct Sphere {
  double radius = 0;
};
/// Cylinder about the local z axis, from z = -height/2 to +height/2.
struct Cylinder {
  double radius = 0;
  double height = 0;
};
/// Cone or frustum about the local z axis: radius bottom_radius at z = -height/2, top_radius at
/// z = +height/2 (either radius may be 0, not both).
struct Cone {
  double bottom_radius = 0;
  double top_radius = 0;
  double height = 0;
};

/// The closed set of primitive shapes.
using Shape = std::variant<Box, Sphere, Cylinder, Cone>;

/// A shape placed in the object frame: frame P has its origin at the geometric centre
/// (mid-height on the axis for cylinder/cone) and the shape's axis along its local z.
struct Primitive {
  Shape shape;
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
};

/// "box", "sphere", "cylinder" or "cone".
std::string PrimitiveName(const Shape& shape);

/// Range of every primitive dimension [m] (box sizes, radii, heights): 1 um to 1 km. Beyond it
/// the derived quantities over- or underflow (box:1e308,1e308,1e308 has torque_scale inf; rays
/// aimed at sphere:1e200 or cylinder:1e-200,1e-200 miss), and no hand grasps such an object.
inline constexpr double kMinPrimitiveSize = 1e-6;
inline constexpr double kMaxPrimitiveSize = 1e3;

/// True when every dimension is finite and in [kMinPrimitiveSize, kMaxPrimitiveSize] (cone radii
/// may also be 0, not both). On false, `*error` (if not null) names the bad field, e.g.
/// "cylinder height must be between 1e-06 and 1000 m (got 0)".
bool IsValidShape(const Shape& shape, std::string* error);

/// @brief Parses a contract §4 spec: `box:sx,sy,sz`, `sphere:r`, `cylinder:r,h`,
/// `cone:rb,rt,h` (metres; whitespace around numbers allowed). The pose is the identity.
/// @throws std::invalid_argument naming the problem, e.g. "primitive spec 'box:0.06,abc':
///   'abc' is not a number (box needs 3 numbers: sx,sy,sz)".
Primitive ParsePrimitiveSpec(const std::string& spec);

/// True when `text` starts with `box:`, `sphere:`, `cylinder:` or `cone:` (it may still be
/// malformed).
bool LooksLikePrimitiveSpec(const std::string& text);

/// Spec string that ParsePrimitiveSpec reads back to the same shape (pose not included).
std::string PrimitiveSpec(const Shape& shape);

/// Enclosed volume (m^3).
double Volume(const Shape& shape);
/// Surface area (m^2).
double SurfaceArea(const Shape& shape);
/// Largest distance from the geometric centre (frame P origin) to a point of the shape.
double Circumradius(const Shape& shape);
/// Exact axis-aligned bounds of the placed primitive in frame O.
Eigen::AlignedBox3d PrimitiveBounds(const Primitive& primitive);

/// @brief Closed triangle mesh of the primitive in frame O, vertices on the exact surface.
/// @param[in] resolution segments around round shapes (>= 8); the sphere uses resolution
///   longitudes and resolution/2 latitude bands. Boxes get 2 triangles per face.
/// @throws std::invalid_argument for an invalid shape or resolution < 8.
TriangleMesh Tessellate(const Primitive& primitive, int resolution = 64);

/// @brief Exact first intersection of origin + t dir/|dir|, 0 <= t <= t_max, with the surface
/// (rays starting inside hit the surface from inside). Normals are the exact outward normals;
/// `triangle` = -1. std::nullopt on a miss or zero direction.
std::optional<RayHit> IntersectRay(const Primitive& primitive, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction,
                                   double t_max = std::numeric_limits<double>::infinity());

/// @brief Exact signed distance (negative inside), gradient and closest point to the surface.
/// Box, sphere and cylinder in closed form; cone by the exact 2-D (r, z) profile distance.
SignedDistanceResult PrimitiveSignedDistance(const Primitive& primitive,
                                             const Eigen::Vector3d& p_OQ);

}  // namespace trigrasp::meshes
