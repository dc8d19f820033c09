#include "controller/nmpc/consistent_reference.h"

#include <Eigen/Dense>

namespace cablesim::nmpc {

using namespace layout;

ConsistentReference::ConsistentReference(const ModelParams& model, const std::vector<Vec3>& nominal_forces)
    : p_(model), n_(model.num_cables()), f_(3 * model.num_cables()), t_(model.num_cables()) {
  // A maps the stacked forces to the wrench about the CoM (load frame); the
  // pseudo-inverse keeps the minimum norm also when A is rank-deficient (two
  // cables: no torque about the line through their attach points)
  Eigen::MatrixXd A(6, 3 * n_);
  Eigen::VectorXd fnom(3 * n_);
  for (int i = 0; i < n_; ++i) {
    A.block<3, 3>(0, 3 * i).setIdentity();
    A.block<3, 3>(3, 3 * i) = hat(p_.attach[i]);
    fnom.segment<3>(3 * i) = nominal_forces[i];
  }
  pinv_ = A.completeOrthogonalDecomposition().pseudoInverse();
  internal_ = fnom - pinv_ * (A * fnom);
  for (auto& s : s_) s.assign(n_, Vec3::UnitZ());
}

void ConsistentReference::cables(const LoadMotion& m, double* t, Vec3* s) {
  const Mat3 R = quat_to_rot(m.q.normalized());
  const Mat3& I = p_.load_inertia;
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = R.transpose() * (p_.load_mass * (m.a - p_.gravity));
  w.tail<3>() = I * m.wdot + m.w.cross(I * m.w);
  f_.noalias() = pinv_ * w;
  f_ += internal_;
  for (int i = 0; i < n_; ++i) {
    const Vec3 fw = R * f_.segment<3>(3 * i);
    t[i] = fw.norm();
    // a slack cable has no direction: hang it vertically
    s[i] = t[i] > 1e-9 ? Vec3(-fw / t[i]) : Vec3(-Vec3::UnitZ());
  }
}

void ConsistentReference::node(const LoadMotion* m, double d, VRef x, Eigen::VectorXd* u) {
  // the middle time last: its tensions are the ones kept
  for (int j : {0, 1, 3, 4, 2}) cables(m[j], t_.data(), s_[j].data());
  x.segment<3>(kP) = m[2].p;
  x.segment<3>(kV) = m[2].v;
  x.segment<4>(kQ) = m[2].q;
  x.segment<3>(kW) = m[2].w;
  for (int i = 0; i < n_; ++i) {
    const Vec3 &s0 = s_[2][i];
    const Vec3 ds = (s_[3][i] - s_[1][i]) / (2 * d);
    const Vec3 dds = (s_[3][i] - 2 * s0 + s_[1][i]) / (d * d);
    const Vec3 ddds = (s_[4][i] - 2 * s_[3][i] + 2 * s_[1][i] - s_[0][i]) / (2 * d * d * d);
    x.segment<3>(s(i)) = s0;
    x.segment<3>(r(i)) = s0.cross(ds);
    x.segment<3>(rdot(i)) = s0.cross(dds);
    if (!u) continue;
    u->segment<3>(c(i)) = ds.cross(dds) + s0.cross(ddds);
    (*u)[t(i)] = t_[i];
  }
}

}  // namespace cablesim::nmpc
