// physics sanity of the generated models in MuJoCo.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scenarios/scenario.h"
#include "sim/physics.h"

using namespace cablesim;

namespace {

constexpr double kG = 9.81;

std::string ring_yaml(int n, const std::string& cable) {
  return "name: t\nload: {mass: " + std::to_string(n) +
         ", shape: {type: cylinder, size: [2.4, 2.4, 0.2]}}\n"
         "uavs: {ring: {count: " + std::to_string(n) + ", radius: 1.0, height: 0.1, cable_length: 4.0}}\n"
         "cable: " + cable + "\n";
}

// hover thrusts from the model's own masses: each UAV lifts itself and an equal
// share of the load (symmetric ring)
void set_hover(sim::Physics& p, int n) {
  const mjModel* m = p.model();
  const auto& ix = p.index();
  const double load = m->body_subtreemass[ix.load_body];
  for (int i = 0; i < n; ++i) {
    const double thrust = (m->body_mass[ix.uav_body[i]] + load / n) * kG;
    for (int k = 0; k < 4; ++k) p.data()->ctrl[ix.rotor[i][k]] = thrust / 4;
  }
}

void run(sim::Physics& p, double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / p.model()->opt.timestep));
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(p.forward(), sim::StepStatus::ok);
    ASSERT_EQ(p.integrate(), sim::StepStatus::ok);
  }
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
}

}  // namespace

TEST(Models, EveryTeamSizeAndCableModelCompilesAndSteps) {
  for (const std::string cable : {"{model: rigid}", "{model: elastic, stiffness: 20000, damping: 50}",
                                  "{model: rope, mass: 0.2, segments: 8, stiffness: 1000, damping: 0.5}"}) {
    for (int n = 2; n <= 10; ++n) {
      SCOPED_TRACE(cable + " n=" + std::to_string(n));
      sim::Physics p(scenario::load_string(ring_yaml(n, cable), "ring.yaml"));
      EXPECT_EQ(p.index().n_uavs(), n);
      EXPECT_EQ(p.model()->nu, 4 * n + (cable.find("elastic") != std::string::npos ? n : 0));
      set_hover(p, n);
      run(p, 0.05);
      EXPECT_EQ(p.warnings().total(), 0);
    }
  }
}

TEST(Physics, RigidSystemHoversWithShareOfLoadWeight) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml");
  sim::Physics p(s);
  set_hover(p, 4);
  const mjData* d = p.data();
  const int load = p.index().load_body;
  run(p, 1.0);
  const double* x = d->xpos + 3 * load;
  EXPECT_LT(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), 0.01);
  for (int i = 0; i < 4; ++i) {
    const double t = models::cable_tension(d, p.index(), i);
    EXPECT_NEAR(t, s.load.mass * kG / 4, 0.01 * s.load.mass * kG / 4) << "cable " << i;
    // the rigid cable does not stretch measurably
    EXPECT_NEAR(models::cable_span(d, p.index(), i), 4.0, 1e-4);
  }
  EXPECT_EQ(p.warnings().total(), 0);
}

TEST(Physics, UavFlownDownTowardTheLoadSlacksItsCable) {
  sim::Physics p(scenario::load_string(ring_yaml(4, "{model: rigid}"), "ring.yaml"));
  set_hover(p, 4);
  run(p, 0.2);
  EXPECT_GT(models::cable_tension(p.data(), p.index(), 0), 0.9);
  // UAV 0 cuts its rotors: it falls faster than the load the others still hold
  for (int k = 0; k < 4; ++k) p.data()->ctrl[p.index().rotor[0][k]] = 0;
  run(p, 0.3);
  EXPECT_EQ(models::cable_tension(p.data(), p.index(), 0), 0.0);
  EXPECT_LT(models::cable_span(p.data(), p.index(), 0), 4.0 - 0.05);
  EXPECT_GT(models::cable_tension(p.data(), p.index(), 1), 0.9);
}

TEST(Physics, ElasticCableStretchesByWeightOverStiffness) {
  const double k = 2000;
  sim::Physics p(scenario::load_string(
      ring_yaml(4, "{model: elastic, stiffness: " + std::to_string(k) + ", damping: 20}"), "ring.yaml"));
  set_hover(p, 4);
  run(p, 2.0);
  const double share = 4.0 * kG / 4;
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(models::cable_tension(p.data(), p.index(), i), share, 0.01 * share);
    EXPECT_NEAR(models::cable_span(p.data(), p.index(), i) - 4.0, share / k, 0.02 * share / k);
  }
}

// elastic cables start stretched by their share of the weight: taut from the
// first step, the load at rest (unstretched they would be slack at t = 0 and
// the load would drop into them)
TEST(Physics, ElasticCablesStartTautAtRest) {
  const double k = 2000;
  sim::Physics p(scenario::load_string(
      ring_yaml(4, "{model: elastic, stiffness: " + std::to_string(k) + ", damping: 20}"), "ring.yaml"));
  set_hover(p, 4);
  const double share = 4.0 * kG / 4;
  for (int step = 0; step < 100; ++step) {
    run(p, 0.001);
    for (int i = 0; i < 4; ++i)
      ASSERT_NEAR(models::cable_tension(p.data(), p.index(), i), share, 0.02 * share)
          << "cable " << i << " at step " << step;
  }
  EXPECT_LT(std::abs(p.data()->qvel[2]), 1e-3);  // the load's vertical speed (m/s)
}

TEST(Physics, RopeCarriesTheLoad) {
  const double rope_mass = 0.2;
  sim::Physics p(scenario::load_string(
      ring_yaml(4, "{model: rope, mass: 0.2, segments: 8, stiffness: 1000, damping: 0.5}"), "ring.yaml"));
  set_hover(p, 4);
  // each UAV also lifts its own rope
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) p.data()->ctrl[p.index().rotor[i][k]] += rope_mass * kG / 4;
  }
  run(p, 1.0);
  // the lightly damped stretch oscillates about the load's share of weight: average it
  double sum = 0;
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) {
    run(p, 0.001);
    for (int i = 0; i < 4; ++i) sum += models::cable_tension(p.data(), p.index(), i);
  }
  EXPECT_NEAR(sum / (4 * steps), kG, 0.03 * kG);
  EXPECT_EQ(p.warnings().total(), 0);
}

TEST(Physics, DivergenceIsReportedNotReset) {
  sim::Physics p(scenario::load_string(ring_yaml(2, "{model: rigid}"), "ring.yaml"));
  p.data()->qvel[0] = std::nan("");
  EXPECT_EQ(p.forward(), sim::StepStatus::diverged);
  EXPECT_TRUE(std::isnan(p.data()->qvel[0]));  // not silently reset to the initial state
}
