#include "opt/internal/hand_margin_problem.h"

#include <cmath>
#include <stdexcept>

namespace trigrasp::opt::internal {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

}  // namespace

Eigen::Matrix3d So3LeftJacobian(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d K = Skew(phi);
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
      data_(hand),
      self_(hand, /*include_palm=*/false, self_cutoff_m_) {
  if (pads_.size() < 2) throw std::invalid_argument("HandMarginProblem: pads needs >= 2 entries");
  link_row_.assign(hand.num_links(), -1);
  for (int l = 0; l < hand.num_links(); ++l) {
    if (!hand.link(l).hull.empty()) {
      link_row_[l] = static_cast<int>(hull_links_.size());
      hull_links_.push_back(l);
    }
  }
  if (settings_.self_collision) pairs_ = self_.pairs();
  distances_.reserve(hand.num_links() + pairs_.size());
}

int HandMarginProblem::num_constraints() const {
  const int nl = static_cast<int>(hull_links_.size());
  return 2 * num_contacts() + nl + (settings_.table ? nl : 0) + static_cast<int>(pairs_.size());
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
  // table and self rows: ≥ 0 (already).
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

  // Link distance rows: value and (ξ, q) gradient with the witness held on the link.
  const int nl = static_cast<int>(hull_links_.size());
  kinematics::DofGradient d_dq;
  Eigen::Matrix<double, 1, 6> d_dxi;
  auto put_row = [&](int row, const kinematics::LinkDistance& d) {
    (*g)[row] = d.distance;
    kinematics::ObjectDistanceGradient(hand_, data_, X_OH, d, &d_dq, &d_dxi);
    dg_dz->block(row, 0, 1, 3) = d_dxi.leftCols<3>();
    dg_dz->block(row, 3, 1, 3) = d_dxi.rightCols<3>() * Jl;
    dg_dz->block(row, 6, 1, nd_) = d_dq;
  };
  kinematics::HandObjectOptions ho;
  ho.include_palm = true;
  kinematics::HandObjectDistances(hand_, data_, X_OH, object_, ho, &distances_);
  int row0 = 2 * nc;
  for (int i = 0; i < nl; ++i) (*g)[row0 + i] = 1.0;  // links without an entry: far away
  for (const kinematics::LinkDistance& d : distances_) {
    const int r = link_row_[d.link];
    if (r >= 0) put_row(row0 + r, d);
  }
  row0 += nl;
  if (settings_.table) {
    kinematics::HandTableDistances(hand_, data_, X_OH, settings_.z_table, &distances_);
    for (int i = 0; i < nl; ++i) (*g)[row0 + i] = 1.0;
    for (const kinematics::LinkDistance& d : distances_) {
      const int r = link_row_[d.link];
      if (r >= 0) put_row(row0 + r, d);
    }
    row0 += nl;
  }
  if (!pairs_.empty()) {
    for (size_t i = 0; i < pairs_.size(); ++i) (*g)[row0 + i] = self_cutoff_m_;
    self_.Distances(data_, &distances_);
    for (const kinematics::LinkDistance& d : distances_) {
      for (size_t i = 0; i < pairs_.size(); ++i) {
        const auto& p = pairs_[i];
        if ((p.first == d.link && p.second == d.other_link) ||
            (p.second == d.link && p.first == d.other_link)) {
          (*g)[row0 + i] = d.distance;
          kinematics::SelfDistanceGradient(hand_, data_, d, &d_dq);
          dg_dz->block(row0 + i, 6, 1, nd_) = d_dq;
          break;
        }
      }
    }
  }
  return true;
}

}  // namespace trigrasp::opt::internal
