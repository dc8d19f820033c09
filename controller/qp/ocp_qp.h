// structure-exploiting interior-point solver for optimal-control QPs (the
// inner solver of the NMPC's SQP real-time iteration).
//
// problem, stages k = 0..N (no input at the terminal stage N):
//
//   min  sum_k 1/2 x_k^T Q_k x_k + u_k^T S_k x_k + 1/2 u_k^T R_k u_k + q_k^T x_k + r_k^T u_k
//        + sum over soft rows i of   zl_i sl_i + 1/2 Zl_i sl_i^2 + zu_i su_i + 1/2 Zu_i su_i^2
//   s.t. x_{k+1} = A_k x_k + B_k u_k + b_k               k = 0..N-1
//        x_0     = x0                                  (given, e.g. the measured state)
//        lg_k - sl_k <= C_k x_k + D_k u_k <= ug_k + su_k   (ng_k rows per stage)
//        sl_k, su_k >= 0  (soft rows);  sl = su = 0 on rows marked hard.
//
// S_k is stored nu_k x nx_k (the cost cross term is u^T S x). Q_k, R_k may be
// only positive semi-definite as long as every R_k + B_k^T P_{k+1} B_k (plus the
// constraint curvature added by the interior point) is positive definite.
// a bound equal to -inf (lg) or +inf (ug) makes that side of the row inactive.
// the problem is unit-agnostic: the solver works in the caller's units, the
// NMPC decides the scaling of x, u and of the constraint rows.
//
// lagrangian sign convention (the returned multipliers follow it):
//   L = cost + sum_k pi_k^T (A_k x_k + B_k u_k + b_k - x_{k+1}) + lam_x0^T (x0 - x_0)
//       + sum_k lam_lg_k^T (lg_k - sl_k - C_k x_k - D_k u_k)
//       + sum_k lam_ug_k^T (C_k x_k + D_k u_k - ug_k - su_k)      (- slack-bound terms)
// so at the solution
//   Q_k x_k + S_k^T u_k + q_k + A_k^T pi_k - pi_{k-1} + C_k^T (lam_ug_k - lam_lg_k) = 0
//   (pi_{-1} := lam_x0, no A_N^T pi_N term at k = N),
//   S_k x_k + R_k u_k + r_k + B_k^T pi_k + D_k^T (lam_ug_k - lam_lg_k) = 0,
//   lam_lg, lam_ug >= 0 and, on soft rows, lam_lg <= zl + Zl sl, lam_ug <= zu + Zu su.
//
// method: primal-dual interior point with Mehrotra predictor-corrector; slacks
// are eliminated diagonally, each Newton system is solved by a Riccati
// recursion (cost linear in N, Cholesky of R + B^T P B), and the corrector
// reuses the factorisation of the predictor. the step of the dynamics
// multipliers comes from the stationarity of the next stage (a backward pass
// with the update), so only two cost-to-go hessians P are kept at a time;
// the interior-point variables are kept per finite side of a row.
// structure: exact zeros are detected at every solve (cheap scan) and exploited:
// constraint rows of [D C] with few nonzeros are handled row by row (the
// dense ones by one product), and [B A] is cut into groups of consecutive
// rows on the union of their nonzero column runs (e.g. the rows of a cable,
// which depend only on that cable), which cut the Riccati products into
// sub-block products; rows join a group while that is cheaper than a block
// product of their own. callers should write exact zeros (setZero on the
// block) where the structure is zero. a caller whose structure is fixed
// declares it once instead (set_structure): the scans are skipped, a sparse
// stage hessian is handled entry by entry, and the blocks need only be
// written where the structure is (for large stages most of the time of a
// sweep is memory traffic).
//
// real-time mode: prepare() and feedback() split one interior-point Newton
// step around the arrival of x0 (see below).
//
// memory: OcpQpData, OcpQpSolution and OcpQpSolver allocate everything in their
// constructors from the dims. the solver reads the matrices and vectors of the
// data in place (it packs only the blocks of [B A]'s row groups, the sparse
// rows of [D C] and a declared structure's hessian entries, when it loads a
// stage): they must stay alive and unchanged during solve() and from
// prepare() to its feedback(). solve() allocates nothing, never throws and
// reports through OcpQpStatus / OcpQpStats. callers write the data in place,
// e.g. data.A[k].noalias() = ..., data.Q[k].setZero(); they must not resize a
// block (solve() returns invalid_input if a block has the wrong size).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace cablesim::qp {

// sizes per stage. nx, nu, ng have N + 1 entries (k = 0..N); nu[N] must be 0.
struct OcpQpDims {
  int N = 0;
  std::vector<int> nx;
  std::vector<int> nu;
  std::vector<int> ng;

  // same nx, nu, ng at every stage, ng_terminal rows at stage N, nu[N] = 0.
  static OcpQpDims uniform(int N, int nx, int nu, int ng, int ng_terminal);

  // throws std::invalid_argument (N >= 1, sizes >= 0, nx > 0, nu[k] > 0 for k < N,
  // nu[N] == 0, vector lengths N + 1).
  void validate() const;
};

using BoolVec = Eigen::Array<bool, Eigen::Dynamic, 1>;

// problem data, blocks preallocated from the dims (vectors of length N + 1
// unless noted; A, B, b have N entries; R, S, r at stage N are empty).
// default after construction: all matrices and vectors zero, lg = -inf,
// ug = +inf, zl = zu = 0, Zl = Zu = 0, hard = false, x0 = 0.
struct OcpQpData {
  explicit OcpQpData(const OcpQpDims& dims);

  // dynamics x_{k+1} = A_k x_k + B_k u_k + b_k (k = 0..N-1)
  std::vector<Eigen::MatrixXd> A;  // nx[k+1] x nx[k]
  std::vector<Eigen::MatrixXd> B;  // nx[k+1] x nu[k]
  std::vector<Eigen::VectorXd> b;  // nx[k+1]

  // cost (only the lower triangles of Q and R are read; keep them symmetric anyway)
  std::vector<Eigen::MatrixXd> Q;  // nx[k] x nx[k]
  std::vector<Eigen::MatrixXd> S;  // nu[k] x nx[k], cross term u^T S x
  std::vector<Eigen::MatrixXd> R;  // nu[k] x nu[k]
  std::vector<Eigen::VectorXd> q;  // nx[k]
  std::vector<Eigen::VectorXd> r;  // nu[k]

  // general constraints lg <= C x + D u <= ug (ng[k] rows)
  std::vector<Eigen::MatrixXd> C;   // ng[k] x nx[k]
  std::vector<Eigen::MatrixXd> D;   // ng[k] x nu[k]
  std::vector<Eigen::VectorXd> lg;  // ng[k], -inf: no lower side
  std::vector<Eigen::VectorXd> ug;  // ng[k], +inf: no upper side

  // soft-constraint penalties per row and side (>= 0), ignored on hard rows
  std::vector<Eigen::VectorXd> zl, zu;  // linear (L1) weights
  std::vector<Eigen::VectorXd> Zl, Zu;  // quadratic weights
  std::vector<BoolVec> hard;            // true: no slack on this row

  // initial state (stage 0 is fixed to it)
  Eigen::VectorXd x0;  // nx[0]
};

// primal and dual solution (also the warm-start guess when options.warm_start).
struct OcpQpSolution {
  explicit OcpQpSolution(const OcpQpDims& dims);

  std::vector<Eigen::VectorXd> x;   // N + 1 entries, nx[k] (x[0] == data.x0)
  std::vector<Eigen::VectorXd> u;   // N + 1 entries, nu[k] (u[N] empty)
  std::vector<Eigen::VectorXd> pi;  // N entries, nx[k+1]: multiplier of the dynamics k
  Eigen::VectorXd lam_x0;           // nx[0]: multiplier of x_0 = x0 (sensitivity of the cost to x0)
  std::vector<Eigen::VectorXd> lam_lg;  // ng[k] >= 0, lower side (0 where lg = -inf)
  std::vector<Eigen::VectorXd> lam_ug;  // ng[k] >= 0, upper side (0 where ug = +inf)
  std::vector<Eigen::VectorXd> sl;  // ng[k] >= 0, lower slack (violation of lg), 0 on hard rows
  std::vector<Eigen::VectorXd> su;  // ng[k] >= 0, upper slack (violation of ug), 0 on hard rows
  // interior-point internals, kept for the real-time mode (carried from one
  // step to the next; the NMPC shifts them with the multipliers):
  std::vector<Eigen::VectorXd> tl, tu;          // ng[k] > 0: C x + D u - lg + sl, ug + su - C x - D u
  std::vector<Eigen::VectorXd> lam_sl, lam_su;  // ng[k] >= 0: multipliers of sl >= 0, su >= 0
};

// a caller that builds the QP data stage by stage (e.g. the NMPC's
// linearisation) and hands each stage to prepare() while it is still in the
// cache: write_stage(k) writes every block and vector of stage k of the data
// given to prepare(). allocation-free and non-throwing, as prepare() is.
// the matrices (A, B, Q, R, S, C, D) of stage k are read in the backward
// pass until write_stage(k - 1) is called (or the pass ends, at k = 0);
// after it not until the next solve(), solve_cold() or prepare(), which read
// them again, unless OcpQpSolver::matrices_read_after_load(): then also by
// the rest of prepare() and by feedback(). so a writer may write stage k's
// matrices into one set of blocks that stays in cache, swapped into the
// data's stage k until write_stage(k - 1), if the data hold the right
// matrices again before they are next read.
class OcpQpStageWriter {
 public:
  virtual void write_stage(int k) = 0;

 protected:
  ~OcpQpStageWriter() = default;
};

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
  double warm_start_min = 1e-4;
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

class OcpQpSolver {
 public:
  // allocates all workspaces; throws std::invalid_argument on bad dims/options.
  explicit OcpQpSolver(const OcpQpDims& dims, const OcpQpOptions& options = {});
  ~OcpQpSolver();
  OcpQpSolver(const OcpQpSolver&) = delete;
  OcpQpSolver& operator=(const OcpQpSolver&) = delete;
  OcpQpSolver(OcpQpSolver&&) noexcept;
  OcpQpSolver& operator=(OcpQpSolver&&) noexcept;

  // solves the QP; sol must be constructed from the same dims. with
  // options().warm_start the contents of sol are the initial guess. never
  // throws, allocates nothing; the last iterate is written to sol whatever the status.
  OcpQpStatus solve(const OcpQpData& data, OcpQpSolution& sol);
  // solve() from a cold start whatever options().warm_start says (e.g. once
  // more after a warm start that failed); sol is only written.
  OcpQpStatus solve_cold(const OcpQpData& data, OcpQpSolution& sol);

  // real-time mode: one primal-dual Newton step of the interior-point method
  // per call pair, split so that everything but the effect of x_0 is done
  // before the measurement arrives.
  //   prepare(data, sol): start point from sol (primal, duals and the
  //     interior-point variables tl, tu, lam_sl, lam_su, e.g. the shifted
  //     previous step; x_0 = data.x0; duals lifted to rt_lift; the slacks
  //     tl, tu, lam_sl, lam_su set to the values the rows give but not below
  //     a tenth of their previous values, the difference left as residual),
  //     residuals, Riccati factorisation (with the feedback gain of x_0),
  //     Mehrotra's predictor-corrector right-hand side from the affine step
  //     at x_0 = data.x0, the backward sweep.
  //   feedback(x0, sol): the forward sweep from x_0 = x0 (vector operations
  //     only; it reads the data passed to prepare(), which must not have
  //     changed, their matrices only if matrices_read_after_load()), the
  //     step to the boundary (fraction tau), sol updated (only its x and u
  //     with options().rt_defer_update, see there).
  // stats(): residuals of the start point; step_length is the fraction of the
  // Newton step that keeps every interior-point variable interior (fraction
  // tau of the way to the boundary at most): after prepare() predicted for
  // x0 = data.x0, after feedback() (iterations = 1) the one taken; it is near
  // 1 when the active set does not change. success means a step was taken,
  // not that the QP is solved. feedback() without a prepare() since the last
  // solve or feedback returns invalid_input. prepare() goes over the stages
  // once, from N to 0: on invalid data (invalid_input, nan_detected) the
  // slacks of the later stages in sol may already be set from the data. with
  // a writer, writer->write_stage(k) is called on the way right before stage
  // k of data is first read (k = N, ..., 0; data.x0 is read before, at the
  // start): the caller's writes are still in the cache when the solver reads
  // them, and a long horizon's data are not streamed from memory once more.
  // on a failure the pass stops, so the stages below the failed one are not
  // written. both never throw and allocate nothing.
  OcpQpStatus prepare(const OcpQpData& data, OcpQpSolution& sol, OcpQpStageWriter* writer = nullptr);
  OcpQpStatus feedback(const Eigen::Ref<const Eigen::VectorXd>& x0, OcpQpSolution& sol);
  // options().rt_defer_update: the update a feedback() left pending done
  // now (into sol, the solution given to that feedback(), which must not
  // have been changed since but for x and u; nothing pending: no-op). a
  // caller that reads or changes the duals of sol (pi, lam_*, the slacks,
  // tl, tu, lam_x0) before the next prepare() or solve() calls it first.
  // never throws, allocates nothing; the next prepare() or solve() checks
  // the iterate it gives (nan_detected).
  void complete_update(OcpQpSolution& sol);
  bool update_pending() const;

  const OcpQpStats& stats() const { return stats_; }
  const OcpQpDims& dims() const { return dims_; }
  const OcpQpOptions& options() const { return options_; }
  // throws std::invalid_argument on invalid options (configuration time only).
  void set_options(const OcpQpOptions& options);

  // declared structure (configuration time; allocates, throws
  // std::invalid_argument if a block of pattern does not have the sizes of
  // the dims or an update is pending, see complete_update): the entries of
  // Q, R (lower triangles), S, A, B, C and D that are nonzero in pattern are the only ones that can be nonzero. the solver
  // then reads the data by this structure instead of scanning it for zeros at
  // every solve (for large stages the scans and the products with the zeros
  // cost memory traffic). the data of every later solve must be zero outside
  // the pattern: such an entry may be read or skipped. the row groups of
  // [B A] may cover a few more entries than the pattern (see the header
  // comment); outside_structure() checks against what the solver uses.
  void set_structure(const OcpQpData& pattern);
  // back to the scans at every solve (throws as set_structure() does on a
  // pending update)
  void clear_structure();
  // gradient of the lagrangian (sign convention above) of stage k at x = 0,
  // u = 0: gu = r_k + D_k^T dlam + B_k^T pi_k, gx = q_k - pi_{k-1} + C_k^T dlam
  // + A_k^T pi_k (dlam = lam_ug - lam_lg; pi_prev = pi_{k-1}, nullptr at k = 0;
  // pi = pi_k, nullptr at k = N). with a declared structure it reads only the
  // structure's entries of the blocks. gu, gx must have the sizes nu[k],
  // nx[k] (nothing is checked: a caller's helper, e.g. for the KKT residual
  // of an SQP); allocates nothing.
  void stage_gradient(const OcpQpData& data, int k, const Eigen::VectorXd& dlam,
                      const Eigen::VectorXd* pi_prev, const Eigen::VectorXd* pi,
                      Eigen::VectorXd& gu, Eigen::VectorXd& gx) const;
  // whether the sweeps of prepare() and feedback() read the data's matrices
  // (or only the solver's packed copies, made when a stage is loaded): false
  // once a declared structure leaves every stage's hessian and [D C] rows
  // sparse enough to be packed; fixed until the structure changes (see
  // OcpQpStageWriter)
  bool matrices_read_after_load() const;
  // number of entries of data that are nonzero outside the declared
  // structure, -1 if none is declared: a check for tests, it reads every block.
  // throws std::invalid_argument on wrong sizes.
  long outside_structure(const OcpQpData& data) const;

 private:
  // common entry of solve() and prepare(): stats reset, sizes checked, the
  // data loaded (load = false: prepare() loads it stage by stage)
  OcpQpStatus begin(const OcpQpData& data, OcpQpSolution& sol, bool load);
  // solve() and solve_cold(): the interior-point iterations from a warm or a cold start
  OcpQpStatus solve_from(const OcpQpData& data, OcpQpSolution& sol, bool warm);

  struct Workspace;
  OcpQpDims dims_;
  OcpQpOptions options_;
  OcpQpStats stats_;
  std::unique_ptr<Workspace> ws_;
};

}  // namespace cablesim::qp
