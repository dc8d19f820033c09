#include "controller/cooperative.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cablesim::controller {

namespace {

constexpr double kG = 9.81;  // m/s^2

void require_positive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(field + " must be finite and > 0 (got " + std::to_string(v) + ")");
  }
}

// the norm of v at most len
Vec3 clipped(const Vec3& v, double len) {
  const double n = v.norm();
  return n > len ? Vec3(v * (len / n)) : v;
}

}  // namespace

void CooperativeParams::validate() const {
  const size_t n = attach.size();
  if (n < 2 || n > static_cast<size_t>(kMaxCables)) {
    throw std::invalid_argument("the cooperative controller takes 2 to " + std::to_string(kMaxCables) +
                                " cables (got " + std::to_string(n) + ")");
  }
  if (cable_length.size() != n || uav_mass.size() != n) {
    throw std::invalid_argument("the cooperative controller needs one cable length and UAV mass per cable");
  }
  require_positive(load_mass, "load.mass");
  for (int k = 0; k < 3; ++k) require_positive(load_inertia[k], "load.inertia[" + std::to_string(k) + "]");
  for (size_t i = 0; i < n; ++i) {
    require_positive(cable_length[i], "cable_length of uavs[" + std::to_string(i) + "]");
    require_positive(uav_mass[i], "mass of uavs[" + std::to_string(i) + "]");
    if (!attach[i].allFinite()) throw std::invalid_argument("attach of uavs[" + std::to_string(i) + "] is not finite");
  }
  require_positive(tension_floor, "controller.tension_floor");
  require_positive(gains.position_frequency, "controller.gains.position_frequency");
  require_positive(gains.position_damping, "controller.gains.position_damping");
  require_positive(gains.attitude_frequency, "controller.gains.attitude_frequency");
  require_positive(gains.attitude_damping, "controller.gains.attitude_damping");
  require_positive(gains.max_position_error, "controller.gains.max_position_error");
}

LoadWrench load_wrench(const CooperativeParams& p, const LoadMeasurement& x, const LoadSetpoint& r) {
  const CooperativeGains& g = p.gains;
  LoadWrench w;
  // translation: PD on the clipped position error, feedforward m (a_d + g e3)
  const double m = p.load_mass, wp = g.position_frequency;
  const double kp = m * wp * wp, kd = 2 * g.position_damping * m * wp;
  w.e_p = x.p - r.p;
  const Vec3 e_v = x.v - r.v;
  w.force = m * (r.a + Vec3(0, 0, kG)) - kp * clipped(w.e_p, g.max_position_error) - kd * e_v;
  // rotation: the large-angle error of the inner loops, per load axis gains
  const Vec3& J = p.load_inertia;
  const double wa = g.attitude_frequency;
  const Vec3 kR = J * (wa * wa), kW = J * (2 * g.attitude_damping * wa);
  w.e_R = attitude_error(x.q, r.q).e_R;
  const Vec3 e_W = angular_rate_error(x.q, r.q, x.omega, r.omega);
  // the reference's rate and acceleration in the load's frame
  const Mat3 Re = quat_to_rot(x.q).transpose() * quat_to_rot(r.q);
  const Vec3 Wd = Re * r.omega, Wd_dot = Re * r.omega_dot;
  const Vec3 JW = J.cwiseProduct(x.omega);
  w.moment = -kR.cwiseProduct(w.e_R) - kW.cwiseProduct(e_W) + x.omega.cross(JW) -
             J.cwiseProduct(x.omega.cross(Wd) - Wd_dot);
  return w;
}

Vec3 attach_acceleration(const LoadSetpoint& r, const Vec3& rho) {
  return r.a + quat_to_rot(r.q) * (r.omega_dot.cross(rho) + r.omega.cross(r.omega.cross(rho)));
}

CableForceSplit::CableForceSplit(const std::vector<Vec3>& attach, double floor)
    : n_(static_cast<int>(attach.size())), floor_(floor), rho_(attach), active_(attach.size(), 0) {
  if (n_ < 2 || n_ > kMaxCables) throw std::invalid_argument("CableForceSplit takes 2 to 10 cables");
  if (!(floor > 0) || !std::isfinite(floor)) throw std::invalid_argument("CableForceSplit: the floor must be > 0");
  active_list_.reserve(n_);
}

void CableForceSplit::solve_active(const Vec3& up) {
  const int rows = 6 + static_cast<int>(active_list_.size()), cols = 3 * n_;
  A_.setZero(rows, cols);
  for (int i = 0; i < n_; ++i) {
    A_.block<3, 3>(0, 3 * i).setIdentity();
    A_.block<3, 3>(3, 3 * i) = hat(rho_[i]);
  }
  b_.conservativeResize(rows);
  for (size_t k = 0; k < active_list_.size(); ++k) {
    A_.block<1, 3>(6 + k, 3 * active_list_[k]) = up.transpose();
    b_[6 + k] = floor_;
  }
  // pseudo-inverse of the Gram matrix: rank-deficient rows (two cables) dropped
  G_.noalias() = A_ * A_.transpose();
  eig_.compute(G_);
  const auto& d = eig_.eigenvalues();
  const double tol = 1e-10 * d.cwiseAbs().maxCoeff();
  lambda_.noalias() = eig_.eigenvectors().transpose() * b_;
  for (int k = 0; k < rows; ++k) lambda_[k] = d[k] > tol ? lambda_[k] / d[k] : 0.0;
  lambda_ = eig_.eigenvectors() * lambda_;
  nu_.noalias() = A_.transpose() * lambda_;
}

CableForceSplit::Result CableForceSplit::split(const Vec4& q, const Vec3& force_world, const Vec3& moment_load,
                                               std::vector<Vec3>& mu) {
  const Mat3 R = quat_to_rot(q);
  const Vec3 up = R.transpose() * Vec3::UnitZ();
  Result res;
  b_.resize(6);
  b_.head<3>() = R.transpose() * force_world;
  b_.segment<3>(3) = moment_load;
  const Eigen::Matrix<double, 6, 1> wrench = b_.head<6>();
  std::fill(active_.begin(), active_.end(), 0);
  active_list_.clear();
  const double tol = 1e-9 * (1 + floor_);
  res.converged = false;
  // active set: add the cable furthest below the floor, else drop the floor
  // whose multiplier is most negative, until neither exists
  for (res.iterations = 1; res.iterations <= 3 * n_ + 3; ++res.iterations) {
    solve_active(up);
    int add = -1, drop = -1;
    double worst = tol, most_negative = -1e-12;
    for (int i = 0; i < n_; ++i) {
      const double below = floor_ - up.dot(nu_.segment<3>(3 * i));
      if (!active_[i] && below > worst) {
        worst = below;
        add = i;
      }
    }
    for (size_t k = 0; add < 0 && k < active_list_.size(); ++k) {
      if (lambda_[6 + k] < most_negative) {
        most_negative = lambda_[6 + k];
        drop = static_cast<int>(k);
      }
    }
    if (add >= 0) {
      active_[add] = 1;
      active_list_.push_back(add);
    } else if (drop >= 0) {
      active_[active_list_[drop]] = 0;
      active_list_.erase(active_list_.begin() + drop);
    } else {
      res.converged = true;
      break;
    }
  }
  if (!res.converged) res.iterations = 3 * n_ + 3;
  res.active_floors = static_cast<int>(active_list_.size());
  res.wrench_residual = (A_.topRows<6>() * nu_ - wrench).norm();
  for (int i = 0; i < n_; ++i) mu[i] = R * nu_.segment<3>(3 * i);
  return res;
}

CooperativeController::CooperativeController(const CooperativeParams& p)
    : p_((p.validate(), p)), split_(p.attach, p.tension_floor) {}

CooperativeOutput CooperativeController::make_output() const {
  const size_t n = p_.attach.size();
  CooperativeOutput o;
  o.cable_force.assign(n, Vec3::Zero());
  o.cable_direction.assign(n, Vec3(0, 0, -1));
  o.tension.assign(n, 0.0);
  o.uav.assign(n, Reference{});
  return o;
}

void CooperativeController::step(const LoadMeasurement& x, const LoadSetpoint& r, const std::vector<double>& heading,
                                 CooperativeOutput& out) {
  out.wrench = load_wrench(p_, x, r);
  out.split = split_.split(x.q, out.wrench.force, out.wrench.moment, out.cable_force);
  const Mat3 R = quat_to_rot(x.q);
  for (size_t i = 0; i < p_.attach.size(); ++i) {
    // the floor keeps mu_i . e3 >= floor > 0: the tension is never zero
    const Vec3& mu = out.cable_force[i];
    const double t = mu.norm();
    const Vec3 s = -mu / t;
    out.tension[i] = t;
    out.cable_direction[i] = s;
    // the UAV where its cable points along s from the measured attach point,
    // moving with it; the cable's pull on the UAV (t s) fed forward
    const Vec3& rho = p_.attach[i];
    Reference& u = out.uav[i];
    u.p = x.p + R * rho - p_.cable_length[i] * s;
    u.v = x.v + R * x.omega.cross(rho);
    u.a = attach_acceleration(r, rho);
    u.yaw = heading[i];
    u.cable_force = t * s;
  }
}

}  // namespace cablesim::controller
