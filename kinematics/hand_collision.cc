#include "kinematics/hand_collision.h"

#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "kinematics/forward_kinematics.h"
#include "kinematics/internal/link_shape.h"
#include "math/skew.h"
#include "meshes/object_model.h"
#include "meshes/signed_distance.h"

namespace trigrasp::kinematics {

namespace {

void CheckData(const HandModel& model, const HandData& data, const char* where) {
  if (data.num_dofs != model.num_dofs() ||
      static_cast<int>(data.X_HL.size()) != model.num_links()) {
    throw std::invalid_argument(std::string(where) + ": data was sized for another hand");
  }
}

void CheckOptions(const HandObjectOptions& options, const char* where) {
  if (!(options.exact_band_m >= 0) || !(options.relative_tolerance >= 0)) {
    throw std::invalid_argument(std::string(where) +
                                ": exact_band_m and relative_tolerance must be >= 0");
  }
}

/// The object's mesh vertices inside the hull (see MeshDistanceField::DeepestVertexInside): the
/// hull samples alone miss a thin feature, e.g. a bowl's rim, that enters between them.
void VertexPenetration(const LinkHull& hull, const Eigen::Isometry3d& X_OL,
                       const meshes::MeshDistanceField& field, double min_depth, LinkDistance* d) {
  Eigen::AlignedBox3d bounds_O;
  for (Eigen::Index v = 0; v < hull.vertices.cols(); ++v) {
    bounds_O.extend(X_OL * hull.vertices.col(v));
  }
  const Eigen::Isometry3d X_LO = X_OL.inverse();
  const meshes::MeshDistanceField::VertexPenetration pen =
      field.DeepestVertexInside(hull.planes, X_LO, bounds_O, std::max(min_depth, -d->distance));
  if (pen.vertex < 0) return;
  const Eigen::Vector3d n_O = X_OL.linear() * hull.planes.col(pen.plane).head<3>();
  d->distance = -pen.depth;
  d->p_other = pen.p_O;
  d->p_link = d->p_other + pen.depth * n_O;  // the nearest hull face, behind which the vertex is
  d->p_L = X_LO * d->p_link;
  d->direction = -n_O;  // moving that face inwards (against n) pushes it off the vertex
}

// The object's distance queries: sd(p, band) is exact where |d| < band (see HandObjectOptions);
// sd.Below(p, bound, &r) sets r to the exact value when d < bound, else returns false.
struct ObjectQueries {
  const meshes::ObjectModel& object;
  double relative_tolerance;
  meshes::SignedDistanceResult operator()(const Eigen::Vector3d& p, double band) const {
    return object.SignedDistance(p, band, relative_tolerance);
  }
  bool Below(const Eigen::Vector3d& p, double bound, meshes::SignedDistanceResult* r) const {
    return object.SignedDistanceBelow(p, bound, r);
  }
};

// A bare distance field: every query exact.
struct FieldQueries {
  const meshes::MeshDistanceField& field;
  meshes::SignedDistanceResult operator()(const Eigen::Vector3d& p, double) const {
    return field.SignedDistance(p);
  }
  bool Below(const Eigen::Vector3d& p, double bound, meshes::SignedDistanceResult* r) const {
    *r = field.SignedDistance(p);
    return r->distance < bound;
  }
};

/// Min over one link's hull samples of the object's signed distance, and the vertex
/// penetration above (see header); sd is ObjectQueries or FieldQueries.
template <typename SignedDistanceFn>
LinkDistance LinkDistanceImpl(const HandModel& model, const HandData& data,
                              const Eigen::Isometry3d& X_OH, const SignedDistanceFn& sd,
                              const meshes::MeshDistanceField& field,
                              const HandObjectOptions& options, int i,
                              GroupBounds* cache = nullptr) {
  const LinkHull& hull = model.link(i).hull;
  const Eigen::Isometry3d X_OL = X_OH * data.X_HL[i];
  LinkDistance d;
  d.link = i;
  // Bounding-sphere test: sd(centre) - radius is a lower bound of the link's distance.
  const Eigen::Vector3d c_O = X_OL * hull.center;
  // Bounds need no exact band: their lower bound prunes as well as the exact value, up to the
  // tolerance, and an exact query as far as a link's radius is what made fine meshes slow.
  constexpr double sphere_band = 0;
  const meshes::SignedDistanceResult rc = sd(c_O, sphere_band);
  const double rc_lower =
      meshes::BandedLowerBound(rc.distance, sphere_band, options.relative_tolerance);
  if (rc_lower - hull.radius > options.cutoff_m) {
    d.distance = rc_lower - hull.radius;
    d.direction = rc.gradient;
    d.p_link = c_O - hull.radius * rc.gradient;
    d.p_L = X_OL.inverse() * d.p_link;
    d.p_other = rc.closest_point;
    return d;
  }
  // Groups nearest the object first (lower bound sd(centre) - radius), then prune: signed
  // distance is 1-Lipschitz, so no sample of a group beats the best so far when its lower
  // bound does not. Bounds for up to kMaxGroups groups live on the stack; later groups are
  // bounded on the fly.
  constexpr int kMaxGroups = 128;
  const int num_groups = static_cast<int>(hull.group_radius.size());
  std::array<double, kMaxGroups> bound;
  std::array<int, kMaxGroups> order;
  const int sorted = std::min(num_groups, kMaxGroups);
  auto group_bound = [&](int g) {
    return meshes::BandedLowerBound(sd(X_OL * hull.group_center.col(g), 0.0).distance, 0.0,
                                    options.relative_tolerance) -
           hull.group_radius[g];
  };
  // Wide enough that the lower bound of a sample beyond it is still >= the cutoff, so a link
  // within the cutoff keeps its exact minimum.
  const double exact_limit = std::max(options.exact_band_m, std::abs(options.cutoff_m));
  const double sample_band = (1.0 + options.relative_tolerance) * exact_limit;
  // Cached bounds are lower bounds that may be stale (lower than the group's own bound): a group
  // they do not prune is bounded afresh before its samples are.
  const bool cached = cache != nullptr && cache->bound.size() == static_cast<std::size_t>(sorted);
  if (cache != nullptr && !cached) cache->bound.assign(sorted, 0.0);
  std::array<char, kMaxGroups> fresh;
  for (int g = 0; g < sorted; ++g) {
    fresh[g] = !cached;
    bound[g] = cached ? cache->bound[g] : group_bound(g);
    if (cache != nullptr) cache->bound[g] = bound[g];
    order[g] = g;
  }
  std::sort(order.begin(), order.begin() + sorted,
            [&](int a, int b) { return bound[a] < bound[b]; });
  d.distance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < num_groups; ++k) {
    const int g = k < sorted ? order[k] : k;
    double lower = k < sorted ? bound[g] : group_bound(g);
    if (lower >= d.distance || lower > options.cutoff_m) {
      if (sorted == num_groups) break;  // all sorted: every later group is bounded higher
      continue;
    }
    if (k < sorted && !fresh[g]) {
      lower = bound[g] = cache->bound[g] = group_bound(g);
      fresh[g] = 1;
      if (lower >= d.distance || lower > options.cutoff_m) continue;
    }
    for (int s = hull.group_begin[g]; s < hull.group_begin[g + 1]; ++s) {
      const Eigen::Vector3d p_O = X_OL * hull.samples.col(s);
      // A sample can only matter if its value comes below the best so far. With an exact best,
      // that needs d below it: any value the full query gives a sample not below is >= the best
      // (an exact one, or a lower bound beyond exact_limit). A best beyond exact_limit is a
      // tolerant value: outside, a sample needs d < (1 + tol) best (beyond, even its lower bound
      // d~ / (1 + tol) >= d / (1 + tol) is >= the best); inside, d < best / (1 + tol) (a depth
      // is overstated by at most 1 + tol). The bounded query skips the others cheaply; the rest
      // get the value the full query gives (exact in the band).
      meshes::SignedDistanceResult r;
      if (std::isfinite(d.distance)) {
        const double f = 1.0 + options.relative_tolerance;
        const double below = std::abs(d.distance) <= exact_limit ? d.distance
                             : d.distance > 0                    ? f * d.distance
                                                                 : d.distance / f;
        if (!sd.Below(p_O, below, &r)) continue;
        if (!(std::abs(r.distance) < sample_band)) r = sd(p_O, sample_band);
      } else {
        r = sd(p_O, sample_band);
      }
      const double lower =
          meshes::BandedLowerBound(r.distance, sample_band, options.relative_tolerance);
      if (lower < d.distance) {
        d.distance = lower;
        d.p_link = p_O;
        d.p_L = hull.samples.col(s);
        d.p_other = r.closest_point;
        d.direction = r.gradient;
      }
    }
  }
  if (!std::isfinite(d.distance)) {
    // Every group is farther than the cutoff: report the smallest group lower bound (bounded
    // afresh, so a stale cached bound does not lower it).
    int best = 0;
    double best_bound = std::numeric_limits<double>::infinity();
    for (bool again = true; again;) {
      best_bound = std::numeric_limits<double>::infinity();
      for (int g = 0; g < num_groups; ++g) {
        const double b = g < sorted ? bound[g] : group_bound(g);
        if (b < best_bound) best_bound = b, best = g;
      }
      again = best < sorted && !fresh[best];
      if (again) {
        bound[best] = cache->bound[best] = group_bound(best);
        fresh[best] = 1;
      }
    }
    const Eigen::Vector3d c = X_OL * hull.group_center.col(best);
    const meshes::SignedDistanceResult r = sd(c, 0.0);
    d.distance = best_bound;
    d.direction = r.gradient;
    d.p_link = c - hull.group_radius[best] * r.gradient;
    d.p_L = X_OL.inverse() * d.p_link;
    d.p_other = r.closest_point;
  }
  // Object vertices inside the hull: possible only when the bounding sphere reaches the
  // surface; depths up to -cutoff_m need not be exact (as for the samples above).
  if (rc_lower < hull.radius) {
    VertexPenetration(hull, X_OL, field, std::max(0.0, -options.cutoff_m), &d);
  }
  return d;
}

/// Every link with a hull (the palm unless excluded), in link order.
template <typename SignedDistanceFn>
void ObjectDistancesImpl(const HandModel& model, const HandData& data,
                         const Eigen::Isometry3d& X_OH, const SignedDistanceFn& sd,
                         const meshes::MeshDistanceField& field, const HandObjectOptions& options,
                         std::vector<LinkDistance>* out) {
  CheckData(model, data, "HandObjectDistances");
  CheckOptions(options, "HandObjectDistances");
  out->clear();
  for (int i = 0; i < model.num_links(); ++i) {
    if (model.link(i).hull.empty() || (i == 0 && !options.include_palm)) continue;
    out->push_back(LinkDistanceImpl(model, data, X_OH, sd, field, options, i));
  }
}

}  // namespace

void HandObjectDistances(const HandModel& model, const HandData& data,
                         const Eigen::Isometry3d& X_OH, const meshes::ObjectModel& object,
                         const HandObjectOptions& options, std::vector<LinkDistance>* out) {
  ObjectDistancesImpl(model, data, X_OH, ObjectQueries{object, options.relative_tolerance},
                      object.distance_field(), options, out);
}

LinkDistance LinkObjectDistance(const HandModel& model, const HandData& data,
                                const Eigen::Isometry3d& X_OH, const meshes::ObjectModel& object,
                                int link, const HandObjectOptions& options, GroupBounds* bounds) {
  CheckData(model, data, "LinkObjectDistance");
  CheckOptions(options, "LinkObjectDistance");
  if (link < 0 || link >= model.num_links() || model.link(link).hull.empty()) {
    throw std::invalid_argument("LinkObjectDistance: link " + std::to_string(link) +
                                " is not a link with a hull");
  }
  return LinkDistanceImpl(model, data, X_OH, ObjectQueries{object, options.relative_tolerance},
                          object.distance_field(), options, link, bounds);
}

void GroupBounds::Moved(double moved_m) {
  for (double& b : bound) b -= moved_m;
}

void HandObjectDistances(const HandModel& model, const HandData& data,
                         const Eigen::Isometry3d& X_OH, const meshes::MeshDistanceField& object,
                         const HandObjectOptions& options, std::vector<LinkDistance>* out) {
  ObjectDistancesImpl(model, data, X_OH, FieldQueries{object}, object, options, out);
}

void HandTableDistances(const HandModel& model, const HandData& data, const Eigen::Isometry3d& X_OH,
                        double z_table, std::vector<LinkDistance>* out) {
  CheckData(model, data, "HandTableDistances");
  out->clear();
  for (int i = 0; i < model.num_links(); ++i) {
    const LinkHull& hull = model.link(i).hull;
    if (hull.empty()) continue;
    const Eigen::Isometry3d X_OL = X_OH * data.X_HL[i];
    LinkDistance d;
    d.link = i;
    d.distance = std::numeric_limits<double>::infinity();
    for (int v = 0; v < hull.vertices.cols(); ++v) {
      const Eigen::Vector3d p_O = X_OL * hull.vertices.col(v);
      if (p_O.z() - z_table < d.distance) {
        d.distance = p_O.z() - z_table;
        d.p_link = p_O;
        d.p_L = hull.vertices.col(v);
      }
    }
    d.p_other = Eigen::Vector3d(d.p_link.x(), d.p_link.y(), z_table);
    d.direction = Eigen::Vector3d::UnitZ();
    out->push_back(d);
  }
}

void ObjectDistanceGradient(const HandModel& model, const HandData& data,
                            const Eigen::Isometry3d& X_OH, const LinkDistance& d, DofGradient* d_dq,
                            Eigen::Matrix<double, 1, 6>* d_dxi) {
  if (d.link < 0 || d.link >= model.num_links()) {
    throw std::invalid_argument("ObjectDistanceGradient: link index out of range");
  }
  const Eigen::Vector3d p_H = data.X_HL[d.link] * d.p_L;
  DofJacobian J;
  PointJacobian(model, data, d.link, p_H, &J);
  const Eigen::Vector3d g_H = X_OH.linear().transpose() * d.direction;
  if (d_dq) d_dq->noalias() = g_H.transpose() * J;
  if (d_dxi) {
    // d p_O / d xi = [I, -[p_O - t_OH]x]  (ApplyWristTwist).
    d_dxi->leftCols<3>() = d.direction.transpose();
    d_dxi->rightCols<3>() = -d.direction.transpose() * math::Skew(d.p_link - X_OH.translation());
  }
}

void SelfDistanceGradient(const HandModel& model, const HandData& data, const LinkDistance& d,
                          DofGradient* d_dq) {
  if (d.link < 0 || d.other_link < 0) {
    throw std::invalid_argument("SelfDistanceGradient: not a self-collision pair");
  }
  DofJacobian Ja, Jb;
  PointJacobian(model, data, d.link, d.p_link, &Ja);
  PointJacobian(model, data, d.other_link, d.p_other, &Jb);
  d_dq->noalias() = d.direction.transpose() * (Ja - Jb);
}

// ---- Self-collision (FCL convex-convex) ----

struct SelfCollisionChecker::Impl {
  const HandModel* model = nullptr;
  double cutoff = 0.01;
  std::vector<std::shared_ptr<const internal::LinkShape>> shapes;  // per link (null: no hull)
  std::vector<std::pair<int, int>> pairs;

  // Appends pair (a, b)'s LinkDistance to *out: exact (FCL) within the sphere cutoff; beyond it
  // the sphere gap when `bounds`, else nothing.
  void Pair(const HandData& data, int a, int b, bool bounds, std::vector<LinkDistance>* out) const;
};

SelfCollisionChecker::SelfCollisionChecker(const HandModel& model, bool include_palm,
                                           double cutoff_m)
    : impl_(std::make_unique<Impl>()) {
  if (!(cutoff_m >= 0)) throw std::invalid_argument("SelfCollisionChecker: cutoff_m < 0");
  impl_->model = &model;
  impl_->cutoff = cutoff_m;
  impl_->shapes.resize(model.num_links());
  for (int i = 0; i < model.num_links(); ++i) {
    const LinkHull& hull = model.link(i).hull;
    if (hull.empty()) continue;
    impl_->shapes[i] = hull.shape ? hull.shape : internal::MakeLinkShape(hull);
  }
  // Pairs: links of different fingers, plus finger links against the palm (root) on request.
  for (int a = 0; a < model.num_links(); ++a) {
    for (int b = a + 1; b < model.num_links(); ++b) {
      if (!impl_->shapes[a] || !impl_->shapes[b]) continue;
      const int fa = model.link(a).finger, fb = model.link(b).finger;
      const bool fingers = fa >= 0 && fb >= 0 && fa != fb;
      const bool palm = include_palm && ((a == 0 && fb >= 0) || (b == 0 && fa >= 0));
      if (fingers || palm) impl_->pairs.emplace_back(a, b);
    }
  }
  // Drop pairs that overlap in the reference pose (q = 0 clamped to the limits; attached parts,
  // such as a knuckle and the palm it sits in): they would always report contact (the usual
  // "default collision" filter).
  HandData home(model);
  ForwardKinematics(model, model.q_reference(), &home, FkLevel::kPoses);
  std::vector<LinkDistance> d;
  const double saved = impl_->cutoff;
  impl_->cutoff = std::numeric_limits<double>::infinity();
  Distances(home, &d);
  impl_->cutoff = saved;
  std::vector<std::pair<int, int>> kept;
  for (const LinkDistance& x : d) {
    if (x.distance > 0) kept.emplace_back(x.link, x.other_link);
  }
  impl_->pairs = kept;
}

SelfCollisionChecker::~SelfCollisionChecker() = default;
SelfCollisionChecker::SelfCollisionChecker(SelfCollisionChecker&&) noexcept = default;
SelfCollisionChecker& SelfCollisionChecker::operator=(SelfCollisionChecker&&) noexcept = default;

double SelfCollisionChecker::cutoff_m() const { return impl_->cutoff; }

const std::vector<std::pair<int, int>>& SelfCollisionChecker::pairs() const { return impl_->pairs; }

void SelfCollisionChecker::Distances(const HandData& data, std::vector<LinkDistance>* out) const {
  CheckData(*impl_->model, data, "SelfCollisionChecker::Distances");
  out->clear();
  for (const auto& [a, b] : impl_->pairs) impl_->Pair(data, a, b, /*bounds=*/false, out);
}

void SelfCollisionChecker::BoundedDistances(const HandData& data, const std::vector<char>& links,
                                            std::vector<LinkDistance>* out) const {
  CheckData(*impl_->model, data, "SelfCollisionChecker::BoundedDistances");
  if (links.size() != static_cast<std::size_t>(impl_->model->num_links())) {
    throw std::invalid_argument("SelfCollisionChecker::BoundedDistances: links has " +
                                std::to_string(links.size()) + " entries for " +
                                std::to_string(impl_->model->num_links()) + " links");
  }
  out->clear();
  for (const auto& [a, b] : impl_->pairs) {
    if (links[a] || links[b]) impl_->Pair(data, a, b, /*bounds=*/true, out);
  }
}

void SelfCollisionChecker::Impl::Pair(const HandData& data, int a, int b, bool bounds,
                                      std::vector<LinkDistance>* out) const {
  const LinkHull& ha = model->link(a).hull;
  const LinkHull& hb = model->link(b).hull;
  const Eigen::Vector3d ca = data.X_HL[a] * ha.center, cb = data.X_HL[b] * hb.center;
  const double gap = (ca - cb).norm() - ha.radius - hb.radius;
  LinkDistance d;
  d.link = a;
  d.other_link = b;
  if (gap > cutoff) {
    if (!bounds) return;
    const Eigen::Vector3d dir = (ca - cb).normalized();
    d.distance = gap;
    d.p_link = ca - ha.radius * dir;
    d.p_other = cb + hb.radius * dir;
    d.p_L = data.X_HL[a].inverse() * d.p_link;
    d.p_other_L = data.X_HL[b].inverse() * d.p_other;
    d.direction = dir;
    out->push_back(d);
    return;
  }
  const fcl::DistanceRequestd request(true, true);  // nearest points, signed distance
  fcl::DistanceResultd result;
  const fcl::Transform3d Ta(data.X_HL[a].matrix()), Tb(data.X_HL[b].matrix());
  fcl::distance(&shapes[a]->convex, Ta, &shapes[b]->convex, Tb, request, result);
  d.distance = result.min_distance;
  d.p_link = result.nearest_points[0];
  d.p_other = result.nearest_points[1];
  d.p_L = data.X_HL[a].inverse() * d.p_link;
  d.p_other_L = data.X_HL[b].inverse() * d.p_other;
  Eigen::Vector3d dir = d.p_link - d.p_other;
  if (dir.norm() < 1e-12) dir = ca - cb;
  dir.normalize();
  // Separated: p_a - p_b points away from b. Penetrating: the witness difference may point
  // either way; take the sense that separates the hull centres.
  if (d.distance < 0 && dir.dot(ca - cb) < 0) dir = -dir;
  d.direction = dir;
  out->push_back(d);
}

}  // namespace trigrasp::kinematics
