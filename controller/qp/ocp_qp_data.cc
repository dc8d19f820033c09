// dims, data and solution of the OCP QP: construction, validation and the
// size checks of the solver's entry points. see ocp_qp_data.h.
#include "controller/qp/ocp_qp_data.h"

#include <stdexcept>
#include <string>

#include "controller/qp/ocp_qp_aux.h"
#include "controller/qp/ocp_qp_stage.h"

namespace cablesim::qp {

namespace detail {

void require(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument("OcpQp: " + msg);
}

}  // namespace detail

using Eigen::MatrixXd;
using Eigen::VectorXd;
using detail::kInf;
using detail::require;

// ---------------------------------------------------------------- dims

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

// ---------------------------------------------------------------- size checks

namespace detail {

namespace {
template <class V>
bool len(const V& v, size_t n) {
  return v.size() == n;
}
}  // namespace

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

}  // namespace detail

}  // namespace cablesim::qp
