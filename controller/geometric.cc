#include "controller/geometric.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace cablesim::controller {

namespace {

const Vec3 kGravity(0.0, 0.0, -9.81);  // m/s^2, world

// below these norms a force or a cross product has no usable direction
constexpr double kMinForce = 1e-6;    // N
constexpr double kMinCross = 1e-6;

void require_positive(double v, const std::string& field) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(field + " must be finite and > 0 (got " + std::to_string(v) +
                                ")");
}

template <typename V>
bool finite(const V& v) {
  return v.allFinite();
}

bool finite(double v) { return std::isfinite(v); }

template <typename T>
bool finite(const std::optional<T>& v) {
  return !v || finite(*v);
}

const Params& validated(const Params& p) {
  p.validate();
  return p;
}

}  // namespace

Mode parse_mode(const std::string& name) {
  if (name == "position") return Mode::position;
  if (name == "attitude") return Mode::attitude;
  throw std::invalid_argument("inner_loop.mode must be \"position\" or \"attitude\" (got \"" +
                              name + "\")");
}

const char* to_string(Mode mode) { return mode == Mode::position ? "position" : "attitude"; }

void Params::validate() const {
  if (mode != Mode::position && mode != Mode::attitude)
    throw std::invalid_argument("inner_loop.mode is not a known mode");
  require_positive(rate, "inner_loop.rate");
  require_positive(gains.kx, "inner_loop.gains.kx");
  require_positive(gains.kv, "inner_loop.gains.kv");
  require_positive(gains.kR, "inner_loop.gains.kR");
  require_positive(gains.kw, "inner_loop.gains.kw");
  if (!(max_tilt > 0.0 && max_tilt < M_PI / 2))
    throw std::invalid_argument("inner_loop.max_tilt must be in (0, pi/2) rad (got " +
                                std::to_string(max_tilt) + ")");
  require_positive(vehicle.mass, "uav.mass");
  for (int i = 0; i < 3; ++i)
    require_positive(vehicle.inertia[i], "uav.inertia[" + std::to_string(i) + "]");
  require_positive(vehicle.arm_length, "uav.arm_length");
  require_positive(vehicle.rotor_max_thrust, "uav.rotor_max_thrust");
  require_positive(vehicle.yaw_moment_coefficient, "uav.yaw_moment_coefficient");
  // the rotors must at least carry the vehicle
  const double weight = vehicle.mass * -kGravity.z();
  if (4.0 * vehicle.rotor_max_thrust <= weight)
    throw std::invalid_argument("uav.rotor_max_thrust: 4 rotors (" +
                                std::to_string(4.0 * vehicle.rotor_max_thrust) +
                                " N) cannot carry uav.mass (" + std::to_string(weight) + " N)");
}

AttitudeError attitude_error(const Vec4& q, const Vec4& q_d) {
  // error quaternion q_e = q_d^* q, i.e. R_e = R_d^T R; the sign picks the short way
  const Vec4 qe = quat_mul(quat_conj(q_d.normalized()), q.normalized());
  // at exactly 180 deg (w = 0) either way is shortest: pick one from R_e alone
  // (first non-zero axis component positive) so that q and -q still agree
  double s = qe[0] > 0.0 ? 1.0 : -1.0;
  if (qe[0] == 0.0) {
    const double lead = qe[1] != 0.0 ? qe[1] : qe[2] != 0.0 ? qe[2] : qe[3];
    s = lead >= 0.0 ? 1.0 : -1.0;
  }
  AttitudeError e;
  e.e_R = 2.0 * s * qe.tail<3>();
  e.psi = std::max(0.0, 4.0 * (1.0 - std::abs(qe[0])));
  return e;
}

Vec3 angular_rate_error(const Vec4& q, const Vec4& q_d, const Vec3& omega, const Vec3& omega_d) {
  // R^T R_d omega_d = R_e^T omega_d
  const Mat3 Re = quat_to_rot(quat_mul(quat_conj(q_d.normalized()), q.normalized()));
  return omega - Re.transpose() * omega_d;
}

bool desired_attitude(const Vec3& b, const Vec3& b_dot, const Vec3& h, const Vec3& h_dot,
                      Mat3& R_d, Vec3& omega_d) {
  // thrust axis and its rate
  const double nb = b.norm();
  if (!(nb > kMinForce)) return false;
  const Vec3 b3 = b / nb;
  const Vec3 b3_dot = (b_dot - b3 * b3.dot(b_dot)) / nb;
  // second axis normal to thrust axis and heading
  const Vec3 c = b3.cross(h);
  const double nc = c.norm();
  if (!(nc > kMinCross * std::max(1.0, h.norm()))) return false;
  const Vec3 b2 = c / nc;
  const Vec3 c_dot = b3_dot.cross(h) + b3.cross(h_dot);
  const Vec3 b2_dot = (c_dot - b2 * b2.dot(c_dot)) / nc;
  // first axis completes the frame
  const Vec3 b1 = b2.cross(b3);
  const Vec3 b1_dot = b2_dot.cross(b3) + b2.cross(b3_dot);
  R_d.col(0) = b1;
  R_d.col(1) = b2;
  R_d.col(2) = b3;
  // vee(R_d^T R_d_dot)
  omega_d = Vec3(b3.dot(b2_dot), b1.dot(b3_dot), b2.dot(b1_dot));
  return true;
}

Tilt limit_tilt(const Vec3& b, const Vec3& b_dot, double max_tilt, Vec3& b_lim,
                Vec3& b_lim_dot) {
  // no upward part: nothing a thrust can do
  if (!(b.z() > 0.0)) {
    b_lim.setZero();
    b_lim_dot.setZero();
    return Tilt::downward;
  }
  const double tan_max = std::tan(max_tilt);
  const Vec3 bh(b.x(), b.y(), 0.0), bh_dot(b_dot.x(), b_dot.y(), 0.0);
  const double nh = bh.norm(), cap = b.z() * tan_max;
  if (nh <= cap) {
    b_lim = b;
    b_lim_dot = b_dot;
    return Tilt::inside;
  }
  // horizontal part shortened to the cone: cap u, u = bh / |bh|
  const Vec3 u = bh / nh;
  const Vec3 u_dot = (bh_dot - u * u.dot(bh_dot)) / nh;
  b_lim = cap * u + Vec3(0, 0, b.z());
  b_lim_dot = tan_max * (b_dot.z() * u + b.z() * u_dot) + Vec3(0, 0, b_dot.z());
  return Tilt::limited;
}

namespace {

// whether the state and the reference of the active mode are all finite
bool valid_input(const State& x, const Reference& ref, bool position) {
  bool ok = finite(x.p) && finite(x.v) && finite(x.q) && finite(x.omega) && x.q.norm() > 0.5;
  if (position)
    ok = ok && finite(ref.p) && finite(ref.v) && finite(ref.a) && finite(ref.j) &&
         finite(ref.yaw) && finite(ref.yaw_rate) && finite(ref.heading) &&
         finite(ref.cable_force);
  else
    ok = ok && finite(ref.thrust) && finite(ref.q_d) && ref.q_d.norm() > 0.5 &&
         finite(ref.omega_d) && finite(ref.omega_dot_d);
  return ok;
}

// desired force of position mode, limited to the tilt cone, with its rate; f is its
// part along the body thrust axis
Tilt desired_force(const Params& p, const Reference& ref, const Mat3& R, const Vec3& e_x,
                   const Vec3& e_v, Vec3& b, Vec3& b_dot, double& f) {
  const Gains& k = p.gains;
  const double m = p.vehicle.mass;
  // feedback, reference acceleration, gravity, cable force
  const Vec3 b_raw = -k.kx * e_x - k.kv * e_v + m * (ref.a - kGravity) - ref.cable_force;
  const Tilt tilt = limit_tilt(b_raw, Vec3::Zero(), p.max_tilt, b, b_dot);
  f = b.dot(R.col(2));
  // rate of the desired force along the model's acceleration (cable force assumed
  // constant), then of its limited version
  const Vec3 a_model = (f * R.col(2) + ref.cable_force) / m + kGravity;
  Vec3 b_raw_dot = -k.kx * e_v - k.kv * (a_model - ref.a);
  if (ref.j) b_raw_dot += m * *ref.j;
  limit_tilt(b_raw, b_raw_dot, p.max_tilt, b, b_dot);
  return tilt;
}

// heading direction and rate
void heading(const Reference& ref, Vec3& h, Vec3& h_dot) {
  if (ref.heading) {
    h = *ref.heading;
    h_dot.setZero();
  } else {
    h = Vec3(std::cos(ref.yaw), std::sin(ref.yaw), 0.0);
    h_dot = ref.yaw_rate * Vec3(-h.y(), h.x(), 0.0);
  }
}

// desired attitude of a force and heading; holds the last axes when the request has no
// direction (then true)
bool held_attitude(const Vec3& b, Vec3& b_dot, const Vec3& h, const Vec3& h_dot, const Mat3& R,
                   Vec3& last_b3, Vec3& last_b1, Mat3& R_d, Vec3& omega_d) {
  bool degenerate = false;
  Vec3 b_use = b;
  if (!(b.norm() > kMinForce)) {
    b_use = last_b3;
    b_dot.setZero();
    degenerate = true;
  }
  R_d = R;
  if (!desired_attitude(b_use, b_dot, h, h_dot, R_d, omega_d)) {
    degenerate = true;
    const Vec3 zero = Vec3::Zero();
    if (!desired_attitude(b_use, b_dot, last_b1, zero, R_d, omega_d) &&
        !desired_attitude(b_use, b_dot, R.col(0), zero, R_d, omega_d))
      desired_attitude(b_use, b_dot, R.col(1), zero, R_d, omega_d);
  }
  last_b3 = R_d.col(2);
  last_b1 = R_d.col(0);
  return degenerate;
}

// position mode: thrust, desired attitude and rate from the errors in out; true when
// the request had no direction
bool position_target(const Params& p, const Reference& ref, const Mat3& R, const Output& out,
                     Vec3& last_b3, Vec3& last_b1, std::uint64_t& tilt_limited, double& f,
                     Vec4& q_d, Vec3& omega_d) {
  Vec3 b, b_dot;
  const Tilt tilt = desired_force(p, ref, R, out.e_x, out.e_v, b, b_dot, f);
  tilt_limited += tilt != Tilt::inside;
  Vec3 h, h_dot;
  heading(ref, h, h_dot);
  Mat3 R_d;
  const bool degenerate = held_attitude(b, b_dot, h, h_dot, R, last_b3, last_b1, R_d, omega_d);
  q_d = rot_to_quat(R_d);
  return degenerate;
}

// errors on SO(3), and the moment with gyroscopic and reference-rate feedforward
void attitude_moment(const Gains& k, const Mat3& J, const Vec4& q, const Vec4& q_d,
                     const Vec3& omega_d, const Vec3& omega_dot_d, const Vec3& w, Output& out) {
  const AttitudeError err = attitude_error(q, q_d);
  const Mat3 Re = quat_to_rot(quat_mul(quat_conj(q_d), q));
  const Vec3 wd_body = Re.transpose() * omega_d;  // R^T R_d omega_d
  out.e_R = err.e_R;
  out.psi = err.psi;
  out.e_w = w - wd_body;
  const Vec3 Jw = J * w;
  out.moment_cmd = -k.kR * out.e_R - k.kw * out.e_w + w.cross(Jw) -
                   J * (w.cross(wd_body) - Re.transpose() * omega_dot_d);
}

}  // namespace

GeometricController::GeometricController(const Params& params)
    : params_(validated(params)),
      alloc_(params.vehicle.arm_length, params.vehicle.rotor_max_thrust,
             params.vehicle.yaw_moment_coefficient),
      J_(params.vehicle.inertia.asDiagonal()) {
  reset();
}

void GeometricController::reset() {
  last_b3_ = Vec3::UnitZ();
  last_b1_ = Vec3::UnitX();
  counters_ = Counters();
}

Status GeometricController::step(const State& x, const Reference& ref, Output& out) {
  ++counters_.steps;
  const bool position = params_.mode == Mode::position;

  // reject non-finite inputs of the active mode: rotors off
  if (!valid_input(x, ref, position)) {
    out = Output();
    ++counters_.invalid_input;
    return Status::invalid_input;
  }

  const Vec4 q = x.q.normalized();
  const Mat3 R = quat_to_rot(q);
  out.e_x = x.p - ref.p;
  out.e_v = x.v - ref.v;
  bool degenerate = false;

  Vec4 q_d;
  Vec3 omega_d = Vec3::Zero(), omega_dot_d = Vec3::Zero();
  double f;
  if (position) {
    degenerate = position_target(params_, ref, R, out, last_b3_, last_b1_,
                                 counters_.tilt_limited, f, q_d, omega_d);
  } else {
    f = ref.thrust;
    q_d = ref.q_d.normalized();
    omega_d = ref.omega_d;
    omega_dot_d = ref.omega_dot_d ? *ref.omega_dot_d : Vec3::Zero();
  }

  attitude_moment(params_.gains, J_, q, q_d, omega_d, omega_dot_d, x.omega, out);
  out.thrust_cmd = f;
  out.q_d = q_d;
  out.omega_d = omega_d;

  // rotors
  out.allocation = alloc_.allocate(f, out.moment_cmd);
  const Allocation& a = out.allocation;
  const bool saturated = a.saturated();
  counters_.saturated += saturated;
  counters_.thrust_adjusted += a.thrust_adjusted;
  counters_.roll_pitch_reduced += a.roll_pitch_reduced;
  counters_.yaw_reduced += a.yaw_reduced;
  counters_.degenerate += degenerate;
  if (degenerate) return Status::degenerate;
  return saturated ? Status::saturated : Status::ok;
}

}  // namespace cablesim::controller
