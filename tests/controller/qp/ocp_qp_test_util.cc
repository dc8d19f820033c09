// helpers of the OCP QP solver's tests. see ocp_qp_test_util.h.
#include "tests/controller/qp/ocp_qp_test_util.h"

#include <algorithm>
#include <cmath>

namespace cablesim::qp::test {

namespace {

// a sparse stage hessian in [u; x] ordering (a dominant diagonal, one
// off-diagonal pair in every third row, some of them in S, and one in Q's
// corner) and rows of [D C] with three nonzeros each, one on an input if
// the stage has inputs (a row on x_0 alone would leave its multiplier free)
void make_sparse(int k, int nu, MatrixXd& H, MatrixXd& C, MatrixXd& D, Rng& rng) {
  const int nz = static_cast<int>(H.rows());
  H.setZero();
  for (int i = 0; i < nz; ++i) H(i, i) = rng.uni(1.0, 2.0);
  for (int i = 3; i < nz; i += 3) {
    const int j = (5 * i + k) % i;
    H(i, j) = H(j, i) = rng.uni(-0.2, 0.2);
  }
  H(nz - 1, nu) = H(nu, nz - 1) = rng.uni(0.05, 0.2);
  for (int i = 0; i < C.rows(); ++i) {
    const int keep[3] = {(3 * i + k) % (nu > 0 ? nu : nz), (7 * i + 1) % nz, (11 * i + 2) % nz};
    for (int j = 0; j < nz; ++j) {
      if (j == keep[0] || j == keep[1] || j == keep[2]) continue;
      (j < nu ? D(i, j) : C(i, j - nu)) = 0.0;
    }
  }
}

}  // namespace

void make_arrow(MatrixXd& A, MatrixXd& B) {
  constexpr int kDense = 4, kBlock = 3;
  for (int r = kDense; r < A.rows(); ++r) {
    const int blk = (r - kDense) / kBlock;
    for (int c = 0; c < A.cols(); ++c)
      if (c < kDense || (c - kDense) / kBlock != blk) A(r, c) = 0.0;
    for (int c = 0; c < B.cols(); ++c)
      if (c != blk % B.cols()) B(r, c) = 0.0;
  }
}


void random_dynamics_cost(const OcpQpDims& d, OcpQpData& qp, Rng& rng, bool psd, bool arrow,
                          bool sparse) {
  for (int k = 0; k < d.N; ++k) {
    qp.A[k] = MatrixXd::Identity(d.nx[k + 1], d.nx[k]) +
              rng.mat(d.nx[k + 1], d.nx[k], 0.3 / std::sqrt(d.nx[k]));
    qp.B[k] = rng.mat(d.nx[k + 1], d.nu[k], 0.7);
    qp.b[k] = rng.vec(d.nx[k + 1], 0.2);
    if (arrow) make_arrow(qp.A[k], qp.B[k]);
  }
  for (int k = 0; k <= d.N; ++k) {
    const int nx = d.nx[k], nu = d.nu[k], nz = nx + nu;
    const int rank = psd ? nz - nx / 2 : nz;
    const MatrixXd G = rng.mat(nz, rank);
    MatrixXd H = G * G.transpose() / rank;  // [u; x] ordering
    H.topLeftCorner(nu, nu) += 0.1 * MatrixXd::Identity(nu, nu);
    if (!psd) H.bottomRightCorner(nx, nx) += 0.1 * MatrixXd::Identity(nx, nx);
    qp.C[k] = rng.mat(d.ng[k], nx);
    qp.D[k] = rng.mat(d.ng[k], nu);
    if (sparse) make_sparse(k, nu, H, qp.C[k], qp.D[k], rng);
    qp.R[k] = H.topLeftCorner(nu, nu);
    qp.S[k] = H.topRightCorner(nu, nx);
    qp.Q[k] = H.bottomRightCorner(nx, nx);
    qp.q[k] = rng.vec(nx);
    qp.r[k] = rng.vec(nu);
  }
  qp.x0 = rng.vec(d.nx[0]);
}

DenseSolution dense_solve(const OcpQpDims& d, const OcpQpData& qp, const std::vector<DenseRow>& rows) {
  std::vector<int> ox(d.N + 1), ou(d.N + 1);
  int n = 0;
  for (int k = 0; k <= d.N; ++k) {
    ox[k] = n;
    n += d.nx[k];
    ou[k] = n;
    n += d.nu[k];
  }
  int m = d.nx[0];
  for (int k = 0; k < d.N; ++k) m += d.nx[k + 1];
  int n_eq_rows = 0;
  for (const auto& r : rows) n_eq_rows += r.penalty ? 0 : 1;
  const int me = m + n_eq_rows;
  MatrixXd H = MatrixXd::Zero(n, n), E = MatrixXd::Zero(me, n);
  VectorXd g = VectorXd::Zero(n), e = VectorXd::Zero(me);
  for (int k = 0; k <= d.N; ++k) {
    const int nx = d.nx[k], nu = d.nu[k];
    H.block(ox[k], ox[k], nx, nx) = qp.Q[k];
    H.block(ou[k], ou[k], nu, nu) = qp.R[k];
    H.block(ou[k], ox[k], nu, nx) = qp.S[k];
    H.block(ox[k], ou[k], nx, nu) = qp.S[k].transpose();
    g.segment(ox[k], nx) = qp.q[k];
    g.segment(ou[k], nu) = qp.r[k];
  }
  // x_0 = x0 (multiplier lam_x0 with the sign of the header: row -x_0 = -x0)
  E.block(0, 0, d.nx[0], d.nx[0]) = -MatrixXd::Identity(d.nx[0], d.nx[0]);
  e.head(d.nx[0]) = -qp.x0;
  int row = d.nx[0];
  std::vector<int> opi(d.N);
  for (int k = 0; k < d.N; ++k) {
    opi[k] = row;
    const int nx1 = d.nx[k + 1];
    E.block(row, ox[k], nx1, d.nx[k]) = qp.A[k];
    E.block(row, ou[k], nx1, d.nu[k]) = qp.B[k];
    E.block(row, ox[k + 1], nx1, nx1) = -MatrixXd::Identity(nx1, nx1);
    e.segment(row, nx1) = -qp.b[k];
    row += nx1;
  }
  std::vector<int> eq_row_of(rows.size(), -1);
  for (size_t j = 0; j < rows.size(); ++j) {
    const auto& r = rows[j];
    VectorXd c = VectorXd::Zero(n);
    c.segment(ox[r.k], d.nx[r.k]) = qp.C[r.k].row(r.i).transpose();
    c.segment(ou[r.k], d.nu[r.k]) = qp.D[r.k].row(r.i).transpose();
    const double bound = r.upper ? qp.ug[r.k][r.i] : qp.lg[r.k][r.i];
    if (r.penalty) {
      if (r.upper) {
        H += qp.Zu[r.k][r.i] * c * c.transpose();
        g += (qp.zu[r.k][r.i] - qp.Zu[r.k][r.i] * bound) * c;
      } else {
        H += qp.Zl[r.k][r.i] * c * c.transpose();
        g -= (qp.zl[r.k][r.i] + qp.Zl[r.k][r.i] * bound) * c;
      }
    } else {
      E.row(row) = c.transpose();
      e[row] = bound;
      eq_row_of[j] = row++;
    }
  }
  MatrixXd K = MatrixXd::Zero(n + me, n + me);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, me) = E.transpose();
  K.bottomLeftCorner(me, n) = E;
  VectorXd rhs(n + me);
  rhs << -g, e;
  const VectorXd sol = K.partialPivLu().solve(rhs);
  DenseSolution out;
  for (int k = 0; k <= d.N; ++k) {
    out.x.push_back(sol.segment(ox[k], d.nx[k]));
    out.u.push_back(sol.segment(ou[k], d.nu[k]));
    if (k < d.N) out.pi.push_back(sol.segment(n + opi[k], d.nx[k + 1]));
  }
  out.lam_x0 = sol.segment(n, d.nx[0]);
  for (size_t j = 0; j < rows.size(); ++j)
    out.row_mult.push_back(eq_row_of[j] >= 0 ? sol[n + eq_row_of[j]] : 0.0);
  return out;
}

double kkt_violation(const OcpQpDims& d, const OcpQpData& qp, const OcpQpSolution& s) {
  double v = (s.x[0] - qp.x0).lpNorm<Eigen::Infinity>();
  for (int k = 0; k <= d.N; ++k) {
    const VectorXd dl = s.lam_ug[k] - s.lam_lg[k];
    VectorXd gx = qp.Q[k] * s.x[k] + qp.S[k].transpose() * s.u[k] + qp.q[k] + qp.C[k].transpose() * dl;
    VectorXd gu = qp.R[k] * s.u[k] + qp.S[k] * s.x[k] + qp.r[k] + qp.D[k].transpose() * dl;
    if (k < d.N) {
      gx += qp.A[k].transpose() * s.pi[k];
      gu += qp.B[k].transpose() * s.pi[k];
      const VectorXd dyn = qp.A[k] * s.x[k] + qp.B[k] * s.u[k] + qp.b[k] - s.x[k + 1];
      v = std::max(v, dyn.lpNorm<Eigen::Infinity>());
    }
    gx -= k > 0 ? s.pi[k - 1] : s.lam_x0;
    if (gx.size()) v = std::max(v, gx.lpNorm<Eigen::Infinity>());
    if (gu.size()) v = std::max(v, gu.lpNorm<Eigen::Infinity>());
    const VectorXd gr = qp.C[k] * s.x[k] + qp.D[k] * s.u[k];
    for (int i = 0; i < d.ng[k]; ++i) {
      const bool hard = qp.hard[k][i];
      const double sides[2][5] = {
          {qp.lg[k][i] - s.sl[k][i] - gr[i], s.lam_lg[k][i], s.sl[k][i], qp.zl[k][i], qp.Zl[k][i]},
          {gr[i] - qp.ug[k][i] - s.su[k][i], s.lam_ug[k][i], s.su[k][i], qp.zu[k][i], qp.Zu[k][i]}};
      for (const auto& sd : sides) {
        const double viol = sd[0], lam = sd[1], sl = sd[2], z = sd[3], Z = sd[4];
        if (!std::isfinite(viol)) {  // infinite bound: inactive side
          v = std::max(v, std::abs(lam));
          continue;
        }
        v = std::max({v, viol, -lam, -sl});
        v = std::max(v, std::abs(lam * viol));  // complementarity of the row
        if (hard) {
          v = std::max(v, std::abs(sl));
        } else {
          const double nu = z + Z * sl - lam;  // dual of sl >= 0
          v = std::max({v, -nu, std::abs(nu * sl)});
        }
      }
    }
  }
  return v;
}

OcpQpOptions tight() {
  OcpQpOptions o;
  o.tol_stationarity = o.tol_equality = o.tol_inequality = 1e-11;
  o.tol_complementarity = 1e-12;
  return o;
}

void expect_near(const VectorXd& a, const VectorXd& b, double tol, const char* what, int k) {
  ASSERT_EQ(a.size(), b.size());
  if (a.size() == 0) return;
  EXPECT_LE((a - b).lpNorm<Eigen::Infinity>(), tol) << what << " stage " << k;
}

void expect_matches_dense(const OcpQpDims& d, const OcpQpSolution& s, const DenseSolution& ref,
                          double tol) {
  for (int k = 0; k <= d.N; ++k) {
    expect_near(s.x[k], ref.x[k], tol, "x", k);
    expect_near(s.u[k], ref.u[k], tol, "u", k);
    if (k < d.N) expect_near(s.pi[k], ref.pi[k], tol, "pi", k);
  }
  expect_near(s.lam_x0, ref.lam_x0, tol, "lam_x0", 0);
}

namespace {
// row i of stage k of a known solution by its kind (see Known): bounds
// around the row's value gi at the solution, penalties, multipliers and
// slacks
void make_known_row(int kind, int k, int i, double gi, OcpQpData& qp, OcpQpSolution& s, Rng& rng) {
  double& lg = qp.lg[k][i];
  double& ug = qp.ug[k][i];
  qp.zl[k][i] = rng.uni(0.5, 2.0);
  qp.zu[k][i] = rng.uni(0.5, 2.0);
  qp.Zl[k][i] = (i % 2) ? rng.uni(0.5, 3.0) : 0.0;  // pure L1 on some rows
  qp.Zu[k][i] = (i % 3) ? rng.uni(0.5, 3.0) : 0.0;
  qp.hard[k][i] = kind == 1 || kind == 2;
  s.lam_lg[k][i] = s.lam_ug[k][i] = s.sl[k][i] = s.su[k][i] = 0;
  switch (kind) {
    case 0:
      lg = gi - rng.uni(0.3, 1.0);
      ug = gi + rng.uni(0.3, 1.0);
      break;
    case 1:
      lg = gi;
      ug = gi + rng.uni(0.3, 1.0);
      s.lam_lg[k][i] = rng.uni(0.3, 2.0);
      break;
    case 2:
      lg = (i % 2) ? -kInf : gi - rng.uni(0.3, 1.0);
      ug = gi;
      s.lam_ug[k][i] = rng.uni(0.3, 2.0);
      break;
    case 3:
      s.sl[k][i] = rng.uni(0.2, 1.0);
      lg = gi + s.sl[k][i];
      ug = lg + rng.uni(0.3, 1.0);
      s.lam_lg[k][i] = qp.zl[k][i] + qp.Zl[k][i] * s.sl[k][i];
      break;
    case 4:
      s.su[k][i] = rng.uni(0.2, 1.0);
      ug = gi - s.su[k][i];
      lg = -kInf;
      s.lam_ug[k][i] = qp.zu[k][i] + qp.Zu[k][i] * s.su[k][i];
      break;
    case 5:
      lg = gi;
      ug = kInf;
      s.lam_lg[k][i] = qp.zl[k][i] * rng.uni(0.2, 0.8);
      break;
    default:
      lg = -kInf;
      ug = gi + rng.uni(0.3, 1.0);
      break;
  }
}
}  // namespace

Known make_known(const OcpQpDims& d, unsigned seed, bool psd, bool soft, bool hard, bool arrow,
                 bool sparse) {
  Known kn(d);
  OcpQpData& qp = kn.qp;
  OcpQpSolution& s = kn.sol;
  Rng rng(seed);
  random_dynamics_cost(d, qp, rng, psd, arrow, sparse);
  s.x[0] = qp.x0;
  for (int k = 0; k < d.N; ++k) {
    s.u[k] = rng.vec(d.nu[k]);
    s.x[k + 1] = qp.A[k] * s.x[k] + qp.B[k] * s.u[k] + qp.b[k];
    s.pi[k] = rng.vec(d.nx[k + 1]);
  }
  s.lam_x0 = rng.vec(d.nx[0]);
  for (int k = 0; k <= d.N; ++k) {
    const VectorXd g = qp.C[k] * s.x[k] + qp.D[k] * s.u[k];
    // at most nu[k-1]/2 active rows per stage keeps the active rows independent
    const int budget = std::max(1, (k < d.N ? d.nu[k] : d.nu[k - 1]) / 2);
    int active = 0;
    for (int i = 0; i < d.ng[k]; ++i) {
      std::vector<int> kinds = {0, 6};
      if (hard) kinds.insert(kinds.end(), {1, 2});
      if (soft) kinds.insert(kinds.end(), {3, 4, 5});
      int kind = kinds[(i * 7 + k * 3 + seed) % kinds.size()];
      if (kind >= 1 && kind <= 5 && kind != 3 && kind != 4 && active >= budget) kind = 0;
      if ((kind == 1 || kind == 2 || kind == 5)) ++active;
      make_known_row(kind, k, i, g[i], qp, s, rng);
    }
    // gradients from stationarity
    const VectorXd dl = s.lam_ug[k] - s.lam_lg[k];
    qp.q[k] = -(qp.Q[k] * s.x[k] + qp.S[k].transpose() * s.u[k] + qp.C[k].transpose() * dl);
    qp.q[k] += k > 0 ? s.pi[k - 1] : s.lam_x0;
    qp.r[k] = -(qp.R[k] * s.u[k] + qp.S[k] * s.x[k] + qp.D[k].transpose() * dl);
    if (k < d.N) {
      qp.q[k] -= qp.A[k].transpose() * s.pi[k];
      qp.r[k] -= qp.B[k].transpose() * s.pi[k];
    }
  }
  return kn;
}

// the primal and dual solutions agree to tol
void expect_same_solution(const OcpQpDims& d, const OcpQpSolution& a, const OcpQpSolution& b,
                          double tol) {
  for (int k = 0; k <= d.N; ++k) {
    expect_near(a.x[k], b.x[k], tol, "x", k);
    expect_near(a.u[k], b.u[k], tol, "u", k);
    if (k < d.N) expect_near(a.pi[k], b.pi[k], tol, "pi", k);
    expect_near(a.lam_lg[k], b.lam_lg[k], tol, "lam_lg", k);
    expect_near(a.lam_ug[k], b.lam_ug[k], tol, "lam_ug", k);
    expect_near(a.sl[k], b.sl[k], tol, "sl", k);
    expect_near(a.su[k], b.su[k], tol, "su", k);
  }
  expect_near(a.lam_x0, b.lam_x0, tol, "lam_x0", 0);
}

void expect_matches_known(const Known& kn, const OcpQpSolution& s, double tol) {
  expect_same_solution(kn.d, s, kn.sol, tol);
}

}  // namespace cablesim::qp::test
