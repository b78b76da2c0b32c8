#pragma once
// Private: a link hull as an FCL convex shape, for the finger-finger and finger-palm distance
// queries. FCL's constructor validates the whole topology (about 0.5 ms per Barrett link), so a
// hull builds its shape once and every copy of the model and every SelfCollisionChecker shares
// it (FCL's distance queries only read it).

#include <fcl/geometry/shape/convex.h>

#include <memory>

#include "kinematics/hand_model.h"

namespace trigrasp::kinematics::internal {

struct LinkShape {
  explicit LinkShape(const LinkHull& hull);
  fcl::Convexd convex;
};

/// The shape of a non-empty hull (its vertices and triangles).
std::shared_ptr<const LinkShape> MakeLinkShape(const LinkHull& hull);

}  // namespace trigrasp::kinematics::internal
