// rotor allocation of the X quadrotor: collective thrust and body moment to the
// four rotor thrusts, within 0..rotor_max_thrust per rotor.
//
// layout (conventions.md): rotor k at body position a (cos th_k, sin th_k, 0),
// th_k = 45 deg + k 90 deg (k = 0 front-left (+,+), 1 (-,+), 2 (-,-), 3 (+,-)),
// thrust along body +z, reaction yaw torque kappa_k f_k with kappa = (-c, +c, -c, +c).
// mixing: f = sum f_k, M_x = sum y_k f_k, M_y = -sum x_k f_k, M_z = sum kappa_k f_k.
//
// saturation priorities when the request cannot be met exactly:
//   1. collective thrust is clipped to [0, 4 rotor_max_thrust];
//   2. yaw moment is given up first (scaled down toward zero);
//   3. if collective thrust and roll/pitch moment are infeasible even without yaw,
//      the roll/pitch moment is kept (attitude first) and the collective thrust is
//      moved as little as possible; only if the roll/pitch moment alone needs more
//      than the rotor range it is scaled down, keeping its direction.
#pragma once

#include <array>

#include "common/so3.h"

namespace cablesim::controller {

// what the allocator achieved for one request
struct Allocation {
  Vec4 rotor_thrust = Vec4::Zero();  // N, rotors k = 0..3, each in [0, rotor_max_thrust]
  double thrust = 0.0;               // N, achieved collective thrust along body +z
  Vec3 moment = Vec3::Zero();        // N m, achieved body-frame moment
  // rotor k: the unconstrained solution (exact inverse) left [0, rotor_max_thrust]
  std::array<bool, 4> rotor_saturated{false, false, false, false};
  bool thrust_adjusted = false;      // achieved collective differs from the request
  bool roll_pitch_reduced = false;   // roll/pitch moment scaled down
  bool yaw_reduced = false;          // yaw moment scaled down
  // any of the above: the request was not met exactly
  bool saturated() const {
    return thrust_adjusted || roll_pitch_reduced || yaw_reduced || rotor_saturated[0] ||
           rotor_saturated[1] || rotor_saturated[2] || rotor_saturated[3];
  }
};

// (f, M_x, M_y, M_z) = mixing_matrix(a, c) * (f_0, f_1, f_2, f_3);
// a = arm length (m), c = yaw moment coefficient (N m per N)
Mat4 mixing_matrix(double arm_length, double yaw_moment_coefficient);

class RotorAllocator {
 public:
  // throws std::invalid_argument (naming the field) unless every value is > 0
  RotorAllocator(double arm_length, double rotor_max_thrust, double yaw_moment_coefficient);

  // thrust in N (body +z), moment in N m (body). never throws, never allocates;
  // non-finite request components are treated as 0 and flagged.
  Allocation allocate(double thrust, const Vec3& moment) const;

  // rotor thrusts (N) to (f N, M_x, M_y, M_z N m)
  Vec4 mix(const Vec4& rotor_thrust) const { return mix_ * rotor_thrust; }

  const Mat4& mixing() const { return mix_; }
  double rotor_max_thrust() const { return fmax_; }

 private:
  Mat4 mix_, unmix_;
  double fmax_;
};

}  // namespace cablesim::controller
