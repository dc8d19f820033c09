// data of the OCP QP solver (see ocp_qp.h): the problem's sizes, its
// matrices and vectors, and the primal-dual solution.
//
//
// problem, stages k = 0..N (no input at the terminal stage N):
//
//   min  sum_k 1/2 x_k^T Q_k x_k + u_k^T S_k x_k + 1/2 u_k^T R_k u_k + q_k^T x_k + r_k^T u_k
//        + sum over soft rows i of   zl_i sl_i + 1/2 Zl_i sl_i^2 + zu_i su_i + 1/2 Zu_i su_i^2
//   s.t. x_{k+1} = A_k x_k + B_k u_k + b_k               k = 0..N-1
//        x_0     = x0                                  (given, e.g. the measured state)
//        lg_k - sl_k <= C_k x_k + D_k u_k <= ug_k + su_k   (ng_k rows per stage)
//        sl_k, su_k >= 0  (soft rows);  sl = su = 0 on rows marked hard.
//
// S_k is stored nu_k x nx_k (the cost cross term is u^T S x). Q_k, R_k may be
// only positive semi-definite as long as every R_k + B_k^T P_{k+1} B_k (plus the
// constraint curvature added by the interior point) is positive definite.
// a bound equal to -inf (lg) or +inf (ug) makes that side of the row inactive.
// the problem is unit-agnostic: the solver works in the caller's units, the
// NMPC decides the scaling of x, u and of the constraint rows.
//
// lagrangian sign convention (the returned multipliers follow it):
//   L = cost + sum_k pi_k^T (A_k x_k + B_k u_k + b_k - x_{k+1}) + lam_x0^T (x0 - x_0)
//       + sum_k lam_lg_k^T (lg_k - sl_k - C_k x_k - D_k u_k)
//       + sum_k lam_ug_k^T (C_k x_k + D_k u_k - ug_k - su_k)      (- slack-bound terms)
// so at the solution
//   Q_k x_k + S_k^T u_k + q_k + A_k^T pi_k - pi_{k-1} + C_k^T (lam_ug_k - lam_lg_k) = 0
//   (pi_{-1} := lam_x0, no A_N^T pi_N term at k = N),
//   S_k x_k + R_k u_k + r_k + B_k^T pi_k + D_k^T (lam_ug_k - lam_lg_k) = 0,
//   lam_lg, lam_ug >= 0 and, on soft rows, lam_lg <= zl + Zl sl, lam_ug <= zu + Zu su.
//
// memory: OcpQpData and OcpQpSolution allocate every block in their
// constructors from the dims; callers write the blocks in place, e.g.
// data.A[k].noalias() = ..., data.Q[k].setZero(), and must not resize one
// (the solver returns invalid_input if a block has the wrong size).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace cablesim::qp {

// sizes per stage. nx, nu, ng have N + 1 entries (k = 0..N); nu[N] must be 0.
struct OcpQpDims {
  int N = 0;
  std::vector<int> nx;
  std::vector<int> nu;
  std::vector<int> ng;

  // same nx, nu, ng at every stage, ng_terminal rows at stage N, nu[N] = 0.
  static OcpQpDims uniform(int N, int nx, int nu, int ng, int ng_terminal);

  // throws std::invalid_argument (N >= 1, sizes >= 0, nx > 0, nu[k] > 0 for k < N,
  // nu[N] == 0, vector lengths N + 1).
  void validate() const;
};

using BoolVec = Eigen::Array<bool, Eigen::Dynamic, 1>;

// problem data, blocks preallocated from the dims (vectors of length N + 1
// unless noted; A, B, b have N entries; R, S, r at stage N are empty).
// default after construction: all matrices and vectors zero, lg = -inf,
// ug = +inf, zl = zu = 0, Zl = Zu = 0, hard = false, x0 = 0.
struct OcpQpData {
  explicit OcpQpData(const OcpQpDims& dims);

  // dynamics x_{k+1} = A_k x_k + B_k u_k + b_k (k = 0..N-1)
  std::vector<Eigen::MatrixXd> A;  // nx[k+1] x nx[k]
  std::vector<Eigen::MatrixXd> B;  // nx[k+1] x nu[k]
  std::vector<Eigen::VectorXd> b;  // nx[k+1]

  // cost (only the lower triangles of Q and R are read; keep them symmetric anyway)
  std::vector<Eigen::MatrixXd> Q;  // nx[k] x nx[k]
  std::vector<Eigen::MatrixXd> S;  // nu[k] x nx[k], cross term u^T S x
  std::vector<Eigen::MatrixXd> R;  // nu[k] x nu[k]
  std::vector<Eigen::VectorXd> q;  // nx[k]
  std::vector<Eigen::VectorXd> r;  // nu[k]

  // general constraints lg <= C x + D u <= ug (ng[k] rows)
  std::vector<Eigen::MatrixXd> C;   // ng[k] x nx[k]
  std::vector<Eigen::MatrixXd> D;   // ng[k] x nu[k]
  std::vector<Eigen::VectorXd> lg;  // ng[k], -inf: no lower side
  std::vector<Eigen::VectorXd> ug;  // ng[k], +inf: no upper side

  // soft-constraint penalties per row and side (>= 0), ignored on hard rows
  std::vector<Eigen::VectorXd> zl, zu;  // linear (L1) weights
  std::vector<Eigen::VectorXd> Zl, Zu;  // quadratic weights
  std::vector<BoolVec> hard;            // true: no slack on this row

  // initial state (stage 0 is fixed to it)
  Eigen::VectorXd x0;  // nx[0]
};

// primal and dual solution (also the warm-start guess when options.warm_start).
struct OcpQpSolution {
  explicit OcpQpSolution(const OcpQpDims& dims);

  std::vector<Eigen::VectorXd> x;   // N + 1 entries, nx[k] (x[0] == data.x0)
  std::vector<Eigen::VectorXd> u;   // N + 1 entries, nu[k] (u[N] empty)
  std::vector<Eigen::VectorXd> pi;  // N entries, nx[k+1]: multiplier of the dynamics k
  Eigen::VectorXd lam_x0;           // nx[0]: multiplier of x_0 = x0 (sensitivity of the cost to x0)
  std::vector<Eigen::VectorXd> lam_lg;  // ng[k] >= 0, lower side (0 where lg = -inf)
  std::vector<Eigen::VectorXd> lam_ug;  // ng[k] >= 0, upper side (0 where ug = +inf)
  std::vector<Eigen::VectorXd> sl;  // ng[k] >= 0, lower slack (violation of lg), 0 on hard rows
  std::vector<Eigen::VectorXd> su;  // ng[k] >= 0, upper slack (violation of ug), 0 on hard rows
  // interior-point internals, kept for the real-time mode (carried from one
  // step to the next; the NMPC shifts them with the multipliers):
  std::vector<Eigen::VectorXd> tl, tu;          // ng[k] > 0: C x + D u - lg + sl, ug + su - C x - D u
  std::vector<Eigen::VectorXd> lam_sl, lam_su;  // ng[k] >= 0: multipliers of sl >= 0, su >= 0
};

}  // namespace cablesim::qp
