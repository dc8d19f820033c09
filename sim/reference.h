// the load's pose reference in time, with its derivatives: a constant set
// point, timed waypoints (minimum-jerk, minimum-snap, cubic Hermite or C2
// spline blends, scenario::Interpolation), or an analytic shape (circle,
// figure eight).
#pragma once

#include <vector>

#include "common/so3.h"
#include "scenarios/scenario.h"

namespace cablesim::sim {

// the reference at one instant: pose, velocity and acceleration of the load
// CoM (world), angular velocity and acceleration (rad/s, rad/s^2, load frame)
struct PoseRef {
  Vec3 p = Vec3::Zero();      // m, world, load CoM
  Vec4 q = Vec4(1, 0, 0, 0);  // w x y z, load to world
  Vec3 v = Vec3::Zero();      // m/s, world
  Vec3 a = Vec3::Zero();      // m/s^2, world
  Vec3 w = Vec3::Zero();      // rad/s, load frame
  Vec3 wdot = Vec3::Zero();   // rad/s^2, load frame
};

class ReferenceTrajectory {
 public:
  explicit ReferenceTrajectory(const scenario::ReferenceSpec& spec);
  // the reference at time t (s); before the first waypoint its pose, after
  // the last the last, both at rest. never allocates.
  PoseRef at(double t) const;
  // whether the reference may move somewhere in [t0, t1] (s): false for a
  // set point, outside the waypoints' times and before a shape's start
  bool moves(double t0, double t1) const;
  // the time from which it rests for good (s; infinite for a shape)
  double end_time() const;
  double tension() const { return tension_; }

 private:
  // legacy: zero velocities at every waypoint with minimum-jerk blends, in
  // the closed form of the set-point era; snap: the same at rest with the
  // 7th-order blend (zero jerk at both ends); quintic: minimum-jerk Hermite
  // blends through the waypoints' velocities; cubic: cubic Hermite blends
  enum class Blend { legacy, snap, quintic, cubic };
  struct Point {
    double t;
    Vec3 p;
    Vec4 q;
    Vec3 v, w;  // m/s world, rad/s load frame
  };
  PoseRef legacy(const Point& a, const Point& b, double t) const;
  PoseRef hermite(const Point& a, const Point& b, double t) const;
  PoseRef shape(double t) const;
  void make_spline();
  std::vector<Point> points_;
  Blend blend_ = Blend::legacy;
  scenario::ShapeSpec shape_;
  double tension_;
};

}  // namespace cablesim::sim
