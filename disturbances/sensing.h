// the controllers' sensors: what the NMPC and the inner loops see of the clean
// measurement of the bridge. a delay line of whole physics steps, then
// Gaussian noise with bias on every measured state (scenario::MeasuredState):
//   p, v, omega, r, r_dot:  x + e
//   q (load or UAV):        q (x) Exp(e), e a rotation vector in the load or body frame
//   s (cable direction):    (s + e) / |s + e|, e in the world frame
// with e = bias + sigma * N(0, 1) per component, drawn every physics step from
// the state's own random stream. the truth metrics never pass through here.
#pragma once

#include <array>
#include <vector>

#include "bridge/bridge.h"
#include "disturbances/random.h"
#include "scenarios/scenario.h"

namespace cablesim::disturbances {

class Sensors {
 public:
  // shape: a measurement of the run (sizes); allocates the delay line
  Sensors(const scenario::SensingDisturbances& spec, unsigned seed, double timestep,
          const bridge::Measurement& shape);

  // once per physics step: stores this step's clean measurement and writes the
  // one delay_steps() older (the first one while fewer exist), with noise, into
  // out (sized like shape). never allocates.
  void process(const bridge::Measurement& clean, bridge::Measurement& out);

  int delay_steps() const { return delay_steps_; }
  double delay() const { return delay_steps_ * dt_; }  // s, as simulated
  // false: process() would copy the clean measurement unchanged
  bool active() const { return active_; }

 private:
  void add_noise(bridge::Measurement& m);
  Vec3 draw(int state);

  double dt_;
  int delay_steps_;
  bool active_;
  long stored_ = 0;
  std::vector<bridge::Measurement> line_;  // ring of delay_steps_ + 1 measurements
  std::array<scenario::NoiseSpec, scenario::kMeasuredStates> noise_;
  std::vector<Random> rng_;                // per measured state
};

// copies a measurement into one of the same sizes without allocating
void copy_measurement(const bridge::Measurement& from, bridge::Measurement& to);

}  // namespace cablesim::disturbances
