// path constraints of the OCP: values and Jacobians in tangent coordinates.
//
// rows of a stage with input (k < N), each group present when enabled, in order:
//   thrust    n       |f_i|                       in [thrust.min, thrust.max]   (N)
//   sigma     n       f_i . s_i                   <= sigma_max                  (N)
//   cable_z   n       (R^T s_i)_z                 <= s_z_max
//   distance  n(n-1)  d_ij = |(p_i - p_j) x s_j|  >= min_distance, pairs (i, j != i)
//                     ordered by i then j                                      (m)
//   tension   n       t_i                         in [tension.min, tension.max] (N)
//   jerk      3n      c_i (each component)        in [-max, max]                (rad/s^3)
// the terminal stage has only the state rows: cable_z, distance.
// f_i is the thrust vector of UAV i from the thrust equation, see uav_reference.h.
#pragma once

#include <Eigen/Core>

#include "controller/nmpc/model.h"

namespace cablesim::nmpc {

class Constraints {
 public:
  // params must be valid; allocates all workspaces.
  Constraints(const LoadCableModel& model, const ConstraintParams& params);

  int rows(bool terminal) const { return terminal ? rows_terminal_ : rows_stage_; }
  // the rows that depend on the state only (cable_z, distance): contiguous,
  // from state_rows_begin(terminal), state_rows() of them
  int state_rows_begin(bool terminal) const {
    return terminal ? 0 : rows_stage_ - rows_input_ - rows_terminal_;
  }
  int state_rows() const { return rows_terminal_; }
  // the input rows (tension, then jerk) end a stage's rows
  int rows_input() const { return rows_input_; }

  // replaces bounds and slack penalties (the enabled flags of the construction
  // are kept). no validation: see bounds_consistent().
  void set_bounds(const ConstraintParams& params);
  // lower <= upper with finite, non-negative penalties in every enabled group
  bool bounds_consistent() const;

  // row values g(x, u) and, when C and D are given, the Jacobians w.r.t. the
  // tangent state (rows x ntx) and the input (rows x nu). terminal: u unused.
  // only the structural entries of C and D are written, the same ones at
  // every point: the others must be zero on entry (e.g. MatrixXd::Zero once).
  void evaluate(const CRef& x, const CRef& u, bool terminal, VRef g, Eigen::MatrixXd* C,
                Eigen::MatrixXd* D);

  // bounds (-inf / +inf on the inactive side) and slack penalties per row
  void bounds(bool terminal, VRef lower, VRef upper, VRef l1, VRef quadratic) const;

 private:
  const LoadCableModel& model_;
  ConstraintParams p_;
  int n_, rows_stage_, rows_terminal_, rows_input_;  // rows_input_: tension and jerk rows
  Eigen::VectorXd xdot_;
  DynamicsJacobian jac_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> G_;  // d(v_dot, omega_dot) / d(dx, u)
  Eigen::Matrix<double, 3, Eigen::Dynamic> F_;  // d f_i / d(dx, u)
};

}  // namespace cablesim::nmpc
