#include "planning/internal/grasp_nlp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "math/planes.h"
#include "math/skew.h"
#include "math/so3.h"

namespace trigrasp::planning::internal {
namespace {

constexpr double kInf = 1e19;  // Ipopt's infinity

}  // namespace

GraspNlp::GraspNlp(const meshes::ObjectModel& object, const kinematics::HandModel& hand,
                   const taxonomy::Preform& preform, const kinematics::SelfCollisionChecker* self,
                   const GraspNlpSettings& settings)
    : object_(object),
      hand_(hand),
      preform_(preform),
      self_(self),
      settings_(settings),
      np_(preform.num_params()),
      nd_(hand.num_dofs()),
      data_(hand) {
  for (int l = 0; l < hand.num_links(); ++l) {
    if (!hand.link(l).hull.empty()) hull_links_.push_back(l);
  }
  touch_.resize(preform.num_contacts());
  J_tmp_.setZero(3, num_params());
}

int GraspNlp::num_constraints() const {
  return 3 * num_contacts() + num_touch_rows() + num_sample_rows() + num_vertex_rows() +
         num_self_rows() + num_table_rows();
}

void GraspNlp::GetBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
  lo->resize(num_params());
  hi->resize(num_params());
  lo->head(np_) = preform_.lower();
  hi->head(np_) = preform_.upper();
  for (int i = 0; i < 3; ++i) {
    (*lo)[np_ + i] = -settings_.wrist_translation_bound_m;
    (*hi)[np_ + i] = settings_.wrist_translation_bound_m;
    (*lo)[np_ + 3 + i] = -settings_.wrist_rotation_bound_rad;
    (*hi)[np_ + 3 + i] = settings_.wrist_rotation_bound_rad;
  }
  lo->tail(nd_) = hand_.q_lower();
  hi->tail(nd_) = hand_.q_upper();
}

void GraspNlp::GetConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
  const int m = num_constraints();
  lo->setZero(m);
  hi->setConstant(m, kInf);
  hi->head(3 * num_contacts()).setZero();  // reach: equalities
  lo->segment(touch_row(), num_touch_rows()).setConstant(-kInf);
  hi->segment(touch_row(), num_touch_rows()).setConstant(0.5 * kTouchBand);
  lo->segment(collision_row(), num_sample_rows() + num_vertex_rows())
      .setConstant(-settings_.penetration_allowance_m);
  lo->segment(self_row(), num_self_rows()).setConstant(-settings_.self_allowance_m);
  lo->segment(table_row(), num_table_rows()).setConstant(-settings_.table_allowance_m);
}

Eigen::VectorXd GraspNlp::Params(const GraspConfiguration& c) const {
  Eigen::VectorXd z(num_params());
  z.head(np_) = c.theta;
  z.segment<3>(np_) = c.X_OH.translation() - X_OH0_.translation();
  const Eigen::AngleAxisd aa(c.X_OH.linear() * X_OH0_.linear().transpose());
  z.segment<3>(np_ + 3) = aa.angle() * aa.axis();
  z.tail(nd_) = c.q;
  return z;
}

GraspConfiguration GraspNlp::Configuration(const Eigen::VectorXd& z) const {
  GraspConfiguration c;
  c.theta = preform_.Clamp(taxonomy::PreformVector(z.head(np_)));
  c.X_OH = kinematics::ApplyWristTwist(X_OH0_, z.segment<6>(np_));
  c.q = z.tail(nd_).cwiseMax(hand_.q_lower()).cwiseMin(hand_.q_upper());
  return c;
}

bool GraspNlp::Pose(const Eigen::VectorXd& z) {
  if (!z.allFinite()) return false;
  X_OH_ = kinematics::ApplyWristTwist(X_OH0_, z.segment<6>(np_));
  Jl_ = math::So3LeftJacobian(z.segment<3>(np_ + 3));
  kinematics::ForwardKinematics(hand_, z.tail(nd_), &data_, kinematics::FkLevel::kPoses);
  return true;
}

void GraspNlp::PointJacobianZ(int link, const Eigen::Vector3d& p_O,
                              Eigen::Matrix<double, 3, Eigen::Dynamic>* J) {
  // p_O = t0 + ξ_t + Exp(ξ_r) R0 p_H:  d/dξ_t = I,  d/dξ_r = −[p_O − t_OH]× J_l(ξ_r),
  // d/dq = R_OH d p_H / dq.
  const Eigen::Vector3d p_H = X_OH_.inverse() * p_O;
  kinematics::PointJacobian(hand_, data_, link, p_H, &J_point_);
  J->setZero(3, num_params());
  J->middleCols<3>(np_).setIdentity();
  J->middleCols<3>(np_ + 3) = -math::Skew(p_O - X_OH_.translation()) * Jl_;
  J->rightCols(nd_) = X_OH_.linear() * J_point_;
}

bool GraspNlp::SetStart(const GraspConfiguration& start) {
  X_OH0_ = start.X_OH;
  samples_.clear();
  vertices_.clear();
  self_pairs_.clear();
  table_links_.clear();
  GraspConfiguration c = start;
  c.q = start.q.cwiseMax(hand_.q_lower()).cwiseMin(hand_.q_upper());
  const Eigen::VectorXd z = Params(c);
  if (!Pose(z)) return false;
  if (preform_.ComputeContacts(object_, c.theta, &contacts_) != taxonomy::PreformStatus::kOk) {
    return false;
  }
  AddNear(true);
  return true;
}

int GraspNlp::ExtendActiveSet(const Eigen::VectorXd& z) {
  if (!Pose(z)) return 0;
  const taxonomy::PreformVector theta = preform_.Clamp(taxonomy::PreformVector(z.head(np_)));
  if (preform_.ComputeContacts(object_, theta, &contacts_) != taxonomy::PreformStatus::kOk) {
    return 0;
  }
  const int before = num_constraints();
  std::vector<LinkPoint> old_touch = touch_;
  AddNear(true);
  int moved = 0;
  for (size_t i = 0; i < touch_.size(); ++i) {
    if (touch_[i].link != old_touch[i].link || (touch_[i].p_L - old_touch[i].p_L).norm() > 1e-9) {
      ++moved;
    }
  }
  return num_constraints() - before + moved;
}

void GraspNlp::AddNear(bool touch_points) {
  const double act = settings_.activation_distance_m;
  // Touch points: where acceptance measures each contact's reach (LinkTouchPoint).
  if (touch_points) {
    for (int i = 0; i < preform_.num_contacts(); ++i) {
      const kinematics::PadId pad = preform_.pad(i);
      const quality::Contact& c = contacts_.contacts[i].contact;
      const Eigen::Vector3d p_O = LinkTouchPoint(hand_, data_, X_OH_, pad, c.p_OC, c.nhat_OC);
      const int link = hand_.pad(pad).link;
      const Eigen::Isometry3d X_OL = X_OH_ * data_.X_HL[link];
      const Eigen::Vector3d t_L = X_OL.inverse() * p_O;
      touch_[i].link = link;
      touch_[i].p_L = t_L;
    }
  }
  const meshes::TriangleMesh& mesh = object_.mesh();
  for (const int l : hull_links_) {
    const kinematics::LinkHull& hull = hand_.link(l).hull;
    const Eigen::Isometry3d X_OL = X_OH_ * data_.X_HL[l];
    const Eigen::Vector3d c_O = X_OL * hull.center;
    // Bounding spheres need only a lower bound, samples exact values below `act` (see
    // HandObjectOptions: the banded search keeps far queries cheap on fine meshes).
    constexpr double kTol = kinematics::HandObjectOptions{}.relative_tolerance;
    auto lower_bound = [&](const Eigen::Vector3d& p) {
      return meshes::BandedLowerBound(object_.SignedDistance(p, 0.0, kTol).distance, 0.0, kTol);
    };
    if (lower_bound(c_O) - hull.radius > act) continue;
    // Hull samples nearest the object (groups bounded by the 1-Lipschitz signed distance).
    std::vector<std::pair<double, Eigen::Vector3d>> near;
    const int num_groups = static_cast<int>(hull.group_radius.size());
    for (int g = 0; g < num_groups; ++g) {
      if (lower_bound(X_OL * hull.group_center.col(g)) - hull.group_radius[g] > act) continue;
      for (int s = hull.group_begin[g]; s < hull.group_begin[g + 1]; ++s) {
        // Exact below act; beyond it, a value that is beyond it too.
        const double d = object_.SignedDistance(X_OL * hull.samples.col(s), act, kTol).distance;
        if (d < act) near.emplace_back(d, hull.samples.col(s));
      }
    }
    std::sort(near.begin(), near.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    int added = 0;
    for (const auto& [d, p_L] : near) {
      if (added >= settings_.max_sample_rows_per_link) break;
      const bool have = std::any_of(samples_.begin(), samples_.end(), [&](const LinkPoint& s) {
        return s.link == l && (s.p_L - p_L).squaredNorm() < 1e-18;
      });
      if (have) continue;
      samples_.push_back({l, p_L});
      ++added;
    }
    // Object vertices within `act` of the hull (largest facet-plane value below act).
    const Eigen::Isometry3d X_LO = X_OL.inverse();
    // The deepest ones only: as many as may be kept, plus the link's rows already there.
    const int have_rows = static_cast<int>(std::count_if(
        vertices_.begin(), vertices_.end(), [&](const VertexRow& r) { return r.link == l; }));
    std::vector<std::pair<double, int>> inside;
    object_.distance_field().VerticesNearPolytope(hull.planes, X_LO, c_O, hull.radius + act, act,
                                                  &inside,
                                                  settings_.max_vertex_rows_per_link + have_rows);
    added = 0;
    for (const auto& [value, v] : inside) {
      if (added >= settings_.max_vertex_rows_per_link) break;
      const bool have = std::any_of(vertices_.begin(), vertices_.end(), [&](const VertexRow& r) {
        return r.link == l && r.vertex == v;
      });
      if (have) continue;
      vertices_.push_back({l, v, Eigen::Vector3d(mesh.vertices.col(v))});
      ++added;
    }
  }
  // Link pairs near contact (kept in the checker's pair order, which Evaluate relies on).
  if (self_ != nullptr) {
    self_->Distances(data_, &self_distances_);
    std::vector<std::pair<int, int>> pairs;
    for (const auto& pair : self_->pairs()) {
      bool active = std::find(self_pairs_.begin(), self_pairs_.end(), pair) != self_pairs_.end();
      for (const kinematics::LinkDistance& d : self_distances_) {
        if (d.link == pair.first && d.other_link == pair.second && d.distance < act) active = true;
      }
      if (active) pairs.push_back(pair);
    }
    self_pairs_ = std::move(pairs);
  }
  // Links near the table.
  if (settings_.table) {
    for (const int l : hull_links_) {
      if (std::find(table_links_.begin(), table_links_.end(), l) != table_links_.end()) continue;
      const Eigen::Isometry3d X_OL = X_OH_ * data_.X_HL[l];
      const double z_min = (X_OL * hand_.link(l).hull.vertices).row(2).minCoeff();
      if (z_min - settings_.z_table < act) table_links_.push_back(l);
    }
    std::sort(table_links_.begin(), table_links_.end());
  }
}

bool GraspNlp::Evaluate(const Eigen::VectorXd& z, std::vector<opt::ContactJet>* contacts,
                        Eigen::VectorXd* g, Eigen::MatrixXd* dg_dz) {
  if (on_evaluate_) on_evaluate_();
  const int nz = num_params(), nc = num_contacts(), m = num_constraints();
  if (z.size() != nz || !Pose(z)) return false;
  const taxonomy::PreformVector theta(z.head(np_));
  if (preform_.ComputeContacts(object_, theta, &contacts_) != taxonomy::PreformStatus::kOk) {
    return false;
  }
  ComputePreformContactJacobians(object_, preform_, theta, contacts_, &jac_);
  contacts->resize(nc);
  g->resize(m);
  dg_dz->setZero(m, nz);
  for (int i = 0; i < nc; ++i) {
    const quality::Contact& c = contacts_.contacts[i].contact;
    opt::ContactJet& cj = (*contacts)[i];
    cj.p_OC = c.p_OC;
    cj.nhat_OC = c.nhat_OC;
    cj.dp_dz.setZero(3, nz);
    cj.dn_dz.setZero(3, nz);
    cj.dp_dz.leftCols(np_) = jac_.dp_dtheta[i];
    cj.dn_dz.leftCols(np_) = jac_.dn_dtheta[i];
    // Reach: the touch point on the contact.
    const LinkPoint& t = touch_[i];
    const Eigen::Vector3d p_T = X_OH_ * data_.X_HL[t.link] * t.p_L;
    g->segment<3>(3 * i) = p_T - c.p_OC;
    PointJacobianZ(t.link, p_T, &J_tmp_);
    J_tmp_.leftCols(np_) = -jac_.dp_dtheta[i];
    dg_dz->middleRows<3>(3 * i) = J_tmp_;
  }
  // Touch: the touching link's support along n, max over its hull vertices and pad point of
  // n · (v − touch), at most β (the argmax point gives the derivative).
  int row = touch_row();
  for (int i = 0; i < nc; ++i) {
    const LinkPoint& t = touch_[i];
    const quality::Contact& c = contacts_.contacts[i].contact;
    const Eigen::Isometry3d X_OL = X_OH_ * data_.X_HL[t.link];
    const Eigen::Vector3d p_T = X_OL * t.p_L;
    const Eigen::Matrix3Xd& v = hand_.link(t.link).hull.vertices;
    Eigen::Vector3d best = hand_.pad(preform_.pad(i)).p_LP;
    double value = c.nhat_OC.dot(X_OL * best - p_T);
    for (int k = 0; k < v.cols(); ++k) {
      const double d = c.nhat_OC.dot(X_OL * Eigen::Vector3d(v.col(k)) - p_T);
      if (d > value) value = d, best = v.col(k);
    }
    const Eigen::Vector3d p_V = X_OL * best;
    (*g)[row] = value;
    PointJacobianZ(t.link, p_V, &J_tmp_);
    Eigen::RowVectorXd d = c.nhat_OC.transpose() * J_tmp_;
    PointJacobianZ(t.link, p_T, &J_tmp_);
    d -= c.nhat_OC.transpose() * J_tmp_;
    d.head(np_) = (p_V - p_T).transpose() * jac_.dn_dtheta[i];
    dg_dz->row(row) = d;
    ++row;
  }
  // Collision: hull samples against the object's signed distance.
  for (const LinkPoint& s : samples_) {
    const Eigen::Vector3d p_O = X_OH_ * data_.X_HL[s.link] * s.p_L;
    const meshes::SignedDistanceResult sd = object_.SignedDistance(p_O);
    if (!std::isfinite(sd.distance)) return false;
    (*g)[row] = sd.distance;
    PointJacobianZ(s.link, p_O, &J_tmp_);
    dg_dz->row(row) = sd.gradient.transpose() * J_tmp_;
    ++row;
  }
  // Collision: object vertices against the hulls' facet planes.
  for (const VertexRow& r : vertices_) {
    const kinematics::LinkHull& hull = hand_.link(r.link).hull;
    const Eigen::Isometry3d X_OL = X_OH_ * data_.X_HL[r.link];
    const Eigen::Vector3d p_L = X_OL.inverse() * r.p_O;
    int best = 0;
    double value = -std::numeric_limits<double>::infinity();
    for (int f = 0; f < hull.planes.cols(); ++f) {
      const double v = hull.planes.col(f).head<3>().dot(p_L) + hull.planes(3, f);
      if (v > value) value = v, best = f;
    }
    (*g)[row] = value;
    // The vertex is fixed in O and the plane moves with the link: d value = −n_Oᵀ dp, dp the
    // motion of the link point at the vertex.
    const Eigen::Vector3d n_O = X_OL.linear() * hull.planes.col(best).head<3>();
    PointJacobianZ(r.link, r.p_O, &J_tmp_);
    dg_dz->row(row) = -n_O.transpose() * J_tmp_;
    ++row;
  }
  // Self-collision pairs (wrist-independent). The checker reports the pairs within its cutoff;
  // the others get their bounding-sphere gap.
  if (!self_pairs_.empty()) {
    self_->Distances(data_, &self_distances_);
    kinematics::DofGradient grad;
    kinematics::DofJacobian Ja, Jb;
    for (const auto& [a, b] : self_pairs_) {
      const auto it = std::find_if(self_distances_.begin(), self_distances_.end(),
                                   [a = a, b = b](const kinematics::LinkDistance& d) {
                                     return d.link == a && d.other_link == b;
                                   });
      if (it != self_distances_.end()) {
        (*g)[row] = it->distance;
        kinematics::SelfDistanceGradient(hand_, data_, *it, &grad);
        dg_dz->block(row, np_ + 6, 1, nd_) = grad;
      } else {
        const kinematics::LinkHull& ha = hand_.link(a).hull;
        const kinematics::LinkHull& hb = hand_.link(b).hull;
        const Eigen::Vector3d ca = data_.X_HL[a] * ha.center, cb = data_.X_HL[b] * hb.center;
        const double dist = (ca - cb).norm();
        (*g)[row] = dist - ha.radius - hb.radius;
        if (dist > 0) {
          const Eigen::Vector3d u = (ca - cb) / dist;
          kinematics::PointJacobian(hand_, data_, a, ca, &Ja);
          kinematics::PointJacobian(hand_, data_, b, cb, &Jb);
          dg_dz->block(row, np_ + 6, 1, nd_) = u.transpose() * (Ja - Jb);
        }
      }
      ++row;
    }
  }
  // Table: the lowest hull vertex of each link near it.
  {
    for (const int l : table_links_) {
      const Eigen::Isometry3d X_OL = X_OH_ * data_.X_HL[l];
      const Eigen::Matrix3Xd& v = hand_.link(l).hull.vertices;
      int best = 0;
      double z_min = std::numeric_limits<double>::infinity();
      for (int k = 0; k < v.cols(); ++k) {
        const double zk = (X_OL * Eigen::Vector3d(v.col(k))).z();
        if (zk < z_min) z_min = zk, best = k;
      }
      (*g)[row] = z_min - settings_.z_table;
      PointJacobianZ(l, X_OL * Eigen::Vector3d(v.col(best)), &J_tmp_);
      dg_dz->row(row) = J_tmp_.row(2);
      ++row;
    }
  }
  return true;
}

bool GraspNlp::GraspAt(const Eigen::VectorXd& z, PlannedGrasp* grasp) {
  const GraspConfiguration c = Configuration(z);
  if (preform_.ComputeContacts(object_, c.theta, &contacts_) != taxonomy::PreformStatus::kOk) {
    return false;
  }
  PlannedGrasp& g = *grasp;
  g = PlannedGrasp{};
  g.type = preform_.type();
  g.preform = preform_.Describe(c.theta);
  g.X_OH = c.X_OH;
  g.q = c.q;
  for (int i = 0; i < contacts_.count; ++i) {
    const kinematics::PadId pad = contacts_.contacts[i].ray.pad;
    GraspContact gc;
    gc.pad = pad;
    gc.finger = std::string(hand_.PadFingerName(pad));
    gc.link = hand_.pad(pad).link_name;
    gc.p_OC = contacts_.contacts[i].contact.p_OC;
    gc.nhat_OC = contacts_.contacts[i].contact.nhat_OC;
    g.contacts.push_back(std::move(gc));
  }
  return true;
}

}  // namespace trigrasp::planning::internal
