// the floating-point operations of one interior-point iteration, counted
// from the structure the solver uses (its row groups of [B A], the sparse
// rows of [D C], a sparse hessian's entries): what the products and
// solves of each phase do, a multiply-add counted as two.
#include <algorithm>

#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

using namespace detail;

namespace {

// the symmetric products of a matrix with d rows and n columns into its
// n x n lower triangle
double lower_flops(double n, double d) { return d * n * (n + 1); }

// H z: the hessian's blocks (dense or its entries, when sparse, an
// off-diagonal one counted on both sides)
double hess_flops(const Stage& s) {
  if (s.hess_sparse) return 4.0 * static_cast<double>(s.hr.size() + s.hs.size() + s.hq.size());
  return 2.0 * s.nz * s.nz;
}

// [D C] z or its transpose: the entries of the rows (all of them when dense)
double cd_flops(const Stage& s) {
  if (!s.sparse_rows) return 2.0 * s.ng * s.nz;
  double n = 0;
  for (int i = 0; i < s.ng; ++i) n += s.nnz[i];
  return 2.0 * n;
}

// the stage hessian and the Riccati step of a stage (first: stage 0, whose
// Riccati step solve() does on the input columns only, without P_0)
double factor_flops(const Stage& s, bool first, bool last) {
  // H + CD^T Wt CD: the sparse rows entry by entry, the dense ones by one product
  double f = 0;
  for (int i = 0; i < s.ng; ++i) {
    const double n = s.nnz[i];
    if (n > 0 && 3 * s.nnz[i] < s.nz) f += n * (n + 1);
  }
  f += lower_flops(s.nz, s.n_dense);
  if (last) return f;
  const double nx1 = s.nx1, nu = s.nu, nx = s.nx;
  const int ncol = first ? s.nu : s.nz;
  // P_{k+1} [B A] and [B A]^T P_{k+1} [B A], block by block (a narrow
  // block's square on the diagonal whole)
  for_blocks(s, 0, ncol, [&](int, int len, int c0, int w, size_t) {
    f += 2.0 * nx1 * len * w;
    if (w <= kWholeSquare)
      f += 2.0 * len * w * (ncol - c0);
    else
      f += lower_flops(w, len) + 2.0 * len * w * std::max(0, ncol - c0 - w);
  });
  // Cholesky of M_uu with the gain M_xu L^{-T} (one pass) and P_k = M_xx - Yt Yt^T
  f += nu * nu * nu / 3.0;
  if (!first) f += nx * nu * nu + lower_flops(nx, nu);
  return f;
}

// one backward sweep on the vectors (predictor: with P_{k+1} rb)
double backward_flops(const Stage& s, bool last, bool predictor) {
  double f = cd_flops(s);
  if (last) return f;
  if (predictor) f += 2.0 * s.nx1 * s.nx1;
  f += 2.0 * static_cast<double>(s.n_bav) + s.nu * s.nu + 2.0 * s.nx * s.nu;
  return f;
}

// one forward sweep: the input step, the state step and the rows' steps
double forward_flops(const Stage& s, bool last) {
  double f = cd_flops(s);
  if (!last) f += 2.0 * s.nx * s.nu + s.nu * s.nu + 2.0 * static_cast<double>(s.n_bav);
  return f;
}

// the residuals (H z, [D C] z and its transpose, [B A] z and its transpose)
// and the update (H dz, [D C]^T and [B A]^T of the dual steps)
double residual_update_flops(const Stage& s, bool last) {
  const double ba = last ? 0.0 : 2.0 * static_cast<double>(s.n_bav);
  return 2.0 * hess_flops(s) + 3.0 * cd_flops(s) + 3.0 * ba;
}

}  // namespace

OcpQpFlops OcpQpSolver::iteration_flops() const {
  OcpQpFlops f;
  const Workspace& w = *ws_;
  const int N = w.N();
  for (int k = 0; k <= N; ++k) {
    const Stage& s = w.st[k];
    const bool last = k == N;
    f.factorization += factor_flops(s, k == 0, last);
    // the predictor's and the corrector's backward and forward sweeps
    f.sweeps += backward_flops(s, last, true) + backward_flops(s, last, false) + 2.0 * forward_flops(s, last);
    f.residuals += residual_update_flops(s, last);
  }
  return f;
}

int OcpQpSolver::kernel_stages() const {
  int n = 0;
  for (const Stage& s : ws_->st) n += s.jit;
  return n;
}

}  // namespace cablesim::qp
