// least-squares tracking cost of the OCP and its Gauss-Newton QP terms.
//
// state residual y_x(x; x_ref), ambient reference x_ref in the state layout:
//   p - p_ref, v - v_ref, Log(q_ref^-1 (x) q) (rotation vector, rad), omega - omega_ref,
//   and per cable s_i - s_ref_i, r_i - r_ref_i, rdot_i - rdot_ref_i;
// input residual y_u = u - u_ref. the cost of a node is
//   scale * (||y_x||^2_Wx + ||y_u||^2_Wu)
// (the NMPC uses scale = dt on stages 0..N-1, scale = 1 and no input term on
// the terminal node, Q_e = Q). the Gauss-Newton terms of the QP
// (1/2 dx^T Q dx + q^T dx) are Q = 2 scale J^T W J, q = 2 scale J^T W y with J the
// Jacobian of y w.r.t. the tangent coordinates.
#pragma once

#include <Eigen/Core>

#include "controller/nmpc/model.h"

namespace cablesim::nmpc {

class TrackingCost {
 public:
  TrackingCost(const LoadCableModel& model, const WeightParams& weights);

  // scale * ||y_x||^2; with Q, q non-null also the QP terms. only the
  // structural entries of Q (the diagonal and the attitude block) and R (the
  // diagonal) are written, the same ones at every point: the others must be
  // zero on entry (e.g. MatrixXd::Zero once).
  double state_terms(const CRef& x, const CRef& x_ref, double scale, Eigen::MatrixXd* Q,
                     Eigen::VectorXd* q) const;
  // scale * ||y_u||^2; with R, r non-null also the QP terms
  double input_terms(const CRef& u, const CRef& u_ref, double scale, Eigen::MatrixXd* R,
                     Eigen::VectorXd* r) const;

 private:
  int n_;
  WeightParams w_;
};

}  // namespace cablesim::nmpc
