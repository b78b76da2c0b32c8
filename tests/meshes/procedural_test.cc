// Procedural cup and flask: closed meshes with known (polygonal) volumes.
#include "meshes/procedural.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "meshes/object_model.h"

namespace trigrasp::meshes {
namespace {

// Area of a regular n-gon with circumradius 1.
double Polygon(int n) { return 0.5 * n * std::sin(2 * M_PI / n); }

TEST(ProceduralTest, FlaskIsAWatertightSurfaceOfRevolution) {
  const FlaskOptions o;
  const TriangleMesh m = MakeFlask(o);
  const MeshLoadReport r = AnalyzeMesh(m);
  EXPECT_TRUE(r.watertight);
  EXPECT_EQ(r.shells, 1);
  // Polygonal frusta (similar n-gon sections): V = P h (a^2 + a b + b^2) / 3, exact.
  const double P = Polygon(o.resolution);
  auto frustum = [&](double a, double b, double h) { return P * h * (a * a + a * b + b * b) / 3; };
  const double expected = frustum(o.base_radius, o.base_radius, o.base_height) +
                          frustum(o.base_radius, o.neck_radius, o.shoulder_height) +
                          frustum(o.neck_radius, o.neck_radius, o.neck_height);
  EXPECT_NEAR(ComputeMassProperties(m, true).volume, expected, 1e-15);
  const Eigen::AlignedBox3d b = MeshBounds(m);
  EXPECT_NEAR(b.min().z(), 0, 1e-15);
  EXPECT_NEAR(b.max().z(), o.base_height + o.shoulder_height + o.neck_height, 1e-15);
}

TEST(ProceduralTest, CupIsClosedWithATouchingHandle) {
  const CupOptions o;
  const TriangleMesh m = MakeCup(o);
  const MeshLoadReport r = AnalyzeMesh(m);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.self_intersections, 0);
  EXPECT_EQ(r.shells, 2);
  const double body = Polygon(o.resolution) * o.radius * o.radius * o.height;
  // Handle: a half torus (Pappus: section area x centre-line length pi R) of polygonal section;
  // the centre line is a polyline of `along` chords, shorter than the arc by at most
  // 1 - sin(x)/x with x = pi / (2 along) (< 0.2 % for along = 32); allow 0.5 %.
  const int around = std::max(8, o.resolution / 4);
  const double handle = Polygon(around) * o.handle_tube * o.handle_tube * M_PI * o.handle_radius;
  EXPECT_NEAR(ComputeMassProperties(m, true).volume, body + handle, 0.005 * handle);
  // The handle reaches x = radius + handle_radius + handle_tube.
  EXPECT_NEAR(MeshBounds(m).max().x(), o.radius + o.handle_radius + o.handle_tube, 1e-12);
  const ObjectModel cup = LoadObject("cup");
  EXPECT_TRUE(cup.solid());
  EXPECT_GT(cup.center().x(), 0);  // the handle pulls the centroid towards +x
}

TEST(ProceduralTest, BadOptionsNameTheField) {
  CupOptions c;
  c.handle_tube = -1;
  try {
    MakeCup(c);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CupOptions.handle_tube"), std::string::npos);
  }
  FlaskOptions f;
  f.neck_radius = 0.1;
  EXPECT_THROW(MakeFlask(f), std::invalid_argument);
  f = FlaskOptions();
  f.resolution = 4;
  EXPECT_THROW(MakeFlask(f), std::invalid_argument);
}

}  // namespace
}  // namespace trigrasp::meshes
