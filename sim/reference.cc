#include "sim/reference.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cablesim::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;

// shortest-path spherical interpolation of unit quaternions
Vec4 slerp(const Vec4& a, Vec4 b, double u) {
  double c = a.dot(b);
  if (c < 0) {
    b = -b;
    c = -c;
  }
  if (c > 1 - 1e-12) return (a + u * (b - a)).normalized();
  const double th = std::acos(c);
  return ((std::sin((1 - u) * th) * a + std::sin(u * th) * b) / std::sin(th)).normalized();
}

// right Jacobian of SO(3): the body rate of q Exp(phi) is Jr(phi) phi_dot
Mat3 right_jacobian(const Vec3& phi) {
  const double th = phi.norm();
  const Mat3 k = hat(phi);
  if (th < 1e-6) return Mat3::Identity() - 0.5 * k + k * k / 6.0;
  return Mat3::Identity() - (1 - std::cos(th)) / (th * th) * k + (th - std::sin(th)) / (th * th * th) * k * k;
}

// the rotation vector from a to b (the shorter way)
Vec3 relative(const Vec4& a, const Vec4& b) { return quat_log(quat_mul(quat_conj(a), b)); }

// Hermite basis h00 h10 h01 h11 at x in [0, 1], derivative order d (0 to 2):
// cubic, or quintic with zero second derivatives at both ends
Eigen::Vector4d basis(bool quintic, double x, int d) {
  const double x2 = x * x, x3 = x2 * x, x4 = x3 * x, x5 = x4 * x;
  if (!quintic) {
    if (d == 0) return {2 * x3 - 3 * x2 + 1, x3 - 2 * x2 + x, -2 * x3 + 3 * x2, x3 - x2};
    if (d == 1) return {6 * x2 - 6 * x, 3 * x2 - 4 * x + 1, -6 * x2 + 6 * x, 3 * x2 - 2 * x};
    return {12 * x - 6, 6 * x - 4, -12 * x + 6, 6 * x - 2};
  }
  if (d == 0) return {1 - 10 * x3 + 15 * x4 - 6 * x5, x - 6 * x3 + 8 * x4 - 3 * x5, 10 * x3 - 15 * x4 + 6 * x5, -4 * x3 + 7 * x4 - 3 * x5};
  if (d == 1) return {-30 * x2 + 60 * x3 - 30 * x4, 1 - 18 * x2 + 32 * x3 - 15 * x4, 30 * x2 - 60 * x3 + 30 * x4, -12 * x2 + 28 * x3 - 15 * x4};
  return {-60 * x + 180 * x2 - 120 * x3, -36 * x + 96 * x2 - 60 * x3, 60 * x - 180 * x2 + 120 * x3, -24 * x + 84 * x2 - 60 * x3};
}

// slopes of the C2 cubic spline through y at times t with zero end slopes
// (tridiagonal system, Thomas algorithm; configuration time)
std::vector<double> spline_slopes(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t n = t.size();
  std::vector<double> m(n, 0.0);
  if (n < 3) return m;
  std::vector<double> diag(n, 1.0), up(n, 0.0), low(n, 0.0), rhs(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    low[i] = 1 / h0;
    diag[i] = 2 * (1 / h0 + 1 / h1);
    up[i] = 1 / h1;
    rhs[i] = 3 * ((y[i] - y[i - 1]) / (h0 * h0) + (y[i + 1] - y[i]) / (h1 * h1));
  }
  for (size_t i = 1; i < n; ++i) {
    const double f = low[i] / diag[i - 1];
    diag[i] -= f * up[i - 1];
    rhs[i] -= f * rhs[i - 1];
  }
  for (size_t i = n - 1; i-- > 1;) m[i] = (rhs[i] - up[i] * m[i + 1]) / diag[i];
  return m;
}

// the shape's phase th (rad) and its first two derivatives at time t: from
// rest, a minimum-jerk ramp of the rate up to 2 pi / period over `ramp` s
void phase(const scenario::ShapeSpec& sh, double t, double& th, double& dth, double& ddth) {
  const double rate = 2 * kPi / sh.period, tau = t - sh.start;
  th = dth = ddth = 0;
  if (tau <= 0) return;
  if (tau < sh.ramp) {
    const double x = tau / sh.ramp, x2 = x * x;
    th = rate * sh.ramp * x2 * x2 * (2.5 - 3 * x + x2);
    dth = rate * x2 * x * (10 - 15 * x + 6 * x2);
    ddth = rate * 30 * x2 * (1 - 2 * x + x2) / sh.ramp;
    return;
  }
  th = rate * (0.5 * sh.ramp + tau - sh.ramp);
  dth = rate;
}

// the path's offset from the centre and its first two derivatives in th
void path(const scenario::ShapeSpec& sh, double th, Vec3& c, Vec3& d1, Vec3& d2) {
  if (sh.kind == scenario::ShapeKind::circle) {
    const double r = sh.radius;
    c = Vec3(r * std::cos(th), r * std::sin(th), 0);
    d1 = Vec3(-r * std::sin(th), r * std::cos(th), 0);
    d2 = Vec3(-c.x(), -c.y(), 0);
    return;
  }
  const double a = 0.5 * sh.size[0], b = 0.5 * sh.size[1];
  c = Vec3(a * std::sin(th), b * std::sin(2 * th), 0);
  d1 = Vec3(a * std::cos(th), 2 * b * std::cos(2 * th), 0);
  d2 = Vec3(-a * std::sin(th), -4 * b * std::sin(2 * th), 0);
}

// heading of the path's tangent (rad) and its derivative in th
double tangent_turn(const scenario::ShapeSpec& sh, double th) {
  Vec3 c, d1, d2;
  path(sh, th, c, d1, d2);
  return (d1.x() * d2.y() - d1.y() * d2.x()) / d1.head<2>().squaredNorm();
}
double tangent_heading(const scenario::ShapeSpec& sh, double th) {
  Vec3 c, d1, d2;
  path(sh, th, c, d1, d2);
  return std::atan2(d1.y(), d1.x());
}

}  // namespace

ReferenceTrajectory::ReferenceTrajectory(const scenario::ReferenceSpec& spec)
    : shape_(spec.shape), tension_(spec.tension) {
  bool any_velocity = false;
  for (const auto& w : spec.waypoints) {
    const auto v = w.velocity.value_or(scenario::Arr3{0, 0, 0});
    const auto om = w.angular_velocity.value_or(scenario::Arr3{0, 0, 0});
    any_velocity = any_velocity || w.velocity || w.angular_velocity;
    points_.push_back({w.t, Vec3(w.position[0], w.position[1], w.position[2]),
                       Vec4(w.quaternion[0], w.quaternion[1], w.quaternion[2], w.quaternion[3]).normalized(),
                       Vec3(v[0], v[1], v[2]), Vec3(om[0], om[1], om[2])});
  }
  using scenario::Interpolation;
  if (spec.interpolation == Interpolation::min_jerk) blend_ = any_velocity ? Blend::quintic : Blend::legacy;
  if (spec.interpolation == Interpolation::min_snap) blend_ = Blend::snap;
  if (spec.interpolation == Interpolation::hermite) blend_ = Blend::cubic;
  if (spec.interpolation == Interpolation::spline) {
    blend_ = Blend::cubic;
    make_spline();
  }
}

// knot velocities of the spline: position per component; attitude from the
// spline of the rotation vectors from the first attitude (signs kept
// continuous), the body rate Jr(phi) phi_dot
void ReferenceTrajectory::make_spline() {
  const size_t n = points_.size();
  std::vector<double> t(n), y(n);
  std::vector<Vec3> phi(n);
  for (size_t k = 0; k < n; ++k) {
    t[k] = points_[k].t;
    if (k > 0 && points_[k].q.dot(points_[k - 1].q) < 0) points_[k].q = -points_[k].q;
    phi[k] = relative(points_[0].q, points_[k].q);
  }
  std::vector<Vec3> dphi(n, Vec3::Zero());
  for (int c = 0; c < 3; ++c) {
    for (size_t k = 0; k < n; ++k) y[k] = points_[k].p[c];
    const auto m = spline_slopes(t, y);
    for (size_t k = 0; k < n; ++k) points_[k].v[c] = m[k];
    for (size_t k = 0; k < n; ++k) y[k] = phi[k][c];
    const auto mq = spline_slopes(t, y);
    for (size_t k = 0; k < n; ++k) dphi[k][c] = mq[k];
  }
  for (size_t k = 0; k < n; ++k) points_[k].w = right_jacobian(phi[k]) * dphi[k];
}

PoseRef ReferenceTrajectory::legacy(const Point& a, const Point& b, double t) const {
  const double T = b.t - a.t, x = (t - a.t) / T;
  // minimum-jerk blend: zero velocity and acceleration at both waypoints;
  // minimum-snap: 35x^4 - 84x^5 + 70x^6 - 20x^7, zero jerk there as well
  double u = x * x * x * (10 - 15 * x + 6 * x * x);
  double du = 30 * x * x * (1 - 2 * x + x * x) / T, ddu = 60 * x * (1 - 3 * x + 2 * x * x) / (T * T);
  if (blend_ == Blend::snap) {
    const double x2 = x * x, y = 1 - x;
    u = x2 * x2 * (35 - 84 * x + 70 * x2 - 20 * x2 * x);
    du = 140 * x2 * x * y * y * y / T;
    ddu = 420 * x2 * y * y * (1 - 2 * x) / (T * T);
  }
  PoseRef r{a.p + u * (b.p - a.p), slerp(a.q, b.q, u)};
  // slerp turns about one fixed axis: the rate is u_dot times the whole turn
  const Vec3 phi = relative(a.q, b.q);
  r.v = du * (b.p - a.p);
  r.a = ddu * (b.p - a.p);
  r.w = du * phi;
  r.wdot = ddu * phi;
  return r;
}

PoseRef ReferenceTrajectory::hermite(const Point& a, const Point& b, double t) const {
  const bool quintic = blend_ == Blend::quintic;
  const double T = b.t - a.t, x = (t - a.t) / T;
  // attitude a (x) Exp(phi(x)), phi from 0 to the whole turn with the end rates
  const Vec3 phi1 = relative(a.q, b.q);
  const Vec3 m1 = right_jacobian(phi1).inverse() * b.w * T, m0 = a.w * T;
  const auto phi_at = [&](double xx, int d) {
    const Eigen::Vector4d h = basis(quintic, xx, d);
    return Vec3(h[1] * m0 + h[2] * phi1 + h[3] * m1);
  };
  const auto rate_at = [&](double xx) { return Vec3(right_jacobian(phi_at(xx, 0)) * phi_at(xx, 1) / T); };
  const Eigen::Vector4d h0 = basis(quintic, x, 0), h1 = basis(quintic, x, 1), h2 = basis(quintic, x, 2);
  PoseRef r;
  r.p = h0[0] * a.p + h0[1] * T * a.v + h0[2] * b.p + h0[3] * T * b.v;
  r.v = (h1[0] * a.p + h1[1] * T * a.v + h1[2] * b.p + h1[3] * T * b.v) / T;
  r.a = (h2[0] * a.p + h2[1] * T * a.v + h2[2] * b.p + h2[3] * T * b.v) / (T * T);
  r.q = quat_mul(a.q, quat_exp(phi_at(x, 0))).normalized();
  r.w = rate_at(x);
  // angular acceleration by a central difference within the blend
  const double e = 1e-4, lo = std::max(0.0, x - e), hi = std::min(1.0, x + e);
  r.wdot = (rate_at(hi) - rate_at(lo)) / ((hi - lo) * T);
  return r;
}

PoseRef ReferenceTrajectory::at(double t) const {
  if (shape_.kind != scenario::ShapeKind::none) return shape(t);
  if (t <= points_.front().t) return {points_.front().p, points_.front().q};
  if (t >= points_.back().t) return {points_.back().p, points_.back().q};
  const auto next = std::upper_bound(points_.begin(), points_.end(), t,
                                     [](double x, const Point& p) { return x < p.t; });
  if (blend_ == Blend::legacy || blend_ == Blend::snap) return legacy(*(next - 1), *next, t);
  return hermite(*(next - 1), *next, t);
}

PoseRef ReferenceTrajectory::shape(double t) const {
  double th, dth, ddth;
  phase(shape_, t, th, dth, ddth);
  Vec3 c, d1, d2;
  path(shape_, th, c, d1, d2);
  PoseRef r;
  r.p = Vec3(shape_.center[0], shape_.center[1], shape_.center[2]) + c;
  r.v = d1 * dth;
  r.a = d2 * dth * dth + d1 * ddth;
  const auto& q0 = shape_.quaternion;
  r.q = Vec4(q0[0], q0[1], q0[2], q0[3]).normalized();
  if (!shape_.tangent) return r;
  // yawed about the world z axis along the tangent, from its heading at the start
  const double psi = tangent_heading(shape_, th) - tangent_heading(shape_, 0.0);
  const double e = 1e-5;
  const double turn = tangent_turn(shape_, th);
  const double dturn = (tangent_turn(shape_, th + e) - tangent_turn(shape_, th - e)) / (2 * e);
  r.q = quat_mul(Vec4(std::cos(0.5 * psi), 0, 0, std::sin(0.5 * psi)), r.q);
  const Mat3 Rt = quat_to_rot(r.q).transpose();
  r.w = Rt * Vec3(0, 0, turn * dth);
  r.wdot = Rt * Vec3(0, 0, dturn * dth * dth + turn * ddth);
  return r;
}

bool ReferenceTrajectory::moves(double t0, double t1) const {
  if (shape_.kind != scenario::ShapeKind::none) return t1 > shape_.start;
  return points_.size() > 1 && t1 > points_.front().t && t0 < points_.back().t;
}

double ReferenceTrajectory::end_time() const {
  if (shape_.kind != scenario::ShapeKind::none) return std::numeric_limits<double>::infinity();
  return points_.back().t;
}

}  // namespace cablesim::sim
