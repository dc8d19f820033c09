// sensing disturbances: noise statistics, bias, delay, independence, seeding.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/so3.h"
#include "disturbances/sensing.h"

using namespace cablesim;
using scenario::MeasuredState;

namespace {

bridge::Measurement shape(int n) {
  bridge::Measurement m;
  m.cables.resize(n);
  m.uavs.resize(n);
  return m;
}

// a clean measurement with every state set (cables hanging vertically)
bridge::Measurement clean_measurement(int n) {
  bridge::Measurement m = shape(n);
  m.load.p = Vec3(1, 2, 3);
  m.load.v = Vec3(0.1, 0.2, 0.3);
  m.load.q = Vec4(0.9, 0.1, -0.3, 0.2).normalized();
  m.load.omega = Vec3(0.01, 0.02, -0.03);
  for (int i = 0; i < n; ++i) {
    m.cables[i].s = Vec3(0, 0, -1);
    m.cables[i].r = Vec3(0.1 * i, 0, 0);
    m.uavs[i].p = Vec3(i, 0, 4);
    m.uavs[i].q = Vec4(1, 0, 0, 0);
  }
  return m;
}

scenario::NoiseSpec noise(const Vec3& bias, const Vec3& sigma) {
  scenario::NoiseSpec n;
  for (int k = 0; k < 3; ++k) {
    n.bias[k] = bias[k];
    n.sigma[k] = sigma[k];
  }
  return n;
}

struct Stats {
  Vec3 sum = Vec3::Zero(), sq = Vec3::Zero();
  long n = 0;
  void add(const Vec3& e) {
    sum += e;
    sq += e.cwiseProduct(e);
    ++n;
  }
  Vec3 mean() const { return sum / n; }
  Vec3 std() const { return (sq / n - mean().cwiseProduct(mean())).cwiseSqrt(); }
};

}  // namespace

TEST(Sensing, NoiseHasItsBiasAndStd) {
  const int n = 3;
  scenario::SensingDisturbances spec;
  const Vec3 bp(0.1, -0.2, 0.05), sp(0.02, 0.05, 0.01);
  const Vec3 bq(0.01, 0.0, -0.02), sq(0.005, 0.01, 0.02);
  const Vec3 br(0.0, 0.3, 0.0), sr(0.1, 0.1, 0.2);
  spec.noise[static_cast<int>(MeasuredState::load_p)] = noise(bp, sp);
  spec.noise[static_cast<int>(MeasuredState::load_q)] = noise(bq, sq);
  spec.noise[static_cast<int>(MeasuredState::cable_r)] = noise(br, sr);
  spec.noise[static_cast<int>(MeasuredState::uav_omega)] = noise(Vec3(0.05, 0.05, 0.05), Vec3::Zero());
  disturbances::Sensors sensors(spec, 11, 0.001, shape(n));
  EXPECT_TRUE(sensors.active());
  EXPECT_EQ(sensors.delay_steps(), 0);
  const bridge::Measurement clean = clean_measurement(n);
  bridge::Measurement out = shape(n);
  Stats p, q, r0, r2;
  double cross = 0;
  const long samples = 200000;
  for (long k = 0; k < samples; ++k) {
    sensors.process(clean, out);
    p.add(out.load.p - clean.load.p);
    // q_meas = q (x) Exp(e): e is the rotation vector of q^-1 q_meas
    q.add(quat_log(quat_mul(quat_conj(clean.load.q), out.load.q)));
    const Vec3 e0 = out.cables[0].r - clean.cables[0].r, e2 = out.cables[2].r - clean.cables[2].r;
    r0.add(e0);
    r2.add(e2);
    cross += (e0.x() - br.x()) * (e2.x() - br.x()) / samples;
    // untouched states stay exact, a bias without std is constant
    ASSERT_EQ(out.load.v, clean.load.v);
    ASSERT_EQ(out.cables[1].s, clean.cables[1].s);
    ASSERT_EQ(out.uavs[1].p, clean.uavs[1].p);
    ASSERT_NEAR((out.uavs[2].omega - clean.uavs[2].omega - Vec3(0.05, 0.05, 0.05)).norm(), 0.0, 1e-15);
  }
  auto check = [&](const Stats& st, const Vec3& bias, const Vec3& sigma, const char* what) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(st.mean()[j], bias[j], 4 * sigma[j] / std::sqrt(double(samples))) << what << " " << j;
      EXPECT_NEAR(st.std()[j], sigma[j], 0.01 * sigma[j]) << what << " " << j;
    }
    std::printf("%s: mean %+.5f %+.5f %+.5f (bias %+.5f %+.5f %+.5f), std %.5f %.5f %.5f (sigma %.5f %.5f %.5f)\n",
                what, st.mean()[0], st.mean()[1], st.mean()[2], bias[0], bias[1], bias[2], st.std()[0], st.std()[1],
                st.std()[2], sigma[0], sigma[1], sigma[2]);
  };
  check(p, bp, sp, "load_p");
  check(q, bq, sq, "load_q");
  check(r0, br, sr, "cable_r[0]");
  check(r2, br, sr, "cable_r[2]");
  // every cable draws its own noise
  EXPECT_NEAR(cross / (sr.x() * sr.x()), 0.0, 0.02);
}

TEST(Sensing, CableDirectionNoiseTiltsTheUnitVector) {
  scenario::SensingDisturbances spec;
  spec.noise[static_cast<int>(MeasuredState::cable_s)] = noise(Vec3::Zero(), Vec3(0.01, 0.02, 0.01));
  disturbances::Sensors sensors(spec, 5, 0.001, shape(2));
  const bridge::Measurement clean = clean_measurement(2);
  bridge::Measurement out = shape(2);
  Stats tilt;
  for (int k = 0; k < 100000; ++k) {
    sensors.process(clean, out);
    ASSERT_NEAR(out.cables[0].s.norm(), 1.0, 1e-14);
    // for a vertical cable the x, y components are the tilt (rad, small)
    tilt.add(out.cables[0].s);
  }
  EXPECT_NEAR(tilt.std().x(), 0.01, 3e-4);
  EXPECT_NEAR(tilt.std().y(), 0.02, 6e-4);
}

TEST(Sensing, DelayShiftsTheMeasurementByWholeSteps) {
  scenario::SensingDisturbances spec;
  spec.delay = 0.005;
  const double dt = 0.001;
  disturbances::Sensors sensors(spec, 1, dt, shape(2));
  EXPECT_TRUE(sensors.active());
  EXPECT_EQ(sensors.delay_steps(), 5);
  EXPECT_NEAR(sensors.delay(), 0.005, 1e-15);
  bridge::Measurement clean = clean_measurement(2), out = shape(2);
  for (int k = 0; k < 40; ++k) {
    clean.t = k * dt;
    clean.load.p.x() = k;
    clean.uavs[1].v.z() = -k;
    clean.cables[0].r_dot.y() = 2 * k;
    sensors.process(clean, out);
    // the first sample until five exist, then the one five steps old
    const int want = std::max(0, k - 5);
    EXPECT_EQ(out.load.p.x(), want);
    EXPECT_EQ(out.uavs[1].v.z(), -want);
    EXPECT_EQ(out.cables[0].r_dot.y(), 2 * want);
    EXPECT_NEAR(out.t, want * dt, 1e-15);
  }
}

TEST(Sensing, SeededAndOffByDefault) {
  scenario::SensingDisturbances off;
  disturbances::Sensors none(off, 1, 0.001, shape(2));
  EXPECT_FALSE(none.active());
  scenario::SensingDisturbances spec;
  spec.noise[static_cast<int>(MeasuredState::uav_p)] = noise(Vec3::Zero(), Vec3(1, 1, 1));
  disturbances::Sensors a(spec, 9, 0.001, shape(2)), b(spec, 9, 0.001, shape(2)), c(spec, 10, 0.001, shape(2));
  // turning on another state's noise does not change this one's numbers
  spec.noise[static_cast<int>(MeasuredState::load_v)] = noise(Vec3::Zero(), Vec3(1, 1, 1));
  disturbances::Sensors d(spec, 9, 0.001, shape(2));
  const bridge::Measurement clean = clean_measurement(2);
  bridge::Measurement oa = shape(2), ob = shape(2), oc = shape(2), od = shape(2);
  for (int k = 0; k < 50; ++k) {
    a.process(clean, oa);
    b.process(clean, ob);
    c.process(clean, oc);
    d.process(clean, od);
    EXPECT_EQ(oa.uavs[0].p, ob.uavs[0].p);
    EXPECT_NE(oa.uavs[0].p, oc.uavs[0].p);
    EXPECT_EQ(oa.uavs[1].p, od.uavs[1].p);
  }
}
