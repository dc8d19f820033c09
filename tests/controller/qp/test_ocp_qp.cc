// tests of the OCP QP interior-point solver against dense references.
// this file and the solver sources are compiled with EIGEN_RUNTIME_NO_MALLOC
// (and without NDEBUG) so the no-allocation test can fail.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>

#include "controller/qp/ocp_qp.h"

// count every operator new while armed (catches std containers, not only Eigen).
// gcc cannot see that the replaced new/delete below are a malloc/free pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<bool> g_count_new{false};
std::atomic<long> g_news{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_count_new) ++g_news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace cablesim::qp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Rng {
  std::mt19937 gen;
  explicit Rng(unsigned seed) : gen(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  MatrixXd mat(int r, int c, double s = 1.0) {
    MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = uni(-s, s);
    return m;
  }
  VectorXd vec(int n, double s = 1.0) { return mat(n, 1, s); }
};

// arrow structure like the load-cable model: the first 4 state rows depend on
// everything, the other rows come in blocks of 3 that depend only on their own
// block and on one input each (about 20% nonzeros in [B A] at nx = 31, nu = 12).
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

// random dynamics and cost. psd: Q_k only semi-definite (rank nx/2, Gauss-Newton like).
// arrow: structured sparse dynamics (make_arrow). sparse: sparse hessian
// and constraint rows (make_sparse; psd is then ignored).
void random_dynamics_cost(const OcpQpDims& d, OcpQpData& qp, Rng& rng, bool psd, bool arrow = false,
                          bool sparse = false) {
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

// dense KKT solve of the equality-constrained QP in w = (x_0, u_0, x_1, ..., x_N):
// extra rows (stage, row, side) are treated as equalities C x + D u = bound,
// soft rows listed as violated contribute their penalty on the violation.
struct DenseRow {
  int k, i;
  bool upper;
  bool penalty;  // violated soft row (else equality)
};

struct DenseSolution {
  std::vector<VectorXd> x, u, pi;
  VectorXd lam_x0;
  std::vector<double> row_mult;  // multiplier of each equality row (ug side +, lg side -)
};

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

// optimality conditions of the QP checked with the data directly (independent
// of the solver's internals); returns the largest violation.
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

struct Size {
  int N, nx, nu, ng, ngN;
};
const Size kSizes[] = {{1, 2, 1, 0, 0}, {5, 4, 2, 3, 1}, {12, 8, 3, 6, 2}, {20, 13, 6, 10, 3},
                       {8, 31, 12, 20, 4}};

// ---------------------------------------------------------------- tests

TEST(OcpQp, UnconstrainedMatchesDenseKkt) {
  for (bool psd : {false, true}) {
    unsigned seed = 1;
    for (const Size& z : kSizes) {
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, 0, 0);
      OcpQpData qp(d);
      Rng rng(seed++);
      random_dynamics_cost(d, qp, rng, psd);
      OcpQpSolver solver(d, tight());
      OcpQpSolution s(d);
      ASSERT_EQ(solver.solve(qp, s), OcpQpStatus::success);
      EXPECT_LE(solver.stats().iterations, 1);
      expect_matches_dense(d, s, dense_solve(d, qp, {}), 1e-6);
      EXPECT_LE(kkt_violation(d, qp, s), 1e-8);
    }
  }
}

TEST(OcpQp, VaryingStageSizesMatchDenseKkt) {
  OcpQpDims d;
  d.N = 4;
  d.nx = {3, 5, 4, 6, 2};
  d.nu = {2, 1, 3, 2, 0};
  d.ng = {0, 0, 0, 0, 0};
  OcpQpData qp(d);
  Rng rng(7);
  random_dynamics_cost(d, qp, rng, false);
  OcpQpSolver solver(d, tight());
  OcpQpSolution s(d);
  ASSERT_EQ(solver.solve(qp, s), OcpQpStatus::success);
  expect_matches_dense(d, s, dense_solve(d, qp, {}), 1e-6);
}

// rows loose around the unconstrained solution (some sides infinite, some hard)
void make_inactive_rows(const OcpQpDims& d, OcpQpData& qp, const DenseSolution& ref, Rng& rng) {
  for (int k = 0; k <= d.N; ++k) {
    const VectorXd g = qp.C[k] * ref.x[k] + qp.D[k] * ref.u[k];
    for (int i = 0; i < d.ng[k]; ++i) {
      const int kind = (i + k) % 4;
      qp.lg[k][i] = kind == 1 ? -kInf : g[i] - rng.uni(0.5, 2.0);
      qp.ug[k][i] = kind == 2 ? kInf : g[i] + rng.uni(0.5, 2.0);
      qp.hard[k][i] = kind == 3;
      qp.zl[k][i] = qp.zu[k][i] = 10.0;
      qp.Zl[k][i] = qp.Zu[k][i] = 1.0;
    }
  }
}

TEST(OcpQp, InactiveConstraintsMatchDenseKkt) {
  unsigned seed = 11;
  for (const Size& z : kSizes) {
    const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
    OcpQpData qp(d);
    Rng rng(seed++);
    random_dynamics_cost(d, qp, rng, false);
    const DenseSolution ref = dense_solve(d, qp, {});
    make_inactive_rows(d, qp, ref, rng);
    OcpQpSolver solver(d, tight());
    OcpQpSolution s(d);
    ASSERT_EQ(solver.solve(qp, s), OcpQpStatus::success) << z.nx;
    expect_matches_dense(d, s, ref, 1e-6);
    for (int k = 0; k <= d.N; ++k) {
      if (d.ng[k] == 0) continue;
      EXPECT_LE(s.lam_lg[k].maxCoeff(), 1e-8);
      EXPECT_LE(s.lam_ug[k].maxCoeff(), 1e-8);
      EXPECT_LE(s.sl[k].maxCoeff(), 1e-8);
      EXPECT_LE(s.su[k].maxCoeff(), 1e-8);
    }
    EXPECT_LE(kkt_violation(d, qp, s), 1e-8);
    EXPECT_LE(solver.stats().max_violation, 0.0);
  }
}

// a QP with a known primal-dual solution: pick x*, u* on the dynamics, pi*,
// the row activities, then choose q, r and the bounds so the KKT conditions hold.
// row kinds: 0 inactive, 1 hard lower active, 2 hard upper active, 3 soft lower
// violated, 4 soft upper violated, 5 soft lower at the bound (0 < lam < zl),
// 6 soft row inactive with one infinite side.
struct Known {
  OcpQpDims d;
  OcpQpData qp;
  OcpQpSolution sol;
  Known(const OcpQpDims& dims) : d(dims), qp(dims), sol(dims) {}
};

Known make_known(const OcpQpDims& d, unsigned seed, bool psd, bool soft, bool hard,
                 bool arrow = false, bool sparse = false) {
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
          lg = g[i] - rng.uni(0.3, 1.0);
          ug = g[i] + rng.uni(0.3, 1.0);
          break;
        case 1:
          lg = g[i];
          ug = g[i] + rng.uni(0.3, 1.0);
          s.lam_lg[k][i] = rng.uni(0.3, 2.0);
          break;
        case 2:
          lg = (i % 2) ? -kInf : g[i] - rng.uni(0.3, 1.0);
          ug = g[i];
          s.lam_ug[k][i] = rng.uni(0.3, 2.0);
          break;
        case 3:
          s.sl[k][i] = rng.uni(0.2, 1.0);
          lg = g[i] + s.sl[k][i];
          ug = lg + rng.uni(0.3, 1.0);
          s.lam_lg[k][i] = qp.zl[k][i] + qp.Zl[k][i] * s.sl[k][i];
          break;
        case 4:
          s.su[k][i] = rng.uni(0.2, 1.0);
          ug = g[i] - s.su[k][i];
          lg = -kInf;
          s.lam_ug[k][i] = qp.zu[k][i] + qp.Zu[k][i] * s.su[k][i];
          break;
        case 5:
          lg = g[i];
          ug = kInf;
          s.lam_lg[k][i] = qp.zl[k][i] * rng.uni(0.2, 0.8);
          break;
        default:
          lg = -kInf;
          ug = g[i] + rng.uni(0.3, 1.0);
          break;
      }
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

// the active set of the known solution, as rows for the dense KKT reference
std::vector<DenseRow> active_rows(const Known& kn) {
  std::vector<DenseRow> rows;
  for (int k = 0; k <= kn.d.N; ++k)
    for (int i = 0; i < kn.d.ng[k]; ++i) {
      if (kn.sol.sl[k][i] > 0) rows.push_back({k, i, false, true});
      else if (kn.sol.su[k][i] > 0) rows.push_back({k, i, true, true});
      else if (kn.sol.lam_lg[k][i] > 0) rows.push_back({k, i, false, false});
      else if (kn.sol.lam_ug[k][i] > 0) rows.push_back({k, i, true, false});
    }
  return rows;
}

void run_known(bool psd, bool soft, bool hard, unsigned seed0) {
  unsigned seed = seed0;
  for (const Size& z : kSizes) {
    if (z.ng == 0) continue;
    const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
    const Known kn = make_known(d, seed++, psd, soft, hard);
    // the dense KKT on the known active set reproduces the constructed solution
    const auto rows = active_rows(kn);
    const DenseSolution ref = dense_solve(d, kn.qp, rows);
    expect_matches_dense(d, kn.sol, ref, 1e-8);
    for (size_t j = 0; j < rows.size(); ++j) {
      if (rows[j].penalty) continue;
      const double lam = rows[j].upper ? kn.sol.lam_ug[rows[j].k][rows[j].i]
                                       : -kn.sol.lam_lg[rows[j].k][rows[j].i];
      EXPECT_NEAR(ref.row_mult[j], lam, 1e-8);
    }
    OcpQpSolver solver(d, tight());
    OcpQpSolution s(d);
    ASSERT_EQ(solver.solve(kn.qp, s), OcpQpStatus::success) << "nx " << z.nx;
    expect_matches_known(kn, s, 1e-6);
    EXPECT_LE(kkt_violation(d, kn.qp, s), 1e-8);
    EXPECT_LE(solver.stats().res_complementarity, 1e-12);
    EXPECT_LE(solver.stats().iterations, 40);
  }
}

TEST(OcpQp, ActiveHardConstraintsMatchKnownSolution) { run_known(false, false, true, 100); }
TEST(OcpQp, ActiveSoftConstraintsMatchKnownSolution) { run_known(false, true, false, 200); }
TEST(OcpQp, MixedConstraintsSemidefiniteHessian) { run_known(true, true, true, 300); }

// sparse [B A] takes the column-sparse Riccati products
TEST(OcpQp, StructuredSparseDynamicsMatchReferences) {
  const Size sizes[] = {{6, 31, 12, 10, 3}, {10, 49, 16, 20, 4}};
  unsigned seed = 400;
  for (const Size& z : sizes) {
    const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
    for (bool psd : {false, true}) {
      const Known kn = make_known(d, seed++, psd, true, true, true);
      const double nnz = (kn.qp.A[0].array() != 0).count() + (kn.qp.B[0].array() != 0).count();
      ASSERT_LT(nnz, 0.3 * z.nx * (z.nx + z.nu));
      OcpQpSolver solver(d, tight());
      OcpQpSolution s(d);
      ASSERT_EQ(solver.solve(kn.qp, s), OcpQpStatus::success);
      expect_matches_known(kn, s, 1e-6);
      EXPECT_LE(kkt_violation(d, kn.qp, s), 1e-8);
    }
    // unconstrained: the dense KKT
    OcpQpData qp(OcpQpDims::uniform(z.N, z.nx, z.nu, 0, 0));
    Rng rng(seed++);
    const auto d0 = OcpQpDims::uniform(z.N, z.nx, z.nu, 0, 0);
    random_dynamics_cost(d0, qp, rng, true, true);
    OcpQpSolver solver(d0, tight());
    OcpQpSolution s(d0);
    ASSERT_EQ(solver.solve(qp, s), OcpQpStatus::success);
    expect_matches_dense(d0, s, dense_solve(d0, qp, {}), 1e-6);
  }
}

// a declared structure replaces the scans: solve() and the real-time step
// give what they give without it, with sparse and with dense hessians, so
// does stage_gradient(), and outside_structure() counts the data's nonzeros
// the pattern lacks
TEST(OcpQp, DeclaredStructureGivesTheScannedResult) {
  const Size sizes[] = {{6, 31, 12, 10, 3}, {5, 49, 16, 20, 4}};
  unsigned seed = 450;
  for (const Size& z : sizes)
    for (bool sparse : {false, true}) {
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
      Known kn = make_known(d, seed++, !sparse, true, true, true, sparse);
      OcpQpSolver scan(d, tight()), declared(d, tight());
      declared.set_structure(kn.qp);
      EXPECT_EQ(declared.outside_structure(kn.qp), 0);
      EXPECT_EQ(scan.outside_structure(kn.qp), -1);  // nothing declared
      OcpQpSolution a(d), b(d);
      ASSERT_EQ(scan.solve(kn.qp, a), OcpQpStatus::success);
      ASSERT_EQ(declared.solve(kn.qp, b), OcpQpStatus::success);
      EXPECT_EQ(scan.stats().iterations, declared.stats().iterations);
      expect_matches_known(kn, b, 1e-6);
      expect_same_solution(d, a, b, 1e-6);
      // a real-time step from the solution, fed back a moved x0
      Rng rng(seed);
      const VectorXd x0 = kn.qp.x0 + rng.vec(d.nx[0], 0.05);
      ASSERT_EQ(scan.prepare(kn.qp, a), OcpQpStatus::success);
      ASSERT_EQ(declared.prepare(kn.qp, b), OcpQpStatus::success);
      EXPECT_EQ(scan.stats().step_length, declared.stats().step_length);
      ASSERT_EQ(scan.feedback(x0, a), OcpQpStatus::success);
      ASSERT_EQ(declared.feedback(x0, b), OcpQpStatus::success);
      expect_same_solution(d, a, b, 1e-6);
      // the stage gradient at zero, by the structure and by the dense blocks
      for (const int k : {0, 2, d.N}) {
        const VectorXd dlam = rng.vec(d.ng[k]);
        const VectorXd* pp = k > 0 ? &kn.sol.pi[k - 1] : nullptr;
        const VectorXd* pk = k < d.N ? &kn.sol.pi[k] : nullptr;
        VectorXd eu = kn.qp.r[k] + kn.qp.D[k].transpose() * dlam;
        VectorXd ex = kn.qp.q[k] + kn.qp.C[k].transpose() * dlam;
        if (pp) ex -= *pp;
        if (pk) {
          eu += kn.qp.B[k].transpose() * *pk;
          ex += kn.qp.A[k].transpose() * *pk;
        }
        for (const OcpQpSolver* solver : {&scan, &declared}) {
          VectorXd gu(d.nu[k]), gx(d.nx[k]);
          solver->stage_gradient(kn.qp, k, dlam, pp, pk, gu, gx);
          expect_near(gu, eu, 1e-12, "gradient u", k);
          expect_near(gx, ex, 1e-12, "gradient x", k);
        }
      }
      // entries missing from the pattern are counted (a constraint entry, a
      // hessian entry below the diagonal)
      OcpQpData pattern = kn.qp;
      Eigen::Index i = 0, j = 0;  // the first nonzero of C_1 (column-major)
      while (kn.qp.C[1](i, j) == 0.0) {
        if (++i == kn.qp.C[1].rows()) {
          i = 0;
          ++j;
        }
      }
      pattern.C[1](i, j) = 0.0;
      Eigen::Index r = 1, c = 0;  // the first nonzero below the diagonal of Q_2
      while (kn.qp.Q[2](r, c) == 0.0) {
        if (++c == r) {
          c = 0;
          ++r;
        }
      }
      pattern.Q[2](r, c) = pattern.Q[2](c, r) = 0.0;
      declared.set_structure(pattern);
      EXPECT_EQ(declared.outside_structure(kn.qp), 2);
      if (sparse) {
        // sparse stages go by the lists: the entries the pattern lacks are
        // not read, the QP solved is the one without them
        OcpQpData dropped = kn.qp;
        dropped.C[1](i, j) = 0.0;
        dropped.Q[2](r, c) = dropped.Q[2](c, r) = 0.0;
        ASSERT_EQ(scan.solve(dropped, a), OcpQpStatus::success);
        ASSERT_EQ(declared.solve(kn.qp, b), OcpQpStatus::success);
        expect_same_solution(d, a, b, 1e-6);
      }
      // back to the scans
      declared.clear_structure();
      EXPECT_EQ(declared.outside_structure(kn.qp), -1);
      ASSERT_EQ(declared.solve(kn.qp, b), OcpQpStatus::success);
      expect_matches_known(kn, b, 1e-6);
      // a pattern of the wrong sizes
      OcpQpData bad = kn.qp;
      bad.Q[0].resize(2, 2);
      EXPECT_THROW(declared.set_structure(bad), std::invalid_argument);
      EXPECT_THROW(declared.outside_structure(bad), std::invalid_argument);
    }
}

// stages with one pattern of [D C] share one copy of its columns; a stage
// with another pattern in between starts a new copy. the declared solver
// still solves the QP the scans solve
TEST(OcpQp, DeclaredStructureSharedByStages) {
  const auto d = OcpQpDims::uniform(6, 31, 12, 10, 3);
  const Known kn = make_known(d, 470, false, true, false, true, true);
  OcpQpData qp = kn.qp;
  for (int k = 0; k < d.N; ++k) {
    qp.C[k] = kn.qp.C[1];
    qp.D[k] = kn.qp.D[1];
  }
  // stage 3: its first nonzero of C (column-major) dropped
  Eigen::Index i = 0, j = 0;
  while (qp.C[3](i, j) == 0.0)
    if (++i == qp.C[3].rows()) i = 0, ++j;
  qp.C[3](i, j) = 0.0;
  OcpQpSolver scan(d, tight()), declared(d, tight());
  declared.set_structure(qp);
  EXPECT_EQ(declared.outside_structure(qp), 0);
  OcpQpSolution a(d), b(d);
  ASSERT_EQ(scan.solve(qp, a), OcpQpStatus::success);
  ASSERT_EQ(declared.solve(qp, b), OcpQpStatus::success);
  expect_same_solution(d, a, b, 1e-6);
  Rng rng(471);
  const VectorXd x0 = qp.x0 + rng.vec(d.nx[0], 0.05);
  ASSERT_EQ(scan.prepare(qp, a), OcpQpStatus::success);
  ASSERT_EQ(declared.prepare(qp, b), OcpQpStatus::success);
  ASSERT_EQ(scan.feedback(x0, a), OcpQpStatus::success);
  ASSERT_EQ(declared.feedback(x0, b), OcpQpStatus::success);
  expect_same_solution(d, a, b, 1e-6);
}

TEST(OcpQp, SoftViolationReported) {
  const auto d = OcpQpDims::uniform(6, 4, 2, 3, 1);
  const Known kn = make_known(d, 17, false, true, false);
  OcpQpSolver solver(d, tight());
  OcpQpSolution s(d);
  ASSERT_EQ(solver.solve(kn.qp, s), OcpQpStatus::success);
  double smax = 0;
  for (int k = 0; k <= d.N; ++k)
    if (d.ng[k]) smax = std::max({smax, kn.sol.sl[k].maxCoeff(), kn.sol.su[k].maxCoeff()});
  ASSERT_GT(smax, 0.1);
  EXPECT_NEAR(solver.stats().max_violation, smax, 1e-7);
}

TEST(OcpQp, ChangingOnlyX0Resolves) {
  const auto d = OcpQpDims::uniform(10, 6, 3, 4, 2);
  Known kn = make_known(d, 23, false, true, true);
  OcpQpSolver solver(d, tight());
  OcpQpSolution s(d);
  ASSERT_EQ(solver.solve(kn.qp, s), OcpQpStatus::success);
  expect_matches_known(kn, s, 1e-6);
  // new initial state, nothing else touched: still optimal, and different
  Rng rng(5);
  const VectorXd x_old = s.x[3];
  kn.qp.x0 += rng.vec(d.nx[0], 0.3);
  ASSERT_EQ(solver.solve(kn.qp, s), OcpQpStatus::success);
  EXPECT_LE((s.x[0] - kn.qp.x0).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_LE(kkt_violation(d, kn.qp, s), 1e-8);
  EXPECT_GT((s.x[3] - x_old).norm(), 1e-3);
  // unconstrained problem: compare against the dense reference for several x0
  const auto d0 = OcpQpDims::uniform(8, 5, 2, 0, 0);
  OcpQpData qp0(d0);
  random_dynamics_cost(d0, qp0, rng, true);
  OcpQpSolver solver0(d0, tight());
  OcpQpSolution s0(d0);
  for (int rep = 0; rep < 3; ++rep) {
    qp0.x0 = rng.vec(d0.nx[0]);
    ASSERT_EQ(solver0.solve(qp0, s0), OcpQpStatus::success);
    expect_matches_dense(d0, s0, dense_solve(d0, qp0, {}), 1e-6);
  }
}

TEST(OcpQp, WarmStartReducesIterations) {
  const auto d = OcpQpDims::uniform(20, 13, 6, 10, 3);
  Known kn = make_known(d, 41, false, true, true);
  OcpQpOptions o;  // default tolerances (as used by the NMPC)
  OcpQpSolver cold(d, o);
  OcpQpSolution s(d);
  ASSERT_EQ(cold.solve(kn.qp, s), OcpQpStatus::success);
  // small change of the initial state, as between two control steps
  Rng rng(3);
  kn.qp.x0 += rng.vec(d.nx[0], 1e-3);
  OcpQpSolution s_cold(d);
  ASSERT_EQ(cold.solve(kn.qp, s_cold), OcpQpStatus::success);
  o.warm_start = true;
  OcpQpSolver warm(d, o);
  ASSERT_EQ(warm.solve(kn.qp, s), OcpQpStatus::success);
  EXPECT_LT(warm.stats().iterations, cold.stats().iterations);
  for (int k = 0; k <= d.N; ++k) {
    expect_near(s.x[k], s_cold.x[k], 1e-6, "x", k);
    expect_near(s.u[k], s_cold.u[k], 1e-6, "u", k);
  }
}

// solve_cold() starts cold whatever the options say: on a warm-start solver
// whose solution holds the previous QP's iterate it takes the very steps of
// a cold-start solver
TEST(OcpQp, SolveColdIgnoresTheWarmStartOption) {
  const auto d = OcpQpDims::uniform(20, 13, 6, 10, 3);
  Known kn = make_known(d, 41, false, true, true);
  OcpQpOptions o;
  OcpQpSolver cold(d, o);
  o.warm_start = true;
  OcpQpSolver warm(d, o);
  OcpQpSolution s_warm(d), s_cold(d);
  ASSERT_EQ(warm.solve(kn.qp, s_warm), OcpQpStatus::success);
  Rng rng(3);
  kn.qp.x0 += rng.vec(d.nx[0], 1e-3);
  ASSERT_EQ(cold.solve(kn.qp, s_cold), OcpQpStatus::success);
  ASSERT_EQ(warm.solve_cold(kn.qp, s_warm), OcpQpStatus::success);
  EXPECT_EQ(warm.stats().iterations, cold.stats().iterations);
  for (int k = 0; k <= d.N; ++k) {
    EXPECT_TRUE(s_warm.x[k] == s_cold.x[k]) << "x " << k;
    EXPECT_TRUE(s_warm.lam_lg[k] == s_cold.lam_lg[k]) << "lam_lg " << k;
  }
  // and solve() of the same solver still starts warm (fewer iterations)
  ASSERT_EQ(warm.solve(kn.qp, s_warm), OcpQpStatus::success);
  EXPECT_LT(warm.stats().iterations, cold.stats().iterations);
}

TEST(OcpQp, NanDataDetected) {
  const auto d = OcpQpDims::uniform(5, 4, 2, 3, 1);
  for (int which = 0; which < 5; ++which) {
    Known kn = make_known(d, 51, false, true, true);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    switch (which) {
      case 0: kn.qp.Q[2](1, 1) = nan; break;
      case 1: kn.qp.A[3](0, 2) = nan; break;
      case 2: kn.qp.x0[1] = nan; break;
      case 3: kn.qp.lg[1][0] = nan; break;
      default: kn.qp.C[4](1, 0) = nan; break;
    }
    OcpQpSolver solver(d);
    OcpQpSolution s(d);
    EXPECT_EQ(solver.solve(kn.qp, s), OcpQpStatus::nan_detected) << which;
    EXPECT_EQ(solver.stats().status, OcpQpStatus::nan_detected);
  }
}

TEST(OcpQp, IterationCapReported) {
  const auto d = OcpQpDims::uniform(8, 6, 3, 4, 2);
  const Known kn = make_known(d, 61, false, true, true);
  OcpQpOptions o;
  o.max_iterations = 1;
  OcpQpSolver solver(d, o);
  OcpQpSolution s(d);
  EXPECT_EQ(solver.solve(kn.qp, s), OcpQpStatus::max_iterations);
  EXPECT_EQ(solver.stats().iterations, 1);
  EXPECT_GT(solver.stats().res_complementarity, o.tol_complementarity);
}

TEST(OcpQp, InvalidInputAndFactorisationFailure) {
  const auto d = OcpQpDims::uniform(4, 3, 2, 2, 1);
  {
    Known kn = make_known(d, 71, false, true, true);
    kn.qp.B[1].resize(3, 1);  // wrong block size
    OcpQpSolver solver(d);
    OcpQpSolution s(d);
    EXPECT_EQ(solver.solve(kn.qp, s), OcpQpStatus::invalid_input);
  }
  {
    Known kn = make_known(d, 71, false, true, true);
    kn.qp.hard[2][0] = false;
    kn.qp.Zl[2][0] = -1.0;  // negative penalty
    OcpQpSolver solver(d);
    OcpQpSolution s(d);
    EXPECT_EQ(solver.solve(kn.qp, s), OcpQpStatus::invalid_input);
  }
  {
    Known kn = make_known(d, 71, false, true, true);
    kn.qp.lg[1][1] = 2.0;
    kn.qp.ug[1][1] = 1.0;  // lg > ug
    OcpQpSolver solver(d);
    OcpQpSolution s(d);
    EXPECT_EQ(solver.solve(kn.qp, s), OcpQpStatus::invalid_input);
  }
  {
    // concave in u: R + B^T P B is not positive definite
    const auto d0 = OcpQpDims::uniform(4, 3, 2, 0, 0);
    OcpQpData qp(d0);
    Rng rng(2);
    random_dynamics_cost(d0, qp, rng, false);
    qp.R[1] = -10.0 * Eigen::MatrixXd::Identity(2, 2);
    OcpQpSolver solver(d0);
    OcpQpSolution s(d0);
    EXPECT_EQ(solver.solve(qp, s), OcpQpStatus::factorization_failed);
  }
  EXPECT_THROW(OcpQpSolver(OcpQpDims::uniform(0, 3, 2, 0, 0)), std::invalid_argument);
  OcpQpOptions bad;
  bad.tau = 1.5;
  EXPECT_THROW(OcpQpSolver(d, bad), std::invalid_argument);
}

TEST(OcpQp, RegularizationHandlesSingularInputHessian) {
  // cost only on x_N and B_k square: after one stage P = 0, so R + B^T P B = 0
  const auto d = OcpQpDims::uniform(4, 2, 2, 0, 0);
  OcpQpData qp(d);
  Rng rng(13);
  random_dynamics_cost(d, qp, rng, false);
  for (int k = 0; k <= d.N; ++k) {
    qp.Q[k].setZero();
    qp.S[k].setZero();
    qp.R[k].setZero();
    qp.q[k].setZero();
    qp.r[k].setZero();
  }
  qp.Q[d.N].setIdentity();
  OcpQpOptions o = tight();
  OcpQpSolver plain(d, o);
  OcpQpSolution s(d);
  EXPECT_EQ(plain.solve(qp, s), OcpQpStatus::factorization_failed);
  o.regularization = 1e-9;
  OcpQpSolver reg(d, o);
  ASSERT_EQ(reg.solve(qp, s), OcpQpStatus::success);
  // the terminal state reaches the origin, the cost minimum
  EXPECT_LE(s.x[d.N].norm(), 1e-6);
}

TEST(OcpQp, InfeasibleHardConstraintsNotSuccess) {
  // u_0[0] >= 1 and u_0[0] <= 0 as two hard rows
  const auto d = OcpQpDims::uniform(3, 2, 1, 2, 0);
  OcpQpData qp(d);
  Rng rng(9);
  random_dynamics_cost(d, qp, rng, false);
  qp.C[0].setZero();
  qp.D[0].setOnes();
  qp.lg[0][0] = 1.0;
  qp.ug[0][1] = 0.0;
  qp.hard[0].setConstant(true);
  OcpQpSolver solver(d);
  OcpQpSolution s(d);
  const OcpQpStatus st = solver.solve(qp, s);
  EXPECT_NE(st, OcpQpStatus::success);
  EXPECT_GT(solver.stats().res_inequality + solver.stats().max_violation, 1e-3);
}

TEST(OcpQp, SolveDoesNotAllocate) {
  // includes the 10-UAV sizes (nx 103, nu 40, ng 140), cold and warm, dense
  // and structured sparse dynamics
  const Size sizes[] = {{6, 8, 3, 6, 2}, {3, 103, 40, 140, 20}, {3, 103, 40, 140, 20}};
  for (const Size& z : sizes) {
    const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
    Known kn = make_known(d, 81, true, true, true, &z == &sizes[2]);
    OcpQpOptions o;
    OcpQpSolver solver(d, o);
    OcpQpSolution s(d);
    OcpQpStatus st[3];
    for (int pass = 0; pass < 3; ++pass) {
      if (pass == 2) {
        o.warm_start = true;
        solver.set_options(o);
        kn.qp.x0[0] += 1e-3;
      }
      g_news = 0;
      g_count_new = true;
      Eigen::internal::set_is_malloc_allowed(false);
      st[pass] = solver.solve(kn.qp, s);
      Eigen::internal::set_is_malloc_allowed(true);
      g_count_new = false;
      EXPECT_EQ(g_news.load(), 0) << "pass " << pass;
    }
    for (auto v : st) EXPECT_EQ(v, OcpQpStatus::success) << to_string(v);
    // the real-time step
    g_news = 0;
    g_count_new = true;
    Eigen::internal::set_is_malloc_allowed(false);
    const OcpQpStatus sp = solver.prepare(kn.qp, s);
    const OcpQpStatus sf = solver.feedback(kn.qp.x0, s);
    Eigen::internal::set_is_malloc_allowed(true);
    g_count_new = false;
    EXPECT_EQ(g_news.load(), 0) << "real-time step";
    EXPECT_EQ(sp, OcpQpStatus::success) << to_string(sp);
    EXPECT_EQ(sf, OcpQpStatus::success) << to_string(sf);
  }
}

// ---------------------------------------------------------------- real-time mode

// a QP is solved by one Newton step: prepared at one x0, fed back another, the
// step must be the exact solution at the second (the x_0 gain of stage 0)
TEST(OcpQpRealTime, OneStepSolvesUnconstrainedQpAtTheFedBackState) {
  unsigned seed = 501;
  for (bool arrow : {false, true})
    for (const Size& z : kSizes) {
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, 0, 0);
      OcpQpData qp(d);
      Rng rng(seed++);
      random_dynamics_cost(d, qp, rng, false, arrow);
      const VectorXd x0 = qp.x0;
      qp.x0 = x0 + rng.vec(d.nx[0]);  // the prediction the step is prepared at
      OcpQpSolver solver(d, tight());
      OcpQpSolution s(d);
      ASSERT_EQ(solver.prepare(qp, s), OcpQpStatus::success);
      ASSERT_EQ(solver.feedback(x0, s), OcpQpStatus::success);
      EXPECT_EQ(solver.stats().iterations, 1);
      EXPECT_EQ(solver.stats().step_length, 1.0);
      qp.x0 = x0;
      expect_matches_dense(d, s, dense_solve(d, qp, {}), 1e-6);
    }
}

// the QP of kn with x0 moved (so the active set changes), solved into s: the
// start point of the real-time tests below
OcpQpData solve_neighbour(const Known& kn, unsigned seed, OcpQpSolver& solver, OcpQpSolution& s) {
  OcpQpData pred = kn.qp;
  Rng rng(seed);
  pred.x0 = kn.qp.x0 + rng.vec(static_cast<int>(kn.qp.x0.size()), 0.1);
  EXPECT_EQ(solver.solve(pred, s), OcpQpStatus::success);
  return pred;
}

// repeated real-time steps converge to the solution of QPs with active hard
// and soft rows: started from the solution of a neighbouring QP (x0 moved,
// so the active set changes), solved only to the barrier floor, each step
// prepared at the x_0 of the iterate (as the NMPC does: its linearisation
// point) and fed back the true x0. the floor is lowered once the active set
// has settled (one step per call does not need more than 20 of each).
TEST(OcpQpRealTime, RepeatedStepsConvergeToTheKnownSolution) {
  unsigned seed = 601;
  for (bool arrow : {false, true})
    for (const Size& z : kSizes) {
      if (z.ng == 0) continue;
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
      const Known kn = make_known(d, seed++, true, true, true, arrow);
      OcpQpOptions o;
      o.rt_mu_min = o.tol_complementarity = 1e-3;
      OcpQpSolver solver(d, o);
      OcpQpSolution s(d);
      OcpQpData pred = solve_neighbour(kn, seed, solver, s);
      for (int step = 0; step < 40; ++step) {
        if (step == 20) {
          o.rt_mu_min = 1e-13;
          solver.set_options(o);
        }
        pred.x0 = s.x[0];
        ASSERT_EQ(solver.prepare(pred, s), OcpQpStatus::success) << "step " << step;
        ASSERT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success) << "step " << step;
      }
      expect_matches_known(kn, s, 1e-6);
      EXPECT_GT(solver.stats().step_length, 0.99) << "nx " << z.nx;
    }
}

// the lagrangian gradient is linear in the primal and dual variables, so a
// Newton step of length alpha leaves (1 - alpha) of it: checks the step of
// every multiplier, the dynamics' ones included (taken from the next stage's
// stationarity). started from the solution of a neighbouring QP (active hard
// and soft rows), one step at the prepared x0; the residual of the new point
// is that of the next prepare()
TEST(OcpQpRealTime, StepScalesTheStationarityResidual) {
  unsigned seed = 701;
  for (bool arrow : {false, true})
    for (const Size& z : kSizes) {
      if (z.ng == 0) continue;
      const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
      const Known kn = make_known(d, seed++, false, true, true, arrow);
      OcpQpOptions o;
      o.tol_complementarity = 1e-3;
      OcpQpSolver solver(d, o);
      OcpQpSolution s(d);
      solve_neighbour(kn, seed, solver, s);
      ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
      const double r0 = solver.stats().res_stationarity;
      ASSERT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success);
      const double alpha = solver.stats().step_length;
      ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
      const double r1 = solver.stats().res_stationarity;
      EXPECT_GT(r0, 1e-6) << "nx " << z.nx;  // the step has something to do
      EXPECT_LE(r1, (1 - alpha) * r0 + 1e-9 * (1 + r0)) << "nx " << z.nx << " alpha " << alpha;
    }
}

// the duals of stage k of a and b (pi_k, and pi_{k-1} with prev) are equal
bool same_duals(const OcpQpSolution& a, const OcpQpSolution& b, int k, bool prev) {
  bool same = a.lam_lg[k] == b.lam_lg[k] && a.lam_ug[k] == b.lam_ug[k] && a.sl[k] == b.sl[k] &&
              a.su[k] == b.su[k] && a.tl[k] == b.tl[k] && a.tu[k] == b.tu[k] &&
              a.lam_sl[k] == b.lam_sl[k] && a.lam_su[k] == b.lam_su[k];
  if (k < static_cast<int>(a.pi.size())) same = same && a.pi[k] == b.pi[k];
  if (prev && k > 0) same = same && a.pi[k - 1] == b.pi[k - 1];
  return same;
}

// a writer that copies the stages of src into dst when asked (dst starts as
// NaN everywhere but x0, so a stage read before it is written fails the
// step) and records the order
struct CopyWriter final : OcpQpStageWriter {
  CopyWriter(const OcpQpData& s, OcpQpData& d) : src(s), dst(d) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (auto* blocks : {&dst.A, &dst.B, &dst.Q, &dst.S, &dst.R, &dst.C, &dst.D})
      for (MatrixXd& m : *blocks) m.setConstant(nan);
    for (auto* vecs : {&dst.b, &dst.q, &dst.r, &dst.lg, &dst.ug, &dst.zl, &dst.zu, &dst.Zl, &dst.Zu})
      for (VectorXd& v : *vecs) v.setConstant(nan);
    dst.x0 = src.x0;
  }
  void write_stage(int k) override {
    order.push_back(k);
    const size_t i = static_cast<size_t>(k);
    if (i < src.A.size()) {
      dst.A[i] = src.A[i];
      dst.B[i] = src.B[i];
      dst.b[i] = src.b[i];
    }
    for (auto blocks : {&OcpQpData::Q, &OcpQpData::S, &OcpQpData::R, &OcpQpData::C, &OcpQpData::D})
      (dst.*blocks)[i] = (src.*blocks)[i];
    for (auto vecs : {&OcpQpData::q, &OcpQpData::r, &OcpQpData::lg, &OcpQpData::ug, &OcpQpData::zl,
                       &OcpQpData::zu, &OcpQpData::Zl, &OcpQpData::Zu})
      (dst.*vecs)[i] = (src.*vecs)[i];
    dst.hard[i] = src.hard[i];
  }
  const OcpQpData& src;
  OcpQpData& dst;
  std::vector<int> order;
};

// prepare() with a writer reads every stage only after the writer wrote it,
// in the order N to 0, and takes the same step as with the data written
// before; a failure stops the pass at the failed stage
TEST(OcpQpRealTime, WriterBuildsTheDataStageByStage) {
  unsigned seed = 801;
  for (const Size& z : kSizes) {
    if (z.ng == 0) continue;
    const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
    const Known kn = make_known(d, seed++, false, true, true);
    OcpQpSolver solver(d);
    OcpQpSolution start(d);
    solve_neighbour(kn, seed, solver, start);
    OcpQpSolution s = start, w = start;
    ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
    ASSERT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success);
    OcpQpData built(d);
    CopyWriter writer(kn.qp, built);
    ASSERT_EQ(solver.prepare(built, w, &writer), OcpQpStatus::success);
    ASSERT_EQ(solver.feedback(kn.qp.x0, w), OcpQpStatus::success);
    ASSERT_EQ(writer.order.size(), static_cast<size_t>(d.N + 1));
    for (int k = 0; k <= d.N; ++k) {
      EXPECT_EQ(writer.order[k], d.N - k);
      EXPECT_TRUE(s.x[k] == w.x[k] && s.u[k] == w.u[k] && same_duals(s, w, k, false))
          << "nx " << z.nx << " stage " << k;
    }
    // a NaN in stage 2: the pass stops there, stages 1 and 0 stay unwritten
    OcpQpData bad = kn.qp;
    bad.Q[2](0, 0) = std::numeric_limits<double>::quiet_NaN();
    CopyWriter stop(bad, built);
    OcpQpSolution f = start;
    EXPECT_EQ(solver.prepare(built, f, &stop), OcpQpStatus::nan_detected);
    ASSERT_FALSE(stop.order.empty());
    EXPECT_EQ(stop.order.back(), 2) << "nx " << z.nx;
  }
}

// a writer that writes the stages as CopyWriter does and sets the matrices
// of a stage back to NaN once the next stage is asked for (and at done()):
// what OcpQpStageWriter allows when the solver does not read the matrices
// after loading them
struct PoisonWriter final : OcpQpStageWriter {
  PoisonWriter(const OcpQpData& s, OcpQpData& d) : copy(s, d) {}
  void done() {
    if (at < 0) return;
    const size_t i = static_cast<size_t>(at);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (i < copy.dst.A.size()) {
      copy.dst.A[i].setConstant(nan);
      copy.dst.B[i].setConstant(nan);
    }
    for (auto blocks : {&OcpQpData::Q, &OcpQpData::S, &OcpQpData::R, &OcpQpData::C, &OcpQpData::D})
      (copy.dst.*blocks)[i].setConstant(nan);
    at = -1;
  }
  void write_stage(int k) override {
    done();
    copy.write_stage(k);
    at = k;
  }
  CopyWriter copy;
  int at = -1;
};

// with a declared structure whose stages are packed, prepare() and
// feedback() read the data's matrices of a stage only until the next stage
// is written: a writer that sets them to NaN then takes the same step.
// without a declared structure they are read later too
TEST(OcpQpRealTime, PackedStagesReadTheMatricesOnlyWhileLoading) {
  const Size z{6, 31, 12, 10, 3};
  const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
  Known kn = make_known(d, 870, false, true, true, true, true);
  OcpQpSolver solver(d);
  EXPECT_TRUE(solver.matrices_read_after_load());
  solver.set_structure(kn.qp);
  ASSERT_FALSE(solver.matrices_read_after_load());
  OcpQpSolution start(d);
  solve_neighbour(kn, 871, solver, start);
  OcpQpSolution s = start, w = start;
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  const double predicted = solver.stats().step_length;
  const VectorXd x0 = kn.qp.x0 + Rng(872).vec(d.nx[0], 0.05);
  ASSERT_EQ(solver.feedback(x0, s), OcpQpStatus::success);
  OcpQpData built(d);
  PoisonWriter writer(kn.qp, built);
  ASSERT_EQ(solver.prepare(built, w, &writer), OcpQpStatus::success);
  writer.done();
  EXPECT_TRUE(std::isnan(built.A[1](0, 0)) && std::isnan(built.C[3](0, 0)));
  EXPECT_EQ(solver.stats().step_length, predicted);
  ASSERT_EQ(solver.feedback(x0, w), OcpQpStatus::success);
  for (int k = 0; k <= d.N; ++k) {
    EXPECT_TRUE(s.x[k] == w.x[k] && s.u[k] == w.u[k] && same_duals(s, w, k, false)) << "stage " << k;
  }
  solver.clear_structure();
  EXPECT_TRUE(solver.matrices_read_after_load());
}

// a writer (as CopyWriter) that checks, when stage k is asked for, that the
// duals the solver holds for it are those of a reference (the update a
// feedback deferred must be done before the writer and the start read them)
struct DualsCheckWriter final : OcpQpStageWriter {
  DualsCheckWriter(const OcpQpData& s, OcpQpData& d, const OcpQpSolution& held, const OcpQpSolution& ref)
      : copy(s, d), held(held), ref(ref) {}
  void write_stage(int k) override {
    if (!same_duals(held, ref, k, true)) wrong.push_back(k);
    copy.write_stage(k);
  }
  CopyWriter copy;
  const OcpQpSolution& held;
  const OcpQpSolution& ref;
  std::vector<int> wrong;
};

// rt_defer_update: feedback() moves only x and u; the rest of the update
// is done by the next prepare() stage by stage before the writer is asked
// for the stage, by solve() or by complete_update(), and gives the duals
// of the update done at once, bit for bit (lam_x0 to rounding). only with
// packed stages: else the update is done at once
TEST(OcpQpRealTime, DeferredUpdateTakesTheSameSteps) {
  const Size z{6, 31, 12, 10, 3};
  const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
  Known kn = make_known(d, 880, false, true, true, true, true);
  OcpQpOptions o;
  OcpQpSolver now(d, o);
  o.rt_defer_update = true;
  OcpQpSolver later(d, o);
  // without packed stages the option does nothing
  OcpQpSolution start(d);
  solve_neighbour(kn, 881, now, start);
  OcpQpSolution a = start, b = start;
  ASSERT_EQ(later.prepare(kn.qp, b), OcpQpStatus::success);
  ASSERT_EQ(later.feedback(kn.qp.x0, b), OcpQpStatus::success);
  EXPECT_FALSE(later.update_pending());
  now.set_structure(kn.qp);
  later.set_structure(kn.qp);
  a = start, b = start;
  const VectorXd x0 = kn.qp.x0 + Rng(882).vec(d.nx[0], 0.05);
  OcpQpData pred = kn.qp;
  OcpQpData built(d);
  OcpQpSolution held(d);  // a after its last feedback, its update done at once
  for (int step = 0; step < 4; ++step) {
    pred.x0 = a.x[0];
    held = a;
    // the first step starts from one point; later b's duals are those of
    // a only once the deferred update is done
    EXPECT_EQ(later.update_pending(), step > 0);
    if (step > 0) {
      EXPECT_FALSE(same_duals(b, held, 0, true)) << step;
    }
    DualsCheckWriter writer(pred, built, b, held);
    ASSERT_EQ(now.prepare(pred, a), OcpQpStatus::success) << step;
    ASSERT_EQ(later.prepare(built, b, &writer), OcpQpStatus::success) << step;
    EXPECT_TRUE(writer.wrong.empty()) << "step " << step << ", stage " << writer.wrong.front();
    EXPECT_FALSE(later.update_pending());
    EXPECT_EQ(later.stats().step_length, now.stats().step_length) << step;
    ASSERT_EQ(now.feedback(x0, a), OcpQpStatus::success) << step;
    ASSERT_EQ(later.feedback(x0, b), OcpQpStatus::success) << step;
    EXPECT_EQ(later.stats().step_length, now.stats().step_length) << step;
    for (int k = 0; k <= d.N; ++k) EXPECT_TRUE(a.x[k] == b.x[k] && a.u[k] == b.u[k]) << step << " " << k;
  }
  // done by complete_update(): the same duals, lam_x0 to rounding
  EXPECT_TRUE(later.update_pending());
  EXPECT_THROW(later.set_structure(kn.qp), std::invalid_argument);
  later.complete_update(b);
  EXPECT_FALSE(later.update_pending());
  for (int k = 0; k <= d.N; ++k) EXPECT_TRUE(same_duals(a, b, k, false)) << "stage " << k;
  EXPECT_LT((a.lam_x0 - b.lam_x0).cwiseAbs().maxCoeff(), 1e-9 * (1 + a.lam_x0.cwiseAbs().maxCoeff()));
  // and by solve(): the same solution in the same iterations
  ASSERT_EQ(now.prepare(pred, a), OcpQpStatus::success);
  ASSERT_EQ(later.prepare(pred, b), OcpQpStatus::success);
  ASSERT_EQ(now.feedback(x0, a), OcpQpStatus::success);
  ASSERT_EQ(later.feedback(x0, b), OcpQpStatus::success);
  o.warm_start = true;
  now.set_options(o);
  later.set_options(o);
  ASSERT_EQ(now.solve(kn.qp, a), OcpQpStatus::success);
  ASSERT_EQ(later.solve(kn.qp, b), OcpQpStatus::success);
  EXPECT_EQ(later.stats().iterations, now.stats().iterations);
  for (int k = 0; k <= d.N; ++k)
    EXPECT_TRUE(a.x[k] == b.x[k] && a.u[k] == b.u[k] && same_duals(a, b, k, false)) << "stage " << k;
}

TEST(OcpQpRealTime, FeedbackNeedsAPreparedStep) {
  const auto d = OcpQpDims::uniform(4, 3, 2, 2, 1);
  const Known kn = make_known(d, 9, false, true, true);
  OcpQpSolver solver(d);
  OcpQpSolution s(d);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::invalid_input);
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  EXPECT_EQ(solver.feedback(VectorXd::Zero(5), s), OcpQpStatus::invalid_input);  // wrong size
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  VectorXd bad = kn.qp.x0;
  bad[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.feedback(bad, s), OcpQpStatus::nan_detected);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::invalid_input);  // consumed
  // a solve consumes a pending prepare too; from its solution the step succeeds
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  ASSERT_EQ(solver.solve(kn.qp, s), OcpQpStatus::success);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::invalid_input);
  ASSERT_EQ(solver.prepare(kn.qp, s), OcpQpStatus::success);
  EXPECT_EQ(solver.feedback(kn.qp.x0, s), OcpQpStatus::success);
}

// prepare() checks the data stage by stage inside its one pass over the
// horizon: every bad datum is reported as solve() reports it, whichever
// stage holds it, and leaves no step to feed back
TEST(OcpQpRealTime, PrepareReportsBadDataAsSolveDoes) {
  const auto d = OcpQpDims::uniform(5, 4, 2, 3, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 7; ++which) {
    Known kn = make_known(d, 61, false, true, true);
    switch (which) {
      case 0: kn.qp.Q[2](1, 1) = nan; break;
      case 1: kn.qp.A[3](0, 2) = nan; break;
      case 2: kn.qp.lg[1][0] = nan; break;
      case 3: kn.qp.C[4](1, 0) = nan; break;
      case 4: kn.qp.lg[3][1] = 2.0, kn.qp.ug[3][1] = 1.0; break;  // lg > ug
      case 5: kn.qp.hard[0][2] = false, kn.qp.Zu[0][2] = -1.0; break;  // negative penalty
      default: kn.qp.R[1] = -10.0 * Eigen::MatrixXd::Identity(2, 2); break;  // concave in u
    }
    OcpQpSolver solver(d);
    OcpQpSolution s(d);
    const OcpQpStatus solved = solver.solve(kn.qp, s);
    ASSERT_NE(solved, OcpQpStatus::success) << which;
    OcpQpSolution r(d);
    EXPECT_EQ(solver.prepare(kn.qp, r), solved) << which;
    EXPECT_EQ(solver.stats().status, solved) << which;
    EXPECT_EQ(solver.feedback(kn.qp.x0, r), OcpQpStatus::invalid_input) << which;
  }
}

}  // namespace
}  // namespace cablesim::qp
