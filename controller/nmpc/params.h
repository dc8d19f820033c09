// configuration of the centralized load-cable NMPC. plain structs, each with a
// validate() that throws std::invalid_argument naming the offending field
// (configuration time only). units are SI; frames as in the conventions:
// world (z up), load frame L (origin at the load's centre of mass).
#pragma once

#include <vector>

#include "common/so3.h"

namespace cablesim::nmpc {

// physical model of the load, the cables and the UAVs (one UAV per cable).
struct ModelParams {
  double load_mass = 4.0;                                       // kg
  Mat3 load_inertia = Vec3(0.68, 0.68, 1.33).asDiagonal();     // kg m^2, load frame, about the CoM
  std::vector<Vec3> attach;            // rho_i^L (m): attach point i, load frame, relative to the CoM
  std::vector<double> cable_length;    // l_i (m)
  std::vector<double> uav_mass;        // m_i (kg)
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  // m/s^2, world

  int num_cables() const { return static_cast<int>(attach.size()); }
  void validate() const;
};

// weights of the squared errors to the reference (stage and terminal, Q_e = Q),
// one value per block, applied to every component of the block.
struct WeightParams {
  double p = 200;     // load position (1/m^2)
  double v = 200;     // load velocity
  double q = 500;     // load attitude, on the rotation vector of q_ref^-1 q (1/rad^2)
  double w = 50;      // load angular velocity (load frame)
  double s = 50;      // cable directions
  double r = 100;     // cable angular velocities
  double rdot = 10;   // cable angular accelerations
  double c = 1;       // cable angular jerk (input)
  double t = 1;       // cable tension (input, 1/N^2)
  void validate() const;
};

// penalty of a soft constraint's slack sigma >= 0 (violation in the row's unit):
// l1 * sigma + 0.5 * quadratic * sigma^2, per node and per row.
// the l1 weight must exceed the constraint's multiplier for the soft
// constraint to be exact (held whenever feasible); 1e3 is enough for the
// paper's weights, 1e2 is not (1e2 lets UAV-cable distances drop to 0.6 m).
struct SlackPenalty {
  double l1 = 1000.0;
  double quadratic = 100.0;
  void validate(const char* name) const;
};

// path constraints, all soft. the enabled flags fix the structure of the QP at
// construction; bounds and penalties may be changed at run time.
struct ConstraintParams {
  // collective thrust |f_i| of every UAV from the thrust equation (N)
  struct Thrust { bool enabled = true; double min = 2.0, max = 40.0; SlackPenalty slack; } thrust;
  // distance of every UAV i from the line of every other cable j: d_ij >= min_distance (m)
  struct Distance { bool enabled = true; double min_distance = 1.0; SlackPenalty slack; } distance;
  // z component of the cable direction in the load frame: (R^T s_i)_z <= s_z_max < 0
  struct CableZ { bool enabled = true; double s_z_max = -0.3; SlackPenalty slack; } cable_z;
  // sigma_i = f_i . s_i <= sigma_max < 0 (N): cable hangs below its UAV
  struct Sigma { bool enabled = true; double sigma_max = -10.0; SlackPenalty slack; } sigma;
  // cable tension t_i in [min, max] (N)
  struct Tension { bool enabled = true; double min = 5.0, max = 40.0; SlackPenalty slack; } tension;
  // every component of the cable angular jerk c_i in [-max, max] (rad/s^3)
  struct CableJerk { bool enabled = true; double max = 50.0; SlackPenalty slack; } cable_jerk;
  // the tension of node 0 of a plan within max d (N/s times s) of the plan in
  // effect at its measurement, d the time since that plan's measurement (the
  // shift; period for the first plan, from the static tensions the team
  // hovers with): a bound on the step of the commanded tension, which an
  // elastic cable answers with an oscillation of about its size. the tension
  // rows' slack penalty; off unless enabled (then tension must be enabled)
  struct TensionRate { bool enabled = false; double max = 0.0, period = 0.01; } tension_rate;

  // time from which the state-only rows (cable_z, distance) are enforced (s):
  // they are left free on the nodes k with k dt < state_free_time. node 0 is
  // the measurement (its rows cannot change the QP's solution); a measured
  // violation removed within a time T by the cable jerk alone is a dead-beat
  // correction of gain ~ 6 / (l T^3), which destabilises the loop through the
  // inner loops' attitude lag once such a constraint is active at rest; 0.2 s
  // spreads it enough. a time, not a count of nodes: a finer grid over the
  // same horizon then plans the same problem (2 nodes at dt = 0.1 s, 4 at
  // 0.05 s)
  double state_free_time = 0.2;

  void validate() const;
};

// rti: the real-time iteration with one interior-point Newton step per control
//   step: prepare() linearises and factorises the Newton system at the
//   shifted primal-dual iterate, feedback() embeds the measurement by a
//   forward sweep (vector operations only). the first step and every restart
//   after a failure solve the QP to convergence instead.
// rti_qp: the classic real-time iteration, one QP solved to qp_tol per step.
// sqp: Gauss-Newton SQP iterated to max_iterations or tol_kkt.
enum class SolverMode { rti, rti_qp, sqp };
const char* to_string(SolverMode m);

// multipliers of the scaled constraint rows: the start of every restart under
// a budget where restart_floor is 0 (see there)
inline constexpr double kBudgetRestartFloor = 0.1;
// multipliers and slacks of a qp_warm_start start: each raised to at least
// this, and the pairs not re-centred (see nmpc_state.cc)
inline constexpr double kWarmStartLift = 1e-4;

struct SolverParams {
  SolverMode mode = SolverMode::rti;
  int max_iterations = 50;         // SQP iterations (sqp mode)
  double tol_kkt = 1e-6;           // inf-norm of the NLP KKT residual (sqp mode)
  int rk4_substeps = 1;            // RK4 steps per shooting interval
  int qp_max_iterations = 50;      // interior-point iterations per QP
  double qp_tol = 1e-9;            // all QP tolerances (absolute)
  double qp_regularization = 0.0;  // added to the QP Hessian diagonal
  bool qp_warm_start = false;      // start each QP from the previous (shifted) multipliers
  // rti: floor of the barrier parameter (mean complementarity product, in
  // the units of the constraint rows times their multipliers) that the
  // Newton steps aim at: lower tracks the constraints more tightly, higher
  // lets the active set change faster.
  double barrier_min = 1e-7;
  // rti: a step whose length (the fraction of the Newton step that stays
  // interior) is below this is not taken as it is: in the preparation phase
  // (predicted length) more interior-point steps follow at the predicted
  // state, up to newton_steps, then the QP is solved (see restart_floor, to
  // barrier_min) and the step prepared again from its solution; in the
  // feedback phase (the measurement makes it short) the QP is solved (see
  // restart_floor). large changes of the active set, e.g. at the start of an
  // aggressive manoeuvre, cost more Newton systems but no accuracy.
  double restart_step = 0.9;
  // rti: Newton systems the preparation may spend at the predicted state
  // while the predicted step is short (each one a factorisation), before
  // the QP is solved instead (see restart_floor). where restarts spread over
  // steps (see restart_iterations) the QP is solved after the first.
  int newton_steps = 3;
  // rti: the start of every QP the real-time iteration solves (the first
  // step and the restarts). 0: from a cold start (every multiplier and slack
  // at 1). > 0: from the current multipliers and constraint slacks, each
  // raised to at least this value, with the primal at the linearisation
  // point (a warm start, re-centred); a restart that fails from it is solved
  // once more from a cold start. units of the multipliers of the
  // scaled constraint rows; replaces qp_warm_start in rti mode when > 0.
  // with 0.1 the shipped scenarios took 7 to 29 % fewer Newton systems, but
  // the results differ slightly (docs/scenario.md), so it is not the default
  // without a budget. with a budget (see there) 0 means kBudgetRestartFloor:
  // restarts are then always warm, so a restart that the budget stopped
  // short of convergence is continued by the next step's restart from its
  // iterate (multipliers and slacks, shifted by a node) instead of begun
  // again from a cold start (docs/speed.md, "Bounded work per step").
  double restart_floor = 0.0;
  // rti, with a budget: interior-point iterations a restart's QP may take in
  // one step (besides what the budget affords), where the steps are half a
  // node interval or shorter (the last shift()). a restart stopped there is
  // continued by the next steps (see restart_floor): the work of a
  // converged solve spreads over several steps, and the real-time steps in
  // between often make the rest of it unnecessary. with steps of a node or
  // more (10 Hz at dt = 0.1 s) a plan short of convergence is flown for too
  // long: there only the budget stops a restart. where restarts spread, a
  // step restarts at most once (a preparation that restarted takes its
  // feedback's step as it is, however short) and the preparation restarts
  // after its first short Newton step (newton_steps aside), so a step's
  // work is bounded by one restart. no effect without a budget.
  int restart_iterations = 2;
  // after a failed solve: number of consecutive steps that reuse the shifted
  // previous solution before holding the load at its current pose.
  int fallback_steps = 3;
  // rti: a budget on the computation of one control step (prepare() and the
  // feedback() after it, s) on the clock budget_clock says, times
  // budget_scale (the simulated computer's speed, timing.cpu_scale); 0: none.
  // at the budget the step takes what it has: a preparation stops with its
  // last Newton step, however short, instead of more Newton systems or a
  // restart; a restart's QP stops after the iterations it can afford and its
  // iterate is taken; the next steps go on from there. a step that has
  // nothing to take (a failed factorisation) fails and falls back.
  double budget = 0.0;
  // modelled: the counted work times StepCostModel::calibrated (the same
  // figure timing: modelled charges); measured: the thread CPU time
  enum class BudgetClock { modelled, measured };
  BudgetClock budget_clock = BudgetClock::modelled;
  double budget_scale = 1.0;
  void validate() const;
};

// the input the UAV references of a shooting interval are made with.
// node: every node's reference from its own input, so that between nodes k
//   and k + 1 the references run from those of u_k to those of u_k+1 (the
//   thrust, acceleration and attitude of the next interval's tension blend
//   into this one's);
// interval: both ends of interval k from u_k, the input the model holds over
//   it (the end's thrust, acceleration and attitude from x_k+1 and u_k), so
//   that what the inner loops fly between the nodes is the model's motion to
//   first order. costs one more evaluation of the dynamics per node.
enum class ReferenceInput { node, interval };

struct NmpcParams {
  ModelParams model;
  double horizon = 2.0;  // h (s)
  int nodes = 20;        // N shooting intervals, dt = h / N
  ReferenceInput reference_input = ReferenceInput::node;
  WeightParams weights;
  ConstraintParams constraints;
  SolverParams solver;
  void validate() const;
};

}  // namespace cablesim::nmpc
