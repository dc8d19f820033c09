#include <gtest/gtest.h>

#include <cmath>

#include "bridge/bridge.h"
#include "bridge/metrics.h"
#include "scenarios/scenario.h"
#include "sim/physics.h"

using namespace cablesim;

namespace {

const char* kYaml = R"(name: b
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  com_offset: [0.05, -0.03, 0.02]
uavs:
  - {attach: [0.707, 0.707, 0.1], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0.1], cable_length: 3.0}
  - {attach: [-0.707, -0.707, 0.1], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0.1], cable_length: 2.5}
)";

void put(mjtNum* dst, const Vec3& v) {
  for (int k = 0; k < 3; ++k) dst[k] = v[k];
}

}  // namespace

TEST(Bridge, RecoversKnownCableDirectionsRatesAndLoadTwist) {
  const auto s = scenario::load_string(kYaml, "b.yaml");
  sim::Physics phys(s);
  const mjModel* m = phys.model();
  mjData* d = phys.data();
  bridge::Bridge br(m, phys.index(), s);

  // a known load state (CoM) and known cable states, r and r_dot normal to s
  const Vec4 q = Vec4(0.9, 0.1, -0.2, 0.3).normalized();
  const Mat3 R = quat_to_rot(q);
  const Vec3 p(1, -2, 3), v(0.5, -0.3, 0.8), a(1.2, 0.4, -2.0);
  const Vec3 w(0.3, -0.6, 0.9), dw(-1.1, 0.7, 2.3);
  const Vec3 c = br.com_offset();
  // the free joint holds the frame origin: shift CoM quantities by -R c
  put(d->qpos, p - R * c);
  for (int k = 0; k < 4; ++k) d->qpos[3 + k] = q[k];
  put(d->qvel, v - R * w.cross(c));
  put(d->qvel + 3, w);
  put(d->qacc, a - R * (dw.cross(c) + w.cross(w.cross(c))));
  put(d->qacc + 3, dw);

  std::vector<Vec3> S, Rr, Rd;
  for (int i = 0; i < 4; ++i) {
    const Vec3 si = Vec3(0.2 * i - 0.3, 0.1 * i, -1).normalized();
    const Vec3 ri = si.cross(Vec3(0.4, -0.2 * i, 0.3)).normalized() * (0.5 + 0.1 * i);
    const Vec3 rdi = si.cross(Vec3(-0.3 * i, 1.0, 0.2));
    S.push_back(si);
    Rr.push_back(ri);
    Rd.push_back(rdi);
    const double l = s.uavs[i].cable_length;
    const Vec3 rho = br.attach(i) - c;  // CoM to attach point, load frame
    // UAV position, velocity and acceleration from the taut-cable constraint
    const Vec3 pi = p + R * rho - l * si;
    const Vec3 vi = v + R * w.cross(rho) - l * ri.cross(si);
    const Vec3 ai = a + R * (dw.cross(rho) + w.cross(w.cross(rho))) - l * (rdi.cross(si) + ri.cross(ri.cross(si)));
    const int qa = m->jnt_qposadr[m->body_jntadr[phys.index().uav_body[i]]];
    const int va = m->jnt_dofadr[m->body_jntadr[phys.index().uav_body[i]]];
    put(d->qpos + qa, pi);
    d->qpos[qa + 3] = 1;
    d->qpos[qa + 4] = d->qpos[qa + 5] = d->qpos[qa + 6] = 0;
    put(d->qvel + va, vi);
    put(d->qvel + va + 3, Vec3(0.1, 0.2, 0.3 * i));
    put(d->qacc + va, ai);
  }

  auto meas = br.make_measurement();
  br.measure(d, meas);
  EXPECT_LT((meas.load.p - p).norm(), 1e-12);
  EXPECT_LT((meas.load.v - v).norm(), 1e-12);
  EXPECT_LT((meas.load.omega - w).norm(), 1e-12);
  EXPECT_LT((meas.load.omega_dot - dw).norm(), 1e-12);
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    EXPECT_LT((meas.cables[i].s - S[i]).norm(), 1e-12);
    EXPECT_LT((meas.cables[i].r - Rr[i]).norm(), 1e-12);
    EXPECT_LT((meas.cables[i].r_dot - Rd[i]).norm(), 1e-12);
    EXPECT_NEAR(meas.cables[i].span, s.uavs[i].cable_length, 1e-12);
    EXPECT_NEAR(meas.cables[i].span_rate, 0.0, 1e-12);
    EXPECT_LT((meas.uavs[i].omega - Vec3(0.1, 0.2, 0.3 * i)).norm(), 1e-15);
  }
}

TEST(Metrics, PointSegmentDistance) {
  const Vec3 a(0, 0, 0), b(0, 0, -4);
  EXPECT_DOUBLE_EQ(bridge::point_segment_distance(Vec3(3, 4, -2), a, b), 5.0);
  EXPECT_DOUBLE_EQ(bridge::point_segment_distance(Vec3(0, 3, 4), a, b), 5.0);    // beyond the top end
  EXPECT_DOUBLE_EQ(bridge::point_segment_distance(Vec3(0, 0, -7), a, b), 3.0);   // beyond the bottom end
}

TEST(Metrics, HandBuiltHoverStateMatchesGeometry) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  sim::Physics phys(s);
  mjData* d = phys.data();
  const auto& ix = phys.index();
  // hover thrust: own weight plus a quarter of the load
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) d->ctrl[ix.rotor[i][k]] = (1.0 + 1.0) * 9.81 / 4;
  }
  for (int k = 0; k < 200; ++k) {
    phys.forward();
    phys.integrate();
  }
  ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
  bridge::Bridge br(phys.model(), ix, s);
  bridge::TruthMetrics tm(ix);
  auto meas = br.make_measurement();
  auto truth = tm.make_truth();
  br.measure(d, meas);
  const Vec4 yaw90(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  tm.compute(d, meas, Vec3(10, 3, 5), yaw90, truth);
  const double side = std::sqrt(2.0) * 0.707 * std::sqrt(2.0);  // 1.414 m between neighbours
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(truth.tension[i], 9.81, 0.01);
    EXPECT_FALSE(truth.slack[i]);
    EXPECT_NEAR(truth.span[i], s.uavs[i].cable_length, 1e-4);  // taut: the span is the length
    EXPECT_NEAR(truth.thrust[i], 2 * 9.81, 1e-9);
    EXPECT_NEAR(truth.s_z[i], -1.0, 1e-6);
    EXPECT_NEAR(truth.sigma[i], -2 * 9.81, 1e-4);  // thrust up, cable down
    for (int j = 0; j < 4; ++j) {
      if (i == j) continue;
      // neighbours at the side of the square, opposite ones on its diagonal
      const double expect = (i + j) % 2 == 1 ? side : side * std::sqrt(2.0);
      EXPECT_NEAR(truth.distance[i * 4 + j], expect, 1e-4);
    }
  }
  EXPECT_NEAR(truth.distance_min, side, 1e-4);
  EXPECT_NEAR(truth.position_error, std::sqrt(100 + 9 + 25), 1e-4);
  EXPECT_NEAR(truth.attitude_error, M_PI / 2, 1e-5);
}
