// cooperative geometric controller for the full pose of a rigid load carried
// by n quadrotors on cables (derivation: docs/geometric_controller.md). three
// pieces, each usable alone:
//   load_wrench         load pose PD with feedforward from the reference: the
//                       total cable force F (world) and moment M (load frame)
//                       the load needs;
//   CableForceSplit     that wrench distributed over the cables: the
//                       minimum-norm cable forces with a floor on each
//                       cable's vertical pull (active set on a small QP);
//   CooperativeController  both, then per UAV the point on the sphere of its
//                       cable around the measured attach point where the
//                       desired cable force points: a position-mode reference
//                       of the inner loop (controller::Reference) whose
//                       position error is the cable-direction error times the
//                       cable length, with the cable force fed forward.
//
// frames and units: world z up, gravity (0, 0, -9.81) m/s^2; positions,
// velocities, accelerations world (m, m/s, m/s^2); quaternions w x y z, load
// to world; load angular velocity and acceleration in the load frame (rad/s,
// rad/s^2); attach points in the load frame from the load's centre of mass
// (m); forces N, moments N m. nothing allocates after construction.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <vector>

#include "common/so3.h"
#include "controller/geometric.h"

namespace cablesim::controller {

// the most UAVs the fixed-size workspaces hold
inline constexpr int kMaxCables = 10;

// gains as natural frequencies and damping ratios of the closed-loop load,
// scaled by its mass and principal inertia: kp = m w^2, kd = 2 zeta m w, and
// per load axis kR = J w^2, kW = 2 zeta J w
struct CooperativeGains {
  double position_frequency = 1.2;   // rad/s
  double position_damping = 1.0;
  double attitude_frequency = 1.5;   // rad/s
  double attitude_damping = 1.0;
  // m: the position error is clipped to this length (a set point far away is
  // approached at about kp / kd times it, not with the full PD force)
  double max_position_error = 3.0;
};

struct CooperativeParams {
  double load_mass = 4.0;                        // kg
  Vec3 load_inertia = Vec3(0.68, 0.68, 1.33);    // kg m^2, principal, load axes, about the CoM
  std::vector<Vec3> attach;                      // m, load frame, from the CoM, one per cable
  std::vector<double> cable_length;              // m, one per cable
  std::vector<double> uav_mass;                  // kg, one per cable
  double tension_floor = 5.0;                    // N, > 0: least vertical pull of every cable
  CooperativeGains gains;
  // throws std::invalid_argument naming the offending field
  void validate() const;
};

// the measured load (bridge::LoadState's fields)
struct LoadMeasurement {
  Vec3 p = Vec3::Zero();          // m, world, CoM
  Vec3 v = Vec3::Zero();          // m/s, world
  Vec4 q = Vec4(1, 0, 0, 0);      // load to world
  Vec3 omega = Vec3::Zero();      // rad/s, load frame
};

// the load's reference at one instant
struct LoadSetpoint {
  Vec3 p = Vec3::Zero();          // m, world, CoM
  Vec3 v = Vec3::Zero();          // m/s, world
  Vec3 a = Vec3::Zero();          // m/s^2, world
  Vec4 q = Vec4(1, 0, 0, 0);      // load to world
  Vec3 omega = Vec3::Zero();      // rad/s, reference load frame
  Vec3 omega_dot = Vec3::Zero();  // rad/s^2, reference load frame
};

// what the cables must do to the load
struct LoadWrench {
  Vec3 force = Vec3::Zero();      // N, world: the sum of the cable forces on the load
  Vec3 moment = Vec3::Zero();     // N m, load frame, about the CoM
  Vec3 e_p = Vec3::Zero();        // m, world, p - p_d (before clipping)
  Vec3 e_R = Vec3::Zero();        // load frame, large-angle attitude error (|e_R| = 2 sin(angle / 2))
};

// load pose PD with feedforward (gains from p): F = m (a_d + g e3) - kp clip(e_p) - kd e_v;
// M = -kR e_R - kW e_W + W x J W - J (hat(W) R^T R_d W_d - R^T R_d W_dot_d)
LoadWrench load_wrench(const CooperativeParams& p, const LoadMeasurement& x, const LoadSetpoint& r);

// the acceleration (m/s^2, world) of the reference's attach point rho (load
// frame, from the CoM): a_d + R_d (W_dot_d x rho + W_d x (W_d x rho))
Vec3 attach_acceleration(const LoadSetpoint& r, const Vec3& rho);

// the split of a load wrench over the cables: cable forces mu_i (N, world, on
// the load) that minimise sum |mu_i|^2 subject to sum mu_i = F,
// sum (R rho_i) x mu_i = R M, and mu_i . e3 >= floor for every cable.
// where the wrench cannot be made (two cables: no moment about the line
// through their attach points), the least-squares wrench is made.
class CableForceSplit {
 public:
  // attach points (load frame, from the CoM; 2 to kMaxCables) and the floor (N, > 0)
  CableForceSplit(const std::vector<Vec3>& attach, double floor);

  struct Result {
    int active_floors = 0;        // cables held at the floor
    int iterations = 0;           // active-set passes
    double wrench_residual = 0;   // |P nu - w|: N and N m of the wrench not made
    bool converged = true;        // false: the active set did not settle (last pass used)
  };
  // fills mu[i] (world, N, on the load) for the attitude q (load to world)
  Result split(const Vec4& q, const Vec3& force_world, const Vec3& moment_load, std::vector<Vec3>& mu);

  int cables() const { return n_; }

 private:
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6 + kMaxCables, 3 * kMaxCables>;
  using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6 + kMaxCables, 6 + kMaxCables>;
  using RowVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6 + kMaxCables, 1>;
  using Forces = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kMaxCables, 1>;
  // the minimum-norm nu of the wrench rows and the floors of the active cables:
  // nu = A^T pinv(A A^T) b; lambda (the multipliers) kept
  void solve_active(const Vec3& up);

  int n_;
  double floor_;
  std::vector<Vec3> rho_;
  Rows A_;
  Gram G_;
  RowVec b_, lambda_;
  Forces nu_;
  Eigen::SelfAdjointEigenSolver<Gram> eig_;
  std::vector<char> active_;
  std::vector<int> active_list_;
};

// per-step figures of the cooperative controller
struct CooperativeOutput {
  LoadWrench wrench;
  CableForceSplit::Result split;
  std::vector<Vec3> cable_force;      // N, world, mu_i: desired force of cable i on the load
  std::vector<Vec3> cable_direction;  // unit, world, desired s_i (UAV to attach point)
  std::vector<double> tension;        // N, |mu_i|
  std::vector<Reference> uav;         // position-mode references of the inner loops
};

class CooperativeController {
 public:
  // validates p (throws std::invalid_argument)
  explicit CooperativeController(const CooperativeParams& p);

  // allocates out for this team (once, before the loop)
  CooperativeOutput make_output() const;
  // one step from the measured load (the UAVs' references follow from the
  // load alone); heading: rad, per UAV. never allocates, never throws.
  void step(const LoadMeasurement& x, const LoadSetpoint& r, const std::vector<double>& heading,
            CooperativeOutput& out);

  const CooperativeParams& params() const { return p_; }

 private:
  CooperativeParams p_;
  CableForceSplit split_;
};

}  // namespace cablesim::controller
