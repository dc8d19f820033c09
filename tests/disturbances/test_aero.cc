// aerodynamic disturbances: MuJoCo's inertia-box drag under a known wind, the
// 1-cosine gust profile, and the turbulence's statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "disturbances/wind.h"
#include "scenarios/scenario.h"
#include "sim/physics.h"

using namespace cablesim;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string scenario_with(const std::string& aero) {
  return "name: aero\n"
         "load: {mass: 4.0, shape: {type: box, size: [1.4, 1.0, 0.2]}}\n"
         "uav: {mass: 1.0, inertia: [0.01, 0.015, 0.02]}\n"
         "uavs: {ring: {count: 4, radius: 0.5, height: 0.1, cable_length: 4.0}}\n"
         "disturbances: {aerodynamics: " + aero + "}\n";
}

// the equivalent box of a body's principal inertia (MuJoCo's inertia-box model)
Vec3 equivalent_box(double m, const Vec3& j) {
  return Vec3(std::sqrt(6 * std::max(0.0, j[1] + j[2] - j[0]) / m), std::sqrt(6 * std::max(0.0, j[0] + j[2] - j[1]) / m),
              std::sqrt(6 * std::max(0.0, j[0] + j[1] - j[2]) / m));
}

}  // namespace

TEST(Aero, WindOnBodiesAtRestIsTheInertiaBoxDrag) {
  const double rho = 1.2;
  const Vec3 w(3.0, -2.0, 1.5);
  const auto s = scenario::load_string(scenario_with("{density: 1.2, wind: [3.0, -2.0, 1.5]}"), "aero.yaml");
  sim::Physics p(s);
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  const mjModel* m = p.model();
  const mjData* d = p.data();
  // the load: a solid box, so its equivalent box is its shape; at rest, level,
  // the drag along each load axis is 0.5 rho A |w| w with A the face across it
  const Vec3 b(1.4, 1.0, 0.2);
  const Vec3 area(b[1] * b[2], b[0] * b[2], b[0] * b[1]);
  const int dof = m->jnt_dofadr[m->body_jntadr[p.index().load_body]];
  for (int k = 0; k < 3; ++k) {
    const double expect = 0.5 * rho * area[k] * std::abs(w[k]) * w[k];
    EXPECT_NEAR(d->qfrc_passive[dof + k], expect, 1e-9 * std::abs(expect)) << "axis " << k;
    EXPECT_NEAR(d->qfrc_passive[dof + 3 + k], 0.0, 1e-12);  // at the CoM: no torque
  }
  // a UAV (a flat box of its inertia), same formula with its own box
  const Vec3 ub = equivalent_box(1.0, Vec3(0.01, 0.015, 0.02));
  const Vec3 uarea(ub[1] * ub[2], ub[0] * ub[2], ub[0] * ub[1]);
  const int udof = m->jnt_dofadr[m->body_jntadr[p.index().uav_body[2]]];
  for (int k = 0; k < 3; ++k) {
    const double expect = 0.5 * rho * uarea[k] * std::abs(w[k]) * w[k];
    EXPECT_NEAR(d->qfrc_passive[udof + k], expect, 1e-9 * std::abs(expect) + 1e-12) << "axis " << k;
  }
  // 4 kg load: the x drag is about 0.76 N
  EXPECT_NEAR(d->qfrc_passive[dof], 0.5 * 1.2 * 0.2 * 9.0, 1e-9);
}

TEST(Aero, ViscosityAloneIsStokesDragOfTheMeanDiameter) {
  const double mu = 1e-3;
  const auto s = scenario::load_string(scenario_with("{viscosity: 1e-3, wind: [0, 2.0, 0]}"), "aero.yaml");
  sim::Physics p(s);
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  const mjModel* m = p.model();
  const int dof = m->jnt_dofadr[m->body_jntadr[p.index().load_body]];
  const double diam = (1.4 + 1.0 + 0.2) / 3;
  EXPECT_NEAR(p.data()->qfrc_passive[dof + 1], 3 * kPi * diam * mu * 2.0, 1e-12);
  EXPECT_NEAR(p.data()->qfrc_passive[dof], 0.0, 1e-15);
}

TEST(Aero, StillAirDragsAMovingBody) {
  const auto s = scenario::load_string(scenario_with("{density: 1.2}"), "aero.yaml");
  sim::Physics p(s);
  const mjModel* m = p.model();
  const int dof = m->jnt_dofadr[m->body_jntadr[p.index().load_body]];
  p.data()->qvel[dof] = 2.0;  // load moving along +x at 2 m/s
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  EXPECT_NEAR(p.data()->qfrc_passive[dof], -0.5 * 1.2 * (1.0 * 0.2) * 4.0, 1e-9);
  // and set_wind moving with it cancels the drag
  p.set_wind(2.0, 0, 0);
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  EXPECT_NEAR(p.data()->qfrc_passive[dof], 0.0, 1e-12);
}

TEST(Aero, GustIsOneMinusCosine) {
  scenario::Gust g;
  g.start = 2.0;
  g.duration = 1.0;
  g.amplitude = {4, 0, -2};
  EXPECT_EQ(disturbances::gust_wind(g, 1.9), Vec3::Zero());
  EXPECT_EQ(disturbances::gust_wind(g, 2.0), Vec3::Zero());
  EXPECT_NEAR(disturbances::gust_wind(g, 2.25).x(), 2.0, 1e-12);
  EXPECT_NEAR(disturbances::gust_wind(g, 2.5).x(), 4.0, 1e-12);
  EXPECT_NEAR(disturbances::gust_wind(g, 2.5).z(), -2.0, 1e-12);
  EXPECT_NEAR(disturbances::gust_wind(g, 2.75).x(), 2.0, 1e-12);
  EXPECT_EQ(disturbances::gust_wind(g, 3.0), Vec3::Zero());
  // symmetric about its middle, and its mean over the gust is half the peak
  double sum = 0;
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 + (k + 0.5) / n;
    sum += disturbances::gust_wind(g, t).x() / n;
    EXPECT_NEAR(disturbances::gust_wind(g, t).x(), disturbances::gust_wind(g, 5.0 - t).x(), 1e-9);
  }
  EXPECT_NEAR(sum, 2.0, 1e-6);
  // the wind of a run: constant + gust
  scenario::AeroDisturbances a;
  a.density = 1.2;
  a.wind = {1, 1, 0};
  a.gusts = {g};
  disturbances::Wind wind(a, 1, 0.001);
  EXPECT_TRUE(wind.varies());
  EXPECT_NEAR(wind.step(2.5).x(), 5.0, 1e-12);
  EXPECT_NEAR(wind.step(2.501).y(), 1.0, 1e-12);
}

TEST(Aero, TurbulenceHasItsIntensityAndCorrelationTime) {
  scenario::AeroDisturbances a;
  a.density = 1.2;
  a.turbulence.enabled = true;
  a.turbulence.intensity = {1.0, 0.5, 0.2};
  a.turbulence.length_scale = {1.0, 0.5, 0.2};
  a.turbulence.airspeed = 10.0;  // correlation times 0.1, 0.05, 0.02 s
  const double dt = 0.001;
  const long n = 2000000;
  disturbances::Wind wind(a, 7, dt);
  std::vector<double> x[3];
  for (auto& v : x) v.resize(n);
  for (long k = 0; k < n; ++k) {
    const Vec3& w = wind.step(k * dt);
    for (int j = 0; j < 3; ++j) x[j][k] = w[j];
  }
  for (int j = 0; j < 3; ++j) {
    const double sigma = a.turbulence.intensity[j], T = a.turbulence.length_scale[j] / a.turbulence.airspeed;
    double mean = 0, var = 0;
    for (double v : x[j]) mean += v / n;
    for (double v : x[j]) var += (v - mean) * (v - mean) / n;
    // about n dt / (2 T) independent samples
    const double n_eff = n * dt / (2 * T);
    EXPECT_NEAR(mean, 0.0, 4 * sigma / std::sqrt(n_eff)) << "axis " << j;
    EXPECT_NEAR(std::sqrt(var), sigma, 0.03 * sigma) << "axis " << j;
    // autocorrelation: the lag where it falls to 1/e is the correlation time
    auto rho = [&](long lag) {
      double c = 0;
      for (long k = 0; k + lag < n; ++k) c += (x[j][k] - mean) * (x[j][k + lag] - mean);
      return c / (n - lag) / var;
    };
    const long lag_T = std::lround(T / dt);
    EXPECT_NEAR(rho(lag_T), std::exp(-1.0), 0.03) << "axis " << j;
    EXPECT_NEAR(rho(2 * lag_T), std::exp(-2.0), 0.03) << "axis " << j;
    long lag = 1;
    while (rho(lag) > std::exp(-1.0)) ++lag;
    const double r0 = rho(lag - 1), r1 = rho(lag);
    const double t_corr = (lag - 1 + (r0 - std::exp(-1.0)) / (r0 - r1)) * dt;
    EXPECT_NEAR(t_corr, T, 0.05 * T) << "axis " << j;
    std::printf("turbulence axis %d: std %.4f m/s (want %.4f), correlation time %.4f s (want %.4f)\n", j,
                std::sqrt(var), sigma, t_corr, T);
  }
}

TEST(Aero, TurbulenceIsSeeded) {
  scenario::AeroDisturbances a;
  a.density = 1.2;
  a.turbulence.enabled = true;
  a.turbulence.intensity = {1.0, 1.0, 1.0};
  a.turbulence.length_scale = {10, 10, 10};
  a.turbulence.airspeed = 5.0;
  disturbances::Wind w1(a, 3, 0.001), w2(a, 3, 0.001), w3(a, 4, 0.001);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const Vec3 a1 = w1.step(k * 0.001), a2 = w2.step(k * 0.001), a3 = w3.step(k * 0.001);
    EXPECT_EQ(a1, a2);
    differs |= a1 != a3;
  }
  EXPECT_TRUE(differs);
}
