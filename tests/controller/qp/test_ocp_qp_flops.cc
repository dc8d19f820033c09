// tests of the flop count of an iteration (OcpQpSolver::iteration_flops):
// the dense Riccati recursion's closed form, and fewer flops where the
// solver takes the structure of [B A].
#include <gtest/gtest.h>

#include <vector>

#include "controller/qp/ocp_qp.h"
#include "controller/qp/ocp_qp_kernels.h"
#include "tests/controller/qp/ocp_qp_test_util.h"

namespace cablesim::qp::test {
namespace {

// dense [B A] without constraint rows: per stage before N, P_{k+1} [B A]
// (2 nx^2 nz), [B A]^T P_{k+1} [B A] by the input columns (their square,
// whole at these widths, and the state rows below) and the state columns
// (their square), the Cholesky of M_uu, the gain and P_k; stage 0 on the
// input columns only
TEST(OcpQpFlops, DenseRiccatiMatchesTheClosedForm) {
  const int N = 4, nx = 6, nu = 3, nz = nx + nu;
  const auto d = OcpQpDims::uniform(N, nx, nu, 0, 0);
  OcpQpData qp(d);
  Rng rng(7);
  random_dynamics_cost(d, qp, rng, false);
  OcpQpSolver solver(d);
  OcpQpSolution sol(d);
  ASSERT_EQ(solver.solve(qp, sol), OcpQpStatus::success);
  const double lower_u = 2.0 * nx * nu * nu, lower_x = 2.0 * nx * nx * nx;
  const double chol = nu * nu * nu / 3.0;
  const double middle = 2.0 * nx * nx * nz + lower_u + 2.0 * nx * nu * nx + lower_x + chol + nx * nu * nu +
                        nx * (nx + 1.0) * nu;
  const double first = 2.0 * nx * nx * nu + lower_u + chol;
  const OcpQpFlops f = solver.iteration_flops();
  EXPECT_DOUBLE_EQ(f.factorization, first + (N - 1) * middle);
  EXPECT_GT(f.sweeps, 0.0);
  EXPECT_GT(f.residuals, 0.0);
  EXPECT_DOUBLE_EQ(f.total(), f.factorization + f.sweeps + f.residuals);
}

// one QP's cost and constraints with dense dynamics and with the arrow
// structure of the load-cable model
struct TwoDynamics {
  OcpQpDims d = OcpQpDims::uniform(6, 31, 12, 10, 3);
  OcpQpData dense{d}, arrow{d};
  TwoDynamics() {
    Rng r1(11), r2(11);
    random_dynamics_cost(d, dense, r1, false, false);
    random_dynamics_cost(d, arrow, r2, false, true);
  }
};

// the arrow structure of the load-cable model cuts the Riccati products
TEST(OcpQpFlops, StructuredDynamicsCountFewerFlops) {
  const TwoDynamics t;
  const OcpQpDims& d = t.d;
  const OcpQpData &dense = t.dense, &arrow = t.arrow;
  OcpQpSolver a(d), b(d);
  OcpQpSolution sa(d), sb(d);
  ASSERT_EQ(a.solve(dense, sa), OcpQpStatus::success);
  ASSERT_EQ(b.solve(arrow, sb), OcpQpStatus::success);
  EXPECT_LT(b.iteration_flops().factorization, 0.6 * a.iteration_flops().factorization);
  EXPECT_LT(b.iteration_flops().sweeps, a.iteration_flops().sweeps);
}

// without a declared structure, a sparse hessian is scanned into its
// entries: the products count what a declared one counts, fewer than the
// same QP's with its hessian made dense
TEST(OcpQpFlops, ScannedSparseHessianCountsItsEntries) {
  const auto d = OcpQpDims::uniform(6, 31, 12, 10, 3);
  Known kn = make_known(d, 17, false, true, true, true, true);
  OcpQpData dense = kn.qp;
  for (int k = 0; k <= d.N; ++k) dense.Q[k].array() += 1e-3;
  OcpQpSolver scan(d), declared(d), full(d);
  declared.set_structure(kn.qp);
  OcpQpSolution a(d), b(d), c(d);
  ASSERT_EQ(scan.solve(kn.qp, a), OcpQpStatus::success);
  ASSERT_EQ(declared.solve(kn.qp, b), OcpQpStatus::success);
  ASSERT_EQ(full.solve(dense, c), OcpQpStatus::success);
  EXPECT_DOUBLE_EQ(scan.iteration_flops().residuals, declared.iteration_flops().residuals);
  EXPECT_DOUBLE_EQ(scan.iteration_flops().sweeps, declared.iteration_flops().sweeps);
  EXPECT_LT(scan.iteration_flops().residuals, full.iteration_flops().residuals);
}

// a solver keeps the row groups of [B A] while the data's nonzero pattern
// stays, and detects them anew when it changes (an entry outside the arrow
// structure made nonzero, the arrow made dense, and back): each solve
// counts and solves what a new solver does with the same data
TEST(OcpQpFlops, RowGroupsFollowThePatternOfTheData) {
  const TwoDynamics t;
  const OcpQpDims& d = t.d;
  const OcpQpData &dense = t.dense, &arrow = t.arrow;
  OcpQpData filled = arrow;
  // in A_2's last row, far from its cable's columns
  const Eigen::Index i = filled.A[2].rows() - 1, j = filled.A[2].cols() / 3;
  ASSERT_EQ(filled.A[2](i, j), 0.0);
  filled.A[2](i, j) = 0.3;
  OcpQpSolver kept(d);
  OcpQpSolution a(d), b(d);
  std::vector<double> flops;
  const OcpQpData* const sequence[] = {&arrow, &arrow, &filled, &dense, &arrow};
  for (const OcpQpData* qp : sequence) {
    OcpQpSolver fresh(d);
    ASSERT_EQ(kept.solve(*qp, a), OcpQpStatus::success);
    ASSERT_EQ(fresh.solve(*qp, b), OcpQpStatus::success);
    EXPECT_DOUBLE_EQ(kept.iteration_flops().factorization, fresh.iteration_flops().factorization);
    EXPECT_EQ(kept.stats().iterations, fresh.stats().iterations);
    expect_same_solution(d, a, b, 1e-12);
    flops.push_back(kept.iteration_flops().factorization);
  }
  // the three patterns have groups of different cost
  EXPECT_LT(flops[0], flops[2]);
  EXPECT_LT(flops[2], flops[3]);
  EXPECT_EQ(flops[4], flops[0]);
}

// where the build generates kernels, the Riccati products of dense dynamics
// and of a declared structure run on them at every stage but 0; a scanned
// structure with other blocks takes Eigen's, and the declared solver solves
// what it solves
TEST(OcpQpFlops, GeneratedKernelsForDenseAndDeclaredBlocks) {
  const TwoDynamics t;
  const OcpQpDims& d = t.d;
  const OcpQpData &dense = t.dense, &arrow = t.arrow;
  const int every = detail::GemmKernels::enabled() ? d.N - 1 : 0;
  OcpQpSolver full(d), scanned(d), declared(d);
  declared.set_structure(arrow);
  OcpQpSolution a(d), b(d), c(d);
  ASSERT_EQ(full.solve(dense, a), OcpQpStatus::success);
  ASSERT_EQ(scanned.solve(arrow, b), OcpQpStatus::success);
  ASSERT_EQ(declared.solve(arrow, c), OcpQpStatus::success);
  EXPECT_EQ(full.kernel_stages(), every);
  EXPECT_EQ(scanned.kernel_stages(), 0);
  EXPECT_EQ(declared.kernel_stages(), every);
  expect_same_solution(d, b, c, 1e-8);
  // a dense QP's load after the arrow's finds the kernels made for it
  ASSERT_EQ(scanned.solve(dense, b), OcpQpStatus::success);
  EXPECT_EQ(scanned.kernel_stages(), every);
  expect_same_solution(d, a, b, 1e-12);
}

}  // namespace
}  // namespace cablesim::qp::test
