// the generated model's actuators: MuJoCo 2.2.2 wants every actuator without
// activation state before those with one, so the lagged motors come last
// whatever the mix of lagged and ideal UAVs, and the index still names every
// rotor by its UAV.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "models/index.h"
#include "models/mjcf.h"
#include "scenarios/scenario.h"

using namespace cablesim;

namespace {

constexpr int kUavs = 4;

// four UAVs over the corners of a box load; tau[i] > 0 gives UAV i a motor lag
scenario::Scenario square(const std::vector<double>& tau, const std::string& cable) {
  static const char* attach[kUavs] = {"[0.707, 0.707, 0]", "[-0.707, 0.707, 0]", "[-0.707, -0.707, 0]",
                                      "[0.707, -0.707, 0]"};
  std::string uavs;
  for (int i = 0; i < kUavs; ++i) {
    uavs += "  - {attach: " + std::string(attach[i]) + ", cable_length: 4.0, rotor_time_constant: " +
            std::to_string(tau[i]) + "}\n";
  }
  return scenario::load_string(
      "name: t\nload: {mass: 4, shape: {type: box, size: [1.414, 1.414, 0.2]}}\nuavs:\n" + uavs +
          "cable: " + cable + "\n",
      "square.yaml");
}

struct Model {
  mjModel* m = nullptr;
  ~Model() { mj_deleteModel(m); }
};

}  // namespace

TEST(Mjcf, EveryMixOfLaggedAndIdealMotorsCompilesWithEachRotorNamedByItsUav) {
  const std::vector<std::vector<double>> mixes = {
      {0.02, 0, 0, 0}, {0.05, 0.05, 0.05, 0}, {0, 0.03, 0, 0.04}, {0, 0, 0, 0.05}, {0, 0, 0, 0}, {0.05, 0.05, 0.05, 0.05}};
  for (const char* cable : {"{model: rigid}", "{model: elastic, stiffness: 5000, damping: 20}"}) {
    for (const auto& tau : mixes) {
      const std::string what = std::string(cable) + " tau " + std::to_string(tau[0]) + " " + std::to_string(tau[1]) +
                               " " + std::to_string(tau[2]) + " " + std::to_string(tau[3]);
      const auto s = square(tau, cable);
      Model model;
      ASSERT_NO_THROW(model.m = models::compile_mjcf(models::build_mjcf(s))) << what;
      const mjModel* m = model.m;
      const auto ix = models::ModelIndex::resolve(m, kUavs);
      // no actuator without state after one with state
      bool stateful = false;
      for (int a = 0; a < m->nu; ++a) {
        if (m->actuator_dyntype[a] != mjDYN_NONE) stateful = true;
        EXPECT_FALSE(stateful && m->actuator_dyntype[a] == mjDYN_NONE) << what << ": actuator " << a;
      }
      // every rotor once, by its own name, with its own UAV's lag
      std::set<int> ids;
      for (int i = 0; i < kUavs; ++i) {
        for (int k = 0; k < 4; ++k) {
          const int a = ix.rotor[i][k];
          ids.insert(a);
          EXPECT_EQ(std::string(mj_id2name(m, mjOBJ_ACTUATOR, a)), "uav" + std::to_string(i) + "_rotor" + std::to_string(k));
          EXPECT_EQ(m->actuator_dyntype[a], tau[i] > 0 ? mjDYN_FILTER : mjDYN_NONE) << what << ": uav " << i;
          if (tau[i] > 0) {
            EXPECT_DOUBLE_EQ(m->actuator_dynprm[mjNDYN * a], tau[i]) << what << ": uav " << i;
          }
        }
      }
      EXPECT_EQ(ids.size(), 4u * kUavs) << what;
    }
  }
}

// the shipped scenarios lag all their motors or none: their actuators keep
// the UAV order (rotor k of UAV i is actuator 4 i + k, the springs after them)
TEST(Mjcf, AllOrNoMotorsLaggedKeepTheUavOrder) {
  for (const double tau : {0.0, 0.05}) {
    for (const char* cable : {"{model: rigid}", "{model: elastic, stiffness: 5000, damping: 20}"}) {
      if (tau > 0 && std::string(cable).find("elastic") != std::string::npos) continue;
      Model model;
      model.m = models::compile_mjcf(models::build_mjcf(square({tau, tau, tau, tau}, cable)));
      const auto ix = models::ModelIndex::resolve(model.m, kUavs);
      for (int i = 0; i < kUavs; ++i) {
        for (int k = 0; k < 4; ++k) EXPECT_EQ(ix.rotor[i][k], 4 * i + k) << cable << " tau " << tau;
      }
      for (size_t i = 0; i < ix.cable_spring.size(); ++i) EXPECT_EQ(ix.cable_spring[i], 4 * kUavs + static_cast<int>(i));
    }
  }
}
