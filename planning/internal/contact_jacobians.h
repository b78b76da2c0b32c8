#pragma once
// First derivatives of a preform's contacts with respect to θ: the contact point (the ray hit
// held on its triangle's plane, taxonomy::Preform::ContactPointJacobians) and the smooth inward
// normal (exactly: on a mesh the normalised barycentric interpolation of the hit triangle's
// corner normals, on an analytic primitive the surface's curvature).

#include <Eigen/Core>
#include <array>

#include "meshes/object_model.h"
#include "meshes/ray_cast.h"
#include "taxonomy/preform.h"

namespace trigrasp::planning::internal {

/// dp/dθ and dn/dθ of every contact of one preform evaluation (3 x num_params each).
struct PreformContactJacobians {
  std::array<taxonomy::PreformJacobian, taxonomy::kMaxPreformContacts> dp_dtheta;
  std::array<taxonomy::PreformJacobian, taxonomy::kMaxPreformContacts> dn_dtheta;
};

/// @brief d n / d p (3 x 3) of the contract's inward contact normal n = -smooth_normal at a ray
/// hit, for displacements of the hit point within the surface (the tangent plane of an analytic
/// primitive, the hit triangle's plane on a mesh). Mesh: n_out = m / |m| with m = (1 - u - v) N0
/// + u N1 + v N2 (corner normals), so dn_out = (I - n_out n_outᵀ) / |m| (N1 - N0, N2 - N0) d(u, v)
/// and d(u, v) from dp by the triangle's edge Gram matrix. Primitives: zero on planar faces and
/// caps, (I - n nᵀ)/R on a sphere, the azimuthal curvature on cylinder and cone sides.
Eigen::Matrix3d InwardNormalJacobian(const meshes::ObjectModel& object, const meshes::RayHit& hit);

/// Fills dp/dθ and dn/dθ of `contacts` (ComputeContacts at `theta`, status kOk). No allocation.
void ComputePreformContactJacobians(const meshes::ObjectModel& object,
                                    const taxonomy::Preform& preform,
                                    const taxonomy::PreformVector& theta,
                                    const taxonomy::PreformContacts& contacts,
                                    PreformContactJacobians* out);

}  // namespace trigrasp::planning::internal
