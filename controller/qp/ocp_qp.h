// structure-exploiting interior-point solver for optimal-control QPs (the
// inner solver of the NMPC's SQP real-time iteration).
//
// the problem, its sign convention and the data: ocp_qp_data.h; options,
// status codes and statistics: ocp_qp_options.h.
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
// product of their own; a sparse stage hessian (at most an eighth of its
// entries nonzero) is handled entry by entry. callers should write exact
// zeros (setZero on the block) where the structure is zero. a caller whose
// structure is fixed declares it once instead (set_structure): the scans
// are skipped, and the blocks need only be written where the structure is
// (for large stages most of the time of a sweep is memory traffic).
//
// real-time mode: prepare() and feedback() split one interior-point Newton
// step around the arrival of x0 (see below).
//
// memory: OcpQpData, OcpQpSolution and OcpQpSolver allocate everything in their
// constructors from the dims. the solver reads the matrices and vectors of the
// data in place (it packs only the blocks of [B A]'s row groups, the sparse
// rows of [D C] and a sparse hessian's entries, when it loads a stage):
// they must stay alive and unchanged during solve() and from prepare() to
// its feedback(). solve() allocates nothing, never throws and
// reports through OcpQpStatus / OcpQpStats.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "controller/qp/ocp_qp_data.h"
#include "controller/qp/ocp_qp_options.h"

namespace cablesim::qp {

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
  // the flops of one iteration of solve() on the structure of the last
  // data loaded (by solve() or prepare(); before any, of empty stages), for
  // benchmarks: see OcpQpFlops. allocates nothing
  OcpQpFlops iteration_flops() const;
  // the stages whose Riccati products run on kernels generated for their
  // blocks' sizes (a native build with libxsmm, see docs/speed.md), on the
  // structure of the last data loaded. kernels are made at configuration
  // time only: by the constructor for dense dynamics and by set_structure()
  // for the declared blocks; a scanned structure with other blocks takes
  // Eigen's products
  int kernel_stages() const;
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
