// tests of the OCP QP interior-point solver (solve()) against dense
// references and known solutions: status codes, warm starts, no allocation.
// this file and the solver sources are compiled with EIGEN_RUNTIME_NO_MALLOC
// (and without NDEBUG) so the no-allocation test can fail.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include "controller/qp/ocp_qp.h"
#include "tests/controller/qp/ocp_qp_test_util.h"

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

namespace cablesim::qp::test {
namespace {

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

// a tracking QP of the NMPC's kind: nearly integrating dynamics, state
// weights on two of every three states, small input weights, and soft rows
// of a few entries each, some of them active at the solution
OcpQpData tracking_qp(const OcpQpDims& d, Rng& rng) {
  OcpQpData qp(d);
  for (int k = 0; k <= d.N; ++k) {
    const int nx = d.nx[k], nu = d.nu[k];
    if (k < d.N) {
      qp.A[k] = MatrixXd::Identity(nx, nx) + rng.mat(nx, nx, 0.015);
      qp.B[k] = rng.mat(nx, nu, 0.05);
      qp.b[k] = rng.vec(nx, 0.01);
    }
    qp.Q[k].setZero();
    for (int i = 0; i < nx; ++i) qp.Q[k](i, i) = i % 3 == 2 ? 0.0 : 1.0;
    qp.q[k] = rng.vec(nx);
    qp.R[k] = 1e-2 * MatrixXd::Identity(nu, nu);
    for (int i = 0; i < d.ng[k]; ++i) {
      for (int e = 0; e < 3; ++e) qp.C[k](i, (5 * i + 7 * e + k) % nx) = rng.uni(-1, 1);
      for (int e = 0; e < 2 && nu > 0; ++e) qp.D[k](i, (3 * i + e) % nu) = rng.uni(-1, 1);
      qp.lg[k][i] = -rng.uni(1.2, 3.0);
      qp.ug[k][i] = rng.uni(1.2, 3.0);
      qp.zl[k][i] = qp.zu[k][i] = 100.0;
      qp.Zl[k][i] = qp.Zu[k][i] = 10.0;
    }
  }
  qp.x0 = rng.vec(d.nx[0]);
  return qp;
}

// the objective of the primal (x, u) of s with the optimal slacks of the
// soft rows for it
double soft_objective(const OcpQpDims& d, const OcpQpData& qp, const OcpQpSolution& s) {
  double j = 0;
  for (int k = 0; k <= d.N; ++k) {
    const VectorXd& x = s.x[k];
    const VectorXd& u = s.u[k];
    j += 0.5 * x.dot(qp.Q[k] * x) + qp.q[k].dot(x) + 0.5 * u.dot(qp.R[k] * u) + qp.r[k].dot(u) +
         u.dot(qp.S[k] * x);
    const VectorXd g = qp.C[k] * x + qp.D[k] * u;
    for (int i = 0; i < d.ng[k]; ++i) {
      const double sl = std::max(0.0, qp.lg[k][i] - g[i]), su = std::max(0.0, g[i] - qp.ug[k][i]);
      j += qp.zl[k][i] * sl + 0.5 * qp.Zl[k][i] * sl * sl + qp.zu[k][i] * su + 0.5 * qp.Zu[k][i] * su * su;
    }
  }
  return j;
}

// the default warm start from the neighbouring QP's solution, its pairs
// raised onto the central path (warm_start_mu), takes fewer iterations than
// the same start left at the boundary, to the same solution
TEST(OcpQp, CentralWarmStartReducesIterations) {
  const auto d = OcpQpDims::uniform(20, 49, 16, 32, 32);
  Rng rng(3);
  OcpQpData qp = tracking_qp(d, rng);
  OcpQpOptions o;
  OcpQpSolver cold(d, o);
  OcpQpSolution prev(d);
  ASSERT_EQ(cold.solve(qp, prev), OcpQpStatus::success);
  qp.x0 += rng.vec(d.nx[0], 1e-2);
  OcpQpSolution s_cold(d);
  ASSERT_EQ(cold.solve(qp, s_cold), OcpQpStatus::success);
  o.warm_start = true;
  OcpQpOptions ob = o;
  ob.warm_start_mu = 0.0;
  OcpQpSolver boundary(d, ob);
  OcpQpSolution s_boundary = prev;
  ASSERT_EQ(boundary.solve(qp, s_boundary), OcpQpStatus::success);
  EXPECT_GT(o.warm_start_mu, 0.0);  // the default
  OcpQpSolver central(d, o);
  OcpQpSolution s_central = prev;
  ASSERT_EQ(central.solve(qp, s_central), OcpQpStatus::success);
  EXPECT_LT(central.stats().iterations, boundary.stats().iterations);
  // the objective (its soft rows' slacks the optimal ones for x, u): the
  // QP is flat in some directions, its minimiser not unique to the tolerance
  const double j_cold = soft_objective(d, qp, s_cold), j_central = soft_objective(d, qp, s_central);
  EXPECT_NEAR(j_central, j_cold, 1e-6 * std::abs(j_cold));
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
  OcpQpOptions bad_mu;
  bad_mu.warm_start_mu = -1e-5;
  EXPECT_THROW(OcpQpSolver(d, bad_mu), std::invalid_argument);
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
  // and structured sparse dynamics, and a sparse hessian (scanned into its
  // entries by every load)
  const Size sizes[] = {{6, 8, 3, 6, 2}, {3, 103, 40, 140, 20}, {3, 103, 40, 140, 20}, {3, 103, 40, 140, 20}};
  for (const Size& z : sizes) {
    const auto d = OcpQpDims::uniform(z.N, z.nx, z.nu, z.ng, z.ngN);
    const bool sparse = &z == &sizes[3];
    Known kn = make_known(d, 81, !sparse, true, true, &z == &sizes[2], sparse);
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

}  // namespace
}  // namespace cablesim::qp::test
