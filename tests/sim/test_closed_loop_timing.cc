// the NMPC's computation on the simulated clock in the closed loop (scenario
// timing): under ideal every tick makes a step whose plan takes effect at
// once; under modelled each step's plan takes effect when its modelled
// computation ends, the ticks it covers are skipped (the UAVs fly the last
// plan), and two runs are identical.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "controller/nmpc/layout.h"
#include "sim/closed_loop.h"
#include "sim/physics.h"

using namespace cablesim;

namespace {

constexpr double kPeriod = 0.01;  // s, the paper scenarios' NMPC at 100 Hz

struct Flight {
  std::vector<sim::SolveRecord> solves;
  long ticks = 0;               // NMPC ticks flown
  long skipped = 0, overruns = 0;
  bool plan_followed = true;    // the plan in effect was the newest one whose time had come
};

// the closed loop of a paper scenario over `duration` with the given
// settings; seen: called after every solve with the NMPC
using Seen = std::function<void(const nmpc::Nmpc&)>;
Flight fly(const std::vector<std::string>& sets, double duration, const char* file = "paper_2uav.yaml",
           const Seen& seen = {}) {
  std::vector<std::string> all = sets;
  all.push_back("duration=" + std::to_string(duration));
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/" + file, all);
  sim::Physics phys(s);
  sim::ClosedLoop loop(s, phys);
  mjData* d = phys.data();
  Flight f;
  const long steps = std::lround(duration / s.physics.timestep);
  const long every = std::lround(kPeriod / s.physics.timestep);
  for (long k = 0; k <= steps; ++k) {
    EXPECT_EQ(phys.forward(), sim::StepStatus::ok);
    if (loop.step(d)) {
      EXPECT_EQ(phys.refresh_acceleration(), sim::StepStatus::ok);
    }
    if (k % every == 0) ++f.ticks;
    if (const sim::SolveRecord* r = loop.new_solve()) {
      f.solves.push_back(*r);
      if (seen) seen(*loop.nmpc());
    }
    // the newest plan whose time has come is the one the UAVs fly
    double expected = -1;
    for (const auto& r : f.solves)
      if (r.apply_t <= d->time + 1e-12) expected = r.t;
    if (expected >= 0 && loop.active_plan_time() != expected) f.plan_followed = false;
    EXPECT_EQ(phys.integrate(), sim::StepStatus::ok);
  }
  f.skipped = loop.timing().skipped_ticks();
  f.overruns = loop.timing().overruns();
  return f;
}

TEST(ClosedLoopTiming, IdealStepsAtEveryTickAndAppliesAtOnce) {
  const Flight f = fly({}, 0.5);
  ASSERT_EQ(static_cast<long>(f.solves.size()), f.ticks);
  for (size_t k = 0; k < f.solves.size(); ++k) {
    EXPECT_NEAR(f.solves[k].t, k * kPeriod, 1e-9);
    EXPECT_EQ(f.solves[k].apply_t, f.solves[k].t);
    EXPECT_EQ(f.solves[k].compute_s, 0.0);
    EXPECT_EQ(f.solves[k].start_t, f.solves[k].t);
    EXPECT_EQ(f.solves[k].end_t, f.solves[k].t);
  }
  EXPECT_EQ(f.skipped, 0);
  EXPECT_TRUE(f.plan_followed);
}

TEST(ClosedLoopTiming, AModelledStepDelaysItsPlanAndSkipsTheTicksItCovers) {
  // ten times slower than the calibration and without a budget: the start's
  // restarts cost far more than a period
  const Flight f = fly({"timing.mode=modelled", "timing.cpu_scale=10", "nmpc.solver.budget=0"}, 1.0);
  ASSERT_GT(f.solves.size(), 5u);
  long covered = 0;  // ticks that fell inside a step's computation or its successor's preparation
  for (size_t k = 0; k < f.solves.size(); ++k) {
    const sim::SolveRecord& r = f.solves[k];
    // the cost is the modelled one, ten times; the plan waits for it
    EXPECT_NEAR(r.compute_s, 10 * r.model_s, 1e-12);
    EXPECT_GT(r.model_s, 0.0);
    EXPECT_NEAR(r.apply_t, r.end_t, 1e-12);
    EXPECT_GT(r.end_t, r.t);
    EXPECT_LE(r.start_t, r.t + 1e-12);
    // the step took its measurement at a tick
    EXPECT_NEAR(std::round(r.t / kPeriod) * kPeriod, r.t, 1e-9);
    if (k + 1 < f.solves.size()) {
      const sim::SolveRecord& next = f.solves[k + 1];
      // the next measurement comes at a tick after this step's feedback and the next preparation
      EXPECT_GE(next.t + 1e-9, r.end_t);
      EXPECT_GE(next.start_t + 1e-12, r.end_t);
      covered += std::lround((next.t - r.t) / kPeriod) - 1;
    }
  }
  // every tick either made a step or was skipped, and the skipped ones are
  // those between consecutive steps (and after the last)
  EXPECT_EQ(static_cast<long>(f.solves.size()) + f.skipped, f.ticks);
  EXPECT_GE(f.skipped, covered);
  EXPECT_LE(f.skipped - covered, std::lround((f.solves.back().end_t - f.solves.back().t) / kPeriod) + 2);
  EXPECT_GT(f.skipped, 0);
  EXPECT_GT(f.overruns, 0);
  EXPECT_TRUE(f.plan_followed);
}

TEST(ClosedLoopTiming, ModelledRunsAreIdentical) {
  const Flight a = fly({"timing.mode=modelled", "timing.cpu_scale=3"}, 0.5);
  const Flight b = fly({"timing.mode=modelled", "timing.cpu_scale=3"}, 0.5);
  ASSERT_EQ(a.solves.size(), b.solves.size());
  for (size_t k = 0; k < a.solves.size(); ++k) {
    EXPECT_EQ(a.solves[k].t, b.solves[k].t);
    EXPECT_EQ(a.solves[k].end_t, b.solves[k].end_t);
    EXPECT_EQ(a.solves[k].stats.qp_iterations, b.solves[k].stats.qp_iterations);
  }
  EXPECT_EQ(a.skipped, b.skipped);
}

// the aggressive start of a paper manoeuvre, where the unbounded scheme
// restarts with full QPs; budget 0.9 of the period (the default): every step
// and every period within it, the plan at the budget finite and within the
// input bounds, no failure
void expect_budget_holds(const char* file) {
  const double budget = 0.9 * kPeriod;
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/" + file);
  const auto& c = s.nmpc.constraints;
  long limited = 0, outside = 0, nonfinite = 0;
  const Flight f = fly({"timing.mode=modelled"}, 3.0, file, [&](const nmpc::Nmpc& m) {
    limited += m.stats().budget_limited;
    const int n = m.num_cables();
    for (int k = 0; k < m.nodes(); ++k) {
      const Eigen::VectorXd& u = m.input(k);
      nonfinite += !u.allFinite();
      // the cable jerks and tensions within their (soft) bounds: to 1 % at
      // the node flown, to 2 % along the horizon (the interior iterate of a
      // restart stopped at the budget is not the QP's solution: 1.3 % at a
      // later node of the 4-UAV start)
      const double tol = k == 0 ? 0.01 : 0.02;
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < 3; ++j)
          outside += std::abs(u[nmpc::layout::c(i) + j]) > (1 + tol) * c.cable_jerk_max.value;
        const double t = u[nmpc::layout::t(i)];
        outside += t < (1 - tol) * c.tension.min || t > (1 + tol) * c.tension.max;
      }
    }
  });
  ASSERT_GT(f.solves.size(), 250u);
  // the work of every step (its preparation and feedback) and of every
  // period (a step's feedback and the next preparation)
  for (size_t k = 0; k < f.solves.size(); ++k) {
    const sim::SolveRecord& a = f.solves[k];
    EXPECT_LE(a.compute_s, budget + 1e-12) << "the step at " << a.t << " s";
    if (k + 1 == f.solves.size()) break;
    const sim::SolveRecord& b = f.solves[k + 1];
    const double feedback = a.end_t - a.t, preparation = b.compute_s - (b.end_t - b.t);
    EXPECT_LE(feedback + preparation, budget + 1e-12) << "the period after the step at " << a.t << " s";
  }
  EXPECT_GT(limited, 0);  // the budget did bind
  EXPECT_EQ(nonfinite, 0);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(f.overruns, 0);
  for (const auto& r : f.solves) EXPECT_EQ(r.stats.status, nmpc::SolveStatus::success) << r.t;
}

TEST(ClosedLoopTiming, TheBudgetHoldsInEveryPeriodOfTheManoeuvre) { expect_budget_holds("paper_4uav.yaml"); }

// at 10 UAVs a converged restart costs several periods: the budget stops
// nearly every restart of the start, and the next steps continue it
TEST(ClosedLoopTiming, TheBudgetHoldsInEveryPeriodAtTenUavs) { expect_budget_holds("paper_10uav.yaml"); }

}  // namespace
