// the run loop's contract with its observers: what they see, how often and
// in which order, and how a run ends.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/physics.h"
#include "sim/run_loop.h"

using namespace cablesim;

namespace {

// counts the notifications and checks their order within a step
struct Recorder : sim::RunObserver {
  bool started = false, ended = false, had_loop = false, open_loop = false;
  long steps = 0, logs = 0, solves = 0, last_k = -1;
  long solve_k = -1;            // the step whose solve was seen last, before its on_step
  bool out_of_order = false;
  double end_time = -1;
  void on_start(const sim::RunContext& c) override {
    started = true;
    had_loop = c.loop != nullptr;
    open_loop = had_loop && c.loop->open_loop();
  }
  void on_solve(const sim::SolveRecord&) override {
    ++solves;
    solve_k = last_k + 1;
  }
  void on_step(const sim::StepView& v) override {
    out_of_order |= v.k != last_k + 1;
    last_k = v.k;
    ++steps;
  }
  void on_log(const sim::StepView& v) override {
    out_of_order |= v.k != last_k;
    ++logs;
  }
  void report(sim::RunSummary& r) const override { r.nmpc_solves = solves; }
  void on_end(const sim::RunSummary& r) override {
    ended = true;
    end_time = r.simulated_time;
  }
};

scenario::Scenario paper(const std::vector<std::string>& sets) {
  return scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml", sets);
}

// runs s to its end with a recorder (stop: polled every step)
sim::RunSummary run(const scenario::Scenario& s, Recorder& rec, const std::atomic<bool>* stop = nullptr) {
  sim::Physics phys(s);
  sim::RunLoop loop(s, phys);
  loop.add(rec);
  // a folder of this process's own: tests run in parallel
  const auto dir = std::filesystem::temp_directory_path() / ("cablesim_test_run_loop_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  loop.start(dir);
  long steps = 0;
  while (loop.step(stop)) ++steps;
  EXPECT_FALSE(loop.step(stop));  // an ended run stays ended
  sim::RunSummary r;
  loop.report(r);
  loop.end(r);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(rec.steps, steps + 1);
  return r;
}

}  // namespace

TEST(RunLoop, ObserversSeeEveryStepEverySolveAndTheLogRate) {
  // 0.1 s at 1 ms steps, the NMPC and the log at 100 Hz
  const auto s = paper({"duration=0.1", "video.enabled=false"});
  Recorder rec;
  const sim::RunSummary r = run(s, rec);
  EXPECT_EQ(r.status, sim::RunStatus::ok);
  EXPECT_TRUE(r.reason.empty());
  EXPECT_NEAR(r.simulated_time, 0.1, 1e-9);
  EXPECT_TRUE(rec.started && rec.ended && rec.had_loop);
  EXPECT_FALSE(rec.out_of_order);
  EXPECT_EQ(rec.steps, 101);
  EXPECT_EQ(rec.logs, 11);
  EXPECT_EQ(rec.solves, 11);
  EXPECT_EQ(rec.solve_k, 100);  // the last step's solve, seen before its on_step
  // the observers' figures are in the summary, the end saw the complete one
  EXPECT_EQ(r.nmpc_solves, 11);
  EXPECT_EQ(rec.end_time, r.simulated_time);
}

TEST(RunLoop, TheHoverStandInSolvesNothing) {
  const auto s = paper({"duration=0.05", "controller=hover", "video.enabled=false"});
  Recorder rec;
  const sim::RunSummary r = run(s, rec);
  EXPECT_EQ(r.status, sim::RunStatus::ok);
  // hover is the closed loop's open-loop controller: no inner loop, no solve
  EXPECT_TRUE(rec.had_loop && rec.open_loop);
  EXPECT_EQ(rec.solves, 0);
  EXPECT_EQ(rec.steps, 51);
}

TEST(RunLoop, AStopEndsTheRunAfterTheStepItWasSeenIn) {
  const auto s = paper({"video.enabled=false"});
  Recorder rec;
  const std::atomic<bool> stop{true};
  const sim::RunSummary r = run(s, rec, &stop);
  EXPECT_EQ(r.status, sim::RunStatus::interrupted);
  EXPECT_EQ(r.reason, "interrupted at t = 0.000000 s");
  EXPECT_EQ(rec.steps, 1);
  EXPECT_EQ(rec.logs, 1);
}
