// internal: the state of an Nmpc and the solver modes that drive it. not a
// public header (included by the nmpc sources and test_access.cc only).
//
// the phase of the controller is held in four enums (each with its
// transitions below) instead of flags:
//
//   IterateState  uninitialised --reset() / first good feedback--> valid
//                 valid --fail() past solver.fallback_steps--> reinit_pending
//                 reinit_pending --reset() / next good feedback--> valid
//                 (a reinit_pending iterate is still shifted; it is replaced
//                 by the load held at the measured pose before it is used)
//   QpState       stale --linearize()--> built
//                 stale / built --prepare_step()--> step_prepared (rti)
//                 step_prepared --linearize()--> built
//                 any --a QP or real-time step taken, shift(), reset(),
//                 set_constraint_bounds(), re-initialisation--> stale
//   Warmth        cold --a successful QP or real-time step--> warm
//                 any --clear_multipliers() (reset, failure)--> cold
//                 (rti: warm makes prepare() build the real-time step and
//                 feedback() take it; cold makes feedback() solve the QP)
//   OutputState   none --successful feedback--> plan
//                 plan / none --fail() past the shifted fallback, with a
//                 measurement--> hold_pose
//                 hold_pose --successful feedback--> plan
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <chrono>
#include <memory>
#include <vector>

#include "controller/nmpc/constraints.h"
#include "controller/nmpc/cost.h"
#include "controller/nmpc/model.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/step_cost.h"
#include "controller/qp/ocp_qp.h"

namespace cablesim::nmpc::detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

enum class IterateState { uninitialised, valid, reinit_pending };
enum class QpState { stale, built, step_prepared };
enum class Warmth { cold, warm };
enum class OutputState { none, plan, hold_pose };

// the point where the last QP was built, for the stats of a feedback
struct SolvePoint {
  SolveStatus status = SolveStatus::success;
  double kkt = 0.0;   // NLP KKT residual, the initial-state gap included
  double cost = 0.0;  // objective without slack penalties
};

// one solver mode (SolverParams::mode), chosen at construction: what
// prepare() does once the reference is set, and the solve of feedback()
// once the iterate is initialised. solve returns false when the step
// failed (NmpcCore::fail has then set the stats).
struct NmpcCore;

class ModeStrategy {
 public:
  virtual ~ModeStrategy() = default;
  virtual void prepare(NmpcCore& m) = 0;
  virtual bool solve(NmpcCore& m, SolvePoint& at) = 0;
};
std::unique_ptr<ModeStrategy> make_strategy(SolverMode mode);

struct NmpcCore final : qp::OcpQpStageWriter {
  explicit NmpcCore(const NmpcParams& params);

  // --- setup and fallback (nmpc_state.cc) ---
  void fill_penalties();
  bool normalize_state(const Eigen::Ref<const Eigen::VectorXd>& in, Eigen::VectorXd& out) const;
  void hold_trajectory(const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>& X,
                       std::vector<Eigen::VectorXd>& U);
  void init_from(const Eigen::VectorXd& x);
  SolveStats& fail(SolveStatus status);
  void accept(const SolvePoint& at);
  void set_output_from_iterate();
  void build_uav_references();

  // --- the QP data (nmpc_linearize.cc) ---
  double node_blocks(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                     const Eigen::VectorXd& x1, const Eigen::VectorXd& xref,
                     const Eigen::VectorXd& uref);
  double node_blocks_at_iterate(int k);
  void declare_structure();
  void linearize_node(int k);
  void linearize();
  void linearize_timed();
  void write_stage(int k) override;
  void release_state_rows(int k);
  // constraints.tension_rate: the tensions node 0 keeps near (those of U[0],
  // d s after their plan's measurement), and their bounds on node 0
  void hold_tension_step(const std::vector<Eigen::VectorXd>& U, double d);
  void bound_tension_step();
  double kkt_residual(int k);
  double path_violation();
  void measure_point(SolvePoint& at);

  // --- iterate, multipliers, shift (nmpc_iterate.cc) ---
  void zero_primal();
  void step(const qp::OcpQpSolution& sol);
  void shift_trajectory(std::vector<Eigen::VectorXd>& X, std::vector<Eigen::VectorXd>& U,
                        double dt);
  void shift_multipliers(int nodes);
  void clear_multipliers();
  bool take_qp(qp::OcpQpStatus qs);
  // the QP solver's iteration cap (the budget's, or qp_max_iterations back)
  void set_qp_iterations(int k);
  bool solve_qp();

  // --- the real-time step (nmpc_rti.cc) ---
  void prepare_step(bool fused);
  // rti: the QP of a restart at the current data (data.x0 set by the caller)
  // from the start of solver.restart_floor; a warm start that fails is
  // solved once more from a cold start. the solver's stats are those of the
  // last solve; a failed first try is counted in the result
  struct RestartSolve {
    qp::OcpQpStatus status;
    int failed_iterations = 0;   // of a failed first try
    double failed_time_s = 0.0;  // its wall time
  };
  // a restart within the budget: solve_restart() with the QP's iterations
  // capped at what the budget affords after `after` more Newton systems,
  // and at solver.restart_iterations; an iterate stopped there is taken
  // (status success, stats.budget_limited). false: not even one iteration
  // fits
  bool budgeted_restart(int after, RestartSolve& r);
  // under a budget with steps of half a node interval or less: restarts
  // capped at restart_iterations, at most one per step
  bool restarts_spread() const;
  RestartSolve solve_restart();
  bool real_time_step();

  // --- the budget of a step (nmpc_budget.cc) ---
  // s spent in the budget's window so far on its clock (the phase's work
  // and the other phase of its window)
  double spent() const;
  // Newton systems the budget still affords (a large number without a
  // budget); a feedback keeps the least preparation of the next step for it
  int affordable() const;
  // at the start of a phase (a feedback opens a window), at its end
  void start_budget(bool feedback_phase);
  void end_budget_phase();

  NmpcParams p;
  int n, N;
  double dt;
  int state_free_nodes;  // nodes 0.. below it leave the state-only rows free
  LoadCableModel model;
  Rk4 rk4;
  TangentLinearization lin;
  Constraints con;
  TrackingCost cost;
  UavReferenceBuilder uav_builder;
  qp::OcpQpDims dims;
  qp::OcpQpData data;
  qp::OcpQpSolution sol;
  qp::OcpQpSolver solver;
  std::unique_ptr<ModeStrategy> mode;

  // phase (see the transitions above)
  IterateState iterate = IterateState::uninitialised;
  QpState qp = QpState::stale;
  Warmth warmth = Warmth::cold;
  OutputState output = OutputState::none;
  bool reference_ok = true;       // last prepare() had a valid reference
  bool have_measurement = false;  // xlast holds a valid measurement

  // iterate and reference
  std::vector<Eigen::VectorXd> xs, us, xs_tmp, us_tmp;
  std::vector<Eigen::VectorXd> xr, ur;
  std::vector<double> heading;
  // linearisation workspace
  Eigen::VectorXd phi, xtmp, dx0, gx, gu, gu_t, xmeas, xlast;  // gu_t: empty (no terminal input)
  Rk4Sensitivity sens;
  std::vector<Eigen::VectorXd> g;  // constraint values per node
  Eigen::VectorXd lower_s, upper_s, l1_s, quad_s, lower_t, upper_t, l1_t, quad_t;
  Eigen::VectorXd dlam_s, dlam_t;  // lam_ug - lam_lg of a node
  // output
  std::vector<Eigen::VectorXd> out_x, out_u;
  // constraints.tension_rate: node 0's tensions stay within step_delta (N)
  // of step_tension, when step_held
  Eigen::VectorXd step_tension;
  double step_delta = 0.0;
  bool step_held = false;
  std::vector<std::vector<UavReference>> uav_refs;
  // static tensions of the hold trajectory
  Eigen::Matrix<double, 6, Eigen::Dynamic> eq_A;
  Eigen::MatrixXd eq_M;
  Eigen::VectorXd eq_rhs, eq_t;
  Eigen::LLT<Eigen::MatrixXd> eq_llt;

  // rti: the outcome of the step's preparation
  struct PreparedStep {
    qp::OcpQpStatus status = qp::OcpQpStatus::success;
    int newton = 0;          // Newton systems of the preparation
    bool restarted = false;  // the prepared step comes from a QP solved
  } prepared;
  // KKT residual and cost at the linearisation point (by linearize())
  double kkt_prepared = 0.0, cost_prepared = 0.0;
  int lin_first = 0;  // prepare_step(true): the lowest node linearised so far
  // work since the start of the current phase (prepare or feedback):
  // linearisations and Newton systems factorised (SolveStats counts)
  int lin_count = 0, newton_count = 0;
  // the budget (SolverParams::budget): the unit costs, the thread CPU time at
  // the start of the phase, what the window's earlier phase spent, the phase
  StepCostModel unit_cost;
  double budget_cpu0 = 0.0, window_spent = 0.0;
  double last_prepare_cost = 0.0, last_feedback_cost = 0.0;  // s, on the budget's clock
  bool in_feedback = false, prepared_since_feedback = false;
  double last_shift = 0.0;  // s, the last shift() (the control period)
  SolveStats stats;
};

}  // namespace cablesim::nmpc::detail
