#include "meshes/primitives.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "meshes/internal/revolution.h"

namespace trigrasp::meshes {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// Axial profile of a cylinder/cone: radius at z in [-h/2, h/2].
struct Profile {
  double rb, rt, h;
};

Profile ProfileOf(const Shape& shape) {
  if (const auto* c = std::get_if<Cylinder>(&shape)) return {c->radius, c->radius, c->height};
  const auto& k = std::get<Cone>(shape);
  return {k.bottom_radius, k.top_radius, k.height};
}

}  // namespace

std::string PrimitiveName(const Shape& shape) {
  return std::visit(Overloaded{[](const Box&) { return std::string("box"); },
                               [](const Sphere&) { return std::string("sphere"); },
                               [](const Cylinder&) { return std::string("cylinder"); },
                               [](const Cone&) { return std::string("cone"); }},
                    shape);
}

bool IsValidShape(const Shape& shape, std::string* error) {
  std::string e;
  // "<field> must be between 1e-06 and 1000 m (got <v>)"; `zero_ok` for cone radii.
  auto check = [&](const std::string& field, double v, bool zero_ok = false) {
    if (!e.empty() || (zero_ok && v == 0)) return;
    if (std::isfinite(v) && v >= kMinPrimitiveSize && v <= kMaxPrimitiveSize) return;
    std::ostringstream os;
    os << field << " must be " << (zero_ok ? "0 or " : "") << "between " << kMinPrimitiveSize
       << " and " << kMaxPrimitiveSize << " m (got " << v << ")";
    e = os.str();
  };
  std::visit(Overloaded{[&](const Box& b) {
                          check("box size x", b.size.x());
                          check("box size y", b.size.y());
                          check("box size z", b.size.z());
                        },
                        [&](const Sphere& s) { check("sphere radius", s.radius); },
                        [&](const Cylinder& c) {
                          check("cylinder radius", c.radius);
                          check("cylinder height", c.height);
                        },
                        [&](const Cone& c) {
                          check("cone bottom_radius", c.bottom_radius, true);
                          check("cone top_radius", c.top_radius, true);
                          if (e.empty() && c.bottom_radius == 0 && c.top_radius == 0)
                            e = "cone bottom_radius and top_radius cannot both be 0";
                          check("cone height", c.height);
                        }},
             shape);
  if (error != nullptr) *error = e;
  return e.empty();
}

bool LooksLikePrimitiveSpec(const std::string& text) {
  for (const char* p : {"box:", "sphere:", "cylinder:", "cone:"}) {
    if (text.rfind(p, 0) == 0) return true;
  }
  return false;
}

Primitive ParsePrimitiveSpec(const std::string& spec) {
  const std::string where = "primitive spec '" + spec + "'";
  const size_t colon = spec.find(':');
  if (colon == std::string::npos) {
    throw std::invalid_argument(where + ": expected NAME:NUMBERS, e.g. box:0.06,0.04,0.2");
  }
  const std::string name = spec.substr(0, colon);
  size_t expected = 0;
  std::string usage;
  if (name == "box") {
    expected = 3;
    usage = "box needs 3 numbers: sx,sy,sz";
  } else if (name == "sphere") {
    expected = 1;
    usage = "sphere needs 1 number: radius";
  } else if (name == "cylinder") {
    expected = 2;
    usage = "cylinder needs 2 numbers: radius,height";
  } else if (name == "cone") {
    expected = 3;
    usage = "cone needs 3 numbers: bottom_radius,top_radius,height";
  } else {
    throw std::invalid_argument(where + ": unknown primitive '" + name +
                                "' (box, sphere, cylinder, cone)");
  }
  std::vector<double> values;
  std::stringstream ss(spec.substr(colon + 1));
  std::string item;
  const std::string body = spec.substr(colon + 1);
  if (!Trim(body).empty()) {
    while (std::getline(ss, item, ',')) {
      const std::string token = Trim(item);
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (token.empty() || end != token.c_str() + token.size()) {
        throw std::invalid_argument(where + ": '" + token + "' is not a number (" + usage + ")");
      }
      values.push_back(v);
    }
    if (!body.empty() && body.back() == ',') {
      throw std::invalid_argument(where + ": empty number after the last ',' (" + usage + ")");
    }
  }
  if (values.size() != expected) {
    throw std::invalid_argument(where + ": got " + std::to_string(values.size()) + " numbers (" +
                                usage + ")");
  }
  Primitive p;
  if (name == "box") p.shape = Box{Eigen::Vector3d(values[0], values[1], values[2])};
  if (name == "sphere") p.shape = Sphere{values[0]};
  if (name == "cylinder") p.shape = Cylinder{values[0], values[1]};
  if (name == "cone") p.shape = Cone{values[0], values[1], values[2]};
  std::string error;
  if (!IsValidShape(p.shape, &error)) throw std::invalid_argument(where + ": " + error);
  return p;
}

std::string PrimitiveSpec(const Shape& shape) {
  std::ostringstream os;
  os.precision(17);
  std::visit(
      Overloaded{[&](const Box& b) {
                   os << "box:" << b.size.x() << ',' << b.size.y() << ',' << b.size.z();
                 },
                 [&](const Sphere& s) { os << "sphere:" << s.radius; },
                 [&](const Cylinder& c) { os << "cylinder:" << c.radius << ',' << c.height; },
                 [&](const Cone& c) {
                   os << "cone:" << c.bottom_radius << ',' << c.top_radius << ',' << c.height;
                 }},
      shape);
  return os.str();
}

double Volume(const Shape& shape) {
  return std::visit(
      Overloaded{[](const Box& b) { return b.size.prod(); },
                 [](const Sphere& s) { return 4.0 / 3.0 * M_PI * std::pow(s.radius, 3); },
                 [](const Cylinder& c) { return M_PI * c.radius * c.radius * c.height; },
                 [](const Cone& c) {
                   const double a = c.bottom_radius, b = c.top_radius;
                   return M_PI * c.height * (a * a + a * b + b * b) / 3.0;
                 }},
      shape);
}

double SurfaceArea(const Shape& shape) {
  return std::visit(
      Overloaded{[](const Box& b) {
                   return 2 * (b.size.x() * b.size.y() + b.size.y() * b.size.z() +
                               b.size.z() * b.size.x());
                 },
                 [](const Sphere& s) { return 4 * M_PI * s.radius * s.radius; },
                 [](const Cylinder& c) { return 2 * M_PI * c.radius * (c.radius + c.height); },
                 [](const Cone& c) {
                   const double a = c.bottom_radius, b = c.top_radius;
                   const double slant = std::hypot(a - b, c.height);
                   return M_PI * (a * a + b * b + (a + b) * slant);
                 }},
      shape);
}

double Circumradius(const Shape& shape) {
  return std::visit(
      Overloaded{[](const Box& b) { return 0.5 * b.size.norm(); },
                 [](const Sphere& s) { return s.radius; },
                 [](const Cylinder& c) { return std::hypot(c.radius, 0.5 * c.height); },
                 [](const Cone& c) {
                   return std::max(std::hypot(c.bottom_radius, 0.5 * c.height),
                                   std::hypot(c.top_radius, 0.5 * c.height));
                 }},
      shape);
}

Eigen::AlignedBox3d PrimitiveBounds(const Primitive& p) {
  const Eigen::Matrix3d R = p.X_OP.linear();
  const Eigen::Vector3d o = p.X_OP.translation();
  Eigen::AlignedBox3d box;
  if (const auto* b = std::get_if<Box>(&p.shape)) {
    const Eigen::Vector3d half = R.cwiseAbs() * (0.5 * b->size);
    return Eigen::AlignedBox3d(o - half, o + half);
  }
  if (const auto* s = std::get_if<Sphere>(&p.shape)) {
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(s->radius);
    return Eigen::AlignedBox3d(o - r, o + r);
  }
  // Cylinder / cone: union of the two end disks (a disk of radius r with unit normal a has
  // half-extent r sqrt(1 - a_i^2) along axis i); the lateral surface is their convex hull.
  const Profile pr = ProfileOf(p.shape);
  const Eigen::Vector3d a = R.col(2);
  const Eigen::Vector3d spread =
      (Eigen::Vector3d::Ones() - a.cwiseProduct(a)).cwiseMax(0).cwiseSqrt();
  for (int end = 0; end < 2; ++end) {
    const Eigen::Vector3d c = o + (end == 0 ? -0.5 : 0.5) * pr.h * a;
    const double r = end == 0 ? pr.rb : pr.rt;
    box.extend(c - r * spread);
    box.extend(c + r * spread);
  }
  return box;
}

TriangleMesh Tessellate(const Primitive& p, int resolution) {
  std::string error;
  if (!IsValidShape(p.shape, &error)) throw std::invalid_argument("Tessellate: " + error);
  if (resolution < 8) {
    throw std::invalid_argument("Tessellate: resolution must be >= 8, got " +
                                std::to_string(resolution));
  }
  TriangleMesh local;
  if (const auto* b = std::get_if<Box>(&p.shape)) {
    const Eigen::Vector3d h = 0.5 * b->size;
    local.vertices.resize(3, 8);
    for (int i = 0; i < 8; ++i) {
      local.vertices.col(i) = Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                                              (i & 4) ? h.z() : -h.z());
    }
    // Two triangles per face, counter-clockwise seen from outside: face (k, s) spans axes
    // u = k+1, v = k+2 (u x v = e_k); corners (-,-), (+,-), (+,+), (-,+), reversed for s < 0.
    local.triangles.resize(3, 12);
    int t = 0;
    for (int k = 0; k < 3; ++k) {
      for (int s = 0; s < 2; ++s) {
        const int u = (k + 1) % 3, v = (k + 2) % 3;
        auto corner = [&](int a, int b) { return (s << k) | (a << u) | (b << v); };
        int c[4] = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
        if (s == 0) std::swap(c[1], c[3]);
        local.triangles.col(t++) = Eigen::Vector3i(c[0], c[1], c[2]);
        local.triangles.col(t++) = Eigen::Vector3i(c[0], c[2], c[3]);
      }
    }
  } else {
    std::vector<Eigen::Vector2d> profile;
    if (const auto* s = std::get_if<Sphere>(&p.shape)) {
      const int bands = std::max(4, resolution / 2);
      for (int i = 0; i <= bands; ++i) {
        const double th = M_PI * i / bands;
        profile.emplace_back(i == 0 || i == bands ? 0.0 : s->radius * std::sin(th),
                             -s->radius * std::cos(th));
      }
    } else {
      const Profile pr = ProfileOf(p.shape);
      profile.emplace_back(0.0, -0.5 * pr.h);
      if (pr.rb > 0) profile.emplace_back(pr.rb, -0.5 * pr.h);
      if (pr.rt > 0) profile.emplace_back(pr.rt, 0.5 * pr.h);
      profile.emplace_back(0.0, 0.5 * pr.h);
    }
    local = internal::RevolveProfile(profile, resolution);
  }
  return TransformMesh(local, p.X_OP);
}

namespace {

// Ray-surface candidates in frame P: keeps the smallest t in [0, t_max].
struct Best {
  double t;
  Eigen::Vector3d n;
  bool found = false;
  void Offer(double t_new, const Eigen::Vector3d& n_new) {
    if (t_new >= 0 && t_new <= t && std::isfinite(t_new)) {
      t = t_new;
      n = n_new;
      found = true;
    }
  }
};

// Roots of a t^2 + 2 b t + c = 0 (b is half the linear coefficient).
int SolveQuadratic(double a, double b, double c, double* r0, double* r1) {
  const double scale = std::max({std::abs(a), std::abs(b), 1e-300});
  if (std::abs(a) <= 1e-14 * scale) {
    if (std::abs(b) <= 1e-300) return 0;
    *r0 = -c / (2 * b);
    return 1;
  }
  const double disc = b * b - a * c;
  if (disc < 0) return 0;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  double x0 = q / a, x1 = q != 0 ? c / q : x0;
  if (x0 > x1) std::swap(x0, x1);
  *r0 = x0;
  *r1 = x1;
  return 2;
}

}  // namespace

std::optional<RayHit> IntersectRay(const Primitive& p, const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction, double t_max) {
  const double len = direction.norm();
  if (!(len > 0) || !std::isfinite(len) || !origin.allFinite()) return std::nullopt;
  const Eigen::Vector3d d_O = direction / len;
  const Eigen::Matrix3d R = p.X_OP.linear();
  const Eigen::Vector3d o = R.transpose() * (origin - p.X_OP.translation());
  const Eigen::Vector3d d = R.transpose() * d_O;
  Best best{t_max, Eigen::Vector3d::Zero()};
  if (const auto* b = std::get_if<Box>(&p.shape)) {
    const Eigen::Vector3d h = 0.5 * b->size;
    // Each face plane, hit point inside the face rectangle.
    for (int k = 0; k < 3; ++k) {
      if (d[k] == 0) continue;
      for (double s : {-1.0, 1.0}) {
        const double t = (s * h[k] - o[k]) / d[k];
        const Eigen::Vector3d q = o + t * d;
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        if (std::abs(q[i]) <= h[i] * (1 + 1e-12) && std::abs(q[j]) <= h[j] * (1 + 1e-12)) {
          best.Offer(t, s * Eigen::Vector3d::Unit(k));
        }
      }
    }
  } else if (const auto* s = std::get_if<Sphere>(&p.shape)) {
    double t0, t1;
    const int n = SolveQuadratic(1.0, o.dot(d), o.squaredNorm() - s->radius * s->radius, &t0, &t1);
    if (n == 2) {
      best.Offer(t0, (o + t0 * d).normalized());
      best.Offer(t1, (o + t1 * d).normalized());
    }
  } else {
    const Profile pr = ProfileOf(p.shape);
    const double hh = 0.5 * pr.h;
    const double k = (pr.rt - pr.rb) / pr.h;  // dr/dz
    const double a0 = 0.5 * (pr.rb + pr.rt);  // r at z = 0
    // Side: x^2 + y^2 = (a0 + k z)^2, |z| <= h/2.
    const double ra = a0 + k * o.z();
    const double qa = d.x() * d.x() + d.y() * d.y() - k * k * d.z() * d.z();
    const double qb = o.x() * d.x() + o.y() * d.y() - k * ra * d.z();
    const double qc = o.x() * o.x() + o.y() * o.y() - ra * ra;
    double t0 = 0, t1 = 0;
    const int n = SolveQuadratic(qa, qb, qc, &t0, &t1);
    for (int i = 0; i < n; ++i) {
      const double t = i == 0 ? t0 : t1;
      const Eigen::Vector3d q = o + t * d;
      const double rz = a0 + k * q.z();
      if (std::abs(q.z()) > hh * (1 + 1e-12) || rz < 0) continue;
      Eigen::Vector3d g(q.x(), q.y(), -k * rz);
      const double glen = g.norm();
      if (glen <= 0) continue;
      best.Offer(t, g / glen);
    }
    // Caps.
    if (d.z() != 0) {
      for (double sz : {-1.0, 1.0}) {
        const double r = sz < 0 ? pr.rb : pr.rt;
        if (r <= 0) continue;
        const double t = (sz * hh - o.z()) / d.z();
        const Eigen::Vector3d q = o + t * d;
        if (q.x() * q.x() + q.y() * q.y() <= r * r * (1 + 1e-12)) {
          best.Offer(t, Eigen::Vector3d(0, 0, sz));
        }
      }
    }
  }
  if (!best.found) return std::nullopt;
  RayHit hit;
  hit.t = best.t;
  hit.p_OH = origin + best.t * d_O;
  hit.face_normal = R * best.n;
  hit.smooth_normal = hit.face_normal;
  hit.triangle = -1;
  return hit;
}

SignedDistanceResult PrimitiveSignedDistance(const Primitive& p, const Eigen::Vector3d& p_OQ) {
  const Eigen::Matrix3d R = p.X_OP.linear();
  const Eigen::Vector3d q = R.transpose() * (p_OQ - p.X_OP.translation());
  SignedDistanceResult r;
  Eigen::Vector3d closest, grad;
  double dist = 0;
  if (const auto* b = std::get_if<Box>(&p.shape)) {
    const Eigen::Vector3d h = 0.5 * b->size;
    const Eigen::Vector3d e = q.cwiseAbs() - h;  // per-axis excess
    if ((e.array() > 0).any()) {
      closest = q.cwiseMax(-h).cwiseMin(h);
      dist = (q - closest).norm();
      grad = (q - closest) / dist;
    } else {
      int k = 0;
      dist = e.maxCoeff(&k);  // <= 0
      closest = q;
      const double s = q[k] >= 0 ? 1.0 : -1.0;
      closest[k] = s * h[k];
      grad = s * Eigen::Vector3d::Unit(k);
    }
  } else if (const auto* s = std::get_if<Sphere>(&p.shape)) {
    const double n = q.norm();
    const Eigen::Vector3d u = n > 0 ? Eigen::Vector3d(q / n) : Eigen::Vector3d::UnitZ();
    dist = n - s->radius;
    closest = s->radius * u;
    grad = u;
  } else {
    // Exact distance in the (rho, z) half-plane to the profile polygon boundary: bottom cap,
    // side and top cap (the axis is not surface).
    const Profile pr = ProfileOf(p.shape);
    const double hh = 0.5 * pr.h;
    const double rho = std::hypot(q.x(), q.y());
    const Eigen::Vector2d u2 =
        rho > 0 ? Eigen::Vector2d(q.x() / rho, q.y() / rho) : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d x(rho, q.z());
    const Eigen::Vector2d v[4] = {{0, -hh}, {pr.rb, -hh}, {pr.rt, hh}, {0, hh}};
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d c2 = Eigen::Vector2d::Zero(), n2 = Eigen::Vector2d::Zero();
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d a = v[i], e = v[i + 1] - v[i];
      const double l2 = e.squaredNorm();
      if (l2 <= 0) continue;
      const double t = std::clamp((x - a).dot(e) / l2, 0.0, 1.0);
      const Eigen::Vector2d c = a + t * e;
      const double dd = (x - c).squaredNorm();
      if (dd < best) {
        best = dd;
        c2 = c;
        n2 = Eigen::Vector2d(e.y(), -e.x()).normalized();  // outward (profile is CCW in (rho,z))
      }
    }
    // Inside: |z| <= h/2 and rho <= r(z).
    const double rz = pr.rb + (pr.rt - pr.rb) * (q.z() + hh) / pr.h;
    const bool inside = std::abs(q.z()) <= hh && rho <= rz;
    const double d = std::sqrt(best);
    dist = inside ? -d : d;
    closest = Eigen::Vector3d(c2.x() * u2.x(), c2.x() * u2.y(), c2.y());
    const Eigen::Vector3d diff = q - closest;
    if (d > 1e-14) {
      grad = (inside ? -1.0 : 1.0) * diff / d;
    } else {
      grad = Eigen::Vector3d(n2.x() * u2.x(), n2.x() * u2.y(), n2.y());
    }
  }
  r.distance = dist;
  r.closest_point = p.X_OP * closest;
  r.gradient = R * grad;
  r.triangle = -1;
  return r;
}

}  // namespace trigrasp::meshes
