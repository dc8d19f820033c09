// data load: a stage's blocks bound in place, its finite sides and checks,
// the sparsity of its constraint rows (scanned, or from a declared
// structure) and the row groups of its dynamics, packed.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "controller/qp/ocp_qp_aux.h"
#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

namespace detail {

namespace {

// zero gaps shorter than this inside a row of [B A] are treated as nonzero
// when the block structure of the dynamics is detected
constexpr int kGap = 4;

// cost of one more row group of [B A] in units of (row x column) entries of
// its blocks, see detect_groups
constexpr int kGroupCost = 32;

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

// column j of [B A]
const double* ba_column(const Stage& s, int j) { return j < s.nu ? &(*s.B)(0, j) : &(*s.A)(0, j - s.nu); }

int run_width(const int* runs, int n) {
  int w = 0;
  for (int a = 0; a < n; ++a) w += runs[2 * a + 1];
  return w;
}

}  // namespace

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
    const double* col = ba_column(s, j);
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

bool new_ba_pattern(Stage& s) {
  // 64 rows of a column to a word, compared and recorded in one pass
  uint64_t diff = 0;
  uint64_t* word = s.ba_nz.data();
  for (int j = 0; j < s.nz; ++j) {
    const double* col = ba_column(s, j);
    for (int r0 = 0; r0 < s.nx1; r0 += 64, ++word) {
      const int n = std::min(64, s.nx1 - r0);
      uint64_t w = 0;
      for (int r = 0; r < n; ++r) w |= static_cast<uint64_t>(col[r0 + r] != 0.0) << r;
      diff |= w ^ *word;
      *word = w;
    }
  }
  const bool seen = s.ba_seen;
  s.ba_seen = true;
  return !seen || diff != 0;
}

// the blocks of BA packed (see Stage::bav), from the data
void pack_blocks(Stage& s) {
  size_t at = 0;
  for (int g = 0; g < s.n_grp; ++g)
    for (int a = 0; a < s.grp_nrun[g]; ++a) {
      const int i = s.grp_run[g] + 2 * a, r0 = s.grp_row[g], len = s.grp_len[g];
      s.blk_at[i / 2] = at;
      for (int c = s.run[i]; c < s.run[i] + s.run[i + 1]; ++c, at += len) {
        const double* col = ba_column(s, c) + r0;
        std::copy(col, col + len, &s.bav[at]);
        // the transposed block's column r is the block's row r
        if (s.jit) {
          const int w = s.run[i + 1], c1 = c - s.run[i];
          double* t = &s.bavt[s.blk_at[i / 2] + c1];
          for (int r = 0; r < len; ++r) t[static_cast<size_t>(r) * w] = col[r];
        }
      }
    }
  s.n_bav = at;
}

void assign_kernels(Stage& s, GemmKernels& kernels, bool make, const RiccatiLd& ld) {
  const auto get = [&](const GemmShape& g) { return make ? kernels.make(g) : kernels.find(g); };
  bool all = true;
  int p = 0;
  for_each_block(s, [&](int b, int, int len, int c0, int w, size_t) {
    // (P_{k+1} BA_block)^T = BA_block^T P_{k+1}.middleRows (P symmetric)
    s.jit_pba[b] = get({w, s.nx1, len, w, ld.P, ld.PBAt});
    all = all && s.jit_pba[b];
    s.jit_m_at[b] = p;
    const int pw = jit_panel(w);
    for (int c = c0; c < c0 + w; c += pw, ++p) {
      s.jit_m[p] = get({s.nz - c, std::min(pw, c0 + w - c), len, ld.PBAt, len, ld.M});
      all = all && s.jit_m[p];
    }
    // its products with vectors
    s.jit_bat[b] = get({w, 1, len, w, len, w});
    s.jit_ba[b] = get({len, 1, w, len, w, len});
    all = all && s.jit_bat[b] && s.jit_ba[b];
  });
  // P_k's update M_xx += Yt (-Yt^T), the square whole (Yt in Lf, below M_uu's factor)
  s.jit_p = get({s.nx, s.nx, s.nu, s.nz, ld.YtT, ld.M});
  s.jit = all && s.jit_p;
}

void dense_groups(Stage& s) {
  s.n_grp = 1;
  s.grp_row[0] = 0;
  s.grp_len[0] = s.nx1;
  s.grp_run[0] = 0;
  // the runs of B and of A (as detect_groups finds them: no run crosses nu)
  int n = 0;
  for (const auto& [c0, w] : {std::pair{0, s.nu}, std::pair{s.nu, s.nx}})
    if (w > 0) {
      s.run[2 * n] = c0;
      s.run[2 * n + 1] = w;
      ++n;
    }
  s.grp_nrun[0] = n;
}

// row-wise accumulation of CD z and CD^T v pays off when the rows (nnz
// entries each) are sparse
bool rows_sparse(const Stage& s, const std::vector<int>& nnz) {
  long dense_cost = 0;
  for (int i = 0; i < s.ng; ++i) dense_cost += static_cast<long>(nnz[i]) * nnz[i];
  return 4 * dense_cost < static_cast<long>(s.ng) * s.nz * s.nz;
}

namespace {

// the stage's blocks of the data in place (A, B, b only before stage N)
void bind_stage(Stage& s, const OcpQpOptions& o, const OcpQpData& data, int k, bool dynamics) {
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
  if (dynamics) {
    s.A = &data.A[k];
    s.B = &data.B[k];
    s.b = &data.b[k];
  }
}

// the values of a declared structure's hessian entries, packed
void pack_hessian(Stage& s) {
  if (!s.hess_sparse) return;
  double* v = s.hv.data();
  for (const Entry& e : s.hr) *v++ = (*s.R)(e.i, e.j);
  for (const Entry& e : s.hs) *v++ = (*s.S)(e.i, e.j);
  for (const Entry& e : s.hq) *v++ = (*s.Q)(e.i, e.j);
}

// the finite sides of the stage's rows, lower first (n_pairs counts their
// interior-point pairs); nan_detected or invalid_input on bad bounds or
// penalties
OcpQpStatus load_sides(Stage& s, const OcpQpData& data, int k, double& n_pairs) {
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
  return OcpQpStatus::success;
}

// the entries of the rows of [D C] with an active side: a declared
// structure's pattern (fixed), else the scanned nonzeros
void load_rows(Stage& s, const OcpQpData& data, int k, bool fixed) {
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
}

// the nonzeros of m (lower triangle only if lower) appended to the list es
// and their values to hv while the lists hold at most cap entries; false
// when there are more
bool scan_entries(const MatrixXd& m, bool lower, size_t cap, std::vector<Entry>& es,
                  std::vector<double>& hv) {
  const auto take = [&](int i, int j) {
    if (m(i, j) == 0.0) return true;
    if (hv.size() == cap) return false;
    es.push_back({i, j});
    hv.push_back(m(i, j));
    return true;
  };
  for (int j = 0; j < m.cols(); ++j) {
    // a lower triangle (of a square) starts at the diagonal entry
    int i = 0;
    if (lower) {
      if (!take(j, j)) return false;
      i = j + 1;
    }
    // a sparse hessian's columns are mostly zero below their diagonal: one
    // vectorised sum of magnitudes skips them (a NaN or any nonzero, however
    // small, makes it nonzero)
    if (i >= m.rows() || m.col(j).tail(m.rows() - i).cwiseAbs().sum() == 0.0) continue;
    for (; i < m.rows(); ++i)
      if (!take(i, j)) return false;
  }
  return true;
}

}  // namespace

bool scan_hessian(Stage& s, const MatrixXd& R, const MatrixXd& S, const MatrixXd& Q, size_t cap) {
  for (std::vector<Entry>* es : {&s.hr, &s.hs, &s.hq}) es->clear();
  s.hv.clear();
  return scan_entries(R, true, cap, s.hr, s.hv) && scan_entries(S, false, cap, s.hs, s.hv) &&
         scan_entries(Q, true, cap, s.hq, s.hv);
}

}  // namespace detail

using namespace detail;

OcpQpStatus OcpQpSolver::Workspace::load_stage(const OcpQpOptions& o, const OcpQpData& data, int k) {
  const int n_stages = N();
  Stage& s = st[k];
  bind_stage(s, o, data, k, k < n_stages);
  if (fixed)
    pack_hessian(s);
  else
    s.hess_sparse = scan_hessian(s, *s.R, *s.S, *s.Q, hess_list_cap(s.nz));
  if (const OcpQpStatus r = load_sides(s, data, k, n_pairs); r != OcpQpStatus::success) return r;
  load_rows(s, data, k, fixed);
  // a declared structure sets it once, by its pattern
  if (!fixed) s.sparse_rows = rows_sparse(s, s.nnz);
  if (k < n_stages) {
    if (!fixed && new_ba_pattern(s)) {
      detect_groups(s, row_runs, row_nrun);
      if (k > 0) assign_kernels(s, kernels, false, riccati_ld());
    }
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

}  // namespace cablesim::qp
