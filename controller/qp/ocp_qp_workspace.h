// the solver's workspace (internal, not part of the interface): the stages'
// storage and the shared scratch, allocated by the OcpQpSolver constructor
// (ocp_qp_workspace.cc), and the steps of the interior-point method on them:
// data load (ocp_qp_load.cc), start point, residuals and update of the
// iterate (ocp_qp_iterate.cc), Riccati factorisation and sweeps
// (ocp_qp_riccati.cc), the Newton systems of the predictor-corrector
// (ocp_qp_ipm.cc).
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <vector>

#include "controller/qp/ocp_qp.h"
#include "controller/qp/ocp_qp_stage.h"

namespace cablesim::qp {

// the interior-point machinery on the stages. one Newton system is a
// backward pass (newton_backward: factorisation, right-hand side and backward
// sweep, stage by stage from N to 0) and a forward sweep; see solve(),
// prepare() and feedback(). the work per stage is fused into few passes over
// the horizon: for long horizons the stages do not fit in the cache, and
// every pass reads them from memory again.
struct OcpQpSolver::Workspace {
  std::vector<detail::Stage> st;
  bool fixed = false;     // a declared structure replaces the sparsity scans
  // the declared structure packs every stage's hessian and [D C] rows, so
  // the sweeps read no caller's matrix (see matrices_read_after_load)
  bool packed_only = false;
  double n_pairs = 0;     // interior-point pairs (complementarity products)
  bool prepared = false;  // real-time mode: prepare() done, feedback() pending
  Eigen::VectorXd dx0;           // real-time mode: step of x_0 to the measurement
  // last forward sweep: sums over the pairs of lam t, lam dt + dlam t, dlam dt
  double comp_sum[3] = {0, 0, 0};
  std::vector<int> row_runs, row_nrun;  // column runs of the rows of a [B A] (scratch of load)
  // scratch of factor_stage(), one stage at a time (largest stage sizes): the
  // stage hessian M (nz x nz, its lower triangle; products may write above
  // the diagonal, which is never read), P_{k+1} [B A] (nx1 x nz) and sqrt(Wt)
  // [D C] of the dense rows. shared by the stages: the per-stage storage is
  // smaller and these stay in cache from stage to stage
  Eigen::MatrixXd M, PBA, WCD;
  // with generated kernels (Stage::jit) the transpose (P_{k+1} [B A])^T
  // (nz x nx1) instead of PBA, -Yt^T (nu x nx), and the solver's kernels
  Eigen::MatrixXd PBAt, YtT;
  detail::GemmKernels kernels;
  detail::RiccatiLd riccati_ld() const {
    return {static_cast<int>(Pbuf[0].rows()), static_cast<int>(PBAt.rows()), static_cast<int>(M.rows()),
            static_cast<int>(YtT.rows())};
  }
  // cost-to-go hessians, symmetric and kept whole (the lower triangle is
  // computed, the upper one mirrored from it, so that P_{k+1}'s column
  // blocks are plain operands of the products with the row groups of [B A]
  // and of P_{k+1} rb): only P_{k+1} and P_k are needed at a time (by the
  // factorisation of stage k), so two buffers of the largest size take
  // turns. the dual step of the dynamics is taken from the stationarity
  // instead of from P (see update), so no stage keeps its P: for long
  // horizons the stages' storage then stays in the cache from sweep to sweep
  Eigen::MatrixXd Pbuf[2];

  int N() const { return static_cast<int>(st.size()) - 1; }
  // P_k (nx[k] x nx[k])
  Eigen::Block<Eigen::MatrixXd> P(int k) { return Pbuf[k & 1].topLeftCorner(st[k].nx, st[k].nx); }
  // the data of stage k in place, its sides and sparsity (n_pairs counts its
  // pairs); success, nan_detected or invalid_input
  OcpQpStatus load_stage(const OcpQpOptions& o, const OcpQpData& data, int k);
  // every stage (n_pairs from 0)
  OcpQpStatus load(const OcpQpOptions& o, const OcpQpData& data);
  // start point of stage k (x_0 = x0 is set by the caller): the primal and
  // dual iterate from sol (warm, carry) or zero (cold); constraint slacks
  // from the primal start (cold, warm) or from sol (carry). v0: lift of a
  // warm start, value of a cold one; mu0: a warm start's pairs raised to
  // products of at least mu0 (0: not; OcpQpOptions::warm_start_mu)
  enum class Start { cold, warm, carry };
  void start_stage(int k, OcpQpSolution& sol, Start mode, double v0, double mu0 = 0.0);
  void start(const Eigen::VectorXd& x0, OcpQpSolution& sol, Start mode, double v0, double mu0 = 0.0);
  // residuals of stage k at the iterate; false if one is not finite
  // (z_current: the stage's z and g = CD z are those of the iterate, as
  // start_stage leaves them)
  bool residual_stage(int k, const OcpQpSolution& sol, bool z_current);
  // residuals of every stage; false if one is not finite
  bool residuals(const OcpQpSolution& sol);
  // the stats from the residuals of the stages; returns mu
  double residual_stats(OcpQpStats& stats) const;
  // eliminates slacks and duals, Riccati factorisation of stage k (P_{k+1}
  // done). x0_gain: also the feedback gain of x_0 at stage 0 (needed when
  // x_0 changes after it). false if M_uu is not positive definite.
  bool factor_stage(int k, bool x0_gain);
  // its steps: the stage hessian H + CD^T Wt CD into M (lower triangle;
  // the weights Wt of the sides set), and the Riccati step of a stage
  // before N: M += BA^T P_{k+1} BA, the Cholesky factor of M_uu, the gain
  // Yt and P_k (false if M_uu is not positive definite)
  void stage_hessian(int k);
  bool riccati_stage(int k, bool x0_gain);
  // its products PBA and M += BA^T PBA at a stage before N: by Eigen (at
  // stage 0 on the columns given), or by the stage's generated kernels
  void riccati_products(int k, int ncol, int mcol);
  void riccati_products_jit(int k);
  // complementarity right-hand sides lam t - smu (smu = 0: affine predictor)
  void complementarity_stage(int k, double smu);
  // Mehrotra corrector: adds the second-order term of the affine step
  void corrector_stage(int k, double smu);
  // eliminated rows -> newton gradient, then the backward sweep at stage k
  // (independent of x_0). corrector: only the complementarity right-hand
  // side changed since the last sweep (P_{k+1} rb is kept)
  void backward_stage(int k, bool corrector);
  // backward pass of a Newton system, N to 0: (real-time mode, when carry
  // is given: the caller's writer, then the data, the start point and the
  // residuals of the stage first,) factorisation, the predictor's
  // right-hand side and the backward sweep. success, nan_detected,
  // invalid_input (data) or factorization_failed
  struct Carry {
    const OcpQpOptions& o;
    const OcpQpData& data;
    OcpQpStageWriter* writer;  // nullptr: the data are written already
  };
  OcpQpStatus newton_backward(OcpQpSolution& sol, bool x0_gain, const Carry* carry);
  // backward pass of the corrector: right-hand side and backward sweep
  void corrector_backward(double smu);
  // the memory a vector sweep (forward or corrector backward) reads at stage k
  void prefetch_sweep(int k) const;
  // forward sweep from the step dx0 of x_0 (nullptr: zero): the primal
  // step and the steps of the eliminated variables; returns the largest
  // step in [0, 1] that keeps the iterate interior
  double forward(const Eigen::VectorXd* dx0);
  // mean complementarity product after the step of the last forward sweep
  // scaled by alpha (from the sums of its products, a quadratic in alpha)
  double complementarity_after(double alpha) const;
  // the iterate moved by alpha times the step of the last forward sweep, N
  // to 0; the step of the dynamics multipliers is taken on the way from the
  // stationarity of the next stage
  void update(OcpQpSolution& sol, double alpha);
  // its parts at stage k: x_k and u_k; and, from stage N down (they read
  // the step of pi_k of stage k + 1), pi_{k-1} and the sides, at k = 0 also
  // lam_x0 if x0_multiplier. they read only the step and the solver's
  // packed copies of the data (the caller's data are not read)
  void update_primal(int k, OcpQpSolution& sol, double alpha);
  void update_duals(int k, OcpQpSolution& sol, double alpha, bool x0_multiplier);
  // options.rt_defer_update: the stages pending..0 still to be moved by
  // update_duals, by pending_alpha (-1: none); complete_update does them
  int pending = -1;
  double pending_alpha = 0;
  void complete_update(OcpQpSolution& sol);
};

namespace detail {
// records the status and, into the given time field, the wall time since t0
inline OcpQpStatus stamp(OcpQpStats& stats, double OcpQpStats::*time,
                         std::chrono::steady_clock::time_point t0, OcpQpStatus s) {
  stats.status = s;
  stats.*time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}
}  // namespace detail

}  // namespace cablesim::qp
