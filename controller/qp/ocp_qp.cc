// interior-point OCP QP solver: Riccati-based Newton steps, Mehrotra
// predictor-corrector, soft rows eliminated diagonally. see ocp_qp.h.
#include "controller/qp/ocp_qp.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cablesim::qp {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();

void require(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument("OcpQp: " + msg);
}

bool finite(double v) { return std::isfinite(v); }

template <class V>
double inf_norm(const V& v) {
  return v.size() == 0 ? 0.0 : v.template lpNorm<Eigen::Infinity>();
}

// max step in (0, amax] keeping v + a dv >= 0
double max_step(double v, double dv, double amax) { return dv < 0 ? std::min(amax, -v / dv) : amax; }

// matrix products cut into blocks of at most kBlk rows, columns and depth:
// Eigen's product kernels then keep their packing buffers on the stack
// (below EIGEN_STACK_ALLOCATION_LIMIT) whatever the problem size, so solve()
// never reaches the heap.
constexpr Eigen::Index kBlk = 64;

// zero gaps shorter than this inside a row of [B A] are treated as nonzero
// when the block structure of the dynamics is detected
constexpr int kGap = 4;

// cost of one more row group of [B A] in units of (row x column) entries of
// its blocks, see detect_groups
constexpr int kGroupCost = 32;

// dst += lhs * rhs (dst -= lhs * rhs when subtract). no scalar factor: a
// scaled operand would be evaluated into a heap temporary by Eigen's outer
// products (inner dimension 1)
template <class Dst, class Lhs, class Rhs>
void gemm_add(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool subtract = false) {
  const Eigen::Index m = dst.rows(), n = dst.cols(), d = lhs.cols();
  for (Eigen::Index j = 0; j < n; j += kBlk) {
    const Eigen::Index nj = std::min(kBlk, n - j);
    for (Eigen::Index i = 0; i < m; i += kBlk) {
      const Eigen::Index mi = std::min(kBlk, m - i);
      for (Eigen::Index p = 0; p < d; p += kBlk) {
        const Eigen::Index dp = std::min(kBlk, d - p);
        if (subtract)
          dst.block(i, j, mi, nj).noalias() -= lhs.block(i, p, mi, dp) * rhs.block(p, j, dp, nj);
        else
          dst.block(i, j, mi, nj).noalias() += lhs.block(i, p, mi, dp) * rhs.block(p, j, dp, nj);
      }
    }
  }
}

// lower triangle of the square dst += lhs * rhs (or -=; upper part untouched)
template <class Dst, class Lhs, class Rhs>
void lower_add(Dst&& dst, const Lhs& lhs, const Rhs& rhs, bool subtract = false) {
  const Eigen::Index n = dst.rows(), d = lhs.cols();
  for (Eigen::Index j = 0; j < n; j += kBlk) {
    const Eigen::Index nj = std::min(kBlk, n - j);
    for (Eigen::Index p = 0; p < d; p += kBlk) {
      const Eigen::Index dp = std::min(kBlk, d - p);
      auto tri = dst.block(j, j, nj, nj).template triangularView<Eigen::Lower>();
      if (subtract)
        tri -= lhs.block(j, p, nj, dp) * rhs.block(p, j, dp, nj);
      else
        tri += lhs.block(j, p, nj, dp) * rhs.block(p, j, dp, nj);
    }
    if (j + nj < n)
      gemm_add(dst.block(j + nj, j, n - j - nj, nj), lhs.middleRows(j + nj, n - j - nj),
               rhs.middleCols(j, nj), subtract);
  }
}

// asks the cache for the bytes [p, p + bytes): the stages are separate
// allocations, so a sweep over the horizon jumps to memory that hardware
// prefetchers do not predict. a sweep prefetches the next stage while it
// works on the current one (into the second-level cache: the first level
// has too few slots for a stage's lines, and the loads then wait for them)
void prefetch(const void* p, size_t bytes) {
  const char* c = static_cast<const char*>(p);
  for (size_t o = 0; o < bytes; o += 64) __builtin_prefetch(c + o, 0, 2);
}
template <class M>
void prefetch(const M& m) {
  prefetch(m.data(), sizeof(double) * static_cast<size_t>(m.size()));
}

// dst += P.middleCols(r0, len) * rhs for a symmetric P stored in its lower
// triangle only: the rows above r0 from the transposed block left of the
// diagonal, the diagonal block as a symmetric one, the rows below as stored
template <class Dst, class Sym, class Rhs>
void sym_cols_add(Dst&& dst, const Sym& P, int r0, int len, const Rhs& rhs) {
  const int n = static_cast<int>(P.rows()), r1 = r0 + len;
  if (r0 > 0) gemm_add(dst.topRows(r0), P.block(r0, 0, len, r0).transpose(), rhs);
  dst.middleRows(r0, len).noalias() +=
      P.block(r0, r0, len, len).template selfadjointView<Eigen::Lower>() * rhs;
  if (r1 < n) gemm_add(dst.bottomRows(n - r1), P.block(r1, r0, n - r1, len), rhs);
}

}  // namespace

// ---------------------------------------------------------------- dims / options

OcpQpDims OcpQpDims::uniform(int N, int nx, int nu, int ng, int ng_terminal) {
  OcpQpDims d;
  d.N = N;
  d.nx.assign(N + 1, nx);
  d.nu.assign(N + 1, nu);
  d.ng.assign(N + 1, ng);
  if (N >= 0) {
    d.nu[N] = 0;
    d.ng[N] = ng_terminal;
  }
  return d;
}

void OcpQpDims::validate() const {
  require(N >= 1, "N must be >= 1");
  const size_t n = static_cast<size_t>(N) + 1;
  require(nx.size() == n && nu.size() == n && ng.size() == n, "nx, nu, ng need N + 1 entries");
  for (int k = 0; k <= N; ++k) {
    require(nx[k] > 0, "nx[" + std::to_string(k) + "] must be > 0");
    require(ng[k] >= 0, "ng[" + std::to_string(k) + "] must be >= 0");
    if (k < N) require(nu[k] > 0, "nu[" + std::to_string(k) + "] must be > 0");
  }
  require(nu[N] == 0, "nu[N] must be 0 (no terminal input)");
}

void OcpQpOptions::validate() const {
  require(max_iterations >= 1, "max_iterations must be >= 1");
  require(tol_stationarity > 0 && tol_equality > 0 && tol_inequality > 0 && tol_complementarity > 0,
          "tolerances must be > 0");
  require(regularization >= 0 && finite(regularization), "regularization must be finite and >= 0");
  require(tau > 0 && tau < 1, "tau must be in (0, 1)");
  require(init_value > 0 && finite(init_value), "init_value must be finite and > 0");
  require(warm_start_min > 0 && finite(warm_start_min), "warm_start_min must be finite and > 0");
  require(rt_mu_min >= 0 && finite(rt_mu_min), "rt_mu_min must be finite and >= 0");
  require(rt_lift > 0 && finite(rt_lift), "rt_lift must be finite and > 0");
}

const char* to_string(OcpQpStatus s) {
  switch (s) {
    case OcpQpStatus::success: return "success";
    case OcpQpStatus::max_iterations: return "max_iterations";
    case OcpQpStatus::nan_detected: return "nan_detected";
    case OcpQpStatus::factorization_failed: return "factorization_failed";
    case OcpQpStatus::step_too_small: return "step_too_small";
    case OcpQpStatus::invalid_input: return "invalid_input";
  }
  return "unknown";
}

// ---------------------------------------------------------------- data / solution

OcpQpData::OcpQpData(const OcpQpDims& d) {
  d.validate();
  const int N = d.N;
  A.resize(N);
  B.resize(N);
  b.resize(N);
  for (int k = 0; k < N; ++k) {
    A[k] = MatrixXd::Zero(d.nx[k + 1], d.nx[k]);
    B[k] = MatrixXd::Zero(d.nx[k + 1], d.nu[k]);
    b[k] = VectorXd::Zero(d.nx[k + 1]);
  }
  for (int k = 0; k <= N; ++k) {
    const int nx = d.nx[k], nu = d.nu[k], ng = d.ng[k];
    Q.push_back(MatrixXd::Zero(nx, nx));
    S.push_back(MatrixXd::Zero(nu, nx));
    R.push_back(MatrixXd::Zero(nu, nu));
    q.push_back(VectorXd::Zero(nx));
    r.push_back(VectorXd::Zero(nu));
    C.push_back(MatrixXd::Zero(ng, nx));
    D.push_back(MatrixXd::Zero(ng, nu));
    lg.push_back(VectorXd::Constant(ng, -kInf));
    ug.push_back(VectorXd::Constant(ng, kInf));
    zl.push_back(VectorXd::Zero(ng));
    zu.push_back(VectorXd::Zero(ng));
    Zl.push_back(VectorXd::Zero(ng));
    Zu.push_back(VectorXd::Zero(ng));
    hard.push_back(BoolVec::Constant(ng, false));
  }
  x0 = VectorXd::Zero(d.nx[0]);
}

OcpQpSolution::OcpQpSolution(const OcpQpDims& d) {
  d.validate();
  for (int k = 0; k <= d.N; ++k) {
    x.push_back(VectorXd::Zero(d.nx[k]));
    u.push_back(VectorXd::Zero(d.nu[k]));
    lam_lg.push_back(VectorXd::Zero(d.ng[k]));
    lam_ug.push_back(VectorXd::Zero(d.ng[k]));
    sl.push_back(VectorXd::Zero(d.ng[k]));
    su.push_back(VectorXd::Zero(d.ng[k]));
    tl.push_back(VectorXd::Ones(d.ng[k]));
    tu.push_back(VectorXd::Ones(d.ng[k]));
    lam_sl.push_back(VectorXd::Zero(d.ng[k]));
    lam_su.push_back(VectorXd::Zero(d.ng[k]));
    if (k < d.N) pi.push_back(VectorXd::Zero(d.nx[k + 1]));
  }
  lam_x0 = VectorXd::Zero(d.nx[0]);
}

// ---------------------------------------------------------------- workspace

// one finite side of a constraint row (a lower side: t = g - lg + s, an
// upper side: t = ug + s - g): the interior-point pair (t, lam) and, on a
// soft row, the slack pair (s, nu). the solver works on these copies of the
// solution's values (start_stage gathers them, update writes them back):
// one contiguous array per stage, no storage for the absent sides. two
// cache lines each: the vector sweeps stream them, so the bound and the
// penalties, needed only with the data, are read from the data (see
// side_bound, side_penalty)
struct alignas(64) Side {
  int row = 0;
  bool soft = false;
  bool lower = true;  // lower side (else upper)
  double sg() const { return lower ? 1.0 : -1.0; }
  double t = 1, lam = 0, s = 0, nu = 0;  // iterate
  // residuals: sg (g - b) + s - t, z + Z s - lam - nu (b its bound, z and
  // Z its penalties)
  double rt = 0, rs = 0;
  double W = 0, V = 0;     // lam / t and the slack-eliminated diagonal
  double c = 0;            // rhs term of the eliminated slack
  double rc = 0, rcs = 0;  // complementarity rhs
  double dt = 0, dlam = 0, ds = 0, dn = 0;  // step
};
static_assert(sizeof(Side) == 128, "a side fills two cache lines");

// an entry (row i, column j) of a block; ordered column-major
struct Entry {
  int i, j;
  bool operator<(const Entry& o) const { return j != o.j ? j < o.j : i < o.i; }
};

// the solution's entries of side d of stage k
struct SolSide {
  double &t, &lam, &s, &nu;
};
static SolSide sol_side(OcpQpSolution& sol, int k, const Side& d) {
  const int i = d.row;
  if (d.lower) return {sol.tl[k][i], sol.lam_lg[k][i], sol.sl[k][i], sol.lam_sl[k][i]};
  return {sol.tu[k][i], sol.lam_ug[k][i], sol.su[k][i], sol.lam_su[k][i]};
}
// writes the iterate of side d into the solution
static void store(OcpQpSolution& sol, int k, const Side& d) {
  const SolSide o = sol_side(sol, k, d);
  o.t = d.t;
  o.lam = d.lam;
  o.s = d.s;
  o.nu = d.nu;
}

// per-stage storage. z = [u; x] (nz = nu + nx).

struct Stage {
  int nx = 0, nu = 0, ng = 0, nz = 0, nx1 = 0;  // nx1: size of x_{k+1} (0 at N)

  // the stage's blocks of the OcpQpData (set by load; the data must not
  // change until the solve or the feedback is done). the blocks of [B A],
  // the sparse rows of [D C] and a declared hessian's entries are read from
  // the packed copies load makes (bav, val, hv), the rest in place. in z
  // coordinates the hessian is H = [R S; S^T Q] + reg I, the dynamics
  // [B A] and the constraint rows [D C]
  const MatrixXd *A = nullptr, *B = nullptr, *Q = nullptr, *R = nullptr, *S = nullptr;
  const MatrixXd *C = nullptr, *D = nullptr;
  const VectorXd *b = nullptr, *q = nullptr, *r = nullptr;
  const VectorXd *lg = nullptr, *ug = nullptr;  // bounds
  const VectorXd *zl = nullptr, *zu = nullptr, *Zl = nullptr, *Zu = nullptr;  // penalties
  double reg = 0;  // regularisation on the diagonal of H
  std::vector<Side> side;             // the finite sides (n_side of them), by row
  int n_side = 0;
  std::vector<int> nnz, idx;          // sparsity of CD rows: row i's columns at cols[row_at[i]...]
  // the columns read: idx, or with a declared structure the idx of an
  // earlier stage with the same pattern (read by every sweep, so stages with
  // one pattern share one copy in the cache)
  const int* cols = nullptr;
  std::vector<double> val;            // the nonzeros of CD, same layout as idx
  std::vector<size_t> row_at;         // i nz (room for any row), packed for a declared structure
  bool sparse_rows = false;           // CD z and CD^T v row by row
  // block structure of BA: groups of consecutive rows whose nonzeros lie in
  // the same column runs (e.g. the load rows, dense, and the rows of each
  // cable, nonzero on that cable's columns only)
  int n_grp = 0;
  std::vector<int> grp_row, grp_len, grp_run, grp_nrun;  // first row, rows, offset in run, count
  std::vector<int> run;      // (first column, width) pairs of all groups
  std::vector<int> run_tmp;  // runs of a union (scratch)
  // the blocks (group rows x run columns) packed one after the other by
  // load, each column-major: the sweeps read them, and in the dense storage
  // of A and B they spread over more cache lines. blk_at: offset of each
  // run's block (by the run's index in run)
  std::vector<double> bav;
  std::vector<size_t> blk_at;
  size_t n_bav = 0;
  // constraint rows with many nonzeros: their curvature CD^T W CD is added
  // by one dense product (the others row by row)
  int n_dense = 0;
  std::vector<int> dense_rows;
  // declared structure (OcpQpSolver::set_structure): the pattern's count per
  // row of [D C] (its columns stay in idx), and the pattern's entries
  // (column-major order) of R and Q (lower triangles) and S;
  // hess_sparse: H z and the stage hessian from these lists, by their
  // values hv (those of hr, then hs, then hq), packed by load: the dense
  // blocks hold few of them per cache line
  std::vector<int> pnnz;
  std::vector<Entry> hr, hs, hq;
  std::vector<double> hv;
  bool hess_sparse = false;

  VectorXd z;  // [u; x] of the iterate (the primal iterate itself lives in the solution)

  // per row: g = CD z, its step dg, the weight Wt of the eliminated sides on
  // g, and e, a sum over the sides (lam_u - lam_l in the residual, the
  // newton gradient's term in the backward sweep, the step of lam_u - lam_l
  // in update)
  VectorXd g, dg, Wt, e;
  // residuals
  VectorXd rz;                 // lagrangian gradient wrt z
  VectorXd rb;                 // dynamics residual BA z + b - x_{k+1}
  // their inf-norms (stationarity, equality, inequality), the largest
  // violation of a row and the sum of the complementarity products
  double res_s = 0, res_e = 0, res_i = 0, viol = 0, comp = 0;

  // newton system
  Eigen::LLT<MatrixXd> llt;    // of M_uu
  MatrixXd Yt;                 // nx x nu, M_xu L^{-T}
  VectorXd p;                  // nx, cost-to-go gradient (its hessian P lives in Workspace::P)
  VectorXd h, l, pb;           // nz, nu, nx1
  VectorXd Prb;                // nx1, P_{k+1} rb (the corrector reuses the predictor's)
  VectorXd gn;                 // newton gradient, nz

  // step
  VectorXd dz, dpi;

  void stride_rows() {
    for (int i = 0; i < ng; ++i) row_at[i] = static_cast<size_t>(i) * nz;
  }

  void allocate(int nx_, int nu_, int ng_, int nx1_) {
    nx = nx_, nu = nu_, ng = ng_, nx1 = nx1_, nz = nu + nx;
    for (VectorXd* v : {&g, &dg, &Wt, &e}) v->setZero(ng);
    side.assign(2 * static_cast<size_t>(ng), Side{});
    nnz.assign(ng, 0);
    pnnz.assign(ng, 0);
    row_at.assign(ng, 0);
    stride_rows();
    idx.assign(static_cast<size_t>(ng) * nz, 0);
    cols = idx.data();
    val.assign(static_cast<size_t>(ng) * nz, 0.0);
    const size_t max_run = 2 * (static_cast<size_t>(nz) / 2 + 1);
    grp_row.assign(nx1, 0);
    grp_len.assign(nx1, 0);
    grp_run.assign(nx1, 0);
    grp_nrun.assign(nx1, 0);
    run.assign(nx1 * max_run, 0);
    bav.assign(static_cast<size_t>(nx1) * nz, 0.0);
    blk_at.assign(run.size() / 2, 0);
    run_tmp.assign(max_run, 0);
    dense_rows.assign(ng, 0);
    z.setZero(nz);
    rz.setZero(nz);
    rb.setZero(nx1);
    // the factor sized by a first factorisation (the LLT(size) constructor
    // leaves fields unset that an assignment would copy)
    llt.compute(MatrixXd::Identity(nu, nu));
    Yt.setZero(nx, nu);
    p.setZero(nx);
    h.setZero(nz);
    l.setZero(nu);
    pb.setZero(nx1);
    Prb.setZero(nx1);
    gn.setZero(nz);
    dz.setZero(nz);
    dpi.setZero(nx1);
  }
};

// the interior-point machinery on the stages. one Newton system is a
// backward pass (newton_backward: factorisation, right-hand side and backward
// sweep, stage by stage from N to 0) and a forward sweep; see solve(),
// prepare() and feedback(). the work per stage is fused into few passes over
// the horizon: for long horizons the stages do not fit in the cache, and
// every pass reads them from memory again.
struct OcpQpSolver::Workspace {
  std::vector<Stage> st;
  bool fixed = false;     // a declared structure replaces the sparsity scans
  // the declared structure packs every stage's hessian and [D C] rows, so
  // the sweeps read no caller's matrix (see matrices_read_after_load)
  bool packed_only = false;
  double n_pairs = 0;     // interior-point pairs (complementarity products)
  bool prepared = false;  // real-time mode: prepare() done, feedback() pending
  VectorXd dx0;           // real-time mode: step of x_0 to the measurement
  // last forward sweep: sums over the pairs of lam t, lam dt + dlam t, dlam dt
  double comp_sum[3] = {0, 0, 0};
  std::vector<int> row_runs, row_nrun;  // column runs of the rows of a [B A] (scratch of load)
  // scratch of factor_stage(), one stage at a time (largest stage sizes): the
  // stage hessian M (nz x nz, lower), P_{k+1} [B A] (nx1 x nz) and sqrt(Wt)
  // [D C] of the dense rows. shared by the stages: the per-stage storage is
  // smaller and these stay in cache from stage to stage
  MatrixXd M, PBA, WCD;
  // cost-to-go hessians (lower triangles; the upper parts are never
  // touched): only P_{k+1} and P_k are needed at a time (by the
  // factorisation of stage k), so two buffers of the largest size take
  // turns. the dual step of the dynamics is taken from the stationarity
  // instead of from P (see update), so no stage keeps its P: for long
  // horizons the stages' storage then stays in the cache from sweep to sweep
  MatrixXd Pbuf[2];

  int N() const { return static_cast<int>(st.size()) - 1; }
  // P_k (nx[k] x nx[k])
  Eigen::Block<MatrixXd> P(int k) { return Pbuf[k & 1].topLeftCorner(st[k].nx, st[k].nx); }
  // the data of stage k in place, its sides and sparsity (n_pairs counts its
  // pairs); success, nan_detected or invalid_input
  OcpQpStatus load_stage(const OcpQpOptions& o, const OcpQpData& data, int k);
  // every stage (n_pairs from 0)
  OcpQpStatus load(const OcpQpOptions& o, const OcpQpData& data);
  // start point of stage k (x_0 = x0 is set by the caller): the primal and
  // dual iterate from sol (warm, carry) or zero (cold); constraint slacks
  // from the primal start (cold, warm) or from sol (carry). v0: lift of a
  // warm start, value of a cold one
  enum class Start { cold, warm, carry };
  void start_stage(int k, OcpQpSolution& sol, Start mode, double v0);
  void start(const VectorXd& x0, OcpQpSolution& sol, Start mode, double v0);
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
  double forward(const VectorXd* dx0);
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

OcpQpSolver::OcpQpSolver(const OcpQpDims& dims, const OcpQpOptions& options)
    : dims_(dims), options_(options), ws_(std::make_unique<Workspace>()) {
  dims_.validate();
  options_.validate();
  const int N = dims_.N;
  ws_->st.resize(N + 1);
  ws_->dx0.setZero(dims_.nx[0]);
  size_t runs = 0;
  int nz = 0, nx1 = 0, ng = 0, nx = 0;
  for (int k = 0; k <= N; ++k) {
    Stage& s = ws_->st[k];
    s.allocate(dims_.nx[k], dims_.nu[k], dims_.ng[k], k < N ? dims_.nx[k + 1] : 0);
    runs = std::max(runs, s.run_tmp.size() * s.nx1);
    nz = std::max(nz, s.nz);
    nx1 = std::max(nx1, s.nx1);
    ng = std::max(ng, s.ng);
    nx = std::max(nx, s.nx);
  }
  ws_->row_runs.assign(runs, 0);
  ws_->row_nrun.assign(nx1, 0);
  ws_->M.setZero(nz, nz);
  ws_->PBA.setZero(nx1, nz);
  ws_->WCD.setZero(ng, nz);
  for (MatrixXd& P : ws_->Pbuf) P.setZero(nx, nx);
}

OcpQpSolver::~OcpQpSolver() = default;
OcpQpSolver::OcpQpSolver(OcpQpSolver&&) noexcept = default;
OcpQpSolver& OcpQpSolver::operator=(OcpQpSolver&&) noexcept = default;

void OcpQpSolver::set_options(const OcpQpOptions& options) {
  options.validate();
  options_ = options;
}

namespace {

// ---------------------------------------------------------------- helpers

// a block of [B A] (len rows, w columns) in the packed blocks, from offset at
Eigen::Map<const MatrixXd> ba_block(const Stage& s, int len, int w, size_t at) {
  return Eigen::Map<const MatrixXd>(s.bav.data() + at, len, w);
}

// out += H z
void hess_mul_add(const Stage& s, const VectorXd& z, VectorXd& out) {
  auto ou = out.head(s.nu);
  auto ox = out.tail(s.nx);
  const auto zu = z.head(s.nu);
  const auto zx = z.tail(s.nx);
  if (s.hess_sparse) {
    // symmetric lists: an off-diagonal entry acts on both sides
    const auto sym = [](const double* hv, const std::vector<Entry>& es, const auto& v, auto& o) {
      for (const Entry& e : es) {
        const double a = *hv++;
        o[e.i] += a * v[e.j];
        if (e.i != e.j) o[e.j] += a * v[e.i];
      }
    };
    const double* hs_val = s.hv.data() + s.hr.size();
    sym(hs_val + s.hs.size(), s.hq, zx, ox);
    if (s.nu > 0) {
      sym(s.hv.data(), s.hr, zu, ou);
      for (const Entry& e : s.hs) {
        const double v = *hs_val++;
        ou[e.i] += v * zx[e.j];
        ox[e.j] += v * zu[e.i];
      }
    }
    out += s.reg * z;
    return;
  }
  ox.noalias() += s.Q->selfadjointView<Eigen::Lower>() * zx;
  if (s.nu > 0) {
    ou.noalias() += s.R->selfadjointView<Eigen::Lower>() * zu;
    ou.noalias() += *s.S * zx;
    ox.noalias() += s.S->transpose() * zu;
  }
  out += s.reg * z;
}

// out = H z + [r; q]
void hess_mul(const Stage& s, const VectorXd& z, VectorXd& out) {
  out.head(s.nu) = *s.r;
  out.tail(s.nx) = *s.q;
  hess_mul_add(s, z, out);
}

// s.e = the upper minus the lower side's value of f per row (lam: lam_u -
// lam_l; dlam: its step)
void side_difference(Stage& s, double Side::*f) {
  s.e.setZero();
  for (int j = 0; j < s.n_side; ++j) s.e[s.side[j].row] -= s.side[j].sg() * (s.side[j].*f);
}

// the bound of side d (lg or ug of its row)
double side_bound(const Stage& s, const Side& d) { return (d.lower ? *s.lg : *s.ug)[d.row]; }

// the linear and the quadratic penalty of side d (0 on a hard row)
struct Penalty {
  double z = 0, Z = 0;
};
Penalty side_penalty(const Stage& s, const Side& d) {
  if (!d.soft) return {};
  return d.lower ? Penalty{(*s.zl)[d.row], (*s.Zl)[d.row]} : Penalty{(*s.zu)[d.row], (*s.Zu)[d.row]};
}

// out = CD z (rows without an active side give 0 when the rows are sparse)
void cd_mul(const Stage& s, const VectorXd& z, VectorXd& out) {
  if (!s.sparse_rows) {
    out.noalias() = *s.C * z.tail(s.nx);
    if (s.nu > 0) out.noalias() += *s.D * z.head(s.nu);
    return;
  }
  for (int i = 0; i < s.ng; ++i) {
    const int* id = &s.cols[s.row_at[i]];
    const double* v = &s.val[s.row_at[i]];
    double acc = 0;
    for (int a = 0; a < s.nnz[i]; ++a) acc += v[a] * z[id[a]];
    out[i] = acc;
  }
}

// whether column c joins the column run [c0, end): a zero gap shorter than
// kGap is filled, and no run crosses the border nu of B and A
bool joins_run(int c0, int end, int c, int nu) { return (c0 < nu) == (c < nu) && c < end + kGap; }

// union of the column runs a (na runs) and b (nb runs) into out (runs joined
// as by joins_run); returns the number of runs
int run_union(const int* a, int na, const int* b, int nb, int nu, int* out) {
  int n = 0, i = 0, j = 0;
  while (i < na || j < nb) {
    const bool from_a = j >= nb || (i < na && a[2 * i] <= b[2 * j]);
    const int* r = from_a ? &a[2 * i++] : &b[2 * j++];
    const int c0 = r[0], c1 = r[0] + r[1];
    if (n > 0) {
      const int p0 = out[2 * n - 2], pend = p0 + out[2 * n - 1];
      if (joins_run(p0, pend, c0, nu)) {
        out[2 * n - 1] = std::max(pend, c1) - p0;
        continue;
      }
    }
    out[2 * n] = c0;
    out[2 * n + 1] = c1 - c0;
    ++n;
  }
  return n;
}

int run_width(const int* runs, int n) {
  int w = 0;
  for (int a = 0; a < n; ++a) w += runs[2 * a + 1];
  return w;
}

// block structure of BA (see Stage); a dense BA gives one group with one run.
// consecutive rows share a group (on the union of their column runs) while
// that costs less than a separate group: len rows on width W cost len W
// products plus kGroupCost for every group (the call overhead of its block
// products, which for single rows of a few nonzeros dominates)
void detect_groups(Stage& s, std::vector<int>& row_runs, std::vector<int>& row_nrun) {
  // column runs of the nonzeros of every row (joined as by joins_run); one
  // pass over the columns (column-major)
  const int max_run = static_cast<int>(s.run_tmp.size());
  std::fill(row_nrun.begin(), row_nrun.begin() + s.nx1, 0);
  for (int j = 0; j < s.nz; ++j) {
    const double* col = j < s.nu ? &(*s.B)(0, j) : &(*s.A)(0, j - s.nu);
    for (int r = 0; r < s.nx1; ++r) {
      if (col[r] == 0.0) continue;
      int* rr = &row_runs[static_cast<size_t>(r) * max_run];
      int& n = row_nrun[r];
      if (n > 0 && joins_run(rr[2 * n - 2], rr[2 * n - 2] + rr[2 * n - 1], j, s.nu)) {
        rr[2 * n - 1] = j + 1 - rr[2 * n - 2];
      } else {
        rr[2 * n] = j;
        rr[2 * n + 1] = 1;
        ++n;
      }
    }
  }
  s.n_grp = 0;
  int used = 0;
  for (int r = 0; r < s.nx1; ++r) {
    const int m = row_nrun[r];
    const int* row = &row_runs[static_cast<size_t>(r) * max_run];
    // join the last group if that is cheaper
    if (s.n_grp > 0) {
      const int g = s.n_grp - 1, len = s.grp_len[g];
      int* grun = &s.run[s.grp_run[g]];
      const int mu = run_union(grun, s.grp_nrun[g], row, m, s.nu, s.run_tmp.data());
      const int wg = run_width(grun, s.grp_nrun[g]);
      const int wu = run_width(s.run_tmp.data(), mu);
      if ((len + 1) * wu <= len * wg + run_width(row, m) + kGroupCost) {
        ++s.grp_len[g];
        s.grp_nrun[g] = mu;
        for (int a = 0; a < 2 * mu; ++a) grun[a] = s.run_tmp[a];
        used = s.grp_run[g] + 2 * mu;
        continue;
      }
    }
    const int g = s.n_grp++;
    s.grp_row[g] = r;
    s.grp_len[g] = 1;
    s.grp_run[g] = used;
    s.grp_nrun[g] = m;
    for (int a = 0; a < 2 * m; ++a) s.run[used + a] = row[a];
    used += 2 * m;
  }
}

// calls f(first row, rows, first column, width, offset of the first column
// in the packed blocks) for every block of BA, columns clipped to [lo, hi)
template <class F>
void for_blocks(const Stage& s, int lo, int hi, F&& f) {
  for (int g = 0; g < s.n_grp; ++g)
    for (int a = 0; a < s.grp_nrun[g]; ++a) {
      const int i = s.grp_run[g] + 2 * a, len = s.grp_len[g];
      const int* r = &s.run[i];
      const int c0 = std::max(r[0], lo), w = std::min(r[0] + r[1], hi) - c0;
      if (w > 0) f(s.grp_row[g], len, c0, w, s.blk_at[i / 2] + static_cast<size_t>(c0 - r[0]) * len);
    }
}

// the blocks of BA packed (see Stage::bav), from the data
void pack_blocks(Stage& s) {
  size_t at = 0;
  for (int g = 0; g < s.n_grp; ++g)
    for (int a = 0; a < s.grp_nrun[g]; ++a) {
      const int i = s.grp_run[g] + 2 * a, r0 = s.grp_row[g], len = s.grp_len[g];
      s.blk_at[i / 2] = at;
      for (int c = s.run[i]; c < s.run[i] + s.run[i + 1]; ++c, at += len) {
        const double* col = c < s.nu ? &(*s.B)(r0, c) : &(*s.A)(r0, c - s.nu);
        std::copy(col, col + len, &s.bav[at]);
      }
    }
  s.n_bav = at;
}

// out += BA z
void ba_mul_add(const Stage& s, const VectorXd& z, Eigen::Ref<VectorXd> out) {
  for_blocks(s, 0, s.nz, [&](int r0, int len, int c0, int w, size_t at) {
    out.segment(r0, len).noalias() += ba_block(s, len, w, at) * z.segment(c0, w);
  });
}

// out.segment(lo, hi - lo) += (BA^T v).segment(lo, hi - lo)
void bat_add(const Stage& s, const VectorXd& v, VectorXd& out, int lo, int hi) {
  for_blocks(s, lo, hi, [&](int r0, int len, int c0, int w, size_t at) {
    out.segment(c0, w).noalias() += ba_block(s, len, w, at).transpose() * v.segment(r0, len);
  });
}

// out += CD^T v (v must vanish on rows without an active side)
void cdt_add(const Stage& s, const VectorXd& v, VectorXd& out) {
  if (!s.sparse_rows) {
    if (s.nu > 0) out.head(s.nu).noalias() += s.D->transpose() * v;
    out.tail(s.nx).noalias() += s.C->transpose() * v;
    return;
  }
  for (int i = 0; i < s.ng; ++i) {
    const int* id = &s.cols[s.row_at[i]];
    const double* cv = &s.val[s.row_at[i]];
    for (int a = 0; a < s.nnz[i]; ++a) out[id[a]] += cv[a] * v[i];
  }
}

template <class V>
bool len(const V& v, size_t n) {
  return v.size() == n;
}

// the blocks and vectors of the data have the sizes of the dims
bool sizes_ok(const OcpQpDims& d, const OcpQpData& D) {
  const size_t N = static_cast<size_t>(d.N);
  if (!len(D.A, N) || !len(D.B, N) || !len(D.b, N)) return false;
  for (const auto* v : {&D.Q, &D.S, &D.R, &D.C, &D.D})
    if (!len(*v, N + 1)) return false;
  for (const auto* v : {&D.q, &D.r, &D.lg, &D.ug, &D.zl, &D.zu, &D.Zl, &D.Zu})
    if (!len(*v, N + 1)) return false;
  if (!len(D.hard, N + 1)) return false;
  if (D.x0.size() != d.nx[0]) return false;
  for (int k = 0; k <= d.N; ++k) {
    const int nx = d.nx[k], nu = d.nu[k], ng = d.ng[k];
    auto mat = [](const MatrixXd& m, int r, int c) { return m.rows() == r && m.cols() == c; };
    if (k < d.N) {
      const int nx1 = d.nx[k + 1];
      if (!mat(D.A[k], nx1, nx) || !mat(D.B[k], nx1, nu) || D.b[k].size() != nx1) return false;
    }
    if (!mat(D.Q[k], nx, nx) || !mat(D.S[k], nu, nx) || !mat(D.R[k], nu, nu) ||
        !mat(D.C[k], ng, nx) || !mat(D.D[k], ng, nu))
      return false;
    if (D.q[k].size() != nx || D.r[k].size() != nu) return false;
    for (const auto* v : {&D.lg[k], &D.ug[k], &D.zl[k], &D.zu[k], &D.Zl[k], &D.Zu[k]})
      if (v->size() != ng) return false;
    if (D.hard[k].size() != ng) return false;
  }
  return true;
}

// ... and so do the solution's
bool sizes_ok(const OcpQpDims& d, const OcpQpData& D, const OcpQpSolution& s) {
  if (!sizes_ok(d, D)) return false;
  const size_t N = static_cast<size_t>(d.N);
  if (!len(s.pi, N)) return false;
  for (const auto* v : {&s.x, &s.u, &s.lam_lg, &s.lam_ug, &s.sl, &s.su, &s.tl, &s.tu, &s.lam_sl,
                        &s.lam_su})
    if (!len(*v, N + 1)) return false;
  if (s.lam_x0.size() != d.nx[0]) return false;
  for (int k = 0; k <= d.N; ++k) {
    const int ng = d.ng[k];
    if ((k < d.N && s.pi[k].size() != d.nx[k + 1]) || s.x[k].size() != d.nx[k] ||
        s.u[k].size() != d.nu[k])
      return false;
    for (const auto* v : {&s.lam_lg[k], &s.lam_ug[k], &s.sl[k], &s.su[k], &s.tl[k], &s.tu[k],
                          &s.lam_sl[k], &s.lam_su[k]})
      if (v->size() != ng) return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------- interior point

namespace {
// row-wise accumulation of CD z and CD^T v pays off when the rows (nnz
// entries each) are sparse
bool rows_sparse(const Stage& s, const std::vector<int>& nnz) {
  long dense_cost = 0;
  for (int i = 0; i < s.ng; ++i) dense_cost += static_cast<long>(nnz[i]) * nnz[i];
  return 4 * dense_cost < static_cast<long>(s.ng) * s.nz * s.nz;
}
}  // namespace

OcpQpStatus OcpQpSolver::Workspace::load_stage(const OcpQpOptions& o, const OcpQpData& data, int k) {
  const int n_stages = N();
  Stage& s = st[k];
  s.Q = &data.Q[k];
  s.R = &data.R[k];
  s.S = &data.S[k];
  s.q = &data.q[k];
  s.r = &data.r[k];
  s.C = &data.C[k];
  s.D = &data.D[k];
  s.reg = o.regularization;
  s.lg = &data.lg[k];
  s.ug = &data.ug[k];
  s.zl = &data.zl[k];
  s.zu = &data.zu[k];
  s.Zl = &data.Zl[k];
  s.Zu = &data.Zu[k];
  if (k < n_stages) {
    s.A = &data.A[k];
    s.B = &data.B[k];
    s.b = &data.b[k];
  }
  // the declared hessian entries, packed
  if (s.hess_sparse) {
    double* v = s.hv.data();
    for (const Entry& e : s.hr) *v++ = (*s.R)(e.i, e.j);
    for (const Entry& e : s.hs) *v++ = (*s.S)(e.i, e.j);
    for (const Entry& e : s.hq) *v++ = (*s.Q)(e.i, e.j);
  }
  s.n_side = 0;
  for (int i = 0; i < s.ng; ++i) {
    const double lo = data.lg[k][i], up = data.ug[k][i];
    if (std::isnan(lo) || std::isnan(up)) return OcpQpStatus::nan_detected;
    if (lo == kInf || up == -kInf || lo > up) return OcpQpStatus::invalid_input;
    const bool hard = data.hard[k][i];
    const double pen[4] = {data.zl[k][i], data.Zl[k][i], data.zu[k][i], data.Zu[k][i]};
    if (!hard)
      for (double v : pen) {
        if (std::isnan(v)) return OcpQpStatus::nan_detected;
        if (!(v >= 0) || !finite(v)) return OcpQpStatus::invalid_input;
      }
    // the finite sides, lower first
    for (int a = 0; a < 2; ++a) {
      const double bound = a == 0 ? lo : up;
      if (!finite(bound)) continue;
      Side& d = s.side[s.n_side++];
      d = Side{};
      d.row = i;
      d.soft = !hard;
      d.lower = a == 0;
      n_pairs += hard ? 1 : 2;
    }
  }
  // rows without a side have no entries (their pattern is left out)
  const auto no_side = [&](int i) { return !finite(data.lg[k][i]) && !finite(data.ug[k][i]); };
  if (fixed) {
    // declared structure: the pattern's entries of the rows with an active side
    for (int i = 0; i < s.ng; ++i) {
      s.nnz[i] = no_side(i) ? 0 : s.pnnz[i];
      const size_t at = s.row_at[i];
      for (int a = 0; a < s.nnz[i]; ++a) {
        const int j = s.cols[at + a];
        s.val[at + a] = j < s.nu ? (*s.D)(i, j) : (*s.C)(i, j - s.nu);
      }
    }
  } else {
    // sparsity pattern of the rows with an active side, column by column
    // (the blocks are column-major): each row's nonzeros in column order
    std::fill(s.nnz.begin(), s.nnz.end(), 0);
    for (int j = 0; j < s.nz && s.ng > 0; ++j) {
      const double* col = j < s.nu ? &(*s.D)(0, j) : &(*s.C)(0, j - s.nu);
      for (int i = 0; i < s.ng; ++i)
        if (col[i] != 0.0) {
          const size_t at = s.row_at[i] + s.nnz[i]++;
          s.idx[at] = j;
          s.val[at] = col[i];
        }
    }
    for (int i = 0; i < s.ng; ++i)
      if (no_side(i)) s.nnz[i] = 0;
  }
  // a declared structure sets it once, by its pattern
  if (!fixed) s.sparse_rows = rows_sparse(s, s.nnz);
  if (k < n_stages) {
    if (!fixed) detect_groups(s, row_runs, row_nrun);
    pack_blocks(s);
  }
  // rows dense enough for one product (a third of the columns or more)
  s.n_dense = 0;
  for (int i = 0; i < s.ng; ++i)
    if (3 * s.nnz[i] >= s.nz) s.dense_rows[s.n_dense++] = i;
  return OcpQpStatus::success;
}

OcpQpStatus OcpQpSolver::Workspace::load(const OcpQpOptions& o, const OcpQpData& data) {
  n_pairs = 0;
  for (int k = 0; k <= N(); ++k)
    if (const OcpQpStatus s = load_stage(o, data, k); s != OcpQpStatus::success) return s;
  return OcpQpStatus::success;
}

void OcpQpSolver::Workspace::start_stage(int k, OcpQpSolution& sol, Start mode, double v0) {
  const int n_stages = N();
  const bool warm = mode != Start::cold;
  Stage& s = st[k];
  if (!warm) {
    if (k > 0) sol.x[k].setZero();
    sol.u[k].setZero();
    if (k < n_stages) sol.pi[k].setZero();
  }
  s.z.head(s.nu) = sol.u[k];
  s.z.tail(s.nx) = sol.x[k];
  cd_mul(s, s.z, s.g);
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    const SolSide o = sol_side(sol, k, d);
    if (warm) {
      d.s = d.soft ? std::max(o.s, v0) : 0.0;
      d.lam = std::max(o.lam, v0);
    } else {
      d.s = d.soft ? v0 : 0.0;
      d.lam = v0;
    }
    const Penalty pen = side_penalty(s, d);
    const double t = d.sg() * (s.g[d.row] - side_bound(s, d)) + d.s, nu = pen.z + pen.Z * d.s - d.lam;
    if (mode == Start::carry) {
      // consistent with the primal start, but no slack falls below a
      // tenth of its previous value (the rest of the change of the rows
      // stays a residual for the Newton step): an active set that changes
      // keeps the iterate away from the boundary
      constexpr double kKeep = 0.1;
      d.t = std::max({t, kKeep * o.t, v0});
      d.nu = d.soft ? std::max({nu, kKeep * o.nu, v0}) : 0.0;
    } else {
      // consistent with the primal start where that is interior
      d.t = std::max(t, v0);
      d.nu = d.soft ? std::max(nu, v0) : 0.0;
    }
  }
  // the solution: the absent sides fixed (t = 1, the others 0), the sides'
  // start values
  for (VectorXd* v : {&sol.lam_lg[k], &sol.lam_ug[k], &sol.sl[k], &sol.su[k], &sol.lam_sl[k],
                      &sol.lam_su[k]})
    v->setZero();
  sol.tl[k].setOnes();
  sol.tu[k].setOnes();
  for (int j = 0; j < s.n_side; ++j) store(sol, k, s.side[j]);
}

void OcpQpSolver::Workspace::start(const VectorXd& x0, OcpQpSolution& sol, Start mode, double v0) {
  sol.x[0] = x0;
  for (int k = 0; k <= N(); ++k) start_stage(k, sol, mode, v0);
}

bool OcpQpSolver::Workspace::residual_stage(int k, const OcpQpSolution& sol, bool z_current) {
  const int n_stages = N();
  Stage& s = st[k];
  if (!z_current) {
    s.z.head(s.nu) = sol.u[k];
    s.z.tail(s.nx) = sol.x[k];
    cd_mul(s, s.z, s.g);
  }
  side_difference(s, &Side::lam);
  hess_mul(s, s.z, s.rz);
  cdt_add(s, s.e, s.rz);
  s.res_e = 0;
  if (k < n_stages) {
    bat_add(s, sol.pi[k], s.rz, 0, s.nz);
    s.rb.setZero();
    ba_mul_add(s, s.z, s.rb);
    s.rb += *s.b - sol.x[k + 1];
    s.res_e = inf_norm(s.rb);
  }
  if (k > 0) {
    s.rz.tail(s.nx) -= sol.pi[k - 1];
    s.res_s = inf_norm(s.rz);
  } else {
    s.res_s = inf_norm(s.rz.head(s.nu));
  }
  // the sides: residuals, complementarity, violation of the bounds
  double rs = 0, ri = 0, comp = 0, viol = 0, probe = s.rz.sum();
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    const double dev = d.sg() * (s.g[d.row] - side_bound(s, d));
    const Penalty pen = side_penalty(s, d);
    d.rt = dev + d.s - d.t;
    d.rs = d.soft ? pen.z + pen.Z * d.s - d.lam - d.nu : 0.0;
    rs = std::max(rs, std::abs(d.rs));
    ri = std::max(ri, std::abs(d.rt));
    comp += d.lam * d.t + d.nu * d.s;
    viol = std::max(viol, -dev);
    probe += d.rt + d.rs;
  }
  s.res_s = std::max(s.res_s, rs);
  s.res_i = ri;
  s.comp = comp;
  s.viol = viol;
  // a NaN anywhere in the residuals (the norms' max may skip one)
  probe += comp;
  if (k < n_stages) probe += s.rb.sum();
  return std::isfinite(probe);
}

bool OcpQpSolver::Workspace::residuals(const OcpQpSolution& sol) {
  bool ok = true;
  for (int k = 0; k <= N(); ++k) ok = residual_stage(k, sol, false) && ok;
  return ok;
}

double OcpQpSolver::Workspace::residual_stats(OcpQpStats& stats) const {
  double rs = 0, re = 0, ri = 0, viol = 0, comp = 0;
  for (const Stage& s : st) {
    rs = std::max(rs, s.res_s);
    re = std::max(re, s.res_e);
    ri = std::max(ri, s.res_i);
    viol = std::max(viol, s.viol);
    comp += s.comp;
  }
  const double mu = n_pairs > 0 ? comp / n_pairs : 0.0;
  stats.res_stationarity = rs;
  stats.res_equality = re;
  stats.res_inequality = ri;
  stats.res_complementarity = mu;
  stats.max_violation = viol;
  return mu;
}

bool OcpQpSolver::Workspace::factor_stage(int k, bool x0_gain) {
  const int n_stages = N();
  Stage& s = st[k];
  // the weight of the sides on g: W = lam / t, a soft side's slack
  // eliminated (V = Z + W + nu / s, weight W (Z + nu / s) / V)
  s.Wt.setZero();
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    d.W = d.lam / d.t;
    if (!d.soft) {
      s.Wt[d.row] += d.W;
      continue;
    }
    const double ns = d.nu / d.s, Zp = side_penalty(s, d).Z;
    d.V = Zp + d.W + ns;
    s.Wt[d.row] += d.W * (Zp + ns) / d.V;
  }
  // stage hessian (lower triangle): H + CD^T Wt CD, sparse rows one by
  // one, the dense ones by one product
  auto M = this->M.topLeftCorner(s.nz, s.nz);
  if (s.hess_sparse) {
    M.triangularView<Eigen::Lower>().setZero();
    const double* v = s.hv.data();
    for (const Entry& e : s.hr) M(e.i, e.j) = *v++;
    for (const Entry& e : s.hs) M(s.nu + e.j, e.i) = *v++;
    for (const Entry& e : s.hq) M(s.nu + e.i, s.nu + e.j) = *v++;
  } else {
    M.topLeftCorner(s.nu, s.nu).triangularView<Eigen::Lower>() = *s.R;
    M.bottomLeftCorner(s.nx, s.nu) = s.S->transpose();
    M.bottomRightCorner(s.nx, s.nx).triangularView<Eigen::Lower>() = *s.Q;
  }
  M.diagonal().array() += s.reg;
  for (int i = 0; i < s.ng; ++i) {
    const int n = s.nnz[i];
    if (n == 0 || 3 * n >= s.nz || s.Wt[i] == 0.0) continue;
    const int* id = &s.cols[s.row_at[i]];
    const double* v = &s.val[s.row_at[i]];
    for (int a = 0; a < n; ++a) {
      const double wa = s.Wt[i] * v[a];
      for (int c = 0; c <= a; ++c) M(id[a], id[c]) += wa * v[c];
    }
  }
  if (s.n_dense > 0) {
    auto wcd = WCD.topLeftCorner(s.n_dense, s.nz);
    for (int j = 0; j < s.n_dense; ++j) {
      const int i = s.dense_rows[j];
      const double sw = std::sqrt(s.Wt[i]);
      wcd.row(j).head(s.nu) = sw * s.D->row(i);
      wcd.row(j).tail(s.nx) = sw * s.C->row(i);
    }
    lower_add(M, wcd.transpose(), wcd);
  }
  if (k == n_stages) {
    P(k).triangularView<Eigen::Lower>() = M;
    return true;
  }
  const auto P1 = P(k + 1);
  const int nu = s.nu, nx = s.nx;
  // PBA = P_{k+1} BA and the lower part of M += BA^T PBA, block by block
  // (at k = 0 only the input columns unless the x_0 gain is wanted; the
  // gain needs only the input columns of M, x rows included)
  const bool with_x = k > 0 || x0_gain;
  const int ncol = with_x ? s.nz : nu;
  const int mcol = k > 0 ? s.nz : nu;
  auto PBA = this->PBA.topLeftCorner(s.nx1, s.nz);
  PBA.leftCols(ncol).setZero();
  for_blocks(s, 0, ncol, [&](int r0, int len, int c0, int w, size_t at) {
    sym_cols_add(PBA.middleCols(c0, w), P1, r0, len, ba_block(s, len, w, at));
  });
  for_blocks(s, 0, mcol, [&](int r0, int len, int c0, int w, size_t at) {
    // M[c0.., c0..c0+w) += PBA[rows, c0..]^T BA[rows, c0..c0+w): the
    // square part on the diagonal by its lower triangle
    lower_add(M.block(c0, c0, w, w), PBA.block(r0, c0, len, w).transpose(), ba_block(s, len, w, at));
    const int below = ncol - c0 - w;
    if (below > 0)
      gemm_add(M.block(c0 + w, c0, below, w), PBA.block(r0, c0 + w, len, below).transpose(),
               ba_block(s, len, w, at));
  });
  s.llt.compute(M.topLeftCorner(nu, nu));
  if (s.llt.info() != Eigen::Success) return false;
  if (with_x) {
    s.Yt = M.bottomLeftCorner(nx, nu);
    for (Eigen::Index i = 0; i < nx; i += kBlk) {
      auto rows = s.Yt.middleRows(i, std::min<Eigen::Index>(kBlk, nx - i));
      s.llt.matrixU().solveInPlace<Eigen::OnTheRight>(rows);
    }
  }
  if (k > 0) {
    auto Pk = P(k);
    Pk.triangularView<Eigen::Lower>() = M.bottomRightCorner(nx, nx);
    lower_add(Pk, s.Yt, s.Yt.transpose(), true);
  }
  return true;
}

void OcpQpSolver::Workspace::complementarity_stage(int k, double smu) {
  Stage& s = st[k];
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    d.rc = d.lam * d.t - smu;
    d.rcs = d.soft ? d.nu * d.s - smu : 0.0;
  }
}

void OcpQpSolver::Workspace::corrector_stage(int k, double smu) {
  Stage& s = st[k];
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    d.rc += d.dlam * d.dt - smu;
    if (d.soft) d.rcs += d.dn * d.ds - smu;
  }
}

void OcpQpSolver::Workspace::backward_stage(int k, bool corrector) {
  Stage& s = st[k];
  // eliminated sides -> newton gradient: a = rc / t + W rt, a soft side's
  // slack eliminated (c = rs + rcs / s + a, kept for the forward sweep)
  s.e.setZero();
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    const double a = d.rc / d.t + d.W * d.rt;
    if (!d.soft) {
      s.e[d.row] += d.sg() * a;
      continue;
    }
    d.c = d.rs + d.rcs / d.s + a;
    s.e[d.row] += d.sg() * (a - d.W * d.c / d.V);
  }
  s.gn = s.rz;
  cdt_add(s, s.e, s.gn);
  // backward sweep on the vectors
  if (k == N()) {
    s.p = s.gn;
    return;
  }
  const Stage& n1 = st[k + 1];
  if (!corrector) s.Prb.noalias() = P(k + 1).selfadjointView<Eigen::Lower>() * s.rb;
  s.pb = n1.p + s.Prb;
  s.h = s.gn;
  bat_add(s, s.pb, s.h, 0, k > 0 ? s.nz : s.nu);
  s.l = s.h.head(s.nu);
  s.llt.matrixL().solveInPlace(s.l);
  if (k > 0) {
    s.p = s.h.tail(s.nx);
    s.p.noalias() -= s.Yt * s.l;
  }
}

OcpQpStatus OcpQpSolver::Workspace::newton_backward(OcpQpSolution& sol, bool x0_gain,
                                                    const Carry* carry) {
  if (carry) n_pairs = 0;
  for (int k = N(); k >= 0; --k) {
    if (carry) {
      // a deferred update of the stage first (it reads the stage's packed
      // copies of the last load): the writer and the start see its result
      if (pending == k) update_duals(pending--, sol, pending_alpha, true);
      if (carry->writer) carry->writer->write_stage(k);
      if (const OcpQpStatus s = load_stage(carry->o, carry->data, k); s != OcpQpStatus::success)
        return s;
      start_stage(k, sol, Start::carry, carry->o.rt_lift);
      if (!residual_stage(k, sol, true)) return OcpQpStatus::nan_detected;
    }
    if (!factor_stage(k, x0_gain)) return OcpQpStatus::factorization_failed;
    complementarity_stage(k, 0.0);
    backward_stage(k, false);
  }
  return OcpQpStatus::success;
}

void OcpQpSolver::Workspace::corrector_backward(double smu) {
  prefetch_sweep(N());
  for (int k = N(); k >= 0; --k) {
    if (k > 0) prefetch_sweep(k - 1);
    corrector_stage(k, smu);
    backward_stage(k, true);
  }
}

void OcpQpSolver::Workspace::prefetch_sweep(int k) const {
  const Stage& s = st[k];
  if (k < N()) {
    prefetch(s.Yt);
    prefetch(s.llt.matrixLLT());
    prefetch(s.bav.data(), sizeof(double) * s.n_bav);
  }
  if (s.sparse_rows)
    for (int i = 0; i < s.ng; ++i) {
      const size_t at = s.row_at[i], n = s.nnz[i];
      prefetch(&s.val[at], n * sizeof(double));
      prefetch(&s.cols[at], n * sizeof(int));
    }
  prefetch(s.side.data(), sizeof(Side) * static_cast<size_t>(s.n_side));
}

double OcpQpSolver::Workspace::forward(const VectorXd* dx0) {
  const int n_stages = N();
  if (dx0)
    st[0].dz.tail(st[0].nx) = *dx0;
  else
    st[0].dz.tail(st[0].nx).setZero();
  double a = 1.0;
  double c[3] = {0, 0, 0};  // comp_sum
  const auto pair = [&c](double lam, double t, double dlam, double dt) {
    c[0] += lam * t;
    c[1] += lam * dt + dlam * t;
    c[2] += dlam * dt;
  };
  prefetch_sweep(0);
  for (int k = 0; k <= n_stages; ++k) {
    Stage& s = st[k];
    if (k < n_stages) {
      prefetch_sweep(k + 1);
      Stage& n1 = st[k + 1];
      auto du = s.dz.head(s.nu);
      du = s.l;
      if (k > 0 || dx0) du.noalias() += s.Yt.transpose() * s.dz.tail(s.nx);
      s.llt.matrixU().solveInPlace(du);
      du = -du;
      auto dx1 = n1.dz.tail(n1.nx);
      dx1 = s.rb;
      ba_mul_add(s, s.dz, dx1);
    }
    // recover the eliminated variables, and the step to the boundary
    cd_mul(s, s.dz, s.dg);
    for (int j = 0; j < s.n_side; ++j) {
      Side& d = s.side[j];
      const double dg = d.sg() * s.dg[d.row];
      if (d.soft) {
        d.ds = (-d.c - d.W * dg) / d.V;
        d.dn = -(d.rcs + d.nu * d.ds) / d.s;
        pair(d.nu, d.s, d.dn, d.ds);
        a = max_step(d.s, d.ds, max_step(d.nu, d.dn, a));
      }
      d.dt = dg + d.ds + d.rt;
      d.dlam = -(d.rc + d.lam * d.dt) / d.t;
      pair(d.lam, d.t, d.dlam, d.dt);
      a = max_step(d.t, d.dt, max_step(d.lam, d.dlam, a));
    }
  }
  for (int i = 0; i < 3; ++i) comp_sum[i] = c[i];
  return a;
}

double OcpQpSolver::Workspace::complementarity_after(double a) const {
  const double comp = comp_sum[0] + a * (comp_sum[1] + a * comp_sum[2]);
  return n_pairs > 0 ? comp / n_pairs : 0.0;
}

void OcpQpSolver::Workspace::update_primal(int k, OcpQpSolution& sol, double alpha) {
  const Stage& s = st[k];
  sol.u[k] += alpha * s.dz.head(s.nu);
  sol.x[k] += alpha * s.dz.tail(s.nx);
}

void OcpQpSolver::Workspace::update_duals(int k, OcpQpSolution& sol, double alpha, bool x0_multiplier) {
  Stage& s = st[k];
  // the step of pi_{k-1} from the x rows of the Newton system of stage k
  // (the x-stationarity, linearised): rz + H dz + CD^T (dlam_u - dlam_l)
  // + BA^T dpi_k - [0; dpi_{k-1}] = 0. the same step as P_k dx_k + p_k of
  // the Riccati recursion, without keeping P_k. at k = 0 these rows give the
  // multiplier of x_0 = x0 instead: the gradient is affine in the iterate,
  // so at the new point it is rz + alpha (gn - rz)
  if (k > 0 || x0_multiplier) {
    s.gn = s.rz;
    hess_mul_add(s, s.dz, s.gn);
    side_difference(s, &Side::dlam);
    cdt_add(s, s.e, s.gn);
    if (k < N()) bat_add(s, s.dpi, s.gn, s.nu, s.nz);
  }
  if (k > 0) {
    Stage& p = st[k - 1];
    p.dpi = s.gn.tail(s.nx);
    sol.pi[k - 1] += alpha * p.dpi;
  } else if (x0_multiplier) {
    sol.lam_x0 = s.rz.tail(s.nx) + alpha * (s.gn.tail(s.nx) - s.rz.tail(s.nx));
  }
  for (int j = 0; j < s.n_side; ++j) {
    Side& d = s.side[j];
    d.t += alpha * d.dt;
    d.lam += alpha * d.dlam;
    d.s += alpha * d.ds;
    d.nu += alpha * d.dn;
    store(sol, k, d);
  }
}

void OcpQpSolver::Workspace::update(OcpQpSolution& sol, double alpha) {
  for (int k = N(); k >= 0; --k) {
    update_duals(k, sol, alpha, false);
    update_primal(k, sol, alpha);
  }
}

void OcpQpSolver::Workspace::complete_update(OcpQpSolution& sol) {
  for (; pending >= 0; --pending) update_duals(pending, sol, pending_alpha, true);
}

// ---------------------------------------------------------------- solve

namespace {
// records the status and, into the given time field, the wall time since t0
OcpQpStatus stamp(OcpQpStats& stats, double OcpQpStats::*time, std::chrono::steady_clock::time_point t0,
                  OcpQpStatus s) {
  stats.status = s;
  stats.*time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}
}  // namespace

OcpQpStatus OcpQpSolver::begin(const OcpQpData& data, OcpQpSolution& sol, bool load) {
  stats_ = OcpQpStats{};
  ws_->prepared = false;
  if (!sizes_ok(dims_, data, sol)) return OcpQpStatus::invalid_input;
  if (!load) return OcpQpStatus::success;
  ws_->complete_update(sol);
  return ws_->load(options_, data);
}

OcpQpStatus OcpQpSolver::solve(const OcpQpData& data, OcpQpSolution& sol) {
  return solve_from(data, sol, options_.warm_start);
}

OcpQpStatus OcpQpSolver::solve_cold(const OcpQpData& data, OcpQpSolution& sol) {
  return solve_from(data, sol, false);
}

OcpQpStatus OcpQpSolver::solve_from(const OcpQpData& data, OcpQpSolution& sol, bool warm) {
  const auto t_start = std::chrono::steady_clock::now();
  const OcpQpOptions& o = options_;
  Workspace& w = *ws_;
  auto finish = [&](OcpQpStatus s) { return stamp(stats_, &OcpQpStats::solve_time_s, t_start, s); };

  if (const OcpQpStatus s = begin(data, sol, true); s != OcpQpStatus::success) return finish(s);
  if (warm)
    w.start(data.x0, sol, Workspace::Start::warm, o.warm_start_min);
  else
    w.start(data.x0, sol, Workspace::Start::cold, o.init_value);

  OcpQpStatus status = OcpQpStatus::max_iterations;
  for (int it = 0;; ++it) {
    const bool finite_res = w.residuals(sol);
    const double mu = w.residual_stats(stats_);
    stats_.iterations = it;
    if (!finite_res) {
      status = OcpQpStatus::nan_detected;
      break;
    }
    if (stats_.res_stationarity <= o.tol_stationarity && stats_.res_equality <= o.tol_equality &&
        stats_.res_inequality <= o.tol_inequality && mu <= o.tol_complementarity) {
      status = OcpQpStatus::success;
      break;
    }
    if (it >= o.max_iterations) {
      status = OcpQpStatus::max_iterations;
      break;
    }
    // predictor (affine scaling)
    if (const OcpQpStatus s = w.newton_backward(sol, false, nullptr); s != OcpQpStatus::success) {
      status = s;
      break;
    }
    // (without pairs this is the step taken)
    double bound = w.forward(nullptr);
    if (w.n_pairs > 0) {
      // centring parameter from the affine step, then the corrector
      const double mu_aff = w.complementarity_after(bound);
      const double ratio = mu > 0 ? std::clamp(mu_aff / mu, 0.0, 1.0) : 0.0;
      // floor at a tenth of the tolerance: driving mu far below it blows up the
      // barrier weights (1e17) and breaks the Riccati factorisation
      const double smu = std::max(ratio * ratio * ratio * mu, 0.1 * o.tol_complementarity);
      w.corrector_backward(smu);
      bound = w.forward(nullptr);
    }
    double alpha = 1.0;
    if (w.n_pairs > 0) alpha = std::min(1.0, o.tau * bound);
    if (!std::isfinite(alpha)) {
      status = OcpQpStatus::nan_detected;
      break;
    }
    if (alpha < 1e-12) {
      stats_.iterations = it + 1;
      status = OcpQpStatus::step_too_small;
      break;
    }
    w.update(sol, alpha);
  }

  // multiplier of x_0 = x0: the x-part of the stage-0 gradient without it
  if (status != OcpQpStatus::nan_detected) sol.lam_x0 = w.st[0].rz.tail(w.st[0].nx);
  return finish(status);
}

// ---------------------------------------------------------------- real-time step

OcpQpStatus OcpQpSolver::prepare(const OcpQpData& data, OcpQpSolution& sol, OcpQpStageWriter* writer) {
  const auto t_start = std::chrono::steady_clock::now();
  const OcpQpOptions& o = options_;
  Workspace& w = *ws_;
  auto finish = [&](OcpQpStatus s) { return stamp(stats_, &OcpQpStats::prepare_time_s, t_start, s); };

  if (const OcpQpStatus s = begin(data, sol, false); s != OcpQpStatus::success) return finish(s);
  // data, start point, residuals, factorisation and the predictor's
  // backward sweep in one pass
  sol.x[0] = data.x0;
  const Workspace::Carry carry{o, data, writer};
  const OcpQpStatus nb = w.newton_backward(sol, true, &carry);
  stats_.factor_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (nb != OcpQpStatus::success) return finish(nb);
  const double mu = w.residual_stats(stats_);
  // Mehrotra's predictor-corrector with the predicted x_0 (dx_0 = 0): the
  // affine step sets the centring and the second-order term; vector sweeps
  // only, the factorisation is shared
  if (w.n_pairs > 0) {
    const double mu_aff = w.complementarity_after(w.forward(nullptr));
    const double ratio = mu > 0 ? std::clamp(mu_aff / mu, 0.0, 1.0) : 0.0;
    w.corrector_backward(std::max(ratio * ratio * ratio * mu, o.rt_mu_min));
    // the step length this would give if x_0 stays at data.x0
    stats_.step_length = std::min(1.0, o.tau * w.forward(nullptr));
  }
  w.prepared = true;
  return finish(OcpQpStatus::success);
}

OcpQpStatus OcpQpSolver::feedback(const Eigen::Ref<const Eigen::VectorXd>& x0, OcpQpSolution& sol) {
  const auto t_start = std::chrono::steady_clock::now();
  Workspace& w = *ws_;
  auto finish = [&](OcpQpStatus s) { return stamp(stats_, &OcpQpStats::solve_time_s, t_start, s); };
  if (!w.prepared || x0.size() != dims_.nx[0]) return finish(OcpQpStatus::invalid_input);
  w.prepared = false;
  if (!x0.allFinite()) return finish(OcpQpStatus::nan_detected);
  // forward sweep from the step of x_0 (prepared start point -> measurement)
  w.dx0 = x0 - sol.x[0];
  const double bound = w.forward(&w.dx0);
  const double alpha = w.n_pairs > 0 ? std::min(1.0, options_.tau * bound) : 1.0;
  stats_.iterations = 1;
  stats_.step_length = alpha;
  if (!std::isfinite(alpha)) return finish(OcpQpStatus::nan_detected);
  if (alpha < 1e-12) return finish(OcpQpStatus::step_too_small);
  if (options_.rt_defer_update && !matrices_read_after_load()) {
    for (int k = 0; k <= dims_.N; ++k) w.update_primal(k, sol, alpha);
    w.pending = dims_.N;
    w.pending_alpha = alpha;
    return finish(OcpQpStatus::success);
  }
  w.update(sol, alpha);
  // multiplier of x_0 = x0: the x-part of the stage-0 gradient at the new
  // point without it (as at the end of solve())
  const bool finite_res = w.residual_stage(0, sol, false);
  sol.lam_x0 = w.st[0].rz.tail(w.st[0].nx);
  return finish(finite_res ? OcpQpStatus::success : OcpQpStatus::nan_detected);
}

// ---------------------------------------------------------------- declared structure

namespace {
// the nonzeros of m in column-major order (lower triangle only if lower)
void nonzero_entries(const MatrixXd& m, bool lower, std::vector<Entry>& out) {
  out.clear();
  for (int j = 0; j < m.cols(); ++j)
    for (int i = lower ? j : 0; i < m.rows(); ++i)
      if (m(i, j) != 0.0) out.push_back({i, j});
}

// nonzeros of m (lower triangle only if lower) that are not in the sorted list
long outside_entries(const MatrixXd& m, bool lower, const std::vector<Entry>& es) {
  long n = 0;
  for (int j = 0; j < m.cols(); ++j)
    for (int i = lower ? j : 0; i < m.rows(); ++i)
      if (m(i, j) != 0.0 && !std::binary_search(es.begin(), es.end(), Entry{i, j})) ++n;
  return n;
}
}  // namespace

void OcpQpSolver::set_structure(const OcpQpData& pattern) {
  require(sizes_ok(dims_, pattern), "set_structure: the pattern's blocks do not have the sizes of the dims");
  Workspace& w = *ws_;
  require(w.pending < 0, "set_structure: a deferred update is pending (complete_update first)");
  const int N = dims_.N;
  for (int k = 0; k <= N; ++k) {
    Stage& s = w.st[k];
    // rows of [D C], columns in order, packed one after the other
    const auto entry = [&](int i, int j) {
      return j < s.nu ? pattern.D[k](i, j) : pattern.C[k](i, j - s.nu);
    };
    std::fill(s.pnnz.begin(), s.pnnz.end(), 0);
    for (int j = 0; j < s.nz; ++j)
      for (int i = 0; i < s.ng; ++i) s.pnnz[i] += entry(i, j) != 0.0;
    for (int i = 0, at = 0; i < s.ng; at += s.pnnz[i++]) s.row_at[i] = at;
    std::fill(s.pnnz.begin(), s.pnnz.end(), 0);
    for (int j = 0; j < s.nz; ++j)
      for (int i = 0; i < s.ng; ++i)
        if (entry(i, j) != 0.0) s.idx[s.row_at[i] + s.pnnz[i]++] = j;
    // the same pattern as the stage before: read its copy
    s.cols = s.idx.data();
    if (k > 0) {
      const Stage& p = w.st[k - 1];
      const size_t n = s.ng > 0 ? s.row_at[s.ng - 1] + s.pnnz[s.ng - 1] : 0;
      if (p.ng == s.ng && p.nz == s.nz && p.pnnz == s.pnnz &&
          std::equal(s.idx.begin(), s.idx.begin() + n, p.cols))
        s.cols = p.cols;
    }
    // hessian lists, used when they are much shorter than the dense blocks
    nonzero_entries(pattern.R[k], true, s.hr);
    nonzero_entries(pattern.S[k], false, s.hs);
    nonzero_entries(pattern.Q[k], true, s.hq);
    const size_t nh = s.hr.size() + s.hs.size() + s.hq.size();
    s.hess_sparse = 8 * nh < static_cast<size_t>(s.nz) * s.nz;
    s.sparse_rows = rows_sparse(s, s.pnnz);
    s.hv.assign(nh, 0.0);
    // row groups of [B A]
    if (k < N) {
      s.A = &pattern.A[k];
      s.B = &pattern.B[k];
      detect_groups(s, w.row_runs, w.row_nrun);
      s.A = s.B = nullptr;
    }
  }
  w.fixed = true;
  w.packed_only = std::all_of(w.st.begin(), w.st.end(),
                              [](const Stage& s) { return s.hess_sparse && s.sparse_rows; });
  w.prepared = false;
}

void OcpQpSolver::clear_structure() {
  Workspace& w = *ws_;
  require(w.pending < 0, "clear_structure: a deferred update is pending (complete_update first)");
  for (Stage& s : w.st) {
    s.hess_sparse = false;
    s.cols = s.idx.data();
    s.stride_rows();
  }
  w.fixed = false;
  w.packed_only = false;
  w.prepared = false;
}

void OcpQpSolver::stage_gradient(const OcpQpData& data, int k, const VectorXd& dlam,
                                 const VectorXd* pi_prev, const VectorXd* pi, VectorXd& gu,
                                 VectorXd& gx) const {
  const Workspace& w = *ws_;
  const Stage& s = w.st[k];
  gu = data.r[k];
  gx = data.q[k];
  if (pi_prev) gx -= *pi_prev;
  if (!w.fixed) {
    gx.noalias() += data.C[k].transpose() * dlam;
    if (s.nu > 0) gu.noalias() += data.D[k].transpose() * dlam;
    if (pi) {
      gx.noalias() += data.A[k].transpose() * *pi;
      gu.noalias() += data.B[k].transpose() * *pi;
    }
    return;
  }
  // [D C]^T dlam by the rows' pattern columns
  for (int i = 0; i < s.ng; ++i) {
    const int* id = &s.cols[s.row_at[i]];
    for (int a = 0; a < s.pnnz[i]; ++a) {
      const int j = id[a];
      if (j < s.nu)
        gu[j] += data.D[k](i, j) * dlam[i];
      else
        gx[j - s.nu] += data.C[k](i, j - s.nu) * dlam[i];
    }
  }
  // [B A]^T pi by the row groups' blocks
  if (pi)
    for_blocks(s, 0, s.nz, [&](int r0, int len, int c0, int wd, size_t) {
      const auto v = pi->segment(r0, len);
      if (c0 < s.nu)
        gu.segment(c0, wd).noalias() += data.B[k].block(r0, c0, len, wd).transpose() * v;
      else
        gx.segment(c0 - s.nu, wd).noalias() += data.A[k].block(r0, c0 - s.nu, len, wd).transpose() * v;
    });
}

void OcpQpSolver::complete_update(OcpQpSolution& sol) { ws_->complete_update(sol); }

bool OcpQpSolver::update_pending() const { return ws_->pending >= 0; }

bool OcpQpSolver::matrices_read_after_load() const { return !ws_->packed_only; }

long OcpQpSolver::outside_structure(const OcpQpData& data) const {
  require(sizes_ok(dims_, data), "outside_structure: the data's blocks do not have the sizes of the dims");
  const Workspace& w = *ws_;
  if (!w.fixed) return -1;
  long n = 0;
  for (int k = 0; k <= dims_.N; ++k) {
    const Stage& s = w.st[k];
    n += outside_entries(data.R[k], true, s.hr) + outside_entries(data.S[k], false, s.hs) +
         outside_entries(data.Q[k], true, s.hq);
    // [D C]: the row's pattern columns
    for (int i = 0; i < s.ng; ++i) {
      const int* id = &s.cols[s.row_at[i]];
      for (int j = 0; j < s.nz; ++j) {
        const double v = j < s.nu ? data.D[k](i, j) : data.C[k](i, j - s.nu);
        if (v != 0.0 && !std::binary_search(id, id + s.pnnz[i], j)) ++n;
      }
    }
    if (k == dims_.N) continue;
    // [B A]: the column runs of the row's group
    for (int g = 0; g < s.n_grp; ++g)
      for (int r = s.grp_row[g]; r < s.grp_row[g] + s.grp_len[g]; ++r)
        for (int j = 0; j < s.nz; ++j) {
          const double v = j < s.nu ? data.B[k](r, j) : data.A[k](r, j - s.nu);
          if (v == 0.0) continue;
          bool in = false;
          for (int a = 0; a < s.grp_nrun[g] && !in; ++a) {
            const int c0 = s.run[s.grp_run[g] + 2 * a];
            in = j >= c0 && j < c0 + s.run[s.grp_run[g] + 2 * a + 1];
          }
          if (!in) ++n;
        }
  }
  return n;
}

}  // namespace cablesim::qp
