// the flight controller interface's contract, with a scripted controller in
// the closed loop: steps at its rate with the time since the last one, plans
// taking effect after its delay and interpolated along their nodes, and each
// command mode reaching the rotors the way it should.
#include "sim/flight_controller.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "sim/adapters.h"
#include "sim/closed_loop.h"
#include "sim/physics.h"

using namespace cablesim;

namespace {

// records every step; its plan's nodes carry the step's number and their
// own index in p.x and p.y (the UAV hovers where it is, z from the scenario)
class Scripted : public sim::FlightController {
 public:
  Scripted(double rate, sim::CommandMode mode, double delay, int nodes)
      : rate_(rate), mode_(mode), delay_(delay), nodes_(nodes) {}
  const char* name() const override { return "scripted"; }
  double rate() const override { return rate_; }
  sim::CommandMode mode() const override { return mode_; }
  int plan_nodes() const override { return nodes_; }
  double node_dt() const override { return 0.1; }
  double max_delay() const override { return delay_; }
  sim::StepCost step(const sim::ControlInput& in, sim::Plan& plan) override {
    times.push_back(in.t);
    since.push_back(in.since);
    first.push_back(in.first);
    for (auto& uav : plan.uav) {
      for (int k = 0; k < nodes_; ++k) {
        uav[k] = sim::CommandNode{};
        uav[k].p = Vec3(static_cast<double>(times.size()), k, 4);
        uav[k].thrust = 10 + static_cast<double>(times.size());
      }
    }
    sim::StepCost c;
    c.delay_s = delay_;
    return c;
  }
  std::vector<double> times, since;
  std::vector<bool> first;

 private:
  double rate_;
  sim::CommandMode mode_;
  double delay_;
  int nodes_;
};

scenario::Scenario paper(const std::vector<std::string>& sets = {}) {
  return scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml", sets);
}

// steps the closed loop over n physics steps; calls f(k, loop, d) after each
template <class F>
void drive(sim::Physics& phys, sim::ClosedLoop& loop, int n, F&& f) {
  mjData* d = phys.data();
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
    if (loop.step(d)) {
      ASSERT_EQ(phys.refresh_acceleration(), sim::StepStatus::ok);
    }
    f(k, loop, d);
    ASSERT_EQ(phys.integrate(), sim::StepStatus::ok);
  }
}

TEST(FlightController, StepsAtItsRateWithTheTimeSinceTheLast) {
  const auto s = paper({"disturbances.computation.skip_probability=0.3"});
  sim::Physics phys(s);
  auto owned = std::make_unique<Scripted>(40, sim::CommandMode::position, 0, 1);
  Scripted* c = owned.get();
  sim::ClosedLoop loop(s, phys, std::move(owned));
  long stepped = 0;
  drive(phys, loop, 1000, [&](int k, const sim::ClosedLoop& l, const mjData*) {
    if (l.stepped()) {
      ++stepped;
      EXPECT_EQ(k % 25, 0) << k;  // 40 Hz with a 1 ms physics step
    }
  });
  ASSERT_EQ(static_cast<long>(c->times.size()), stepped);
  EXPECT_EQ(stepped + loop.skipped_updates(), 40);
  EXPECT_GT(loop.skipped_updates(), 3);
  EXPECT_TRUE(c->first[0]);
  EXPECT_EQ(c->since[0], 0);
  for (size_t j = 1; j < c->times.size(); ++j) {
    EXPECT_FALSE(c->first[j]);
    // a skipped update lengthens the time since the last step
    EXPECT_NEAR(c->since[j], c->times[j] - c->times[j - 1], 1e-9) << j;
  }
}

TEST(FlightController, PlansTakeEffectAfterTheirDelayAlongTheirNodes) {
  const auto s = paper();
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys, std::make_unique<Scripted>(10, sim::CommandMode::position, 0.035, 3));
  const auto& ix = phys.index();
  const std::vector<double> hover = scenario::hover_thrusts(s);
  drive(phys, loop, 300, [&](int, const sim::ClosedLoop& l, const mjData* d) {
    const double t = d->time;
    if (t < 0.035 - 1e-9) {
      // no plan yet: the rotors hold the hover thrust
      EXPECT_NEAR(d->ctrl[ix.rotor[1][2]], hover[1] / 4, 1e-12) << t;
      return;
    }
    // the newest plan whose delay has passed, the one made at floor((t - delay) / 0.1) * 0.1
    const double made = std::floor((t - 0.035 + 1e-9) / 0.1) * 0.1;
    EXPECT_NEAR(l.active_plan_time(), made, 1e-9) << t;
    EXPECT_EQ(l.active_plan()[0][0].p.x(), std::round(made / 0.1) + 1) << t;
    EXPECT_EQ(l.active_plan()[0][2].p.y(), 2);
  });
}

TEST(FlightController, RotorModeHoldsThrustsWithoutInnerLoops) {
  const auto s = paper();
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys, std::make_unique<Scripted>(0, sim::CommandMode::rotors, 0, 1));
  const auto& ix = phys.index();
  int changed = 0;
  mjData* d = phys.data();
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(phys.forward(), sim::StepStatus::ok);
    changed += loop.step(d);
    for (int i = 0; i < 4; ++i)
      for (int r = 0; r < 4; ++r) EXPECT_EQ(d->ctrl[ix.rotor[i][r]], 11.0 / 4);
    ASSERT_EQ(phys.integrate(), sim::StepStatus::ok);
  }
  EXPECT_TRUE(loop.open_loop());
  EXPECT_EQ(changed, 1);  // rate 0: one step, written once
}

// the inner loop of a position-mode controller flies towards the plan's
// position; an attitude-mode one follows the plan's thrust
TEST(FlightController, CommandModesReachTheirInnerLoops) {
  const auto s = paper();
  for (auto mode : {sim::CommandMode::position, sim::CommandMode::attitude}) {
    sim::Physics phys(s);
    sim::ClosedLoop loop(s, phys, std::make_unique<Scripted>(100, mode, 0, 1));
    drive(phys, loop, 2, [](int, const sim::ClosedLoop&, const mjData*) {});
    const auto& il = loop.inner_loops();
    EXPECT_EQ(il[0].params().mode,
              mode == sim::CommandMode::position ? controller::Mode::position : controller::Mode::attitude);
  }
  // attitude mode: the collective thrust is the plan's (10 + step number)
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys, std::make_unique<Scripted>(100, sim::CommandMode::attitude, 0, 1));
  const auto& ix = phys.index();
  drive(phys, loop, 1, [&](int, const sim::ClosedLoop&, const mjData* d) {
    double sum = 0;
    for (int r = 0; r < 4; ++r) sum += d->ctrl[ix.rotor[0][r]];
    EXPECT_NEAR(sum, 11.0, 1e-6);
  });
}

// the scenario's word picks the implementation
TEST(FlightController, TheScenarioNamesTheController) {
  for (const char* name : {"nmpc", "hover", "geometric"}) {
    const auto s = paper({std::string("controller=") + name});
    EXPECT_STREQ(sim::make_flight_controller(s)->name(), name);
  }
}

// a Python controller needs a program that makes them: without one the
// scenario is refused at its controller key, and the maker set is the one used
TEST(FlightController, APythonControllerNeedsAMaker) {
  const auto s = paper({"controller={type: python, module: m, class: C}"});
  ASSERT_EQ(sim::python_maker(), nullptr);
  EXPECT_THROW(sim::make_flight_controller(s), std::invalid_argument);
  try {
    sim::check(s);
    ADD_FAILURE() << "checked without a maker";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_EQ(e.key, "controller");
    EXPECT_NE(std::string(e.what()).find("Python support"), std::string::npos) << e.what();
  }
  sim::set_python_maker([](const scenario::Scenario&) -> std::unique_ptr<sim::FlightController> {
    return std::make_unique<Scripted>(50, sim::CommandMode::position, 0, 1);
  });
  EXPECT_NO_THROW(sim::check(s));
  EXPECT_STREQ(sim::make_flight_controller(s)->name(), "scripted");
  sim::set_python_maker(nullptr);
}

}  // namespace
