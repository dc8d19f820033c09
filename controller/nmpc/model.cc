#include "controller/nmpc/model.h"

#include <Eigen/Dense>
#include <cmath>

namespace cablesim::nmpc {

using namespace layout;

// --- manifold helpers ---------------------------------------------------------

Mat32 sphere_basis(const Vec3& s) {
  // cross s with the world axis it is least aligned with
  int axis = 0;
  s.cwiseAbs().minCoeff(&axis);
  const Vec3 b1 = Vec3::Unit(axis).cross(s).normalized();
  Mat32 b;
  b.col(0) = b1;
  b.col(1) = s.cross(b1);
  return b;
}

Vec3 sphere_exp(const Vec3& s, const Vec2& d) {
  const Vec3 w = sphere_basis(s) * d;
  const double th = w.norm();
  if (th < 1e-12) return (s + w).normalized();
  return (std::cos(th) * s + (std::sin(th) / th) * w).normalized();
}

Vec2 sphere_log(const Vec3& s, const Vec3& y) {
  const double c = s.dot(y);
  const Vec3 w = y - c * s;
  const double sn = w.norm();
  const double th = std::atan2(sn, c);
  const double scale = sn > 1e-12 ? th / sn : 1.0;
  return scale * (sphere_basis(s).transpose() * w);
}

Mat3 so3_right_jacobian_inv(const Vec3& phi) {
  const double th = phi.norm();
  const Mat3 k = hat(phi);
  double c2;
  if (th < 1e-5)
    c2 = 1.0 / 12.0;
  else
    c2 = 1.0 / (th * th) - (1.0 + std::cos(th)) / (2.0 * th * std::sin(th));
  return Mat3::Identity() + 0.5 * k + c2 * k * k;
}

Mat43 quat_tangent(const Vec4& q) { return 0.5 * quat_left(q).rightCols<3>(); }

void retract(const CRef& x, const CRef& dx, VRef out) {
  const int n = static_cast<int>((x.size() - kLoad) / kCable);
  out.segment<3>(kP) = x.segment<3>(kP) + dx.segment<3>(kTP);
  out.segment<3>(kV) = x.segment<3>(kV) + dx.segment<3>(kTV);
  out.segment<4>(kQ) = quat_mul(x.segment<4>(kQ), quat_exp(dx.segment<3>(kTQ))).normalized();
  out.segment<3>(kW) = x.segment<3>(kW) + dx.segment<3>(kTW);
  for (int i = 0; i < n; ++i) {
    out.segment<3>(s(i)) = sphere_exp(x.segment<3>(s(i)), dx.segment<2>(ts(i)));
    out.segment<6>(r(i)) = x.segment<6>(r(i)) + dx.segment<6>(tr(i));
  }
}

void local_coordinates(const CRef& x, const CRef& y, VRef dx) {
  const int n = static_cast<int>((x.size() - kLoad) / kCable);
  dx.segment<3>(kTP) = y.segment<3>(kP) - x.segment<3>(kP);
  dx.segment<3>(kTV) = y.segment<3>(kV) - x.segment<3>(kV);
  dx.segment<3>(kTQ) = quat_log(quat_mul(quat_conj(x.segment<4>(kQ)), y.segment<4>(kQ)));
  dx.segment<3>(kTW) = y.segment<3>(kW) - x.segment<3>(kW);
  for (int i = 0; i < n; ++i) {
    dx.segment<2>(ts(i)) = sphere_log(x.segment<3>(s(i)), y.segment<3>(s(i)));
    dx.segment<6>(tr(i)) = y.segment<6>(r(i)) - x.segment<6>(r(i));
  }
}

// --- continuous dynamics ------------------------------------------------------

namespace {

// d (R(q)^T s) / d q for the polynomial rotation R^T s = s - 2w u x s + 2 u x (u x s)
Eigen::Matrix<double, 3, 4> drt_s_dq(const Vec4& q, const Vec3& s) {
  const double w = q[0];
  const Vec3 u = q.tail<3>();
  Eigen::Matrix<double, 3, 4> d;
  d.col(0) = -2.0 * u.cross(s);
  d.rightCols<3>() = 2.0 * w * hat(s) +
                     2.0 * (u.dot(s) * Mat3::Identity() + u * s.transpose() - 2.0 * s * u.transpose());
  return d;
}

}  // namespace

DynamicsJacobian::DynamicsJacobian(int n)
    : dv_ds(3, 3 * n), dw_ds(3, 3 * n), dv_dt(3, n), dw_dt(3, n) {}

LoadCableModel::LoadCableModel(const ModelParams& params)
    : p_(params), n_(params.num_cables()), inertia_inv_(params.load_inertia.inverse()) {}

void LoadCableModel::dynamics(const CRef& x, const CRef& u, VRef xdot,
                              DynamicsJacobian* jac) const {
  const Vec4 q = x.segment<4>(kQ);
  const Vec3 w = x.segment<3>(kW);
  const Mat3 R = quat_to_rot(q);
  const Mat3& I = p_.load_inertia;
  const double inv_m = 1.0 / p_.load_mass;

  // load: sum the cable forces and torques
  Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
  for (int j = 0; j < n_; ++j) {
    const Vec3 sj = x.segment<3>(s(j));
    const double tj = u[t(j)];
    const Vec3 sl = R.transpose() * sj;
    force -= tj * sj;
    torque += tj * sl.cross(p_.attach[j]);
  }
  xdot.segment<3>(kP) = x.segment<3>(kV);
  xdot.segment<3>(kV) = force * inv_m + p_.gravity;
  xdot.segment<4>(kQ) = 0.5 * quat_mul(q, Vec4(0, w.x(), w.y(), w.z()));
  xdot.segment<3>(kW) = inertia_inv_ * (torque - w.cross(I * w));

  // cables: kinematic chain up to the angular jerk
  for (int j = 0; j < n_; ++j) {
    xdot.segment<3>(s(j)) = x.segment<3>(r(j)).cross(x.segment<3>(s(j)));
    xdot.segment<3>(r(j)) = x.segment<3>(rdot(j));
    xdot.segment<3>(rdot(j)) = u.segment<3>(c(j));
  }
  if (!jac) return;

  jac->dq_dq = 0.5 * quat_right(Vec4(0, w.x(), w.y(), w.z()));
  jac->dq_dw = quat_tangent(q);
  jac->dw_dw = inertia_inv_ * (hat(I * w) - hat(w) * I);
  jac->dw_dq.setZero();
  for (int j = 0; j < n_; ++j) {
    const Vec3 sj = x.segment<3>(s(j));
    const double tj = u[t(j)];
    // t_j I^-1 (R^T s_j x rho_j) = t_j m R^T s_j
    const Mat3 m = -inertia_inv_ * hat(p_.attach[j]);
    jac->dw_dq.noalias() += tj * m * drt_s_dq(q, sj);
    jac->dw_ds.middleCols<3>(3 * j) = tj * m * R.transpose();
    jac->dw_dt.col(j) = inertia_inv_ * (R.transpose() * sj).cross(p_.attach[j]);
    jac->dv_ds.middleCols<3>(3 * j) = -tj * inv_m * Mat3::Identity();
    jac->dv_dt.col(j) = -inv_m * sj;
  }
}

// --- discretisation -----------------------------------------------------------

Rk4Sensitivity::Rk4Sensitivity(int n) : load(13, nx(n) + nu(n)), cable(n) {}

Rk4::Rk4(const LoadCableModel& model, int substeps)
    : model_(model),
      substeps_(substeps),
      x_(model.nx()),
      xi_(model.nx()),
      k_(4, Eigen::VectorXd(model.nx())),
      kl_(4, Eigen::Matrix<double, 13, Eigen::Dynamic>(13, model.nx() + model.nu())),
      kc_(4, std::vector<Eigen::Matrix<double, 9, 12>>(model.n())),
      xis_(model.n()),
      jac_(model.n()) {}

// stage derivative k_[st] = f(xi, u) and, with_sens, its sensitivity from the
// stage sensitivity xis_ (chain rule through the block structure of f)
void Rk4::stage(const CRef& xi, const CRef& u, int st, bool with_sens) {
  model_.dynamics(xi, u, k_[st], with_sens ? &jac_ : nullptr);
  if (!with_sens) return;
  const int n = model_.n(), nxa = model_.nx();
  auto& K = kl_[st];
  const auto& X = xis_.load;
  K.topRows<3>() = X.middleRows<3>(kV);
  K.middleRows<3>(kV).setZero();
  K.middleRows<4>(kQ).noalias() = jac_.dq_dq * X.middleRows<4>(kQ);
  K.middleRows<4>(kQ).noalias() += jac_.dq_dw * X.middleRows<3>(kW);
  K.middleRows<3>(kW).noalias() = jac_.dw_dq * X.middleRows<4>(kQ);
  K.middleRows<3>(kW).noalias() += jac_.dw_dw * X.middleRows<3>(kW);
  for (int j = 0; j < n; ++j) {
    // load rows through the cable direction s_j and the tension t_j
    const Eigen::Matrix<double, 3, 12> xs = xis_.cable[j].topRows<3>();
    const Mat3 dv = jac_.dv_ds.middleCols<3>(3 * j), dw = jac_.dw_ds.middleCols<3>(3 * j);
    K.block<3, 9>(kV, s(j)).noalias() += dv * xs.leftCols<9>();
    K.block<3, 3>(kV, nxa + c(j)).noalias() += dv * xs.rightCols<3>();
    K.block<3, 9>(kW, s(j)).noalias() += dw * xs.leftCols<9>();
    K.block<3, 3>(kW, nxa + c(j)).noalias() += dw * xs.rightCols<3>();
    K.block<3, 1>(kV, nxa + t(j)) += jac_.dv_dt.col(j);
    K.block<3, 1>(kW, nxa + t(j)) += jac_.dw_dt.col(j);
    // cable rows: s_dot = r x s, r_dot = rdot, rdot_dot = c
    const auto& Xc = xis_.cable[j];
    auto& Kc = kc_[st][j];
    Kc.topRows<3>().noalias() = hat(xi.segment<3>(r(j))) * Xc.topRows<3>();
    Kc.topRows<3>().noalias() -= hat(xi.segment<3>(s(j))) * Xc.middleRows<3>(3);
    Kc.middleRows<3>(3) = Xc.bottomRows<3>();
    Kc.bottomRows<3>().setZero();
    Kc.block<3, 3>(6, 9).setIdentity();
  }
}

void Rk4::integrate(const CRef& x, const CRef& u, double dt, VRef x_next, Rk4Sensitivity* sens) {
  const int n = model_.n();
  const double h = dt / substeps_;
  const bool ws = sens != nullptr;
  Rk4Sensitivity& S = ws ? *sens : xis_;  // S is only touched when ws
  x_ = x;
  if (ws) {
    S.load.setZero();
    S.load.leftCols<13>().setIdentity();
    for (int j = 0; j < n; ++j) {
      S.cable[j].setZero();
      S.cable[j].leftCols<9>().setIdentity();
    }
  }
  static constexpr double a[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  for (int step = 0; step < substeps_; ++step) {
    for (int st = 0; st < 4; ++st) {
      // stage point x + a h k_prev and its sensitivity S + a h K_prev
      if (st == 0) {
        xi_ = x_;
      } else {
        xi_ = x_ + (a[st] * h) * k_[st - 1];
      }
      if (ws) {
        if (st == 0) {
          xis_.load = S.load;
          for (int j = 0; j < n; ++j) xis_.cable[j] = S.cable[j];
        } else {
          xis_.load = S.load + (a[st] * h) * kl_[st - 1];
          for (int j = 0; j < n; ++j) xis_.cable[j] = S.cable[j] + (a[st] * h) * kc_[st - 1][j];
        }
      }
      stage(xi_, u, st, ws);
    }
    for (int st = 0; st < 4; ++st) {
      x_ += (b[st] * h) * k_[st];
      if (ws) {
        S.load += (b[st] * h) * kl_[st];
        for (int j = 0; j < n; ++j) S.cable[j] += (b[st] * h) * kc_[st][j];
      }
    }
    // back onto the manifolds: y / |y| with Jacobian (I - y y^T / |y|^2) / |y|
    const double nq = x_.segment<4>(kQ).norm();
    x_.segment<4>(kQ) /= nq;
    if (ws) {
      // xis_ is free here and serves as the product buffer
      const Vec4 qn = x_.segment<4>(kQ);
      const Mat4 N = (Mat4::Identity() - qn * qn.transpose()) / nq;
      xis_.load.topRows<4>().noalias() = N * S.load.middleRows<4>(kQ);
      S.load.middleRows<4>(kQ) = xis_.load.topRows<4>();
    }
    for (int j = 0; j < n; ++j) {
      const double ns = x_.segment<3>(s(j)).norm();
      x_.segment<3>(s(j)) /= ns;
      if (ws) {
        const Vec3 sn = x_.segment<3>(s(j));
        const Mat3 N = (Mat3::Identity() - sn * sn.transpose()) / ns;
        const Eigen::Matrix<double, 3, 12> top = N * S.cable[j].topRows<3>();
        S.cable[j].topRows<3>() = top;
      }
    }
  }
  x_next = x_;
}

TangentLinearization::TangentLinearization(int n) : n_(n), t_(12, nx(n) + nu(n)) {}

void TangentLinearization::compute(const CRef& x, const CRef& x_next, const CRef& phi,
                                   const Rk4Sensitivity& sens, Eigen::MatrixXd& A,
                                   Eigen::MatrixXd& B, VRef gap) {
  const int nua = nu(n_);
  local_coordinates(x_next, phi, gap);

  // load rows: D_load * dPhi_load, with D_q the derivative of the quaternion log
  const Vec4 qphi = phi.segment<4>(kQ);
  const Eigen::Matrix<double, 3, 4> Dq =
      2.0 * so3_right_jacobian_inv(gap.segment<3>(kTQ)) * quat_left(qphi).transpose().bottomRows<3>();
  t_.topRows<6>() = sens.load.topRows<6>();
  t_.middleRows<3>(6).noalias() = Dq * sens.load.middleRows<4>(kQ);
  t_.bottomRows<3>() = sens.load.middleRows<3>(kW);

  // load rows times the retraction derivative E of the current node
  A.topLeftCorner(12, 6) = t_.leftCols<6>();
  A.block(0, kTQ, 12, 3).noalias() = t_.middleCols<4>(kQ) * quat_tangent(x.segment<4>(kQ));
  A.block(0, kTW, 12, 3) = t_.middleCols<3>(kW);
  for (int j = 0; j < n_; ++j) {
    A.block(0, ts(j), 12, 2).noalias() = t_.middleCols<3>(s(j)) * sphere_basis(x.segment<3>(s(j)));
    A.block(0, tr(j), 12, 6) = t_.middleCols<6>(r(j));
  }
  B.topRows(12) = t_.rightCols(nua);

  // cable rows: only their own block
  for (int j = 0; j < n_; ++j) {
    const Mat32 bn = sphere_basis(x_next.segment<3>(s(j)));
    const Mat32 bx = sphere_basis(x.segment<3>(s(j)));
    const auto& Sc = sens.cable[j];
    Eigen::Matrix<double, 8, 12> m;
    m.topRows<2>().noalias() = bn.transpose() * Sc.topRows<3>();
    m.bottomRows<6>() = Sc.bottomRows<6>();
    A.block<8, 2>(ts(j), ts(j)).noalias() = m.leftCols<3>() * bx;
    A.block<8, 6>(ts(j), tr(j)) = m.middleCols<6>(3);
    B.block<8, 3>(ts(j), c(j)) = m.rightCols<3>();
  }
}

}  // namespace cablesim::nmpc
