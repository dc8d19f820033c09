// the wind of disturbances.aerodynamics, world frame, m/s: the constant wind,
// plus every 1-cosine gust, plus turbulence. turbulence: per world axis an
// exact discretisation of the first-order Gauss-Markov process
//   x' = -x / T + sigma sqrt(2 / T) w(t),   T = length_scale / airspeed,
// whose spectrum sigma^2 (2 T) / (1 + (T omega)^2) is Dryden's longitudinal
// form (L / V as the time scale; the lateral and vertical Dryden forms, of
// second order, are approximated by the same first-order process), started
// in its stationary distribution: std sigma, autocorrelation exp(-|tau| / T).
// the field is uniform in space (every body sees the same wind) and held
// constant over each physics step.
#pragma once

#include "common/so3.h"
#include "disturbances/random.h"
#include "scenarios/scenario.h"

namespace cablesim::disturbances {

// the 1-cosine profile of a gust at time t (s), m/s, world
Vec3 gust_wind(const scenario::Gust& g, double t);

class Wind {
 public:
  Wind(const scenario::AeroDisturbances& spec, unsigned seed, double timestep);

  // the wind at the physics step at time t; call once per step, in order (the
  // turbulence advances one timestep per call after the first). never allocates.
  const Vec3& step(double t);
  const Vec3& current() const { return wind_; }
  const Vec3& turbulence() const { return turb_; }
  // false: the wind is the constant one at every step
  bool varies() const { return varies_; }

 private:
  scenario::AeroDisturbances spec_;
  Vec3 wind_, turb_ = Vec3::Zero();
  Vec3 a_ = Vec3::Zero(), b_ = Vec3::Zero();  // x_{k+1} = a x_k + b n_k per axis
  bool varies_, started_ = false;
  Random rng_;
};

}  // namespace cablesim::disturbances
