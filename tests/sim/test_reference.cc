// the reference trajectory of every source: its derivatives are those of its
// pose (finite differences), and the blends are as smooth as documented
#include <gtest/gtest.h>

#include "scenarios/scenario.h"
#include "sim/reference.h"

using namespace cablesim;
using scenario::Interpolation;

namespace {

scenario::ReferenceSpec waypoints(Interpolation how, bool velocities) {
  scenario::ReferenceSpec r;
  r.interpolation = how;
  const double c = std::cos(0.3), s = std::sin(0.3);
  r.waypoints = {{0.0, {0, 0, 1}, {1, 0, 0, 0}, {}, {}},
                 {2.0, {2, 1, 1.5}, {c, 0, s, 0}, {}, {}},
                 {3.5, {3, 3, 1}, {c, 0, 0, s}, {}, {}},
                 {6.0, {1, 4, 2}, {1, 0, 0, 0}, {}, {}}};
  if (velocities) {
    r.waypoints[1].velocity = scenario::Arr3{1, 0.5, 0};
    r.waypoints[1].angular_velocity = scenario::Arr3{0, 0.2, 0.1};
    r.waypoints[2].velocity = scenario::Arr3{0, 1, -0.2};
  }
  return r;
}

scenario::ReferenceSpec shape(scenario::ShapeKind k, bool tangent) {
  scenario::ReferenceSpec r;
  r.waypoints = {{}};
  r.shape.kind = k;
  r.shape.center = {1, 2, 3};
  r.shape.size = {8, 4};
  r.shape.radius = 2;
  r.shape.period = 12;
  r.shape.ramp = 6;
  r.shape.start = 0.5;
  r.shape.tangent = tangent;
  return r;
}

// v, a, w, wdot against central differences of p, v, q, w at times over [0, 7] s
void expect_consistent(const sim::ReferenceTrajectory& tr, double tol) {
  const double h = 1e-5;
  for (double t = 0.013; t < 7; t += 0.0731) {
    const sim::PoseRef a = tr.at(t - h), b = tr.at(t + h), r = tr.at(t);
    EXPECT_LT((r.v - (b.p - a.p) / (2 * h)).norm(), tol) << t;
    EXPECT_LT((r.a - (b.v - a.v) / (2 * h)).norm(), tol) << t;
    const Vec3 w = quat_log(quat_mul(quat_conj(a.q), b.q)) / (2 * h);
    EXPECT_LT((r.w - w).norm(), tol) << t;
    EXPECT_LT((r.wdot - (b.w - a.w) / (2 * h)).norm(), 10 * tol) << t;
  }
}

}  // namespace

TEST(ReferenceTrajectory, DerivativesOfEverySource) {
  expect_consistent(sim::ReferenceTrajectory(waypoints(Interpolation::min_jerk, false)), 1e-4);
  expect_consistent(sim::ReferenceTrajectory(waypoints(Interpolation::min_jerk, true)), 1e-4);
  expect_consistent(sim::ReferenceTrajectory(waypoints(Interpolation::hermite, true)), 1e-4);
  expect_consistent(sim::ReferenceTrajectory(waypoints(Interpolation::spline, false)), 1e-4);
  expect_consistent(sim::ReferenceTrajectory(waypoints(Interpolation::min_snap, false)), 1e-4);
  expect_consistent(sim::ReferenceTrajectory(shape(scenario::ShapeKind::circle, true)), 1e-4);
  expect_consistent(sim::ReferenceTrajectory(shape(scenario::ShapeKind::figure_eight, false)), 1e-4);
  expect_consistent(sim::ReferenceTrajectory(shape(scenario::ShapeKind::figure_eight, true)), 1e-4);
}

TEST(ReferenceTrajectory, SmoothAcrossTheWaypoints) {
  const sim::ReferenceTrajectory spline(waypoints(Interpolation::spline, false));
  const sim::ReferenceTrajectory hermite(waypoints(Interpolation::hermite, true));
  const sim::ReferenceTrajectory jerk(waypoints(Interpolation::min_jerk, true));
  const double e = 1e-9;
  for (double t : {2.0, 3.5}) {
    const auto a = spline.at(t - e), b = spline.at(t + e);
    EXPECT_LT((a.p - b.p).norm(), 1e-7);
    EXPECT_LT((a.v - b.v).norm(), 1e-7);
    EXPECT_LT((a.a - b.a).norm(), 1e-6);  // C2
    EXPECT_LT((a.w - b.w).norm(), 1e-6);  // continuous angular velocity
    for (const auto* tr : {&hermite, &jerk}) {
      const auto c = tr->at(t - e), d = tr->at(t + e);
      EXPECT_LT((c.v - d.v).norm(), 1e-6);
      EXPECT_LT((c.w - d.w).norm(), 1e-6);
    }
  }
  // the waypoints' velocities are met
  EXPECT_LT((hermite.at(2.0).v - Vec3(1, 0.5, 0)).norm(), 1e-9);
  EXPECT_LT((jerk.at(3.5).v - Vec3(0, 1, -0.2)).norm(), 1e-9);
  EXPECT_LT((jerk.at(2.0).w - Vec3(0, 0.2, 0.1)).norm(), 1e-9);
  // the spline is not the piecewise blend: it moves through the waypoints
  EXPECT_GT(spline.at(2.0).v.norm(), 0.1);
}

// min_snap rests at every waypoint with zero jerk there (the acceleration's
// slope by a one-sided difference), where min_jerk's jerk is 60 delta / T^3
TEST(ReferenceTrajectory, MinSnapHasNoJerkAtTheWaypoints) {
  const sim::ReferenceTrajectory snap(waypoints(Interpolation::min_snap, false));
  const sim::ReferenceTrajectory jerk(waypoints(Interpolation::min_jerk, false));
  const double e = 1e-9, h = 1e-5;
  for (double t : {0.0, 2.0, 3.5, 6.0}) {
    const auto a = snap.at(t - e), b = snap.at(t + e);
    EXPECT_LT((a.p - b.p).norm(), 1e-7) << t;
    EXPECT_LT(a.v.norm() + b.v.norm() + a.a.norm() + b.a.norm(), 1e-6) << t;
    EXPECT_LT(a.w.norm() + b.w.norm() + a.wdot.norm() + b.wdot.norm(), 1e-6) << t;
    if (t == 6.0) continue;
    EXPECT_LT(snap.at(t + h).a.norm() / h, 1e-2) << t;
    EXPECT_LT(snap.at(t + h).wdot.norm() / h, 1e-2) << t;
    EXPECT_GT(jerk.at(t + h).a.norm() / h, 1.0) << t;
  }
  // before the end as well
  EXPECT_LT(snap.at(6.0 - h).a.norm() / h, 1e-2);
  // the blend itself: s(1/2) = 1/2, peak rate s'(1/2) = 35/16 over the leg
  EXPECT_LT((snap.at(1.0).p - Vec3(1, 0.5, 1.25)).norm(), 1e-12);
  EXPECT_NEAR(snap.at(1.0).v.norm(), 35.0 / 16 * Vec3(2, 1, 0.5).norm() / 2, 1e-12);
}

TEST(ReferenceTrajectory, MovesOnlyWhereItMoves) {
  scenario::ReferenceSpec set;
  set.waypoints = {{}};
  EXPECT_FALSE(sim::ReferenceTrajectory(set).moves(0, 100));
  const sim::ReferenceTrajectory w(waypoints(Interpolation::min_jerk, false));
  EXPECT_TRUE(w.moves(5, 7));
  EXPECT_FALSE(w.moves(6, 8));
  EXPECT_EQ(w.end_time(), 6.0);
  const sim::ReferenceTrajectory c(shape(scenario::ShapeKind::circle, false));
  EXPECT_FALSE(c.moves(0, 0.5));
  EXPECT_TRUE(c.moves(0, 0.6));
  EXPECT_EQ(c.at(0).v.norm(), 0.0);
  // full speed after the ramp: 2 pi r / period
  EXPECT_NEAR(c.at(8).v.norm(), 2 * 3.14159265358979 * 2 / 12, 1e-9);
}
