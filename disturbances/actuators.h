// actuator faults of disturbances.actuators between the controllers and
// MuJoCo's motors: every rotor's command is scaled by its effectiveness,
//   eta = product of the losses started by t (loss_of_effectiveness),
//         0 while its UAV is in a dropout [start, start + duration).
// the scaled command is what the motor receives, so with a motor time constant
// (uav.rotor_time_constant) the thrust follows a change of eta with that lag.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

#include "models/index.h"
#include "scenarios/scenario.h"

namespace cablesim::disturbances {

class ActuatorFaults {
 public:
  ActuatorFaults(const scenario::ActuatorDisturbances& spec, const models::ModelIndex& ix);

  // effectiveness of rotor k (0..3) of UAV i at time t (s), in [0, 1]
  double effectiveness(int uav, int rotor, double t) const;
  // fresh: d->ctrl holds new rotor commands from the controller (otherwise the
  // last ones are reused). writes command * effectiveness(t) into d->ctrl and
  // returns true if that changed d->ctrl. never allocates.
  bool apply(double t, bool fresh, mjData* d);
  // false: apply() never changes anything
  bool active() const { return active_; }
  // rotors with effectiveness below 1 at the last apply()
  int degraded_rotors() const { return degraded_; }

 private:
  scenario::ActuatorDisturbances spec_;
  std::vector<int> actuator_;   // per UAV and rotor (4 i + k)
  std::vector<double> command_;
  bool active_;
  int degraded_ = 0;
};

}  // namespace cablesim::disturbances
