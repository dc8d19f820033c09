// a reference state and input of the load-cable model that is consistent with
// its dynamics (model.h) along a moving load trajectory (docs/reference.md):
//   the wrench the load needs, from its Newton-Euler equations
//     sum_i f_i = R^T m (a - g),   sum_i rho_i x f_i = I wdot + w x I w
//   (f_i the force of cable i on the load, load frame), distributed as
//     f = P w + (I - P A) f_nom,   A f = [sum f_i; sum rho_i x f_i],  P = A^+,
//   the minimum-norm change of the nominal forces f_nom (the cables at rest,
//   their internal forces kept); t_i = |f_i|, s_i = -R f_i / t_i; the cable
//   rates r_i = s_i x s_i_dot, rdot_i = s_i x s_i_ddot and jerks
//   c_i = s_i_dot x s_i_ddot + s_i x s_i_dddot by central differences along
//   the trajectory. allocation-free after construction.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "controller/nmpc/model.h"

namespace cablesim::nmpc {

// the load's motion at one instant (CoM, as in layout.h)
struct LoadMotion {
  Vec3 p = Vec3::Zero();      // m, world
  Vec3 v = Vec3::Zero();      // m/s, world
  Vec3 a = Vec3::Zero();      // m/s^2, world
  Vec4 q = Vec4(1, 0, 0, 0);  // w x y z, load -> world
  Vec3 w = Vec3::Zero();      // rad/s, load frame
  Vec3 wdot = Vec3::Zero();   // rad/s^2, load frame
};

class ConsistentReference {
 public:
  // nominal_forces: f_nom_i, the force of cable i on the load at rest (N,
  // load frame), one per cable of the model; only its internal part (the
  // component that makes no wrench) is used
  ConsistentReference(const ModelParams& model, const std::vector<Vec3>& nominal_forces);

  // tensions t (N) and directions s (unit, world, UAV -> attach point) of
  // every cable for the motion m: t and s sized n
  void cables(const LoadMotion& m, double* t, Vec3* s);
  // the reference state x (nx) at the motion m[2] and its input *u (nu; none
  // for a terminal node: nullptr), from the motions m[0..4] at the times
  // -2d, -d, 0, d, 2d (s) around it
  void node(const LoadMotion* m, double d, VRef x, Eigen::VectorXd* u);

 private:
  ModelParams p_;
  int n_;
  Eigen::MatrixXd pinv_;     // 3n x 6, A^+
  Eigen::VectorXd internal_;  // 3n, (I - P A) f_nom
  Eigen::VectorXd f_;        // 3n workspace
  std::vector<Vec3> s_[5];   // directions at the five times
  std::vector<double> t_;    // tensions at the middle time
};

}  // namespace cablesim::nmpc
