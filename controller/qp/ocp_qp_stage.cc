// products with a stage's blocks: the hessian H, the constraint rows [D C]
// (dense or row by row) and the packed row groups of the dynamics [B A].
#include "controller/qp/ocp_qp_stage.h"

namespace cablesim::qp::detail {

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


// out += BA z (by the blocks' kernels where the stage has them)
void ba_mul_add(const Stage& s, const VectorXd& z, Eigen::Ref<VectorXd> out) {
  for_each_block(s, [&](int b, int r0, int len, int c0, int w, size_t at) {
    if (s.jit)
      gemm_run(s.jit_ba[b], &s.bav[at], z.data() + c0, out.data() + r0);
    else
      out.segment(r0, len).noalias() += ba_block(s, len, w, at) * z.segment(c0, w);
  });
}

// out.segment(lo, hi - lo) += (BA^T v).segment(lo, hi - lo) (a block inside
// the columns by its kernel on the transposed block where the stage has them)
void bat_add(const Stage& s, const VectorXd& v, VectorXd& out, int lo, int hi) {
  for_each_block(s, [&](int b, int r0, int len, int c0, int w, size_t at) {
    if (s.jit && c0 >= lo && c0 + w <= hi) {
      gemm_run(s.jit_bat[b], &s.bavt[at], v.data() + r0, out.data() + c0);
      return;
    }
    const auto [a0, wa] = clip_columns(c0, w, lo, hi);
    if (wa > 0)
      out.segment(a0, wa).noalias() +=
          ba_block(s, len, wa, at + static_cast<size_t>(a0 - c0) * len).transpose() * v.segment(r0, len);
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

}  // namespace cablesim::qp::detail
