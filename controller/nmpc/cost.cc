#include "controller/nmpc/cost.h"

namespace cablesim::nmpc {

using namespace layout;

TrackingCost::TrackingCost(const LoadCableModel& model, const WeightParams& weights)
    : n_(model.n()), w_(weights) {}

double TrackingCost::state_terms(const CRef& x, const CRef& xr, double scale, Eigen::MatrixXd* Q,
                                 Eigen::VectorXd* q) const {
  const bool lin = Q != nullptr;
  const double k = 2.0 * scale;
  double cost = 0.0;
  // vector blocks with identity Jacobian: (ambient index, tangent index, weight)
  const auto linear_block = [&](int ia, int it, double w) {
    const Vec3 y = x.segment<3>(ia) - xr.segment<3>(ia);
    cost += w * y.squaredNorm();
    if (!lin) return;
    Q->diagonal().segment<3>(it).setConstant(k * w);
    q->segment<3>(it) = (k * w) * y;
  };
  linear_block(kP, kTP, w_.p);
  linear_block(kV, kTV, w_.v);
  linear_block(kW, kTW, w_.w);

  // attitude: y = Log(q_ref^-1 q), J = Jr^-1(y)
  const Vec3 phi = quat_log(quat_mul(quat_conj(xr.segment<4>(kQ)), x.segment<4>(kQ)));
  cost += w_.q * phi.squaredNorm();
  if (lin) {
    const Mat3 J = so3_right_jacobian_inv(phi);
    Q->block<3, 3>(kTQ, kTQ) = (k * w_.q) * J.transpose() * J;
    q->segment<3>(kTQ) = (k * w_.q) * J.transpose() * phi;
  }

  for (int i = 0; i < n_; ++i) {
    // cable direction: ambient residual, J = B(s) (orthonormal, so J^T J = I)
    const Vec3 ys = x.segment<3>(s(i)) - xr.segment<3>(s(i));
    cost += w_.s * ys.squaredNorm();
    if (lin) {
      Q->diagonal().segment<2>(ts(i)).setConstant(k * w_.s);
      q->segment<2>(ts(i)) = (k * w_.s) * sphere_basis(x.segment<3>(s(i))).transpose() * ys;
    }
    linear_block(r(i), tr(i), w_.r);
    linear_block(rdot(i), trdot(i), w_.rdot);
  }
  return scale * cost;
}

double TrackingCost::input_terms(const CRef& u, const CRef& ur, double scale, Eigen::MatrixXd* R,
                                 Eigen::VectorXd* r) const {
  const double k = 2.0 * scale;
  double cost = 0.0;
  for (int i = 0; i < n_; ++i) {
    const Vec3 yc = u.segment<3>(c(i)) - ur.segment<3>(c(i));
    const double yt = u[t(i)] - ur[t(i)];
    cost += w_.c * yc.squaredNorm() + w_.t * yt * yt;
    if (!R) continue;
    R->diagonal().segment<3>(c(i)).setConstant(k * w_.c);
    (*R)(t(i), t(i)) = k * w_.t;
    r->segment<3>(c(i)) = (k * w_.c) * yc;
    (*r)[t(i)] = k * w_.t * yt;
  }
  return scale * cost;
}

}  // namespace cablesim::nmpc
