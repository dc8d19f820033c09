// the declared structure (set_structure): the pattern's rows of [D C],
// hessian lists and row groups of [B A] fixed once; the stage gradient and
// the check of data against the structure.
#include <algorithm>
#include <cmath>

#include "controller/qp/ocp_qp_aux.h"
#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

using namespace detail;

namespace {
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
    // hessian lists (whole: outside_structure reads them), used when they
    // are much shorter than the dense blocks; load packs their values
    scan_hessian(s, pattern.R[k], pattern.S[k], pattern.Q[k], std::numeric_limits<size_t>::max());
    s.hess_sparse = s.hv.size() <= hess_list_cap(s.nz);
    s.sparse_rows = rows_sparse(s, s.pnnz);
    // row groups of [B A]
    if (k < N) {
      s.A = &pattern.A[k];
      s.B = &pattern.B[k];
      new_ba_pattern(s);
      detect_groups(s, w.row_runs, w.row_nrun);
      if (k > 0) assign_kernels(s, w.kernels, true, w.riccati_ld());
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
