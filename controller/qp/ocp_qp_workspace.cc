// workspace allocation: every stage's storage and the shared scratch, sized
// from the dims by the solver's constructor (solve() and the real-time steps
// allocate nothing).
#include <algorithm>

#include "controller/qp/ocp_qp_workspace.h"

namespace cablesim::qp {

namespace detail {

void Stage::allocate(int nx_, int nu_, int ng_, int nx1_) {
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
  ba_nz.assign(static_cast<size_t>((nx1 + 63) / 64) * nz, 0);
  ba_seen = false;
  jit_pba.assign(blk_at.size(), nullptr);
  jit_bat.assign(blk_at.size(), nullptr);
  jit_ba.assign(blk_at.size(), nullptr);
  jit_m_at.assign(blk_at.size(), 0);
  jit_m.assign(blk_at.size() + static_cast<size_t>(nx1) * nz / kJitPanel + 1, nullptr);
  if (GemmKernels::enabled()) bavt.assign(bav.size(), 0.0);
  dense_rows.assign(ng, 0);
  // room for the scanned hessian lists (load allocates nothing)
  const size_t cap = hess_list_cap(nz);
  hr.reserve(std::min(cap, static_cast<size_t>(nu) * (nu + 1) / 2));
  hs.reserve(std::min(cap, static_cast<size_t>(nu) * nx));
  hq.reserve(std::min(cap, static_cast<size_t>(nx) * (nx + 1) / 2));
  hv.reserve(cap);
  z.setZero(nz);
  rz.setZero(nz);
  rb.setZero(nx1);
  Lf.setZero(nz, nu);
  Lf.topRows(nu).setIdentity();
  p.setZero(nx);
  h.setZero(nz);
  l.setZero(nu);
  pb.setZero(nx1);
  Prb.setZero(nx1);
  gn.setZero(nz);
  dz.setZero(nz);
  dpi.setZero(nx1);
}

}  // namespace detail

OcpQpSolver::OcpQpSolver(const OcpQpDims& dims, const OcpQpOptions& options)
    : dims_(dims), options_(options), ws_(std::make_unique<Workspace>()) {
  dims_.validate();
  options_.validate();
  const int N = dims_.N;
  ws_->st.resize(N + 1);
  ws_->dx0.setZero(dims_.nx[0]);
  size_t runs = 0;
  int nz = 0, nx1 = 0, ng = 0, nx = 0, nu = 0;
  for (int k = 0; k <= N; ++k) {
    detail::Stage& s = ws_->st[k];
    s.allocate(dims_.nx[k], dims_.nu[k], dims_.ng[k], k < N ? dims_.nx[k + 1] : 0);
    runs = std::max(runs, s.run_tmp.size() * s.nx1);
    nz = std::max(nz, s.nz);
    nx1 = std::max(nx1, s.nx1);
    ng = std::max(ng, s.ng);
    nx = std::max(nx, s.nx);
    nu = std::max(nu, s.nu);
  }
  ws_->row_runs.assign(runs, 0);
  ws_->row_nrun.assign(nx1, 0);
  ws_->M.setZero(nz, nz);
  ws_->PBA.setZero(nx1, nz);
  ws_->WCD.setZero(ng, nz);
  for (Eigen::MatrixXd& P : ws_->Pbuf) P.setZero(nx, nx);
  // the kernels of dense dynamics (a scanned pattern finds those made)
  if (detail::GemmKernels::enabled()) {
    ws_->PBAt.setZero(nz, nx1);
    ws_->YtT.setZero(nu, nx);
    for (int k = 1; k < N; ++k) {
      detail::Stage& s = ws_->st[k];
      detail::dense_groups(s);
      detail::assign_kernels(s, ws_->kernels, true, ws_->riccati_ld());
      s.n_grp = 0;
      s.jit = false;
    }
  }
}

OcpQpSolver::~OcpQpSolver() = default;
OcpQpSolver::OcpQpSolver(OcpQpSolver&&) noexcept = default;
OcpQpSolver& OcpQpSolver::operator=(OcpQpSolver&&) noexcept = default;

void OcpQpSolver::set_options(const OcpQpOptions& options) {
  options.validate();
  options_ = options;
}

}  // namespace cablesim::qp
