#include "opt/internal/hand_margin_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "math/skew.h"

namespace trigrasp::opt::internal {
Eigen::Matrix3Xd FarthestPointSubsample(const Eigen::Matrix3Xd& points, int count) {
  const int n = static_cast<int>(points.cols());
  if (n <= count) return points;
  Eigen::Matrix3Xd out(3, count);
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  int next = 0;  // deterministic start: the first point
  for (int k = 0; k < count; ++k) {
    out.col(k) = points.col(next);
    int far = 0;
    for (int i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], (points.col(i) - out.col(k)).squaredNorm());
      if (d2[i] > d2[far]) far = i;
    }
    next = far;
  }
  return out;
}

Eigen::Matrix3d So3LeftJacobian(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d K = math::Skew(phi);
  double a, b;  // (1 − cos θ)/θ², (θ − sin θ)/θ³
  if (th < 1e-4) {
    a = 0.5 - th * th / 24.0;
    b = 1.0 / 6.0 - th * th / 120.0;
  } else {
    a = (1.0 - std::cos(th)) / (th * th);
    b = (th - std::sin(th)) / (th * th * th);
  }
  return Eigen::Matrix3d::Identity() + a * K + b * K * K;
}

HandMarginProblem::HandMarginProblem(const meshes::ObjectModel& object,
                                     const kinematics::HandModel& hand,
                                     std::vector<kinematics::PadId> pads,
                                     const Eigen::Isometry3d& X_OH0,
                                     const HandProblemSettings& settings)
    : object_(object),
      hand_(hand),
      pads_(std::move(pads)),
      X_OH0_(X_OH0),
      settings_(settings),
      nd_(hand.num_dofs()),
      data_(hand) {
  if (pads_.size() < 2) throw std::invalid_argument("HandMarginProblem: pads needs >= 2 entries");
  for (int l = 0; l < hand.num_links(); ++l) {
    const kinematics::LinkHull& hull = hand.link(l).hull;
    if (hull.empty()) continue;
    hull_links_.push_back(l);
    const Eigen::Matrix3Xd& all = hull.samples.cols() > 0 ? hull.samples : hull.vertices;
    points_L_.push_back(FarthestPointSubsample(all, settings_.collision_points_per_link));
  }
}

int HandMarginProblem::num_constraints() const {
  const int nl = static_cast<int>(hull_links_.size());
  return 2 * num_contacts() + nl + (settings_.table ? nl : 0);
}

void HandMarginProblem::GetBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
  lo->resize(num_params());
  hi->resize(num_params());
  for (int i = 0; i < 3; ++i) {
    (*lo)[i] = -settings_.wrist_translation_bound_m;
    (*hi)[i] = settings_.wrist_translation_bound_m;
    (*lo)[3 + i] = -settings_.wrist_rotation_bound_rad;
    (*hi)[3 + i] = settings_.wrist_rotation_bound_rad;
  }
  lo->tail(nd_) = hand_.q_lower();
  hi->tail(nd_) = hand_.q_upper();
}

void HandMarginProblem::GetConstraintBounds(Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
  const int m = num_constraints();
  constexpr double kInf = 1e19;  // Ipopt's infinity
  lo->setConstant(m, 0.0);
  hi->setConstant(m, kInf);
  const int nc = num_contacts();
  for (int i = 0; i < nc; ++i) (*hi)[i] = 0.0;  // reach: equality
  for (int i = 0; i < nc; ++i) (*lo)[nc + i] = std::cos(settings_.max_pad_angle_rad);
  const int nl = static_cast<int>(hull_links_.size());
  for (int i = 0; i < nl; ++i) (*lo)[2 * nc + i] = -settings_.penetration_allowance_m;
  // table rows: ≥ 0 (already).
}

Eigen::VectorXd HandMarginProblem::ParamsFromPose(const Eigen::Isometry3d& X_OH,
                                                  const Eigen::VectorXd& q) const {
  Eigen::VectorXd z(num_params());
  z.head<3>() = X_OH.translation() - X_OH0_.translation();
  const Eigen::AngleAxisd aa(X_OH.linear() * X_OH0_.linear().transpose());
  z.segment<3>(3) = aa.angle() * aa.axis();
  z.tail(nd_) = q;
  return z;
}

Eigen::Isometry3d HandMarginProblem::WristPose(const Eigen::VectorXd& z) const {
  return kinematics::ApplyWristTwist(X_OH0_, z.head<6>());
}

Eigen::VectorXd HandMarginProblem::Joints(const Eigen::VectorXd& z) const { return z.tail(nd_); }

bool HandMarginProblem::Evaluate(const Eigen::VectorXd& z, std::vector<ContactJet>* contacts,
                                 Eigen::VectorXd* g, Eigen::MatrixXd* dg_dz) {
  const int nz = num_params(), nc = num_contacts(), m = num_constraints();
  if (!z.allFinite()) return false;
  contacts->resize(nc);
  g->resize(m);
  dg_dz->setZero(m, nz);
  const Eigen::Isometry3d X_OH = WristPose(z);
  const Eigen::Matrix3d Jl = So3LeftJacobian(z.segment<3>(3));
  const Eigen::VectorXd q = z.tail(nd_);
  kinematics::ForwardKinematics(hand_, q, &data_, kinematics::FkLevel::kPadJacobians);

  // Chain a wrist-twist Jacobian (at the current pose) into z = (ξ, q) columns.
  auto chain = [&](const Eigen::Matrix<double, 3, 6>& J_wrist, const kinematics::DofJacobian& J_q,
                   Eigen::MatrixXd* out) {
    out->resize(3, nz);
    out->leftCols<3>() = J_wrist.leftCols<3>();
    out->middleCols<3>(3) = J_wrist.rightCols<3>() * Jl;
    out->rightCols(nd_) = J_q;
  };

  Eigen::MatrixXd dnpad_dz(3, nz);
  for (int i = 0; i < nc; ++i) {
    kinematics::PadInObjectFrame(hand_, data_, X_OH, pads_[i], &pad_);
    ContactJet& c = (*contacts)[i];
    chain(pad_.Jp_wrist, pad_.Jp_q, &c.dp_dz);
    chain(pad_.Jn_wrist, pad_.Jn_q, &dnpad_dz);
    const meshes::SignedDistanceResult sd = object_.SignedDistance(pad_.p_OP);
    if (!std::isfinite(sd.distance) || !sd.gradient.allFinite()) return false;
    c.p_OC = pad_.p_OP;
    c.nhat_OC = -sd.gradient.normalized();
    // Curvature: dn/dp = −∇²sd, central differences of the gradient (symmetrised).
    const double h = settings_.curvature_step_m;
    Eigen::Matrix3d H;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(j);
      const Eigen::Vector3d gp = object_.SignedDistance(pad_.p_OP + e).gradient;
      const Eigen::Vector3d gm = object_.SignedDistance(pad_.p_OP - e).gradient;
      H.col(j) = (gp - gm) / (2 * h);
    }
    H = 0.5 * (H + H.transpose()).eval();
    c.dn_dz = -H * c.dp_dz;
    (*g)[i] = sd.distance;
    dg_dz->row(i) = sd.gradient.transpose() * c.dp_dz;
    (*g)[nc + i] = pad_.nhat_OP.dot(c.nhat_OC);
    dg_dz->row(nc + i) = c.nhat_OC.transpose() * dnpad_dz + pad_.nhat_OP.transpose() * c.dn_dz;
  }

  // Link rows: the witness point's distance, differentiated with the witness held on the link.
  const int nl = static_cast<int>(hull_links_.size());
  auto point_row = [&](int row, int link, const Eigen::Vector3d& p_O, const Eigen::Vector3d& dir) {
    // d p_O / dξ = [I, −[p_O − t_OH]× J_l],  d p_O / dq = R_OH · d p_H / dq.
    const Eigen::Vector3d p_H = X_OH.inverse() * p_O;
    kinematics::PointJacobian(hand_, data_, link, p_H, &J_point_);
    dg_dz->block(row, 0, 1, 3) = dir.transpose();
    dg_dz->block(row, 3, 1, 3) = -dir.transpose() * math::Skew(p_O - X_OH.translation()) * Jl;
    dg_dz->block(row, 6, 1, nd_) = dir.transpose() * X_OH.linear() * J_point_;
  };
  int row0 = 2 * nc;
  for (int i = 0; i < nl; ++i) {
    const int l = hull_links_[i];
    const kinematics::LinkHull& hull = hand_.link(l).hull;
    const Eigen::Isometry3d X_OL = X_OH * data_.X_HL[l];
    const Eigen::Vector3d c_O = X_OL * hull.center;
    const meshes::SignedDistanceResult sc = object_.SignedDistance(c_O);
    if (sc.distance - hull.radius > settings_.collision_cutoff_m) {
      // Culled: the sphere bound sd(centre) − radius (a lower bound of the link's distance).
      (*g)[row0 + i] = sc.distance - hull.radius;
      point_row(row0 + i, l, c_O, sc.gradient);
      continue;
    }
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d best_p = c_O, best_dir = sc.gradient;
    const Eigen::Matrix3Xd& pts = points_L_[i];
    for (int s = 0; s < pts.cols(); ++s) {
      const Eigen::Vector3d p_O = X_OL * Eigen::Vector3d(pts.col(s));
      const meshes::SignedDistanceResult sd = object_.SignedDistance(p_O);
      if (sd.distance < best) {
        best = sd.distance;
        best_p = p_O;
        best_dir = sd.gradient;
      }
    }
    (*g)[row0 + i] = best;
    point_row(row0 + i, l, best_p, best_dir);
  }
  row0 += nl;
  if (settings_.table) {
    for (int i = 0; i < nl; ++i) {
      const int l = hull_links_[i];
      const Eigen::Isometry3d X_OL = X_OH * data_.X_HL[l];
      const Eigen::Matrix3Xd v_O = X_OL * hand_.link(l).hull.vertices;
      Eigen::Index k = 0;
      const double z_min = v_O.row(2).minCoeff(&k);
      (*g)[row0 + i] = z_min - settings_.z_table;
      point_row(row0 + i, l, v_O.col(k), Eigen::Vector3d::UnitZ());
    }
  }
  return true;
}

}  // namespace trigrasp::opt::internal
