// the Riccati recursion of a Newton system: per stage the elimination of
// the sides and the factorisation (cost-to-go hessian P_k from P_{k+1}),
// the backward sweep on the vectors, and the forward sweep that recovers
// the step and its largest fraction to the boundary.
#include <algorithm>
#include <cmath>

#include "controller/qp/ocp_qp_aux.h"
#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

using namespace detail;

namespace {
// the weight of the sides on g: W = lam / t, a soft side's slack
// eliminated (V = Z + W + nu / s, weight W (Z + nu / s) / V)
void side_weights(Stage& s) {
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
}
}  // namespace

void OcpQpSolver::Workspace::stage_hessian(int k) {
  Stage& s = st[k];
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
}

bool OcpQpSolver::Workspace::factor_stage(int k, bool x0_gain) {
  Stage& s = st[k];
  side_weights(s);
  stage_hessian(k);
  if (k == N()) {
    symmetric_from_lower(P(k), M.topLeftCorner(s.nz, s.nz));
    return true;
  }
  return riccati_stage(k, x0_gain);
}

void OcpQpSolver::Workspace::riccati_products(int k, int ncol, int mcol) {
  const Stage& s = st[k];
  auto M = this->M.topLeftCorner(s.nz, s.nz);
  const auto P1 = P(k + 1);
  auto PBA = this->PBA.topLeftCorner(s.nx1, s.nz);
  PBA.leftCols(ncol).setZero();
  for_blocks(s, 0, ncol, [&](int r0, int len, int c0, int w, size_t at) {
    gemm_add(PBA.middleCols(c0, w), P1.middleCols(r0, len), ba_block(s, len, w, at));
  });
  for_blocks(s, 0, mcol, [&](int r0, int len, int c0, int w, size_t at) {
    // M[c0.., c0..c0+w) += PBA[rows, c0..]^T BA[rows, c0..c0+w): the
    // square part on the diagonal by its lower triangle, a narrow one
    // whole (M's upper triangle is not read) in the product below it
    if (w <= kWholeSquare) {
      gemm_add(M.block(c0, c0, ncol - c0, w), PBA.block(r0, c0, len, ncol - c0).transpose(),
               ba_block(s, len, w, at));
      return;
    }
    lower_add(M.block(c0, c0, w, w), PBA.block(r0, c0, len, w).transpose(), ba_block(s, len, w, at));
    const int below = ncol - c0 - w;
    if (below > 0)
      gemm_add(M.block(c0 + w, c0, below, w), PBA.block(r0, c0 + w, len, below).transpose(),
               ba_block(s, len, w, at));
  });
}

void OcpQpSolver::Workspace::riccati_products_jit(int k) {
  const Stage& s = st[k];
  auto M = this->M.topLeftCorner(s.nz, s.nz);
  const auto P1 = P(k + 1);
  // PBAt = (P_{k+1} BA)^T, block by block: BA_block^T P_{k+1}'s rows
  auto PBAt = this->PBAt.topLeftCorner(s.nz, s.nx1);
  PBAt.setZero();
  for_each_block(s, [&](int b, int r0, int, int c0, int, size_t at) {
    gemm_run(s.jit_pba[b], &s.bavt[at], &P1(r0, 0), &PBAt(c0, 0));
  });
  // M[c.., c..c+pw) += PBAt[c.., rows] BA[rows, c..c+pw), a panel at a time
  for_each_block(s, [&](int b, int r0, int len, int c0, int w, size_t at) {
    const int pw = jit_panel(w);
    const void* const* kernel = &s.jit_m[s.jit_m_at[b]];
    for (int c = c0; c < c0 + w; c += pw)
      gemm_run(*kernel++, &PBAt(c, r0), &s.bav[at + static_cast<size_t>(c - c0) * len], &M(c, c));
  });
}

bool OcpQpSolver::Workspace::riccati_stage(int k, bool x0_gain) {
  Stage& s = st[k];
  auto M = this->M.topLeftCorner(s.nz, s.nz);
  const int nu = s.nu, nx = s.nx;
  // PBA = P_{k+1} BA and the lower part of M += BA^T PBA, block by block
  // (at k = 0 only the input columns unless the x_0 gain is wanted; the
  // gain needs only the input columns of M, x rows included)
  const bool with_x = k > 0 || x0_gain;
  if (k > 0 && s.jit)
    riccati_products_jit(k);
  else
    riccati_products(k, with_x ? s.nz : nu, k > 0 ? s.nz : nu);
  // the Cholesky factor of M_uu and the gain below it, in one pass
  const int rows = with_x ? s.nz : nu;
  auto Lf = s.Lf.topRows(rows);
  Lf = M.topLeftCorner(rows, nu);
  if (!panel_cholesky(Lf)) return false;
  if (k > 0) {
    // P_k = M_xx - Yt Yt^T: the lower triangle in place in M (by a kernel
    // the square whole, from -Yt^T), then P_k whole from it
    if (s.jit) {
      auto YtT = this->YtT.topLeftCorner(nu, nx);
      YtT.noalias() = -s.Yt().transpose();
      gemm_run(s.jit_p, &s.Lf(nu, 0), YtT.data(), &M(nu, nu));
    } else {
      lower_add(M.bottomRightCorner(nx, nx), s.Yt(), s.Yt().transpose(), true);
    }
    symmetric_from_lower(P(k), M.bottomRightCorner(nx, nx));
  }
  return true;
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
  if (!corrector) s.Prb.noalias() = P(k + 1) * s.rb;
  s.pb = n1.p + s.Prb;
  s.h = s.gn;
  bat_add(s, s.pb, s.h, 0, k > 0 ? s.nz : s.nu);
  s.l = s.h.head(s.nu);
  s.L().solveInPlace(s.l);
  if (k > 0) {
    s.p = s.h.tail(s.nx);
    s.p.noalias() -= s.Yt() * s.l;
  }
}

void OcpQpSolver::Workspace::prefetch_sweep(int k) const {
  const Stage& s = st[k];
  if (k < N()) {
    prefetch(s.Lf);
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
      if (k > 0 || dx0) du.noalias() += s.Yt().transpose() * s.dz.tail(s.nx);
      s.LT().solveInPlace(du);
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

}  // namespace cablesim::qp
