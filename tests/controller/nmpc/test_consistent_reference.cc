// the consistent reference (consistent_reference.h) along an analytic load
// trajectory satisfies the NMPC's own dynamics: the model's residual
// d/dt x_ref - f(x_ref, u_ref) is near zero at every instant; the pose-only
// reference (zero velocities) is not
#include <gtest/gtest.h>

#include <cmath>

#include "controller/nmpc/consistent_reference.h"
#include "controller/nmpc/paper_problem.h"

using namespace cablesim;
using namespace cablesim::nmpc;

namespace {

// p(t) a smooth 3-D curve, q(t) = Exp(th(t) n) about a fixed axis n (then
// the body rate is th_dot n, its derivative th_ddot n)
LoadMotion motion(double t) {
  LoadMotion m;
  m.p = Vec3(2 * std::sin(0.8 * t), std::sin(1.6 * t), 0.5 * std::cos(0.8 * t));
  m.v = Vec3(1.6 * std::cos(0.8 * t), 1.6 * std::cos(1.6 * t), -0.4 * std::sin(0.8 * t));
  m.a = Vec3(-1.28 * std::sin(0.8 * t), -2.56 * std::sin(1.6 * t), -0.32 * std::cos(0.8 * t));
  const Vec3 n = Vec3(0.3, 0.2, 1).normalized();
  const double th = 0.4 * std::sin(t), dth = 0.4 * std::cos(t), ddth = -0.4 * std::sin(t);
  m.q = quat_exp(th * n);
  m.w = dth * n;
  m.wdot = ddth * n;
  return m;
}

struct Node {
  Eigen::VectorXd x, u;
};

Node reference_at(ConsistentReference& c, int n, double t) {
  const double d = 0.01;
  LoadMotion m[5];
  for (int j = 0; j < 5; ++j) m[j] = motion(t + (j - 2) * d);
  Node r{Eigen::VectorXd::Zero(layout::nx(n)), Eigen::VectorXd::Zero(layout::nu(n))};
  c.node(m, d, r.x, &r.u);
  return r;
}

// inf-norm of d/dt x - f(x, u), d/dt x by central differences of the reference
double residual(const LoadCableModel& model, ConsistentReference& c, double t, bool zero_rates) {
  const int n = model.n();
  const double h = 1e-4;
  Node a = reference_at(c, n, t - h), b = reference_at(c, n, t + h), r = reference_at(c, n, t);
  if (zero_rates) {
    // the pose-only reference: velocities and cable rates zero
    for (Node* k : {&a, &b, &r}) {
      k->x.segment<3>(layout::kV).setZero();
      k->x.segment<3>(layout::kW).setZero();
      for (int i = 0; i < n; ++i) k->x.segment<6>(layout::r(i)).setZero();
    }
  }
  Eigen::VectorXd f(layout::nx(n));
  model.dynamics(r.x, r.u, f);
  return ((b.x - a.x) / (2 * h) - f).lpNorm<Eigen::Infinity>();
}

std::vector<Vec3> hanging(const ModelParams& p) {
  // vertical cables at rest, each an equal share of the weight
  return std::vector<Vec3>(p.num_cables(), Vec3(0, 0, p.load_mass * 9.81 / p.num_cables()));
}

}  // namespace

TEST(ConsistentReference, TheModelsResidualAlongATrajectoryIsNearZero) {
  for (const NmpcParams& p : {paper_params(), ring_params(6)}) {
    const LoadCableModel model(p.model);
    ConsistentReference c(p.model, hanging(p.model));
    for (double t = 0.1; t < 6; t += 0.37) {
      EXPECT_LT(residual(model, c, t, false), 2e-3) << t;
      EXPECT_GT(residual(model, c, t, true), 0.1) << t;
    }
  }
}

TEST(ConsistentReference, AtRestTheNominalForcesAndTheWeight) {
  const NmpcParams p = paper_params();
  ConsistentReference c(p.model, hanging(p.model));
  double t[4];
  Vec3 s[4];
  c.cables(LoadMotion{}, t, s);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(t[i], p.model.load_mass * 9.81 / 4, 1e-9);
    EXPECT_LT((s[i] - Vec3(0, 0, -1)).norm(), 1e-12);
  }
  // accelerating along x tilts every cable forwards and raises the tensions
  LoadMotion m;
  m.a = Vec3(2, 0, 0);
  c.cables(m, t, s);
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < 4; ++i) sum -= t[i] * s[i];
  EXPECT_LT((sum - p.model.load_mass * (m.a - p.model.gravity)).norm(), 1e-9);
  for (int i = 0; i < 4; ++i) EXPECT_LT(s[i].x(), -0.1);
}
