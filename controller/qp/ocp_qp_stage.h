// per-stage storage of the solver and the operators on a stage's blocks
// (internal, not part of the interface). z = [u; x] (nz = nu + nx).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "controller/qp/ocp_qp_data.h"
#include "controller/qp/ocp_qp_kernels.h"

namespace cablesim::qp::detail {

using Eigen::MatrixXd;
using Eigen::VectorXd;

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
inline SolSide sol_side(OcpQpSolution& sol, int k, const Side& d) {
  const int i = d.row;
  if (d.lower) return {sol.tl[k][i], sol.lam_lg[k][i], sol.sl[k][i], sol.lam_sl[k][i]};
  return {sol.tu[k][i], sol.lam_ug[k][i], sol.su[k][i], sol.lam_su[k][i]};
}
// writes the iterate of side d into the solution
inline void store(OcpQpSolution& sol, int k, const Side& d) {
  const SolSide o = sol_side(sol, k, d);
  o.t = d.t;
  o.lam = d.lam;
  o.s = d.s;
  o.nu = d.nu;
}

// per-stage storage.
struct Stage {
  int nx = 0, nu = 0, ng = 0, nz = 0, nx1 = 0;  // nx1: size of x_{k+1} (0 at N)

  // the stage's blocks of the OcpQpData (set by load; the data must not
  // change until the solve or the feedback is done). the blocks of [B A],
  // the sparse rows of [D C] and a sparse hessian's entries are read from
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
  // the nonzero pattern of [B A] that gave the groups (a bit per entry, 64
  // rows of a column to a word; ba_seen once one is recorded): a load whose
  // data has the same pattern keeps them
  std::vector<uint64_t> ba_nz;
  bool ba_seen = false;
  // the blocks (group rows x run columns) packed one after the other by
  // load, each column-major: the sweeps read them, and in the dense storage
  // of A and B they spread over more cache lines. blk_at: offset of each
  // run's block (by the run's index in run)
  std::vector<double> bav;
  std::vector<size_t> blk_at;
  size_t n_bav = 0;
  // generated kernels (ocp_qp_kernels.h), at the stages 1 to N-1 when
  // every block has its own (jit; else Eigen's products). per block (by its
  // index, see for_each_block): the product of its transpose with P_{k+1}
  // (jit_pba), the products of M's panels with it (jit_m, the block's first
  // at jit_m_at), and the products of its transpose and of itself with a
  // vector (jit_bat, jit_ba).
  // jit_p: P_k's update by the gain. bavt: the blocks transposed (w x len
  // each, at the offsets of bav), packed by load
  bool jit = false;
  const void* jit_p = nullptr;
  std::vector<const void*> jit_pba, jit_m, jit_bat, jit_ba;
  std::vector<int> jit_m_at;
  std::vector<double> bavt;
  // constraint rows with many nonzeros: their curvature CD^T W CD is added
  // by one dense product (the others row by row)
  int n_dense = 0;
  std::vector<int> dense_rows;
  // declared structure (OcpQpSolver::set_structure): the pattern's count per
  // row of [D C] (its columns stay in idx), and the pattern's entries
  // (column-major order) of R and Q (lower triangles) and S; without one,
  // load scans the data's nonzeros into these lists.
  // hess_sparse: H z and the stage hessian from these lists (when they are
  // short, see hess_list_cap), by their values hv (those of hr, then hs,
  // then hq), packed by load: the dense blocks hold few of them per cache
  // line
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
  // the input columns of the stage's M factored in one pass (nz x nu): the
  // Cholesky factor L of M_uu in the top nu rows (lower triangle; the upper
  // one is not used), the gain Yt = M_xu L^{-T} below it
  MatrixXd Lf;
  auto L() const { return Lf.topRows(nu).triangularView<Eigen::Lower>(); }
  auto LT() const { return Lf.topRows(nu).transpose().triangularView<Eigen::Upper>(); }
  auto Yt() const { return Lf.bottomRows(nx); }
  VectorXd p;                  // nx, cost-to-go gradient (its hessian P lives in Workspace::P)
  VectorXd h, l, pb;           // nz, nu, nx1
  VectorXd Prb;                // nx1, P_{k+1} rb (the corrector reuses the predictor's)
  VectorXd gn;                 // newton gradient, nz

  // step
  VectorXd dz, dpi;

  void stride_rows() {
    for (int i = 0; i < ng; ++i) row_at[i] = static_cast<size_t>(i) * nz;
  }

  // every vector and scratch sized for the stage (configuration time)
  void allocate(int nx_, int nu_, int ng_, int nx1_);
};

// the hessian's lists are used when they hold at most this many entries
// (an eighth of a dense nz x nz stage hessian's)
inline size_t hess_list_cap(int nz) { return static_cast<size_t>(nz) * nz / 8; }

// the nonzeros of R and Q (lower triangles) and S into the lists s.hr, s.hs,
// s.hq, their values into s.hv, while they hold at most cap entries in all;
// false when there are more (the lists then incomplete). without a declared
// structure load scans the data so (cap: hess_list_cap), and set_structure
// the pattern (no cap)
bool scan_hessian(Stage& s, const MatrixXd& R, const MatrixXd& S, const MatrixXd& Q, size_t cap);

// blocks of [B A] at most this wide: the Riccati step computes M's square
// on the diagonal whole, in one product with the rows below it
constexpr int kWholeSquare = 16;

// the panels of M's product with a block w columns wide, with generated
// kernels: equal pieces of at most kJitPanel columns, each one product of
// the rows from its first column down (the square above the diagonal is
// computed too, and never read)
constexpr int kJitPanel = 32;
inline int jit_panel(int w) {
  const int pieces = (w + kJitPanel - 1) / kJitPanel;
  return (w + pieces - 1) / pieces;
}

// a block of [B A] (len rows, w columns) in the packed blocks, from offset at
inline Eigen::Map<const MatrixXd> ba_block(const Stage& s, int len, int w, size_t at) {
  return Eigen::Map<const MatrixXd>(s.bav.data() + at, len, w);
}

// out += H z
void hess_mul_add(const Stage& s, const VectorXd& z, VectorXd& out);
// out = H z + [r; q]
void hess_mul(const Stage& s, const VectorXd& z, VectorXd& out);
// s.e = the upper minus the lower side's value of f per row (lam: lam_u -
// lam_l; dlam: its step)
void side_difference(Stage& s, double Side::*f);

// the bound of side d (lg or ug of its row)
inline double side_bound(const Stage& s, const Side& d) { return (d.lower ? *s.lg : *s.ug)[d.row]; }

// the linear and the quadratic penalty of side d (0 on a hard row)
struct Penalty {
  double z = 0, Z = 0;
};
inline Penalty side_penalty(const Stage& s, const Side& d) {
  if (!d.soft) return {};
  return d.lower ? Penalty{(*s.zl)[d.row], (*s.Zl)[d.row]} : Penalty{(*s.zu)[d.row], (*s.Zu)[d.row]};
}

// out = CD z (rows without an active side give 0 when the rows are sparse)
void cd_mul(const Stage& s, const VectorXd& z, VectorXd& out);
// out += CD^T v (v must vanish on rows without an active side)
void cdt_add(const Stage& s, const VectorXd& v, VectorXd& out);

// calls f(block, first row, rows, first column, width, offset in the packed
// blocks) for every block of BA whole, in order (block: its index, the
// run's, for the per-block arrays such as blk_at)
template <class F>
void for_each_block(const Stage& s, F&& f) {
  for (int g = 0; g < s.n_grp; ++g)
    for (int a = 0; a < s.grp_nrun[g]; ++a) {
      const int i = s.grp_run[g] + 2 * a;
      f(i / 2, s.grp_row[g], s.grp_len[g], s.run[i], s.run[i + 1], s.blk_at[i / 2]);
    }
}

// the columns of a block (first c0, width w) inside [lo, hi): first and
// width (not above 0: none)
inline std::pair<int, int> clip_columns(int c0, int w, int lo, int hi) {
  const int a0 = std::max(c0, lo);
  return {a0, std::min(c0 + w, hi) - a0};
}

// calls f(first row, rows, first column, width, offset of the first column
// in the packed blocks) for every block of BA, columns clipped to [lo, hi)
template <class F>
void for_blocks(const Stage& s, int lo, int hi, F&& f) {
  for_each_block(s, [&](int, int r0, int len, int c0, int w, size_t at) {
    const auto [a0, wa] = clip_columns(c0, w, lo, hi);
    if (wa > 0) f(r0, len, a0, wa, at + static_cast<size_t>(a0 - c0) * len);
  });
}

// out += BA z
void ba_mul_add(const Stage& s, const VectorXd& z, Eigen::Ref<VectorXd> out);
// out.segment(lo, hi - lo) += (BA^T v).segment(lo, hi - lo)
void bat_add(const Stage& s, const VectorXd& v, VectorXd& out, int lo, int hi);

// structure of a stage (ocp_qp_load.cc): the block structure of BA (see
// Stage; row_runs, row_nrun: scratch of the largest stage), the blocks
// packed from the data, and whether rows with nnz entries each are sparse
// enough for the row-by-row products
void detect_groups(Stage& s, std::vector<int>& row_runs, std::vector<int>& row_nrun);
// records the nonzero pattern of the stage's [B A] (Stage::ba_nz); true if
// it is not the one recorded before (or none was): its groups are to be
// detected anew
bool new_ba_pattern(Stage& s);
void pack_blocks(Stage& s);
// the stage's generated kernels for its groups (see Stage::jit): made (make,
// configuration time) or found among those made; ld: the leading dimensions
// of P_{k+1}, of (P_{k+1} [B A])^T, of M and of -Yt^T
struct RiccatiLd {
  int P = 0, PBAt = 0, M = 0, YtT = 0;
};
void assign_kernels(Stage& s, GemmKernels& kernels, bool make, const RiccatiLd& ld);
// the groups of a dense [B A]: one group, its runs B and A
void dense_groups(Stage& s);
bool rows_sparse(const Stage& s, const std::vector<int>& nnz);

// the blocks and vectors of the data (and of the solution) have the sizes
// of the dims (ocp_qp_data.cc)
bool sizes_ok(const OcpQpDims& d, const OcpQpData& D);
bool sizes_ok(const OcpQpDims& d, const OcpQpData& D, const OcpQpSolution& s);

}  // namespace cablesim::qp::detail
