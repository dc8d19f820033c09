// flat vector layouts of the load-cable model with n cables.
//
// state x (nx = 13 + 9 n), ambient coordinates:
//   x[0..2]          p      load CoM position (m, world)
//   x[3..5]          v      load CoM velocity (m/s, world)
//   x[6..9]          q      load attitude, unit quaternion (w, x, y, z), load -> world
//   x[10..12]        omega  load angular velocity (rad/s, load frame)
//   x[13+9i..15+9i]  s_i    unit direction of cable i, UAV -> attach point (world)
//   x[16+9i..18+9i]  r_i    cable angular velocity, s_i_dot = r_i x s_i (rad/s, world)
//   x[19+9i..21+9i]  rdot_i cable angular acceleration (rad/s^2, world)
//
// input u (nu = 4 n):
//   u[4i..4i+2]      c_i    cable angular jerk, r_i_ddot = c_i (rad/s^3, world)
//   u[4i+3]          t_i    cable tension (N)
//
// tangent (QP) coordinates dx (ntx = 12 + 8 n): the unit quaternion and the
// unit cable directions are perturbed on their manifolds:
//   dx[0..2] dp, dx[3..5] dv, dx[6..8] dtheta (q <- q (x) Exp(dtheta), load frame),
//   dx[9..11] domega, dx[12+8i..13+8i] ds_i (s_i <- exp_s(B(s_i) ds_i), B an
//   orthonormal basis of the tangent plane at s_i), dx[14+8i..16+8i] dr_i,
//   dx[17+8i..19+8i] drdot_i.
#pragma once

namespace cablesim::nmpc::layout {

inline constexpr int kP = 0, kV = 3, kQ = 6, kW = 10, kLoad = 13, kCable = 9;
inline constexpr int nx(int n) { return kLoad + kCable * n; }
inline constexpr int nu(int n) { return 4 * n; }
inline constexpr int s(int i) { return kLoad + kCable * i; }
inline constexpr int r(int i) { return kLoad + kCable * i + 3; }
inline constexpr int rdot(int i) { return kLoad + kCable * i + 6; }
inline constexpr int c(int i) { return 4 * i; }
inline constexpr int t(int i) { return 4 * i + 3; }

// tangent coordinates
inline constexpr int kTP = 0, kTV = 3, kTQ = 6, kTW = 9, kTLoad = 12, kTCable = 8;
inline constexpr int ntx(int n) { return kTLoad + kTCable * n; }
inline constexpr int ts(int i) { return kTLoad + kTCable * i; }
inline constexpr int tr(int i) { return kTLoad + kTCable * i + 2; }
inline constexpr int trdot(int i) { return kTLoad + kTCable * i + 5; }

}  // namespace cablesim::nmpc::layout
