// options, status codes and statistics of the OCP QP solver (see ocp_qp.h).
// tolerances are absolute, in the caller's units; times in seconds.
#pragma once

namespace cablesim::qp {

struct OcpQpOptions {
  int max_iterations = 50;
  // termination (infinity norms, absolute, in the caller's units)
  double tol_stationarity = 1e-8;     // gradient of the lagrangian
  double tol_equality = 1e-8;         // dynamics and initial state
  double tol_inequality = 1e-8;       // constraint rows (primal slack definition)
  double tol_complementarity = 1e-8;  // mean complementarity product mu
  // added to the diagonal of every Q_k and R_k in the Newton systems (the
  // solution is that of the regularised QP); 0 = none, ~1e-10 helps
  // Gauss-Newton Hessians that are only semi-definite.
  double regularization = 0.0;
  // fraction-to-the-boundary factor of the step length (0 < tau < 1)
  double tau = 0.995;
  // cold start: initial value of the inequality duals and of the constraint
  // slacks (> 0); the primal start is x_0 = x0, x_k = 0, u_k = 0.
  double init_value = 1.0;
  // start from the primal/dual values already in the OcpQpSolution passed to
  // solve() (e.g. the previous, shifted solution).
  bool warm_start = false;
  // warm start: inequality duals and constraint slacks are lifted to at least
  // this value so the iterate is strictly interior.
  double warm_start_min = 1e-9;
  // warm start kept central (0: off): every complementarity pair of the
  // start (a side's slack t and multiplier lam, a soft row's slack s and
  // its multiplier nu, after the lift above) whose product is below this
  // value gets its smaller factor raised to make the product equal to it
  // (both factors to its square root where the larger one is below that).
  // the previous solution's pairs sit on the boundary (products of the
  // order of the tolerance), where a changed QP's first steps are cut
  // short; a start on the central path at this barrier parameter takes
  // nearly full steps (docs/speed.md: 3 to 5 iterations on bench_qp's
  // neighbouring QPs, against 6 to 9 with the pairs lifted to 1e-4 and
  // left there). in the caller's units, as the tolerances are.
  double warm_start_mu = 1e-5;
  // real-time mode (prepare / feedback): floor of the barrier parameter the
  // one Newton step aims at (Mehrotra's centring from the affine step at the
  // predicted x_0, the start point's mean complementarity product mu times
  // (mu_aff / mu)^3, not below this).
  double rt_mu_min = 1e-8;
  // real-time mode: duals and slacks of the start point are lifted to at
  // least this value (the iterate is kept interior by the step rule; this
  // only catches zeros, e.g. of a cleared or newly shifted node).
  double rt_lift = 1e-10;
  // real-time mode: feedback() moves only the primal iterate (x, u) of the
  // solution and leaves the rest of the update (pi, the inequality duals
  // and slacks, lam_x0) pending, to be done stage by stage by the next
  // prepare() in its backward pass, right before it reads (and the writer
  // writes) each stage, or by the next solve(), solve_cold() or
  // complete_update(). the feedback then makes one pass over the horizon's
  // vectors instead of a second one over the stages' data. only where the
  // update reads no caller's matrices (!matrices_read_after_load()); else
  // feedback() updates everything, as without the option. a non-finite
  // dual step is then reported (nan_detected) by the next prepare() or
  // solve() instead of by feedback().
  bool rt_defer_update = false;

  // throws std::invalid_argument on non-positive tolerances etc.
  void validate() const;
};

enum class OcpQpStatus {
  success,               // all tolerances met
  max_iterations,        // iteration cap reached, last iterate returned
  nan_detected,          // NaN/inf in the data or in an iterate
  factorization_failed,  // R + B^T P B not positive definite (try regularization)
  step_too_small,        // no progress (e.g. infeasible hard constraints)
  invalid_input,         // wrong block sizes, lg > ug, negative penalties
};

const char* to_string(OcpQpStatus s);

struct OcpQpStats {
  OcpQpStatus status = OcpQpStatus::invalid_input;
  int iterations = 0;            // interior-point iterations done
  double res_stationarity = 0;   // inf-norm of the lagrangian gradient
  double res_equality = 0;       // inf-norm of the dynamics residuals
  double res_inequality = 0;     // inf-norm of the constraint-row residuals
  double res_complementarity = 0;  // mean complementarity product mu
  double max_violation = 0;      // max over rows of the constraint violation (soft slack or hard-row residual)
  double solve_time_s = 0;       // wall time of solve() or feedback() in seconds
  double prepare_time_s = 0;     // wall time of prepare() in seconds (real-time mode)
  // real-time mode: the part of prepare_time_s spent in its backward pass
  // (data, start point, residuals, factorisation, backward sweep); the rest
  // is vector sweeps
  double factor_time_s = 0;
  double step_length = 1;        // real-time mode: fraction of the Newton step (see prepare)
};

// floating-point operations (a multiply-add counts two) of one
// interior-point iteration of solve() (predictor and corrector), as the
// solver does them with the structure of the last data it loaded, by phase:
// the stage hessians and the Riccati factorisation; the backward and
// forward sweeps on the vectors (two of each); the residuals and the update
struct OcpQpFlops {
  double factorization = 0;
  double sweeps = 0;
  double residuals = 0;
  double total() const { return factorization + sweeps + residuals; }
};

}  // namespace cablesim::qp
