// actuator disturbances in MuJoCo: motor lag, loss of effectiveness, dropout.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "disturbances/actuators.h"
#include "scenarios/scenario.h"
#include "sim/physics.h"

using namespace cablesim;

namespace {

std::string ring(const std::string& uav, const std::string& extra) {
  return "name: act\nduration: 2\n"
         "load: {mass: 4, shape: {type: cylinder, size: [2.4, 2.4, 0.2]}}\n"
         "uav: " + uav + "\n"
         "uavs: {ring: {count: 4, radius: 1.0, height: 0.1, cable_length: 4.0}}\n" + extra;
}

void set_commands(sim::Physics& p, double f) {
  for (const auto& r : p.index().rotor) {
    for (int a : r) p.data()->ctrl[a] = f;
  }
}

}  // namespace

TEST(Actuators, LaggedThrustStepReaches63PercentAfterOneTimeConstant) {
  const double tau = 0.05, f = 5.0;
  sim::Physics p(scenario::load_string(ring("{rotor_time_constant: 0.05}", ""), "act.yaml"));
  const int a = p.index().rotor[0][1];
  set_commands(p, f);
  const double dt = p.model()->opt.timestep;
  const int steps = static_cast<int>(std::lround(tau / dt));
  for (int k = 0; k < steps; ++k) {
    ASSERT_EQ(p.forward(), sim::StepStatus::ok);
    ASSERT_EQ(p.integrate(), sim::StepStatus::ok);
  }
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  const double frac = p.data()->actuator_force[a] / f;
  EXPECT_NEAR(frac, 1 - std::exp(-1.0), 1e-3);
  std::printf("thrust after one time constant: %.5f of the step (1 - 1/e = %.5f)\n", frac, 1 - std::exp(-1.0));
  // and after three
  for (int k = 0; k < 2 * steps; ++k) {
    ASSERT_EQ(p.forward(), sim::StepStatus::ok);
    ASSERT_EQ(p.integrate(), sim::StepStatus::ok);
  }
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  EXPECT_NEAR(p.data()->actuator_force[a] / f, 1 - std::exp(-3.0), 1e-3);
}

TEST(Actuators, LossOfEffectivenessHalvesTheForceFromItsStart) {
  const auto s = scenario::load_string(
      ring("{}", "disturbances: {actuators: {loss_of_effectiveness: [{uav: 1, rotors: [0, 2], effectiveness: 0.5, "
                 "start: 0.2}]}}\n"),
      "act.yaml");
  sim::Physics p(s);
  disturbances::ActuatorFaults faults(s.disturbances.actuators, p.index());
  EXPECT_TRUE(faults.active());
  EXPECT_DOUBLE_EQ(faults.effectiveness(1, 0, 0.1999), 1.0);
  EXPECT_DOUBLE_EQ(faults.effectiveness(1, 2, 0.2), 0.5);
  EXPECT_DOUBLE_EQ(faults.effectiveness(1, 1, 5.0), 1.0);
  EXPECT_DOUBLE_EQ(faults.effectiveness(0, 0, 5.0), 1.0);
  const auto& ix = p.index();
  mjData* d = p.data();
  set_commands(p, 3.0);
  EXPECT_FALSE(faults.apply(0.1, true, d));  // before its start: nothing changes
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  EXPECT_DOUBLE_EQ(d->actuator_force[ix.rotor[1][0]], 3.0);
  EXPECT_TRUE(faults.apply(0.2, false, d));  // from its start, with the last commands
  EXPECT_EQ(faults.degraded_rotors(), 2);
  ASSERT_EQ(p.refresh_acceleration(), sim::StepStatus::ok);
  EXPECT_DOUBLE_EQ(d->actuator_force[ix.rotor[1][0]], 1.5);
  EXPECT_DOUBLE_EQ(d->actuator_force[ix.rotor[1][2]], 1.5);
  EXPECT_DOUBLE_EQ(d->actuator_force[ix.rotor[1][1]], 3.0);
  EXPECT_DOUBLE_EQ(d->actuator_force[ix.rotor[0][0]], 3.0);
  // the generalized force on the UAV: its thrust drops by the lost 3 N
  const int dof = p.model()->jnt_dofadr[p.model()->body_jntadr[ix.uav_body[1]]];
  EXPECT_NEAR(d->qfrc_actuator[dof + 2], 9.0, 1e-12);
  // new commands are scaled as they come
  set_commands(p, 4.0);
  EXPECT_TRUE(faults.apply(0.3, true, d));
  EXPECT_DOUBLE_EQ(d->ctrl[ix.rotor[1][2]], 2.0);
  EXPECT_DOUBLE_EQ(d->ctrl[ix.rotor[1][3]], 4.0);
  EXPECT_FALSE(faults.apply(0.301, false, d));  // nothing new
}

TEST(Actuators, DropoutZeroesTheThrustInItsIntervalOnly) {
  const auto s = scenario::load_string(
      ring("{}", "disturbances: {actuators: {dropout: [{uav: 2, start: 0.1, duration: 0.05}]}}\n"), "act.yaml");
  sim::Physics p(s);
  disturbances::ActuatorFaults faults(s.disturbances.actuators, p.index());
  const auto& ix = p.index();
  mjData* d = p.data();
  const double dt = p.model()->opt.timestep;
  int zero_steps = 0;
  for (int k = 0; k <= 200; ++k) {
    ASSERT_EQ(p.forward(), sim::StepStatus::ok);
    // a controller writing new commands every 2 steps
    const bool fresh = k % 2 == 0;
    if (fresh) set_commands(p, 4.0 + 0.001 * k);
    if (faults.apply(d->time, fresh, d) || fresh) {
      ASSERT_EQ(p.refresh_acceleration(), sim::StepStatus::ok);
    }
    const double t = k * dt;
    const bool inside = t >= 0.1 - 1e-9 && t < 0.15 - 1e-9;
    for (int r = 0; r < 4; ++r) {
      if (inside) {
        EXPECT_EQ(d->actuator_force[ix.rotor[2][r]], 0.0) << "t " << t;
      } else {
        EXPECT_GT(d->actuator_force[ix.rotor[2][r]], 3.9) << "t " << t;
      }
      EXPECT_GT(d->actuator_force[ix.rotor[1][r]], 3.9);
    }
    zero_steps += inside;
    ASSERT_EQ(p.integrate(), sim::StepStatus::ok);
  }
  EXPECT_EQ(zero_steps, 50);
}
