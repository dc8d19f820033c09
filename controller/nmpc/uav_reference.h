// from the load-cable state to the references of the UAVs' inner loops.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller/nmpc/model.h"

namespace cablesim::nmpc {

// reference of one UAV at one instant of the prediction.
struct UavReference {
  Vec3 p = Vec3::Zero();            // position (m, world)
  Vec3 v = Vec3::Zero();            // velocity (m/s, world)
  Vec3 a = Vec3::Zero();            // acceleration (m/s^2, world)
  double thrust = 0.0;              // collective thrust f_i (N)
  Vec3 z = Vec3::UnitZ();           // thrust direction (unit, world)
  Vec4 q = Vec4(1, 0, 0, 0);        // attitude (w, x, y, z), body -> world
  Vec3 omega = Vec3::Zero();        // body rate (rad/s, body frame)
  Vec3 cable_force = Vec3::Zero();  // t_i s_i (N, world): force of the cable on the UAV
  // at the end of the interval that starts here (the next node's state, the
  // input ReferenceInput says): acceleration (m/s^2, world), collective
  // thrust (N), attitude (w, x, y, z) and cable force (N, world); the
  // interpolation runs from the values above to these
  Vec3 a_end = Vec3::Zero();
  double thrust_end = 0.0;
  Vec4 q_end = Vec4(1, 0, 0, 0);
  Vec3 cable_force_end = Vec3::Zero();
};

// kinematics of UAV i from the taut-cable constraint p_i = p + R rho_i - l_i s_i
// and its derivatives; vdot (world) and wdot (load frame) are the load
// accelerations of the dynamics at (x, u). f is the thrust vector from
// m_i a_i = f + t_i s_i + m_i g.
struct UavKinematics {
  Vec3 p, v, a, f;  // m, m/s, m/s^2 (world), N (world)
};
UavKinematics uav_kinematics(const ModelParams& model, const CRef& x, const CRef& u,
                             const Vec3& vdot, const Vec3& wdot, int i);

// attitude whose body z axis is z and whose body x axis lies in the vertical
// plane of heading psi (rad, from world x towards world y):
// e = [cos psi, sin psi, 0], y = z x e / |z x e|, x = y x z, R = [x y z].
Vec4 attitude_from_thrust(const Vec3& z, double psi);

// body rate (rad/s, body) of the motion from q0 to q1 over dt by the
// trapezoidal rule on q_dot = 1/2 q (x) [0, omega] (see the .cc for the
// derivation): the rate that carries q0 to q1 over dt, to O(theta^3).
Vec3 trapezoid_body_rate(const Vec4& q0, const Vec4& q1, double dt);

// UAV references at the nodes of a predicted trajectory (allocation-free after
// construction).
class UavReferenceBuilder {
 public:
  UavReferenceBuilder(const LoadCableModel& model, int nodes, double dt,
                      ReferenceInput input = ReferenceInput::node);
  // fills refs[i][k] for every UAV i and node k = 0..N from the states xs[k]
  // (k = 0..N) and inputs us[k] (k = 0..N-1; node N uses us[N-1]), and the
  // interval's end values (node: node k+1's; interval: from xs[k+1] and
  // us[k]; node N: its own). headings: psi_i (rad). body rate of node k < N:
  // trapezoidal rate of the interval [k, k+1] (the rate that carries q_k to
  // the interval's end attitude, as in the paper); node N repeats the last
  // interval.
  void build(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us,
             const std::vector<double>& headings, std::vector<std::vector<UavReference>>& refs);

 private:
  const LoadCableModel& model_;
  int N_;
  double dt_;
  ReferenceInput input_;
  Eigen::VectorXd xdot_;
};

// reference of one UAV at time tau (s, clamped to [0, N dt]) between the node
// references refs[k]: cubic Hermite position (from p and v of nodes k and
// k+1), linear v; a, thrust and cable force linear from node k's values to
// its interval's end values, slerp attitude from q to q_end with the
// interval's body rate (held over the interval, consistent with the slerp),
// z = third body axis.
UavReference interpolate_uav_reference(const std::vector<UavReference>& refs, double dt, double tau);

}  // namespace cablesim::nmpc
