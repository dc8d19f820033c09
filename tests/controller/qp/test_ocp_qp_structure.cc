// tests of the OCP QP solver on structured data: sparse dynamics taken by
// row groups, and a declared structure (set_structure) against the scans.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <stdexcept>

#include "controller/qp/ocp_qp.h"
#include "tests/controller/qp/ocp_qp_test_util.h"

namespace cablesim::qp::test {
namespace {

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

// the stage gradient at zero of stages 0, 2 and N, by the structure and by
// the dense blocks, against the dense formula (dlam drawn from rng)
void expect_stage_gradients(const Known& kn, const OcpQpSolver& scan, const OcpQpSolver& declared,
                            Rng& rng) {
  const OcpQpDims& d = kn.d;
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
      SCOPED_TRACE(testing::Message() << "nx " << z.nx << (sparse ? " sparse hessian" : " dense hessian"));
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
      // a real-time step from the same solution, fed back a moved x0. the
      // products may differ in rounding (generated kernels for the declared
      // structure's blocks, Eigen's for the scanned ones), and a step from a
      // converged iterate magnifies that: the weights lam / t of its active
      // sides are large
      b = a;
      Rng rng(seed);
      const VectorXd x0 = kn.qp.x0 + rng.vec(d.nx[0], 0.05);
      ASSERT_EQ(scan.prepare(kn.qp, a), OcpQpStatus::success);
      ASSERT_EQ(declared.prepare(kn.qp, b), OcpQpStatus::success);
      EXPECT_EQ(scan.stats().step_length, declared.stats().step_length);
      ASSERT_EQ(scan.feedback(x0, a), OcpQpStatus::success);
      ASSERT_EQ(declared.feedback(x0, b), OcpQpStatus::success);
      expect_same_solution(d, a, b, 1e-5);
      expect_stage_gradients(kn, scan, declared, rng);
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

}  // namespace
}  // namespace cablesim::qp::test
