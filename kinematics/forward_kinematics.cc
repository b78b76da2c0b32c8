#include "kinematics/forward_kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "math/skew.h"

namespace trigrasp::kinematics {

namespace {

void PadJacobiansImpl(const HandModel& model, HandData* data) {
  const int nd = model.num_dofs();
  const auto& joint_dof = model.joint_dof();
  const auto& joint_mult = model.joint_multiplier();
  for (int p = 0; p < model.num_pads(); ++p) {
    PadKinematics& k = data->pads[p];
    k.Jp_q.setZero(3, nd);
    k.Jn_q.setZero(3, nd);
    for (int j : model.ancestor_joints(model.pad(p).link)) {
      const Eigen::Vector3d& a = data->axis_H[j];
      const int d = joint_dof[j];
      const double m = joint_mult[j];
      if (model.link(model.joint_link(j)).joint_type == JointType::kRevolute) {
        k.Jp_q.col(d) += m * a.cross(k.p_HP - data->origin_H[j]);
        k.Jn_q.col(d) += m * a.cross(k.nhat_HP);
      } else {
        k.Jp_q.col(d) += m * a;
      }
    }
  }
  data->jacobians_valid = true;
}

template <typename QVector>
void ForwardKinematicsImpl(const HandModel& model, const QVector& q, HandData* data,
                           FkLevel level) {
  if (data == nullptr) throw std::invalid_argument("ForwardKinematics: data is null");
  const int nd = model.num_dofs();
  if (q.size() != nd) {
    throw std::invalid_argument("ForwardKinematics: q has size " + std::to_string(q.size()) +
                                ", expected " + std::to_string(nd));
  }
  if (data->num_dofs != nd || static_cast<int>(data->X_HL.size()) != model.num_links() ||
      static_cast<int>(data->joint_values.size()) != model.num_joints() ||
      static_cast<int>(data->pads.size()) != model.num_pads()) {
    throw std::invalid_argument("ForwardKinematics: data was sized for another hand");
  }
  data->q = q;
  const auto& joint_dof = model.joint_dof();
  const auto& joint_mult = model.joint_multiplier();
  const Eigen::VectorXd& offset = model.coupling_offset();
  for (int j = 0; j < model.num_joints(); ++j) {
    data->joint_values[j] = joint_mult[j] * q[joint_dof[j]] + offset[j];
  }
  // Link poses, parents first.
  const int nl = model.num_links();
  for (int i = 0; i < nl; ++i) {
    const Link& link = model.link(i);
    if (link.parent < 0) {
      data->X_HL[i].setIdentity();
      continue;
    }
    Eigen::Isometry3d& X = data->X_HL[i];
    X = data->X_HL[link.parent] * link.X_PJ;
    if (link.joint >= 0) {
      const double v = data->joint_values[link.joint];
      if (link.joint_type == JointType::kRevolute) {
        X.linear() = X.linear() * Eigen::AngleAxisd(v, link.axis_J).toRotationMatrix();
      } else {
        X.translation() += X.linear() * (v * link.axis_J);
      }
      data->axis_H[link.joint] = X.linear() * link.axis_J;
      data->origin_H[link.joint] = X.translation();
    }
  }
  // Pads.
  for (int p = 0; p < model.num_pads(); ++p) {
    const Pad& pad = model.pad(p);
    PadKinematics& k = data->pads[p];
    const Eigen::Isometry3d& X = data->X_HL[pad.link];
    k.p_HP = X * pad.p_LP;
    k.nhat_HP = X.linear() * pad.nhat_LP;
  }
  data->jacobians_valid = false;
  if (level == FkLevel::kPadJacobians) PadJacobiansImpl(model, data);
}

}  // namespace

HandData::HandData(const HandModel& model)
    : num_dofs(model.num_dofs()),
      q(DofVector::Zero(model.num_dofs())),
      joint_values(model.num_joints(), 0.0),
      X_HL(model.num_links(), Eigen::Isometry3d::Identity()),
      axis_H(model.num_joints(), Eigen::Vector3d::UnitZ()),
      origin_H(model.num_joints(), Eigen::Vector3d::Zero()),
      pads(model.num_pads()) {
  for (auto& p : pads) {
    p.Jp_q.setZero(3, model.num_dofs());
    p.Jn_q.setZero(3, model.num_dofs());
  }
}

void ForwardKinematics(const HandModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       HandData* data, FkLevel level) {
  ForwardKinematicsImpl(model, q, data, level);
}

void PadJacobians(const HandModel& model, HandData* data) {
  if (data == nullptr) throw std::invalid_argument("PadJacobians: data is null");
  if (data->num_dofs != model.num_dofs() ||
      static_cast<int>(data->pads.size()) != model.num_pads() ||
      static_cast<int>(data->axis_H.size()) != model.num_joints()) {
    throw std::invalid_argument("PadJacobians: data was sized for another hand");
  }
  PadJacobiansImpl(model, data);
}

Eigen::Isometry3d ApplyWristTwist(const Eigen::Isometry3d& X_OH,
                                  const Eigen::Matrix<double, 6, 1>& xi) {
  Eigen::Isometry3d X = X_OH;
  X.translation() += xi.head<3>();
  const Eigen::Vector3d w = xi.tail<3>();
  const double angle = w.norm();
  if (angle > 0) {
    X.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * X_OH.linear();
  }
  return X;
}

void PadInObjectFrame(const HandModel& model, const HandData& data, const Eigen::Isometry3d& X_OH,
                      PadId pad, PadInObject* out) {
  if (!data.jacobians_valid) {
    throw std::invalid_argument("PadInObjectFrame: data holds no Jacobians (FkLevel::kPoses)");
  }
  const PadKinematics& k = data.pads[static_cast<int>(pad)];
  const Eigen::Matrix3d& R = X_OH.linear();
  out->p_OP = X_OH * k.p_HP;
  out->nhat_OP = R * k.nhat_HP;
  out->Jp_q.noalias() = R * k.Jp_q;
  out->Jn_q.noalias() = R * k.Jn_q;
  (void)model;
  out->Jp_wrist.leftCols<3>().setIdentity();
  out->Jp_wrist.rightCols<3>() = -math::Skew(out->p_OP - X_OH.translation());
  out->Jn_wrist.leftCols<3>().setZero();
  out->Jn_wrist.rightCols<3>() = -math::Skew(out->nhat_OP);
}

void PointJacobian(const HandModel& model, const HandData& data, int link,
                   const Eigen::Vector3d& p_H, DofJacobian* J) {
  if (link < 0 || link >= model.num_links()) {
    throw std::invalid_argument("PointJacobian: link index " + std::to_string(link) +
                                " out of range");
  }
  J->setZero(3, model.num_dofs());
  for (int j : model.ancestor_joints(link)) {
    const Eigen::Vector3d& a = data.axis_H[j];
    const int d = model.joint_dof()[j];
    const double m = model.joint_multiplier()[j];
    if (model.link(model.joint_link(j)).joint_type == JointType::kRevolute) {
      J->col(d) += m * a.cross(p_H - data.origin_H[j]);
    } else {
      J->col(d) += m * a;
    }
  }
}

}  // namespace trigrasp::kinematics
