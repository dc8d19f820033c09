// helpers of the OCP QP solver's tests: random problems, dense KKT
// references, QPs with a known primal-dual solution, comparisons.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>
#include <vector>

#include "controller/qp/ocp_qp.h"

namespace cablesim::qp::test {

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
void make_arrow(MatrixXd& A, MatrixXd& B);

// random dynamics and cost. psd: Q_k only semi-definite (rank nx/2, Gauss-Newton like).
// arrow: structured sparse dynamics (make_arrow). sparse: sparse hessian
// and constraint rows (psd is then ignored).
void random_dynamics_cost(const OcpQpDims& d, OcpQpData& qp, Rng& rng, bool psd, bool arrow = false,
                          bool sparse = false);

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

DenseSolution dense_solve(const OcpQpDims& d, const OcpQpData& qp, const std::vector<DenseRow>& rows);

// optimality conditions of the QP checked with the data directly (independent
// of the solver's internals); returns the largest violation.
double kkt_violation(const OcpQpDims& d, const OcpQpData& qp, const OcpQpSolution& s);

// tolerances near the rounding of the test sizes
OcpQpOptions tight();
// |a - b|_inf <= tol (what and k name the vector in the message)
void expect_near(const VectorXd& a, const VectorXd& b, double tol, const char* what, int k);
// the primal solution and the dynamics multipliers of s are those of ref
void expect_matches_dense(const OcpQpDims& d, const OcpQpSolution& s, const DenseSolution& ref,
                          double tol);

struct Size {
  int N, nx, nu, ng, ngN;
};
inline constexpr Size kSizes[] = {{1, 2, 1, 0, 0}, {5, 4, 2, 3, 1}, {12, 8, 3, 6, 2}, {20, 13, 6, 10, 3},
                                  {8, 31, 12, 20, 4}};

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
                 bool arrow = false, bool sparse = false);

// the primal and dual solutions agree to tol
void expect_same_solution(const OcpQpDims& d, const OcpQpSolution& a, const OcpQpSolution& b,
                          double tol);
void expect_matches_known(const Known& kn, const OcpQpSolution& s, double tol);

}  // namespace cablesim::qp::test
