// massive rope cables start in their static shape: every segment's stretch
// joint carries the load's share plus the weight of the rope below it, so the
// load starts at rest on taut ropes (unstretched they would be slack at t = 0
// and the load would drop into them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "scenarios/scenario.h"
#include "sim/physics.h"

using namespace cablesim;

namespace {

constexpr double kG = scenario::kGravity;
constexpr double kRopeMass = 0.4, kStiffness = 1000;
constexpr int kSegments = 8;

// four UAVs, a 4 kg load, vertical 4 m ropes
scenario::Scenario ring() {
  return scenario::load_string(
      "name: t\nload: {mass: 4, shape: {type: cylinder, size: [2.4, 2.4, 0.2]}}\n"
      "uavs: {ring: {count: 4, radius: 1.0, height: 0.1, cable_length: 4.0}}\n"
      "cable: {model: rope, mass: " + std::to_string(kRopeMass) + ", segments: " + std::to_string(kSegments) +
          ", stiffness: " + std::to_string(kStiffness) + ", damping: 0.5}\n",
      "ring.yaml");
}

// qpos address of segment k's stretch joint on rope i
int stretch_qpos(const mjModel* m, int i, int k) {
  const std::string n = "cable" + std::to_string(i) + "_seg" + std::to_string(k) + "_stretch";
  return m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, n.c_str())];
}

}  // namespace

TEST(Rope, StaticTensionGrowsTowardTheTopByTheWeightBelow) {
  const scenario::Scenario s = ring();
  const double share = 4.0 * kG / 4, seg_weight = kRopeMass / kSegments * kG;
  const auto attach = scenario::initial_attach_positions(s);
  const auto uav = scenario::initial_uav_positions(s);
  const auto hover = scenario::hover_thrusts(s);
  for (int i = 0; i < 4; ++i) {
    const auto rope = scenario::static_rope(s, i);
    ASSERT_EQ(rope.size(), static_cast<size_t>(kSegments));
    double length = 0;
    for (int k = 0; k < kSegments; ++k) {
      // the joint at segment k's top holds the segments k..N-1 and the load's share
      EXPECT_NEAR(rope[k].tension, share + (kSegments - k) * seg_weight, 1e-9) << "segment " << k;
      EXPECT_NEAR(rope[k].stretch, rope[k].tension / (kStiffness * kSegments), 1e-12);
      EXPECT_NEAR(rope[k].axis[2], -1.0, 1e-12);
      length += 4.0 / kSegments + rope[k].stretch;
    }
    // the UAV sits above its attach point by the stretched rope
    EXPECT_NEAR(uav[i][2] - attach[i][2], length, 1e-12);
    EXPECT_GT(length - 4.0, (share + 0.5 * kRopeMass * kG) / kStiffness - 1e-9);
    // and lifts itself, the load's share and its rope
    EXPECT_NEAR(hover[i], 1.0 * kG + share + kRopeMass * kG, 1e-9);
  }
}

TEST(Rope, StartsInStaticEquilibrium) {
  const scenario::Scenario s = ring();
  sim::Physics p(s);
  const mjModel* m = p.model();
  mjData* d = p.data();
  const auto& ix = p.index();
  const auto hover = scenario::hover_thrusts(s);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) d->ctrl[ix.rotor[i][k]] = hover[i] / 4;
  }
  const double share = 4.0 * kG / 4, k_seg = kStiffness * kSegments;
  std::vector<std::vector<scenario::RopeSegmentStatics>> rope;
  for (int i = 0; i < 4; ++i) rope.push_back(scenario::static_rope(s, i));
  // the model's initial state is the static one
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < kSegments; ++k) EXPECT_NEAR(d->qpos[stretch_qpos(m, i, k)], rope[i][k].stretch, 1e-12);
  }
  // over the first 100 ms: the tension at the load stays at the load's share,
  // every joint's spring at its static tension, the load and UAVs at rest
  for (int step = 0; step < 100; ++step) {
    ASSERT_EQ(p.forward(), sim::StepStatus::ok);
    for (int i = 0; i < 4; ++i) {
      ASSERT_NEAR(models::cable_tension(d, ix, i), share, 0.02 * share) << "rope " << i << " at step " << step;
      for (int k = 0; k < kSegments; ++k) {
        ASSERT_NEAR(k_seg * d->qpos[stretch_qpos(m, i, k)], rope[i][k].tension, 0.02 * rope[i][k].tension)
            << "rope " << i << " segment " << k << " at step " << step;
      }
    }
    ASSERT_EQ(p.integrate(), sim::StepStatus::ok);
  }
  ASSERT_EQ(p.forward(), sim::StepStatus::ok);
  EXPECT_LT(std::abs(d->qvel[2]), 1e-3);  // the load's vertical speed (m/s)
  for (int i = 0; i < 4; ++i) {
    const int v = m->jnt_dofadr[m->body_jntadr[ix.uav_body[i]]];
    EXPECT_LT(std::abs(d->qvel[v + 2]), 1e-3) << "uav " << i;
  }
  EXPECT_EQ(p.warnings().total(), 0);
}

// a well damped rope: rejected by the explicit step (its damper would need a
// shorter timestep), resolved by the implicit integrator, where the load's
// bounce on the ropes decays at the damper's rate (relative mode of the load
// and the four UAVs, reduced mass 2 kg on 4 x 5000 N/m: 100 rad/s; damping
// 4 x 20 N s/m: zeta = 0.2, envelope exp(-20 t))
TEST(Rope, ImplicitIntegratorResolvesTheRopeDamper) {
  auto yaml = [](const std::string& integrator, double damping) {
    return "name: t\nphysics: {timestep: 0.001, integrator: " + integrator +
           "}\nload: {mass: 4, shape: {type: cylinder, size: [2.4, 2.4, 0.2]}}\n"
           "uavs: {ring: {count: 4, radius: 1.0, height: 0.1, cable_length: 4.0}}\n"
           "cable: {model: rope, mass: 0.2, segments: 4, stiffness: 5000, damping: " + std::to_string(damping) + "}\n";
  };
  EXPECT_THROW(scenario::load_string(yaml("RK4", 20), "rope.yaml"), scenario::ScenarioError);
  // the peak tension deviation at the load over a window after a kick
  auto bounce = [&](double damping, double from, double to) {
    const scenario::Scenario s = scenario::load_string(yaml("implicit", damping), "rope.yaml");
    sim::Physics p(s);
    const auto hover = scenario::hover_thrusts(s);
    for (int i = 0; i < 4; ++i) {
      for (int k = 0; k < 4; ++k) p.data()->ctrl[p.index().rotor[i][k]] = hover[i] / 4;
    }
    p.data()->qvel[2] = -0.1;  // the load, m/s
    double peak = 0;
    for (int step = 0; step * 0.001 < to; ++step) {
      EXPECT_EQ(p.forward(), sim::StepStatus::ok);
      if (step * 0.001 >= from) peak = std::max(peak, std::abs(models::cable_tension(p.data(), p.index(), 0) - kG));
      EXPECT_EQ(p.integrate(), sim::StepStatus::ok);
    }
    return peak;
  };
  const double damped = bounce(20, 0.2, 0.3) / bounce(20, 0, 0.05);
  const double light = bounce(1, 0.2, 0.3) / bounce(1, 0, 0.05);
  std::printf("bounce after 0.2 s: %.3f of the first (damping 20), %.3f (damping 1)\n", damped, light);
  EXPECT_LT(damped, 0.1);  // exp(-20 * 0.2) = 0.018
  EXPECT_GT(light, 0.5);   // exp(-1 * 0.2) = 0.82
}
