#include "sim/reference.h"

#include <algorithm>
#include <cmath>

namespace cablesim::sim {

namespace {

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

}  // namespace

ReferenceTrajectory::ReferenceTrajectory(const scenario::ReferenceSpec& spec) : tension_(spec.tension) {
  for (const auto& w : spec.waypoints) {
    points_.push_back({w.t, Vec3(w.position[0], w.position[1], w.position[2]),
                       Vec4(w.quaternion[0], w.quaternion[1], w.quaternion[2], w.quaternion[3]).normalized()});
  }
}

PoseRef ReferenceTrajectory::at(double t) const {
  if (t <= points_.front().t) return {points_.front().p, points_.front().q};
  if (t >= points_.back().t) return {points_.back().p, points_.back().q};
  const auto next = std::upper_bound(points_.begin(), points_.end(), t,
                                     [](double x, const Point& p) { return x < p.t; });
  const Point& b = *next;
  const Point& a = *(next - 1);
  const double x = (t - a.t) / (b.t - a.t);
  // minimum-jerk blend: zero velocity and acceleration at both waypoints
  const double u = x * x * x * (10 - 15 * x + 6 * x * x);
  return {a.p + u * (b.p - a.p), slerp(a.q, b.q, u)};
}

}  // namespace cablesim::sim
