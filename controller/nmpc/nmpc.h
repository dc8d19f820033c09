// centralized NMPC of the load-cable system (multiple shooting, RK4, soft path
// constraints, Gauss-Newton SQP in the real-time iteration scheme).
//
// control step (allocation-free after construction, never throws):
//   nmpc.shift();              // warm start: previous solution moved by one node (dt)
//   nmpc.prepare(reference);   // linearise around it, build the QP (before the measurement)
//   stats = nmpc.feedback(x);  // embed the measured state, solve the QP, update (latency)
//   nmpc.uav_reference(i, 0) / uav_reference_at(i, tau)  ->  inner loops
// before the first feedback the iterate is initialised from the measured state
// (load held at rest); reset(x) does the same explicitly.
//
// failures (status other than success / max_iterations) do not apply the
// failed QP to the iterate and switch the output trajectory (the one seen by the accessors) to
//   1. the shifted previous solution, for solver.fallback_steps consecutive steps,
//   2. then the load held at its current pose (latched at the switch),
// until the next successful solve; SolveStats::fallback reports which.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "controller/nmpc/params.h"
#include "controller/nmpc/uav_reference.h"

namespace cablesim::nmpc {

namespace detail {
struct NmpcCore;
}

enum class SolveStatus {
  success,         // rti: the QP was solved; sqp: KKT residual <= tol_kkt
  max_iterations,  // sqp: iteration cap reached; the last iterate is used
  qp_failure,      // the QP solver did not converge or failed
  nan_detected,    // non-finite (or degenerate) measurement, reference or QP result
  infeasible,      // contradictory constraint bounds
};
const char* to_string(SolveStatus s);

// where the output trajectory comes from after a feedback
enum class Fallback {
  none,              // this step's solution (or nothing usable yet: no valid measurement ever)
  shifted_previous,  // previous output, moved along by shift()
  hold_pose,         // load held at rest at the pose of the switch, static cable tensions
};
const char* to_string(Fallback f);

struct SolveStats {
  SolveStatus status = SolveStatus::success;
  Fallback fallback = Fallback::none;
  int consecutive_failures = 0;  // failed feedbacks in a row, this one included
  int sqp_iterations = 0;        // QPs solved (rti: Newton steps) in this feedback
  int qp_iterations = 0;         // interior-point iterations (Newton systems), summed over the QPs
  int qp_status = 0;             // qp::OcpQpStatus of the last QP as int (0 = success)
  // NLP KKT residual (inf-norm of stationarity, shooting gaps, initial state,
  // complementarity) at the point where the last QP was built: for rti the
  // shifted warm start, for a converged sqp the solution.
  double kkt_residual = 0.0;
  double cost = 0.0;           // objective (without slack penalties) at that point
  double max_violation = 0.0;  // largest path-constraint violation of the new iterate (row units)
  double prepare_time_s = 0.0;   // last prepare()
  // parts of prepare_time_s: the linearisation (the QP data at the shifted
  // iterate) and (rti) the backward passes of its Newton systems (data,
  // factorisation, backward sweep; the rest of the preparation is the
  // reference's check and copy, vector sweeps and, on a restart, the QP
  // solved, see SolverParams::restart_floor)
  double linearize_time_s = 0.0;
  double factor_time_s = 0.0;
  double feedback_time_s = 0.0;  // this feedback() (measurement to command)
  double qp_time_s = 0.0;        // QP solves (rti: the real-time step's feedback) within it
  double step_length = 1.0;      // rti: fraction of the interior-point Newton step taken
  // rti: the step was prepared from a QP solved (its iterations are counted
  // in qp_iterations), see SolverParams::restart_step and restart_floor
  bool restarted = false;
  // the work of the step, counted for a deterministic model of its cost
  // (step_cost.h): linearisations of the horizon (the QP data built at an
  // iterate) and Newton systems factorised (one per interior-point
  // iteration; the real-time step's forward sweep is not one), of the last
  // prepare() and of this feedback()
  int prepare_linearizations = 0, prepare_newton = 0;
  int feedback_linearizations = 0, feedback_newton = 0;
  // rti: the step stopped at its budget (SolverParams::budget): it took a
  // short Newton step or a QP's iterate short of convergence
  bool budget_limited = false;
};

// reference over the horizon, ambient state layout (layout.h) per node.
struct Reference {
  explicit Reference(const NmpcParams& params);
  std::vector<Eigen::VectorXd> x;  // N + 1 nodes: p, v, q (normalised on use), omega, s_i, r_i, rdot_i
  std::vector<Eigen::VectorXd> u;  // N nodes: c_i, t_i
  std::vector<double> heading;     // psi_i (rad) of every UAV, for the attitude references
  // all nodes: position p (m, world), attitude q (w, x, y, z), every tension
  // (N); all other entries zero (as in the paper).
  void set_constant(const Vec3& p, const Vec4& q, double tension);
  // state node k = 0..N: load position p (m, world) and attitude q (w, x, y,
  // z, load -> world), all other entries zero
  void set_pose(int k, const Vec3& p, const Vec4& q);
  // input node k = 0..N-1: every cable tension (N), the cable jerks zero
  void set_tensions(int k, double tension);
};

class Nmpc {
 public:
  // validates params (throws std::invalid_argument) and allocates everything.
  explicit Nmpc(const NmpcParams& params);
  ~Nmpc();
  Nmpc(const Nmpc&) = delete;
  Nmpc& operator=(const Nmpc&) = delete;

  const NmpcParams& params() const;
  int num_cables() const;
  int nodes() const;
  double dt() const;  // h / N (s)
  // the nodes 0 .. state_free_nodes() - 1 leave the state-only rows free:
  // those with k dt < constraints.state_free_time
  int state_free_nodes() const;

  // initialise the iterate at the load held at rest at the pose of x
  // (returns nan_detected for a non-finite or degenerate x).
  SolveStatus reset(const Eigen::Ref<const Eigen::VectorXd>& x);
  // sets the reference (sizes as built by Reference(params)) and linearises.
  // returns success or nan_detected (then the next feedback fails).
  SolveStatus prepare(const Reference& reference);
  // solves with the measured state x (ambient layout; q and s_i are
  // normalised; non-finite, zero q or s_i, or a wrong size: nan_detected).
  // without a prepare() since the last feedback it linearises itself.
  SolveStats feedback(const Eigen::Ref<const Eigen::VectorXd>& x);
  // moves iterate, multipliers and output along the prediction by dt (s):
  // node k takes the predicted state at k dt_node + dt (RK4 from the node
  // before it), beyond the horizon with the last input. dt <= 0: no-op. a
  // hold-pose output is not moved.
  void shift();
  void shift(double dt);
  // run-time change of bounds and slack penalties (enabled flags stay as
  // constructed). not validated: contradictory bounds make the next feedback
  // return infeasible until corrected. the QP is rebuilt at the next
  // prepare() (or by the next feedback() if none is called).
  void set_constraint_bounds(const ConstraintParams& constraints);

  // output trajectory (solution or fallback), ambient layouts
  const Eigen::VectorXd& state(int k) const;  // k = 0..N
  const Eigen::VectorXd& input(int k) const;  // k = 0..N-1
  // reference of UAV i at node k = 0..N, or at time tau (s) in [0, h]
  const UavReference& uav_reference(int i, int k) const;
  UavReference uav_reference_at(int i, double tau) const;
  const SolveStats& stats() const;

 private:
  // diagnostics for tests (controller/nmpc/test_access.h)
  friend struct NmpcTestAccess;
  std::unique_ptr<detail::NmpcCore> impl_;
};

}  // namespace cablesim::nmpc
