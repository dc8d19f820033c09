// the UAV references between the nodes of a trajectory of the model:
// ReferenceInput node blends into each interval the next node's input,
// interval makes both ends of an interval from its own input, as the model
// holds it.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "controller/nmpc/layout.h"
#include "controller/nmpc/model.h"
#include "controller/nmpc/paper_problem.h"
#include "controller/nmpc/uav_reference.h"
#include "tests/controller/nmpc/nmpc_test_utils.h"

using namespace cablesim;
using namespace cablesim::nmpc;
using namespace cablesim::nmpc::layout;
using Eigen::VectorXd;

namespace {

constexpr int kN = 6;
constexpr double kDt = 0.1;

// a trajectory of the paper's model from a random point, every interval with
// its own random input (the tensions differ by up to 6 N between intervals)
struct Trajectory {
  NmpcParams p = paper_params();
  LoadCableModel model{p.model};
  std::vector<VectorXd> xs, us;
  std::vector<double> headings = std::vector<double>(4, 0.3);
  Trajectory() {
    std::mt19937 rng(7);
    VectorXd x, u;
    test::random_point(4, rng, x, u);
    Rk4 rk4(model, 4);
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    xs.push_back(x);
    for (int k = 0; k < kN; ++k) {
      for (int i = 0; i < 4; ++i) u[t(i)] = 10.0 + 3.0 * d(rng);
      us.push_back(u);
      VectorXd xn(x.size());
      rk4.integrate(xs.back(), u, kDt, xn);
      xs.push_back(xn);
    }
  }
  std::vector<std::vector<UavReference>> build(ReferenceInput in) {
    std::vector<std::vector<UavReference>> refs(4, std::vector<UavReference>(kN + 1));
    UavReferenceBuilder(model, kN, kDt, in).build(xs, us, headings, refs);
    return refs;
  }
  // the model's thrust vector of UAV i at tau (s) into interval k
  Vec3 model_thrust(int k, double tau, int i) const {
    Rk4 rk4(model, 4);
    VectorXd x(xs[k].size()), xdot(xs[k].size());
    rk4.integrate(xs[k], us[k], tau, x);
    model.dynamics(x, us[k], xdot);
    return uav_kinematics(p.model, x, us[k], xdot.segment<3>(kV), xdot.segment<3>(kW), i).f;
  }
};

Vec3 thrust_vector(const UavReference& r) { return r.thrust * r.z; }

}  // namespace

TEST(UavReference, NodeInputEndsEachIntervalAtTheNextNode) {
  Trajectory tr;
  const auto refs = tr.build(ReferenceInput::node);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < kN; ++k) {
      EXPECT_EQ(refs[i][k].thrust_end, refs[i][k + 1].thrust);
      EXPECT_EQ(refs[i][k].q_end, refs[i][k + 1].q);
      EXPECT_EQ(refs[i][k].a_end, refs[i][k + 1].a);
      EXPECT_EQ(refs[i][k].cable_force_end, refs[i][k + 1].cable_force);
    }
}

TEST(UavReference, IntervalInputFollowsTheModelBetweenTheNodes) {
  Trajectory tr;
  const auto node = tr.build(ReferenceInput::node), interval = tr.build(ReferenceInput::interval);
  double worst_node = 0, worst_interval = 0;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < kN; ++k) {
      // both start at the node's own values
      EXPECT_EQ(interval[i][k].thrust, node[i][k].thrust);
      // the end: the next state with this interval's input
      EXPECT_LT((interval[i][k].thrust_end * quat_to_rot(interval[i][k].q_end).col(2) -
                 tr.model_thrust(k, kDt, i)).norm(), 1e-6);
      // just before the next node the interpolation reaches the end
      const double before = (k + 1 - 1e-9) * kDt;
      EXPECT_NEAR(interpolate_uav_reference(interval[i], kDt, before).thrust, interval[i][k].thrust_end, 1e-6);
      // a tenth into the interval (a control period at 100 Hz)
      const double tau = 0.1 * kDt;
      const Vec3 f = tr.model_thrust(k, tau, i);
      worst_node = std::max(worst_node, (thrust_vector(interpolate_uav_reference(node[i], kDt, k * kDt + tau)) - f).norm());
      worst_interval =
          std::max(worst_interval, (thrust_vector(interpolate_uav_reference(interval[i], kDt, k * kDt + tau)) - f).norm());
    }
  // the next interval's tension blended in costs the node references a
  // tenth of up to 6 N; the interval's are off by the interpolation only
  EXPECT_GT(worst_node, 0.2);
  EXPECT_LT(worst_interval, 0.5 * worst_node);
  std::printf("thrust vector off the model's a tenth into an interval: node %.3f N, interval %.3f N\n", worst_node,
              worst_interval);
}
