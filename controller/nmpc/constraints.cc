#include "controller/nmpc/constraints.h"

#include <cmath>
#include <limits>

#include "controller/nmpc/uav_reference.h"

namespace cablesim::nmpc {

using namespace layout;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// the types of Constraints::G_ and F_
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

// G: the load accelerations' Jacobian in tangent coordinates; dtheta through
// dq/dtheta, ds_j through the sphere basis
void acceleration_jacobian(const CRef& x, const Vec4& q, const DynamicsJacobian& jac, int n,
                           int ntx, Mat6X& G) {
  G.setZero();
  G.block<3, 3>(3, kTQ).noalias() = jac.dw_dq * quat_tangent(q);
  G.block<3, 3>(3, kTW) = jac.dw_dw;
  for (int j = 0; j < n; ++j) {
    const Mat32 bj = sphere_basis(x.segment<3>(s(j)));
    G.block<3, 2>(0, ts(j)).noalias() = jac.dv_ds.middleCols<3>(3 * j) * bj;
    G.block<3, 2>(3, ts(j)).noalias() = jac.dw_ds.middleCols<3>(3 * j) * bj;
    G.block<3, 1>(0, ntx + t(j)) = jac.dv_dt.col(j);
    G.block<3, 1>(3, ntx + t(j)) = jac.dw_dt.col(j);
  }
}

// F: the Jacobian of UAV i's thrust f_i from G, with s_i and its sphere basis b_i:
// d f_i = m_i (d v_dot + R (d omega_dot x rho) + ...) - d(t_i s_i)
void thrust_jacobian(const ModelParams& mp, const CRef& x, const CRef& u, const Mat3& R,
                     const Vec3& w, const Vec3& wdot, const Vec3& si, const Mat32& bi, int i,
                     int ntx, const Mat6X& G, Mat3X& F) {
  const double mi = mp.uav_mass[i], l = mp.cable_length[i];
  const Vec3& rho = mp.attach[i];
  const Vec3 ri = x.segment<3>(r(i)), rdi = x.segment<3>(rdot(i));
  const Mat3 M = -R * hat(rho);
  F.noalias() = mi * G.topRows<3>();
  F.noalias() += (mi * M) * G.bottomRows<3>();
  const Vec3 wv = wdot.cross(rho) + w.cross(w.cross(rho));
  F.block<3, 3>(0, kTQ) -= mi * R * hat(wv);
  F.block<3, 3>(0, kTW) +=
      mi * R * (w.dot(rho) * Mat3::Identity() + w * rho.transpose() - 2.0 * rho * w.transpose());
  const Mat3 dsi = -mi * l * (hat(rdi) + hat(ri) * hat(ri)) - u[t(i)] * Mat3::Identity();
  F.block<3, 2>(0, ts(i)) += dsi * bi;
  F.block<3, 3>(0, tr(i)) -=
      mi * l * (ri.dot(si) * Mat3::Identity() + ri * si.transpose() - 2.0 * si * ri.transpose());
  F.block<3, 3>(0, trdot(i)) += mi * l * hat(si);
  F.block<3, 1>(0, ntx + t(i)) -= si;
}

// thrust norm and sigma (thrust along the cable) rows of every UAV from the state
// derivative xdot; their Jacobians through G and F when C is given
void thrust_sigma_rows(const ConstraintParams& p, const ModelParams& mp, const CRef& x,
                       const CRef& u, const Mat3& R, const Eigen::VectorXd& xdot, int n, int ntx,
                       int nu, int thrust_row0, int sigma_row0, const Mat6X& G, Mat3X& F,
                       VRef g, Eigen::MatrixXd* C, Eigen::MatrixXd* D) {
  const Vec3 vdot = xdot.segment<3>(kV), wdot = xdot.segment<3>(kW);
  const Vec3 w = x.segment<3>(kW);
  for (int i = 0; i < n; ++i) {
    const UavKinematics kin = uav_kinematics(mp, x, u, vdot, wdot, i);
    const Vec3 si = x.segment<3>(s(i));
    const double fn = kin.f.norm();
    if (p.thrust.enabled) g[thrust_row0 + i] = fn;
    if (p.sigma.enabled) g[sigma_row0 + i] = kin.f.dot(si);
    if (C == nullptr) continue;
    const Mat32 bi = sphere_basis(si);
    thrust_jacobian(mp, x, u, R, w, wdot, si, bi, i, ntx, G, F);
    if (p.thrust.enabled) {
      const Vec3 fh = fn > 1e-12 ? Vec3(kin.f / fn) : Vec3::Zero();
      C->row(thrust_row0 + i).noalias() = fh.transpose() * F.leftCols(ntx);
      D->row(thrust_row0 + i).noalias() = fh.transpose() * F.rightCols(nu);
    }
    if (p.sigma.enabled) {
      C->row(sigma_row0 + i).noalias() = si.transpose() * F.leftCols(ntx);
      C->block<1, 2>(sigma_row0 + i, ts(i)) += kin.f.transpose() * bi;
      D->row(sigma_row0 + i).noalias() = si.transpose() * F.rightCols(nu);
    }
  }
}

// cable direction in the load frame: d(R^T s)/dtheta = hat(R^T s)
void cable_z_rows(const CRef& x, const Mat3& R, int n, int& row, VRef g, Eigen::MatrixXd* C) {
  for (int i = 0; i < n; ++i, ++row) {
    const Vec3 si = x.segment<3>(s(i));
    const Vec3 sl = R.transpose() * si;
    g[row] = sl.z();
    if (C == nullptr) continue;
    C->block<1, 3>(row, kTQ) = hat(sl).row(2);
    C->block<1, 2>(row, ts(i)) = R.col(2).transpose() * sphere_basis(si);
  }
}

// distance of UAV i from the line of cable j:
// w = (p_i - p_j) x s_j = R (rho_i - rho_j) x s_j - l_i s_i x s_j
void distance_rows(const ModelParams& mp, const CRef& x, const Mat3& R, int n, int& row, VRef g,
                   Eigen::MatrixXd* C) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const Vec3 si = x.segment<3>(s(i)), sj = x.segment<3>(s(j));
      const Vec3 rd = R * (mp.attach[i] - mp.attach[j]);
      const double li = mp.cable_length[i];
      const Vec3 wv = rd.cross(sj) - li * si.cross(sj);
      const double d = wv.norm();
      g[row] = d;
      if (C != nullptr) {
        // (no direction at d = 0: the row's entries are zero)
        const Vec3 wh = d > 1e-12 ? Vec3(wv / d) : Vec3::Zero();
        C->block<1, 3>(row, kTQ) =
            wh.transpose() * hat(sj) * R * hat(mp.attach[i] - mp.attach[j]);
        C->block<1, 2>(row, ts(i)) = (li * wh.transpose() * hat(sj)) * sphere_basis(si);
        C->block<1, 2>(row, ts(j)) = (wh.transpose() * (hat(rd) - li * hat(si))) * sphere_basis(sj);
      }
      ++row;
    }
  }
}

// input rows: tensions and cable jerks, D an identity pick when jac
void input_rows(const ConstraintParams& p, const CRef& u, int n, bool jac, int& row, VRef g,
                Eigen::MatrixXd* D) {
  if (p.tension.enabled) {
    for (int i = 0; i < n; ++i, ++row) {
      g[row] = u[t(i)];
      if (jac) (*D)(row, t(i)) = 1.0;
    }
  }
  if (p.cable_jerk.enabled) {
    for (int i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a, ++row) {
        g[row] = u[c(i) + a];
        if (jac) (*D)(row, c(i) + a) = 1.0;
      }
    }
  }
}

}  // namespace

Constraints::Constraints(const LoadCableModel& model, const ConstraintParams& params)
    : model_(model),
      p_(params),
      n_(model.n()),
      xdot_(model.nx()),
      jac_(model.n()),
      G_(6, model.ntx() + model.nu()),
      F_(3, model.ntx() + model.nu()) {
  const int n = n_;
  rows_terminal_ = (p_.cable_z.enabled ? n : 0) + (p_.distance.enabled ? n * (n - 1) : 0);
  rows_input_ = (p_.tension.enabled ? n : 0) + (p_.cable_jerk.enabled ? 3 * n : 0);
  rows_stage_ = rows_terminal_ + (p_.thrust.enabled ? n : 0) + (p_.sigma.enabled ? n : 0) + rows_input_;
}

void Constraints::set_bounds(const ConstraintParams& params) {
  const ConstraintParams old = p_;
  p_ = params;
  p_.thrust.enabled = old.thrust.enabled;
  p_.distance.enabled = old.distance.enabled;
  p_.cable_z.enabled = old.cable_z.enabled;
  p_.sigma.enabled = old.sigma.enabled;
  p_.tension.enabled = old.tension.enabled;
  p_.cable_jerk.enabled = old.cable_jerk.enabled;
}

bool Constraints::bounds_consistent() const {
  const auto pen = [](const SlackPenalty& s) {
    return std::isfinite(s.l1) && std::isfinite(s.quadratic) && s.l1 >= 0 && s.quadratic >= 0;
  };
  const auto ok = [](bool enabled, bool valid) { return !enabled || valid; };
  const auto& c = p_;
  // written so that NaN bounds fail
  return ok(c.thrust.enabled, c.thrust.min <= c.thrust.max && pen(c.thrust.slack)) &&
         ok(c.distance.enabled, std::isfinite(c.distance.min_distance) && pen(c.distance.slack)) &&
         ok(c.cable_z.enabled, std::isfinite(c.cable_z.s_z_max) && pen(c.cable_z.slack)) &&
         ok(c.sigma.enabled, std::isfinite(c.sigma.sigma_max) && pen(c.sigma.slack)) &&
         ok(c.tension.enabled, c.tension.min <= c.tension.max && pen(c.tension.slack)) &&
         ok(c.cable_jerk.enabled, c.cable_jerk.max >= 0 && pen(c.cable_jerk.slack));
}

void Constraints::bounds(bool terminal, VRef lower, VRef upper, VRef l1, VRef quadratic) const {
  int row = 0;
  const auto put = [&](int count, double lo, double hi, const SlackPenalty& pen) {
    lower.segment(row, count).setConstant(lo);
    upper.segment(row, count).setConstant(hi);
    l1.segment(row, count).setConstant(pen.l1);
    quadratic.segment(row, count).setConstant(pen.quadratic);
    row += count;
  };
  const int n = n_;
  if (!terminal && p_.thrust.enabled) put(n, p_.thrust.min, p_.thrust.max, p_.thrust.slack);
  if (!terminal && p_.sigma.enabled) put(n, -kInf, p_.sigma.sigma_max, p_.sigma.slack);
  if (p_.cable_z.enabled) put(n, -kInf, p_.cable_z.s_z_max, p_.cable_z.slack);
  if (p_.distance.enabled) put(n * (n - 1), p_.distance.min_distance, kInf, p_.distance.slack);
  if (!terminal && p_.tension.enabled) put(n, p_.tension.min, p_.tension.max, p_.tension.slack);
  if (!terminal && p_.cable_jerk.enabled)
    put(3 * n, -p_.cable_jerk.max, p_.cable_jerk.max, p_.cable_jerk.slack);
}

void Constraints::evaluate(const CRef& x, const CRef& u, bool terminal, VRef g,
                           Eigen::MatrixXd* C, Eigen::MatrixXd* D) {
  const int n = n_, ntx = model_.ntx();
  const ModelParams& mp = model_.params();
  const bool jac = C != nullptr;
  const Vec4 q = x.segment<4>(kQ);
  const Mat3 R = quat_to_rot(q);
  int row = 0;

  // thrust and sigma rows need the load accelerations and their Jacobian G
  const bool thrust_rows = !terminal && (p_.thrust.enabled || p_.sigma.enabled);
  if (thrust_rows) {
    model_.dynamics(x, u, xdot_, jac ? &jac_ : nullptr);
    if (jac) acceleration_jacobian(x, q, jac_, n, ntx, G_);
  }
  const int thrust_row0 = row;
  const int sigma_row0 = thrust_row0 + (!terminal && p_.thrust.enabled ? n : 0);
  if (thrust_rows)
    thrust_sigma_rows(p_, mp, x, u, R, xdot_, n, ntx, model_.nu(), thrust_row0, sigma_row0, G_,
                      F_, g, C, D);
  if (!terminal) row = sigma_row0 + (p_.sigma.enabled ? n : 0);

  if (p_.cable_z.enabled) cable_z_rows(x, R, n, row, g, C);
  if (p_.distance.enabled) distance_rows(mp, x, R, n, row, g, C);
  if (terminal) return;
  input_rows(p_, u, n, jac, row, g, D);
}

}  // namespace cablesim::nmpc
