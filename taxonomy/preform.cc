#include "taxonomy/preform.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

namespace trigrasp::taxonomy {
namespace {

using Eigen::Vector3d;
using kinematics::PadId;

constexpr double kPi = 3.14159265358979323846;

int ShapeIndex(const meshes::Shape& shape) { return static_cast<int>(shape.index()); }

// Unit coordinate axis k (0, 1, 2) times sign.
Vector3d Axis(int k, double sign = 1.0) {
  Vector3d e = Vector3d::Zero();
  e[k] = sign;
  return e;
}

// Index of the coordinate axis a (signed) unit axis vector points along.
int AxisIndex(const Vector3d& v) {
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return k;
}

Vector3d Radial(double angle) { return Vector3d(std::cos(angle), std::sin(angle), 0.0); }

PreformParameter Param(std::string name, std::string unit, double lower, double upper,
                       double central, std::string description) {
  PreformParameter p;
  p.name = std::move(name);
  p.unit = std::move(unit);
  p.lower = lower;
  p.upper = std::max(lower, upper);
  p.central = std::clamp(central, p.lower, p.upper);
  p.description = std::move(description);
  return p;
}

// Radius of a cylinder or cone at height z (frame P), clamped to the shape's ends.
double RadiusAt(const meshes::Shape& shape, double z) {
  if (const auto* c = std::get_if<meshes::Cylinder>(&shape)) return c->radius;
  const auto& k = std::get<meshes::Cone>(shape);
  const double s = std::clamp(z / k.height + 0.5, 0.0, 1.0);
  return k.bottom_radius + (k.top_radius - k.bottom_radius) * s;
}

double HeightOf(const meshes::Shape& shape) {
  if (const auto* c = std::get_if<meshes::Cylinder>(&shape)) return c->height;
  return std::get<meshes::Cone>(shape).height;
}

// The spherical preforms' spread: the angle of F1 and F2 from the direction opposite the thumb,
// 45-75 degrees (even 120 degree distribution at 60) within what the pair's spread joints reach
// (+-0.1 rad); for a pair without spread joints, +-0.25 rad around the angle its tip separation
// spans on a circle of radius `radius` when its tips are that far from the grasp's centre.
PreformParameter SphericalSpread(const HandLayout& hand, double radius) {
  constexpr double kMargin = 0.1;
  double lo = kPi / 4, hi = 5 * kPi / 12, central = kPi / 3;
  if (hand.pair_spreads) {
    const double a = std::max(lo, hand.spread_angle_lower - kMargin);
    const double b = std::min(hi, hand.spread_angle_upper + kMargin);
    if (a <= b) {
      lo = a, hi = b;
    } else {  // the reachable range lies outside 45-75 degrees
      lo = std::max(0.05, hand.spread_angle_lower - kMargin);
      hi = std::min(1.4, hand.spread_angle_upper + kMargin);
    }
  } else {
    // The pair's separation when its tips are `radius` from the grasp's centre (linear
    // interpolation in the closing sweep, clamped at its ends).
    const auto& r = hand.spherical_radius;
    const auto& s = hand.spherical_separation;
    const int n = HandLayout::kClosingSamples;
    double separation = radius <= r[0] ? s[0] : s[n - 1];
    for (int k = 1; k < n; ++k) {
      if (radius >= r[k - 1] && radius <= r[k] && r[k] > r[k - 1]) {
        separation = s[k - 1] + (s[k] - s[k - 1]) * (radius - r[k - 1]) / (r[k] - r[k - 1]);
      }
    }
    central = std::clamp(std::asin(std::min(1.0, separation / (2 * radius))), 0.1, 1.3);
    lo = std::max(0.05, central - 0.25);
    hi = std::min(1.4, central + 0.25);
  }
  return Param("spread", "rad", lo, hi, central,
               "angle of F1 and F2 from the direction opposite the thumb "
               "(pi/3: even 120 degree distribution)");
}

}  // namespace

std::string_view PreformStatusName(PreformStatus status) {
  switch (status) {
    case PreformStatus::kOk:
      return "ok";
    case PreformStatus::kRayMissed:
      return "ray_missed";
    case PreformStatus::kBackFacing:
      return "back_facing";
  }
  return "unknown";
}

bool PreformOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (!(ray_margin_fraction > 0 && ray_margin_fraction <= 1)) {
    return fail("ray_margin_fraction must be in (0, 1]");
  }
  if (!(palm_clearance >= 0 && std::isfinite(palm_clearance))) {
    return fail("palm_clearance must be finite and >= 0");
  }
  return true;
}

int Preform::NumVariants(GraspType type, const meshes::Shape& shape) {
  if (!IsAllowed(type, shape)) return 0;
  const int s = ShapeIndex(shape);
  switch (type) {
    case GraspType::kPinch:
      return s == 0 ? 24 : 2;
    case GraspType::kThumbSupportedPinch:
      return s == 0 ? 12 : 2;
    case GraspType::kSpherical:
      return s == 1 ? 1 : 2;
    case GraspType::kPalmSupportedPinch:
      return s == 1 ? 1 : 4;
  }
  return 0;
}

Preform::Preform(GraspType type, const meshes::Primitive& virtual_primitive, int variant,
                 const HandLayout& hand, const PreformOptions& options)
    : type_(type),
      variant_(variant),
      primitive_(virtual_primitive),
      hand_(hand),
      options_(options) {
  std::string error;
  if (!meshes::IsValidShape(primitive_.shape, &error)) {
    throw std::invalid_argument("preform primitive: " + error);
  }
  if (!options_.IsValid(&error)) throw std::invalid_argument("preform options: " + error);
  if (!(hand_.finger_separation >= 0 && hand_.max_depth > 0 && hand_.min_finger_separation >= 0 &&
        hand_.min_finger_separation <= hand_.finger_separation &&
        hand_.spread_angle_lower <= hand_.spread_angle_upper)) {
    throw std::invalid_argument(
        "preform hand layout: needs 0 <= min_finger_separation <= finger_separation, "
        "max_depth > 0, spread_angle_lower <= spread_angle_upper");
  }
  const int nv = NumVariants(type, primitive_.shape);
  if (nv == 0) {
    throw std::invalid_argument("grasp type " + std::string(GraspTypeName(type)) +
                                " is not allowed for a " + meshes::PrimitiveName(primitive_.shape) +
                                " (paper Table 2)");
  }
  if (variant < 0 || variant >= nv) {
    throw std::invalid_argument("preform variant " + std::to_string(variant) +
                                " out of range [0, " + std::to_string(nv) + ")");
  }
  shape_index_ = ShapeIndex(primitive_.shape);
  const double circum = meshes::Circumradius(primitive_.shape);
  margin_ = options_.ray_margin_fraction * circum;
  diameter_ = 2.0 * circum;
  f1_ = hand_.mirrored ? 1.0 : -1.0;
  const double s0 = hand_.finger_separation;        // nominal F1-F2 separation (the central value)
  const double s_lo = hand_.min_finger_separation;  // the smallest the hand makes
  const double reach = hand_.max_depth;

  num_contacts_ = 3;
  pads_ = {PadId::kF1Tip, PadId::kF2Tip, PadId::kF3Tip, PadId::kPalm};

  if (shape_index_ == 0) {
    const Vector3d h = std::get<meshes::Box>(primitive_.shape).size / 2.0;
    if (type == GraspType::kPinch) {
      const int k = variant / 8;
      const double thumb = (variant / 4) % 2 == 0 ? 1.0 : -1.0;
      const int side = variant % 4;
      const int j = side < 2 ? (k + 1) % 3 : (k + 2) % 3;
      const int l = 3 - k - j;
      n_ = Axis(k, thumb);
      u_ = Axis(j, side % 2 == 0 ? 1.0 : -1.0);
      hn_ = h[k];
      hu_ = h[j];
      hb_ = h[l];
      variant_values_ = {{"pinch_axis", k},
                         {"thumb_side", thumb},
                         {"approach_axis", j},
                         {"approach_side", side % 2 == 0 ? -1.0 : 1.0}};
      const double avail = std::min(reach, 2 * hu_);
      const double s_hi = std::max(s_lo, std::min(s0 + 0.03, 2 * hb_ - 0.004));
      const double ob = std::max(0.0, hb_ - s_lo / 2 - 0.002);
      params_ = {
          Param("depth", "m", 0.15 * avail, 0.85 * avail, 0.5 * avail,
                "distance of the contacts from the palm-side face along the approach"),
          Param("offset", "m", -ob, ob, 0.0,
                "shift of the contacts along x_G (F1->F2) from the face centre line"),
          Param("spread", "m", s_lo, s_hi, s0, "distance between the F1 and F2 finger-prints"),
      };
    } else {  // thumb-supported pinch
      const int k = variant / 4;
      const int f = variant % 4;
      const int l = f < 2 ? (k + 1) % 3 : (k + 2) % 3;
      const Vector3d m = Axis(l, f % 2 == 0 ? 1.0 : -1.0);
      const Vector3d x = Axis(k);
      const Vector3d z = x.cross(m);
      n_ = m;
      u_ = -z;
      const int j = AxisIndex(z);
      hn_ = h[k];
      hu_ = h[j];
      hb_ = h[l];
      variant_values_ = {
          {"pinch_axis", k}, {"thumb_face_axis", l}, {"thumb_face_side", f % 2 == 0 ? 1.0 : -1.0}};
      const double avail = std::min(reach, 2 * hu_);
      params_ = {
          Param("depth", "m", 0.15 * avail, 0.85 * avail, 0.5 * avail,
                "depth of the F1/F2 contacts below the palm-side face"),
          Param("thumb_depth", "m", 0.15 * avail, 0.85 * avail, 0.5 * avail,
                "depth of the thumb contact below the palm-side face"),
          Param("finger_offset", "m", -0.7 * hb_, 0.7 * hb_, 0.0,
                "position of the F1-F2 line along y_G (towards the thumb face)"),
      };
    }
  } else if (shape_index_ == 1) {
    const double R = std::get<meshes::Sphere>(primitive_.shape).radius;
    sign_ = 1;
    std::vector<PreformParameter> common = {
        Param("azimuth", "rad", -kPi, kPi, 0.0, "azimuth of the direction the palm comes from"),
        Param("elevation", "rad", -kPi / 2, kPi / 2, 0.0,
              "elevation of the direction the palm comes from"),
        Param("angle", "rad", -kPi, kPi, 0.0, "roll of the finger distribution about the approach"),
    };
    params_ = common;
    if (type == GraspType::kSpherical) {
      params_.push_back(SphericalSpread(hand_, R));
      params_.push_back(
          Param("depth", "m", 0.5 * R, 1.5 * R, R, "depth of the contacts from the top pole"));
    } else {
      num_contacts_ = 4;
      const double depth_c = 1.3 * R;
      const double rho_c = std::sqrt(std::max(1e-12, R * R - (R - depth_c) * (R - depth_c)));
      const double sigma_c = std::clamp(std::asin(std::min(1.0, s0 / (2 * rho_c))), 0.1, 1.2);
      params_.push_back(Param("spread", "rad", std::max(0.05, sigma_c - 0.25),
                              std::min(1.3, sigma_c + 0.25), sigma_c,
                              "angle of F1 and F2 from the direction opposite the thumb"));
      params_.push_back(Param("depth", "m", 1.05 * R, 1.6 * R, depth_c,
                              "depth of the finger contacts from the palm contact (top pole)"));
    }
  } else {
    const double H = HeightOf(primitive_.shape);
    const double r_mid = RadiusAt(primitive_.shape, 0.0);
    const double avail = std::min(reach, H);
    const double z_room = std::max(0.0, H / 2 - s_lo / 2 - 0.003);
    const double s_hi_axis = std::max(s_lo, std::min(s0 + 0.03, H - 0.006));
    if (type == GraspType::kPinch) {
      sign_ = variant == 0 ? 1.0 : -1.0;
      variant_values_ = {{"finger_axis_side", sign_}};
      params_ = {
          Param("angle", "rad", -kPi, kPi, 0.0, "direction of the thumb about the axis"),
          Param("height", "m", -z_room, z_room, 0.0, "height of the contacts along the axis"),
          Param("spread", "m", s_lo, s_hi_axis, s0, "distance between F1 and F2 along the axis"),
      };
    } else if (type == GraspType::kThumbSupportedPinch) {
      sign_ = variant == 0 ? 1.0 : -1.0;
      variant_values_ = {{"thumb_cap", sign_}};
      params_ = {
          Param("angle", "rad", -kPi, kPi, 0.0, "direction of the F1-F2 diameter"),
          Param("depth", "m", 0.15 * avail, 0.85 * avail, 0.5 * avail,
                "depth of the F1/F2 contacts below the thumb's cap"),
          Param("thumb_offset", "m", -0.6 * r_mid, 0.6 * r_mid, 0.0,
                "thumb position on the cap towards the palm"),
      };
    } else if (type == GraspType::kSpherical) {
      sign_ = variant == 0 ? 1.0 : -1.0;
      variant_values_ = {{"approach_end", sign_}};
      params_ = {
          Param("angle", "rad", -kPi, kPi, 0.0, "roll of the finger distribution about the axis"),
          SphericalSpread(hand_, r_mid),
          Param("depth", "m", 0.15 * avail, 0.85 * avail, 0.5 * avail,
                "depth of the contacts from the end the hand comes from"),
      };
    } else {  // palm-supported pinch
      num_contacts_ = 4;
      caps_ = variant >= 2;
      sign_ = variant % 2 == 0 ? 1.0 : -1.0;
      if (!caps_) {
        variant_values_ = {{"caps", 0}, {"finger_axis_side", sign_}};
        params_ = {
            Param("angle", "rad", -kPi, kPi, 0.0, "direction of the palm contact about the axis"),
            Param("height", "m", -z_room, z_room, 0.0, "height of the contacts along the axis"),
            Param("wrap", "rad", 1.75, 2.6, 2.1,
                  "angle about the axis from the palm contact to the fingertips"),
            Param("spread", "m", s_lo, std::max(s_lo, std::min(s0 + 0.02, H - 0.006)), s0,
                  "distance between F1 and F2 along the axis"),
        };
      } else {
        // Thumb on the cap whose outward normal is y_G = -sign_ z (variant 2: bottom cap).
        variant_values_ = {{"caps", 1}, {"thumb_cap", -sign_}};
        const double r3 = RadiusAt(primitive_.shape, -sign_ * H / 2);
        const double r12 = RadiusAt(primitive_.shape, sign_ * H / 2);
        params_ = {
            Param("angle", "rad", -kPi, kPi, 0.0, "direction of the palm contact about the axis"),
            Param("palm_height", "m", -0.3 * H, 0.3 * H, 0.0, "height of the palm contact"),
            Param("finger_offset", "m", -0.6 * r12, 0.6 * r12, 0.0,
                  "radial position of the F1/F2 contacts on their cap towards the palm"),
            Param("thumb_offset", "m", -0.6 * r3, 0.6 * r3, 0.0,
                  "radial position of the thumb contact on its cap towards the palm"),
            Param("spread", "m", s_lo, std::max(s_lo, std::min(s0 + 0.02, 2 * r12 - 0.004)), s0,
                  "distance between F1 and F2 on their cap"),
        };
      }
    }
  }
}

PreformVector Preform::lower() const {
  PreformVector v(num_params());
  for (int i = 0; i < num_params(); ++i) v[i] = params_[i].lower;
  return v;
}
PreformVector Preform::upper() const {
  PreformVector v(num_params());
  for (int i = 0; i < num_params(); ++i) v[i] = params_[i].upper;
  return v;
}
PreformVector Preform::central() const {
  PreformVector v(num_params());
  for (int i = 0; i < num_params(); ++i) v[i] = params_[i].central;
  return v;
}
PreformVector Preform::Clamp(const PreformVector& theta) const {
  PreformVector v = theta;
  for (int i = 0; i < num_params() && i < v.size(); ++i) {
    v[i] = std::clamp(v[i], params_[i].lower, params_[i].upper);
  }
  return v;
}

std::vector<std::pair<std::string, double>> Preform::Describe(const PreformVector& theta) const {
  std::vector<std::pair<std::string, double>> out = variant_values_;
  for (int i = 0; i < num_params() && i < theta.size(); ++i) {
    out.emplace_back(params_[i].name, theta[i]);
  }
  return out;
}

void Preform::RaysInP(const PreformVector& t, PreformRays* out) const {
  // Rays are first written in frame P: p_OS = finger-print, direction = unit inward direction.
  auto set = [&](int i, PadId pad, const Vector3d& p, const Vector3d& d) {
    FingerRay& r = out->rays[i];
    r.pad = pad;
    r.p_OS = p;
    r.direction = d.normalized();
  };
  const double clear = options_.palm_clearance;
  Vector3d x, y, z;  // grasp frame in P
  const double f1 = f1_;

  if (shape_index_ == 0) {
    if (type_ == GraspType::kPinch) {
      const double depth = t[0], offset = t[1], spread = t[2];
      y = n_;
      z = -u_;
      x = y.cross(z);
      const Vector3d c = u_ * (hu_ - depth) + x * offset;
      set(0, PadId::kF1Tip, c - n_ * hn_ + f1 * x * spread / 2, n_);
      set(1, PadId::kF2Tip, c - n_ * hn_ - f1 * x * spread / 2, n_);
      set(2, PadId::kF3Tip, c + n_ * hn_, -n_);
      out->p_O_palm = u_ * (hu_ + clear) + x * offset;
    } else {
      const double depth = t[0], thumb_depth = t[1], finger_offset = t[2];
      y = n_;
      z = -u_;
      x = y.cross(z);
      const Vector3d c12 = u_ * (hu_ - depth) + n_ * finger_offset;
      set(0, PadId::kF1Tip, c12 + f1 * x * hn_, -f1 * x);
      set(1, PadId::kF2Tip, c12 - f1 * x * hn_, f1 * x);
      set(2, PadId::kF3Tip, u_ * (hu_ - thumb_depth) + n_ * hb_, -n_);
      out->p_O_palm = u_ * (hu_ + clear);
    }
  } else if (shape_index_ == 1) {
    const double R = std::get<meshes::Sphere>(primitive_.shape).radius;
    const double az = t[0], el = t[1], roll = t[2], sigma = t[3], depth = t[4];
    const Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const Vector3d e1(-std::sin(az), std::cos(az), 0.0);
    const Vector3d e2 = u.cross(e1);
    z = -u;
    x = std::cos(roll) * e1 + std::sin(roll) * e2;
    y = z.cross(x);
    const double zeta = R - depth;
    const double rho = std::sqrt(std::max(0.0, R * R - zeta * zeta));
    auto finger = [&](int i, PadId pad, double alpha) {
      const Vector3d w = std::cos(alpha) * x + std::sin(alpha) * y;
      const Vector3d p = u * zeta + rho * w;
      set(i, pad, p, -p);
    };
    const double down = 1.5 * kPi;  // opposite the thumb in the (x_G, y_G) plane
    // F1 sits on the F1 side (f1 * x_G): cos(down + a) = sin(a), so a = f1 * sigma.
    finger(0, PadId::kF1Tip, down + f1 * sigma);
    finger(1, PadId::kF2Tip, down - f1 * sigma);
    finger(2, PadId::kF3Tip, 0.5 * kPi);
    if (type_ == GraspType::kPalmSupportedPinch) {
      set(3, PadId::kPalm, u * R, -u);
      out->p_O_palm = u * R;
    } else {
      out->p_O_palm = u * (R + clear);
    }
  } else {
    const meshes::Shape& shape = primitive_.shape;
    const double H = HeightOf(shape);
    const Vector3d ez = Vector3d::UnitZ();
    if (type_ == GraspType::kPinch) {
      const double angle = t[0], height = t[1], spread = t[2];
      y = Radial(angle);
      x = sign_ * ez;
      z = x.cross(y);
      const double r = RadiusAt(shape, height);
      set(2, PadId::kF3Tip, r * y + height * ez, -y);
      const double z1 = height + f1 * sign_ * spread / 2, z2 = height - f1 * sign_ * spread / 2;
      set(0, PadId::kF1Tip, -RadiusAt(shape, z1) * y + z1 * ez, y);
      set(1, PadId::kF2Tip, -RadiusAt(shape, z2) * y + z2 * ez, y);
      out->p_O_palm = height * ez - z * (r + clear);
    } else if (type_ == GraspType::kThumbSupportedPinch) {
      const double angle = t[0], depth = t[1], thumb_offset = t[2];
      const Vector3d m = sign_ * ez;
      x = Radial(angle);
      y = m;
      z = x.cross(y);
      const Vector3d u = -z;
      const double zf = sign_ * (H / 2 - depth);
      const double rf = RadiusAt(shape, zf);
      set(0, PadId::kF1Tip, f1 * rf * x + zf * ez, -f1 * x);
      set(1, PadId::kF2Tip, -f1 * rf * x + zf * ez, f1 * x);
      set(2, PadId::kF3Tip, m * H / 2 + u * thumb_offset, -m);
      out->p_O_palm = zf * ez + u * (rf + clear);
    } else if (type_ == GraspType::kSpherical) {
      const double roll = t[0], sigma = t[1], depth = t[2];
      const Vector3d u = sign_ * ez;
      z = -u;
      x = Vector3d(std::cos(roll), std::sin(roll), 0.0);
      y = z.cross(x);
      const double zc = sign_ * (H / 2 - depth);
      const double rc = RadiusAt(shape, zc);
      auto finger = [&](int i, PadId pad, double alpha) {
        const Vector3d w = std::cos(alpha) * x + std::sin(alpha) * y;
        set(i, pad, zc * ez + rc * w, -w);
      };
      const double down = 1.5 * kPi;
      finger(0, PadId::kF1Tip, down + f1 * sigma);
      finger(1, PadId::kF2Tip, down - f1 * sigma);
      finger(2, PadId::kF3Tip, 0.5 * kPi);
      out->p_O_palm = u * (H / 2 + clear);
    } else if (!caps_) {  // palm-supported pinch, wrap
      const double angle = t[0], height = t[1], wrap = t[2], spread = t[3];
      const Vector3d u = Radial(angle);
      z = -u;
      x = sign_ * ez;
      y = z.cross(x);
      const double rp = RadiusAt(shape, height);
      set(3, PadId::kPalm, rp * u + height * ez, -u);
      const Vector3d w3 = std::cos(wrap) * u + std::sin(wrap) * y;
      const Vector3d w12 = std::cos(wrap) * u - std::sin(wrap) * y;
      set(2, PadId::kF3Tip, rp * w3 + height * ez, -w3);
      const double z1 = height + f1 * sign_ * spread / 2, z2 = height - f1 * sign_ * spread / 2;
      set(0, PadId::kF1Tip, RadiusAt(shape, z1) * w12 + z1 * ez, -w12);
      set(1, PadId::kF2Tip, RadiusAt(shape, z2) * w12 + z2 * ez, -w12);
      out->p_O_palm = rp * u + height * ez;
    } else {  // palm-supported pinch, caps
      const double angle = t[0], palm_height = t[1], finger_offset = t[2], thumb_offset = t[3],
                   spread = t[4];
      const Vector3d u = Radial(angle);
      const Vector3d m = -sign_ * ez;  // outward normal of the thumb's cap
      z = -u;
      y = m;
      x = y.cross(z);
      const double rp = RadiusAt(shape, palm_height);
      set(3, PadId::kPalm, rp * u + palm_height * ez, -u);
      set(2, PadId::kF3Tip, m * H / 2 + u * thumb_offset, -m);
      const Vector3d c12 = -m * H / 2 + u * finger_offset;
      set(0, PadId::kF1Tip, c12 + f1 * x * spread / 2, m);
      set(1, PadId::kF2Tip, c12 - f1 * x * spread / 2, m);
      out->p_O_palm = rp * u + palm_height * ez;
    }
  }
  // Without a palm contact the palm keeps at least the hand's fingertip height (at the type's
  // preshape) behind the finger-prints' centroid, so the seed fits a hand shaped like it.
  const double height = hand_.tip_height[static_cast<int>(type_)];
  if (num_contacts_ == 3 && height > 0) {
    const Vector3d c = (out->rays[0].p_OS + out->rays[1].p_OS + out->rays[2].p_OS) / 3;
    const double behind = z.dot(c - out->p_O_palm);
    if (behind < height) out->p_O_palm -= z * (height - behind);
  }
  out->R_OG.col(0) = x;
  out->R_OG.col(1) = y;
  out->R_OG.col(2) = z;
}

void Preform::ComputeRays(const PreformVector& theta, PreformRays* rays) const {
  if (theta.size() != num_params()) {
    throw std::invalid_argument("preform theta: size " + std::to_string(theta.size()) +
                                ", expected " + std::to_string(num_params()));
  }
  rays->count = num_contacts_;
  RaysInP(theta, rays);
  // Frame P -> O; origins moved outward by the margin.
  const Eigen::Matrix3d R = primitive_.X_OP.linear();
  for (int i = 0; i < rays->count; ++i) {
    FingerRay& r = rays->rays[i];
    r.pad = pads_[i];
    r.direction = R * r.direction;
    r.p_OS = primitive_.X_OP * r.p_OS;
    r.origin = r.p_OS - margin_ * r.direction;
    r.t_max = margin_ + diameter_;
  }
  rays->R_OG = R * rays->R_OG;
  rays->p_O_palm = primitive_.X_OP * rays->p_O_palm;
}

PreformStatus Preform::ComputeContacts(const meshes::ObjectModel& object,
                                       const PreformVector& theta,
                                       PreformContacts* contacts) const {
  ComputeRays(theta, &contacts->rays);
  contacts->count = contacts->rays.count;
  contacts->status = PreformStatus::kOk;
  contacts->failed_ray = -1;
  for (int i = 0; i < contacts->count; ++i) {
    PreformContact& c = contacts->contacts[i];
    c.ray = contacts->rays.rays[i];
    std::optional<meshes::RayHit> hit = object.CastRay(c.ray.origin, c.ray.direction, c.ray.t_max);
    if (!hit) {
      c.hit = meshes::RayHit{};
      c.contact.p_OC = c.ray.p_OS;
      c.contact.nhat_OC = c.ray.direction;
      if (contacts->status == PreformStatus::kOk) {
        contacts->status = PreformStatus::kRayMissed;
        contacts->failed_ray = i;
      }
      continue;
    }
    c.hit = *hit;
    c.contact.p_OC = hit->p_OH;
    c.contact.nhat_OC = -hit->smooth_normal.normalized();
    if (hit->smooth_normal.dot(c.ray.direction) >= 0 && contacts->status == PreformStatus::kOk) {
      contacts->status = PreformStatus::kBackFacing;
      contacts->failed_ray = i;
    }
  }
  return contacts->status;
}

void Preform::ContactPointJacobians(
    const PreformVector& theta, const PreformContacts& contacts,
    std::array<PreformJacobian, kMaxPreformContacts>* dp_dtheta) const {
  const int k = num_params();
  for (int i = 0; i < contacts.count; ++i) (*dp_dtheta)[i].setZero(3, k);
  PreformRays plus, minus;
  for (int j = 0; j < k; ++j) {
    const double range = params_[j].upper - params_[j].lower;
    const double h = 1e-7 * std::max(range, 1e-3);
    PreformVector tp = theta, tm = theta;
    tp[j] += h;
    tm[j] -= h;
    ComputeRays(tp, &plus);
    ComputeRays(tm, &minus);
    for (int i = 0; i < contacts.count; ++i) {
      const PreformContact& c = contacts.contacts[i];
      const Vector3d d_origin = (plus.rays[i].origin - minus.rays[i].origin) / (2 * h);
      const Vector3d d_dir = (plus.rays[i].direction - minus.rays[i].direction) / (2 * h);
      const Vector3d& n = c.hit.face_normal;
      const Vector3d& d = c.ray.direction;
      const Vector3d v = d_origin + c.hit.t * d_dir;
      const double nd = n.dot(d);
      (*dp_dtheta)[i].col(j) = std::abs(nd) > 1e-12 ? Vector3d(v - d * (n.dot(v) / nd)) : v;
    }
  }
}

Eigen::Isometry3d Preform::SeedWristPose(const PreformContacts& contacts,
                                         const std::array<Eigen::Vector3d, 5>& p_H_nominal,
                                         int num_nominal) {
  // Source points: nominal pads in H (rays order, then the palm pad); targets: contact points
  // (finger-prints where a ray missed) and the palm target.
  std::array<Vector3d, 5> src, dst;
  int n = 0;
  for (int i = 0; i < contacts.count && n < num_nominal - 1; ++i, ++n) {
    src[n] = p_H_nominal[n];
    dst[n] = contacts.contacts[i].contact.p_OC;
  }
  src[n] = p_H_nominal[num_nominal - 1];
  dst[n] = contacts.rays.p_O_palm;
  ++n;
  Vector3d cs = Vector3d::Zero(), cd = Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    cs += src[i];
    cd += dst[i];
  }
  cs /= n;
  cd /= n;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) M += (src[i] - cs) * (dst[i] - cd).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = cd - R * cs;
  return X;
}

std::vector<Preform> MakePreforms(const meshes::Primitive& primitive,
                                  const std::vector<GraspType>& types, const HandLayout& hand,
                                  const PreformOptions& options) {
  const std::vector<GraspType> list = types.empty() ? AllowedGraspTypes(primitive.shape) : types;
  std::vector<Preform> out;
  for (GraspType type : list) {
    const int nv = Preform::NumVariants(type, primitive.shape);
    if (nv == 0) {
      throw std::invalid_argument("grasp type " + std::string(GraspTypeName(type)) +
                                  " is not allowed for a " +
                                  meshes::PrimitiveName(primitive.shape) + " (paper Table 2)");
    }
    for (int v = 0; v < nv; ++v) out.emplace_back(type, primitive, v, hand, options);
  }
  return out;
}

}  // namespace trigrasp::taxonomy
