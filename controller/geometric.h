// geometric tracking controller on SE(3) for one quadrotor (Lee, Leok and
// McClamroch, CDC 2010), used as the fast inner loop under the NMPC.
//
// frames and units: world frame z up, gravity (0, 0, -9.81) m/s^2; p, v, a, j
// world (m, m/s, m/s^2, m/s^3); quaternions (w, x, y, z) rotate body vectors into
// the world; angular rates and moments in the body frame (rad/s, N m); forces N.
//
// position mode (slow NMPC): desired force
//   b = -kx e_x - kv e_v + m a_d - m g - T_ff,   e_x = p - p_d, e_v = v - v_d,
// where T_ff = t_i s_i is the force the cable exerts on the UAV, so the controller
// supplies it instead of fighting it; b is limited to max_tilt from vertical (see
// limit_tilt: an addition to the paper); thrust f = b . R e3; desired attitude
// R_d = [b1 b2 b3] with b3 = b / |b| and b1 the heading projected normal to b3;
// omega_d = vee(R_d^T dR_d/dt) from the analytic derivative of b (with the
// reference jerk if given), omega_dot_d = 0.
// attitude mode (fast NMPC): f, q_d, omega_d (and omega_dot_d if given) come from
// the reference directly.
// moment, both modes (R_e = R_d^T R):
//   M = -kR e_R - kw e_w + w x J w - J (hat(w) R_e^T w_d - R_e^T w_dot_d),
//   e_w = w - R_e^T w_d.
// attitude error: the 2010 paper's e_R = vee(R_e - R_e^T)/2 vanishes at 180 deg
// errors (an upside-down start would stay upside down), so the error function is
// the large-angle one of the same authors (Lee 2012):
//   Psi = 4 - 2 sqrt(1 + tr R_e) = 4 (1 - |q_e,w|),
//   e_R = vee(R_e - R_e^T) / sqrt(1 + tr R_e) = 2 sgn(q_e,w) q_e,vec,
// q_e = q_d^* (x) q. both agree to first order (e_R ~ rotation vector), e_R is the
// gradient of Psi, and it depends on R_e only (q and -q give the same moment: no
// unwinding). at exactly 180 deg the direction is chosen from R_e alone.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "controller/allocation.h"
#include "common/so3.h"

namespace cablesim::controller {

enum class Mode { position, attitude };

// "position" / "attitude"; throws std::invalid_argument naming inner_loop.mode
Mode parse_mode(const std::string& name);
const char* to_string(Mode mode);

// controller gains (absolute, not mass- or inertia-normalised). defaults for the
// default UAV (1 kg, J = diag(0.01, 0.01, 0.02)): translation w_n = 4 rad/s,
// zeta = 0.8; roll/pitch w_n = 15.8 rad/s, zeta = 1.0; yaw w_n = 11.2 rad/s,
// zeta = 0.72 (kR/kw ~ 8 keeps large saturated rotations from overshooting)
struct Gains {
  double kx = 16.0;   // N/m, position
  double kv = 6.4;    // N s/m, velocity
  double kR = 2.5;    // N m (per unit e_R ~ rad), attitude
  double kw = 0.32;   // N m s/rad, angular rate
};

// the vehicle the controller is tuned for (scenario key: uavs[i])
struct Vehicle {
  double mass = 1.0;                             // kg
  Vec3 inertia = Vec3(0.01, 0.01, 0.02);         // kg m^2, principal, body axes
  double arm_length = 0.2;                       // m, centre to rotor
  double rotor_max_thrust = 12.0;                // N per rotor
  double yaw_moment_coefficient = 0.016;         // N m of yaw torque per N of thrust
};

// scenario key: inner_loop {mode, rate, gains {kx, kv, kR, kw}, max_tilt}
struct Params {
  Mode mode = Mode::position;
  double rate = 500.0;  // Hz, at which the simulator calls step()
  Gains gains;
  // rad, in (0, pi/2): position mode keeps the desired force within this angle of
  // world +z (vertical part kept, horizontal part shortened); a force pointing
  // down is not followed by turning upside down
  double max_tilt = M_PI / 3;
  Vehicle vehicle;
  // throws std::invalid_argument naming the offending field
  void validate() const;
};

// measured state of the UAV
struct State {
  Vec3 p = Vec3::Zero();             // m, world, centre of mass
  Vec3 v = Vec3::Zero();             // m/s, world
  Vec4 q = Vec4(1, 0, 0, 0);         // w x y z, body to world
  Vec3 omega = Vec3::Zero();         // rad/s, body
};

// reference of one UAV from the NMPC; fields unused by the mode are ignored
struct Reference {
  // position mode
  Vec3 p = Vec3::Zero();             // m, world
  Vec3 v = Vec3::Zero();             // m/s, world
  Vec3 a = Vec3::Zero();             // m/s^2, world
  std::optional<Vec3> j;             // m/s^3, world jerk, feeds omega_d when given
  double yaw = 0.0;                  // rad, heading of body x about world z
  double yaw_rate = 0.0;             // rad/s
  std::optional<Vec3> heading;       // world direction for body x; overrides yaw (rate 0)
  Vec3 cable_force = Vec3::Zero();   // N, world, force of the cable on the UAV (t_i s_i)
  // attitude mode
  double thrust = 0.0;               // N, collective along body +z
  Vec4 q_d = Vec4(1, 0, 0, 0);       // w x y z, body to world (q_d and -q_d are equal)
  Vec3 omega_d = Vec3::Zero();       // rad/s, body (desired body frame)
  std::optional<Vec3> omega_dot_d;   // rad/s^2, body
};

enum class Status : std::uint8_t {
  ok,            // request met exactly
  saturated,     // allocation clipped (see Output::allocation)
  degenerate,    // desired force ~ 0 or parallel to the heading: previous axis held
  invalid_input  // non-finite state or reference: all rotors off
};

// result of one step
struct Output {
  double thrust_cmd = 0.0;           // N, requested collective thrust
  Vec3 moment_cmd = Vec3::Zero();    // N m, body, requested moment
  Allocation allocation;             // rotor thrusts and achieved thrust/moment
  Vec4 q_d = Vec4(1, 0, 0, 0);       // desired attitude used
  Vec3 omega_d = Vec3::Zero();       // rad/s, body, desired rate used
  Vec3 e_x = Vec3::Zero();           // m, world, p - p_d (attitude mode: against ref.p as given)
  Vec3 e_v = Vec3::Zero();           // m/s, world, v - v_d
  Vec3 e_R = Vec3::Zero();           // attitude error (body)
  Vec3 e_w = Vec3::Zero();           // rad/s, body, angular rate error
  double psi = 0.0;                  // attitude error function, [0, 4]
};

// counts since construction or reset()
struct Counters {
  std::uint64_t steps = 0;
  std::uint64_t saturated = 0;           // any allocation clipping
  std::uint64_t thrust_adjusted = 0;
  std::uint64_t roll_pitch_reduced = 0;
  std::uint64_t yaw_reduced = 0;
  std::uint64_t tilt_limited = 0;        // position mode: desired force limited
  std::uint64_t degenerate = 0;
  std::uint64_t invalid_input = 0;
};

// attitude error of q relative to q_d (both body to world)
struct AttitudeError {
  Vec3 e_R;    // 2 sgn(w) vec(q_d^* (x) q), body; |e_R| = 2 sin(angle / 2)
  double psi;  // 4 (1 - |w|), in [0, 4]; d psi/dt = e_R . e_w
};
AttitudeError attitude_error(const Vec4& q, const Vec4& q_d);

// e_w = omega - R^T R_d omega_d (rad/s, body)
Vec3 angular_rate_error(const Vec4& q, const Vec4& q_d, const Vec3& omega, const Vec3& omega_d);

// desired attitude of force b (world, N) with heading h (world, any length not
// parallel to b) and their time derivatives: R_d = [b1 b2 b3], b3 = b/|b|,
// b2 = b3 x h / |b3 x h|, b1 = b2 x b3; omega_d = vee(R_d^T dR_d/dt) (body, rad/s).
// returns false (outputs untouched) if |b| or |b3 x h| is ~ 0.
bool desired_attitude(const Vec3& b, const Vec3& b_dot, const Vec3& h, const Vec3& h_dot,
                      Mat3& R_d, Vec3& omega_d);

// the desired force b (world, N) limited to the cone of half angle max_tilt
// around world +z, keeping the vertical part: the horizontal part is shortened
// to b_z tan(max_tilt); b_z <= 0 gives zero. b_dot is the rate of b, b_lim_dot
// the rate of the limited force.
enum class Tilt { inside, limited, downward };
Tilt limit_tilt(const Vec3& b, const Vec3& b_dot, double max_tilt, Vec3& b_lim, Vec3& b_lim_dot);

class GeometricController {
 public:
  // validates the parameters (throws std::invalid_argument)
  explicit GeometricController(const Params& params);

  // one control step: never throws, never allocates
  Status step(const State& x, const Reference& ref, Output& out);

  // forget the held axes and the counters
  void reset();

  const Params& params() const { return params_; }
  const Counters& counters() const { return counters_; }
  const RotorAllocator& allocator() const { return alloc_; }

 private:
  Params params_;
  RotorAllocator alloc_;
  Mat3 J_;
  // last valid desired thrust axis and heading axis (world), for degenerate steps
  Vec3 last_b3_, last_b1_;
  Counters counters_;
};

}  // namespace cablesim::controller
