// load-cable model of the NMPC: continuous dynamics, the manifold structure of
// the state, and the RK4 discretisation with exact sensitivities.
//
// dynamics (state/input layout in layout.h, units SI):
//   p_dot = v,  v_dot = -sum_i t_i s_i / m + g
//   q_dot = 1/2 q (x) [0, omega],  I omega_dot = -omega x I omega + sum_i t_i (R^T s_i x rho_i)
//   s_i_dot = r_i x s_i,  r_i_dot = rdot_i,  rdot_i_dot = c_i
//
// manifolds: q lives on S^3 and every s_i on S^2. the nonlinear iterate keeps
// them exactly unit (the discrete map normalises after every RK4 step), and the
// QP works in tangent coordinates (layout.h): q (+) dtheta = q (x) Exp(dtheta),
// s (+) ds = exp_s(B(s) ds). the tangent formulation removes the two gauge
// directions (|q|, |s_i|) that would make the QP only semi-definite, and the
// retractions keep every iterate on the manifold without constraints.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller/nmpc/layout.h"
#include "controller/nmpc/params.h"

namespace cablesim::nmpc {

using Vec2 = Eigen::Vector2d;
using Mat32 = Eigen::Matrix<double, 3, 2>;
using Mat43 = Eigen::Matrix<double, 4, 3>;
using CRef = Eigen::Ref<const Eigen::VectorXd>;
using VRef = Eigen::Ref<Eigen::VectorXd>;

// --- manifold helpers ---------------------------------------------------------

// orthonormal basis [b1 b2] of the tangent plane of the unit vector s
// (b1, b2, s right-handed). any basis is valid; it is recomputed at every
// linearisation point and used consistently within one QP.
Mat32 sphere_basis(const Vec3& s);
// s (+) d = cos|w| s + sin|w| w/|w|, w = B(s) d (geodesic step)
Vec3 sphere_exp(const Vec3& s, const Vec2& d);
// y (-) s: the inverse of sphere_exp for unit y (not antipodal to s)
Vec2 sphere_log(const Vec3& s, const Vec3& y);
// inverse right Jacobian of SO(3): Log(Exp(phi) Exp(d)) = phi + Jr^-1(phi) d + O(d^2)
Mat3 so3_right_jacobian_inv(const Vec3& phi);
// d q / d dtheta of q (x) Exp(dtheta) at 0 (4 x 3)
Mat43 quat_tangent(const Vec4& q);

// x (+) dx (ambient x, tangent dx, both with n cables)
void retract(const CRef& x, const CRef& dx, VRef out);
// y (-) x: tangent dx with x (+) dx = y (same rotation; q may come back as -q)
void local_coordinates(const CRef& x, const CRef& y, VRef dx);

// --- continuous dynamics ------------------------------------------------------

// nonzero partial derivatives of the load rows of f (ambient coordinates).
// the remaining structure is implicit: d p_dot / d v = I, the load rows do not
// depend on p, v, r_i, rdot_i, c_i; the rows of cable i depend only on cable i:
//   d s_dot/d s = hat(r), d s_dot/d r = -hat(s), d r_dot/d rdot = I, d rdot_dot/d c = I.
struct DynamicsJacobian {
  explicit DynamicsJacobian(int n);
  Mat4 dq_dq;                          // q_dot w.r.t. q
  Mat43 dq_dw;                         // q_dot w.r.t. omega
  Eigen::Matrix<double, 3, 4> dw_dq;   // omega_dot w.r.t. q
  Mat3 dw_dw;                          // omega_dot w.r.t. omega
  Eigen::Matrix<double, 3, Eigen::Dynamic> dv_ds, dw_ds;  // 3 x 3n: w.r.t. s_j (cols 3j..3j+2)
  Eigen::Matrix<double, 3, Eigen::Dynamic> dv_dt, dw_dt;  // 3 x n: w.r.t. t_j
};

class LoadCableModel {
 public:
  // params must be valid (see ModelParams::validate)
  explicit LoadCableModel(const ModelParams& params);

  int n() const { return n_; }
  int nx() const { return layout::nx(n_); }
  int nu() const { return layout::nu(n_); }
  int ntx() const { return layout::ntx(n_); }
  const ModelParams& params() const { return p_; }

  // xdot = f(x, u). q need not be unit (the rotation is the polynomial
  // quat_to_rot(q), as inside an RK4 step); the Jacobian is exact for it.
  void dynamics(const CRef& x, const CRef& u, VRef xdot, DynamicsJacobian* jac = nullptr) const;

 private:
  ModelParams p_;
  int n_;
  Mat3 inertia_inv_;
};

// --- discretisation -----------------------------------------------------------

// sensitivities of the discrete map Phi(x, u) (ambient), by blocks: the load
// rows depend on everything, the rows of cable i only on cable i and c_i.
struct Rk4Sensitivity {
  explicit Rk4Sensitivity(int n);
  // d Phi_load / d (x, u): 13 x (nx + nu), columns x then u
  Eigen::Matrix<double, 13, Eigen::Dynamic> load;
  // d Phi_cable_i / d (x_cable_i, c_i): 9 x 12, columns s, r, rdot, c; others zero
  std::vector<Eigen::Matrix<double, 9, 12>> cable;
};

// explicit RK4 with the inputs held over the interval; q and s_i are
// normalised after every step (the normalisation is part of Phi and of its
// sensitivities). allocates its workspace at construction only.
class Rk4 {
 public:
  Rk4(const LoadCableModel& model, int substeps);
  // x_next = Phi(x, u) over dt (s) in `substeps` equal steps
  void integrate(const CRef& x, const CRef& u, double dt, VRef x_next,
                 Rk4Sensitivity* sens = nullptr);

 private:
  void stage(const CRef& xi, const CRef& u, int s, bool with_sens);
  const LoadCableModel& model_;
  int substeps_;
  Eigen::VectorXd x_, xi_;
  std::vector<Eigen::VectorXd> k_;                              // 4 stage derivatives
  std::vector<Eigen::Matrix<double, 13, Eigen::Dynamic>> kl_;   // 4 stage load sensitivities
  std::vector<std::vector<Eigen::Matrix<double, 9, 12>>> kc_;  // 4 x n stage cable sensitivities
  Rk4Sensitivity xis_;  // stage-point sensitivity
  DynamicsJacobian jac_;
};

// tangent-space linearisation of the shooting constraint x_{k+1} = Phi(x_k, u_k):
// with phi = Phi(x, u) and its sensitivities, the QP constraint is
//   dx_{k+1} = A dx_k + B du_k + gap,  gap = phi (-) x_next,
// A = d(Phi(x (+) dx, u) (-) x_next)/d dx and B = d(...)/du at 0. exact for
// the quaternion part; for the cable directions the derivative of the log map
// is taken at zero gap (exact once the shooting gaps are closed).
// compute() writes only the structural entries of A and B (the same ones at
// every point: the load rows, each cable's own block); the others are left
// as they are and must be zero on entry (e.g. MatrixXd::Zero once).
class TangentLinearization {
 public:
  explicit TangentLinearization(int n);
  void compute(const CRef& x, const CRef& x_next, const CRef& phi, const Rk4Sensitivity& sens,
               Eigen::MatrixXd& A, Eigen::MatrixXd& B, VRef gap);

 private:
  int n_;
  Eigen::Matrix<double, 12, Eigen::Dynamic> t_;  // load rows in tangent rows, ambient columns
};

}  // namespace cablesim::nmpc
