// the run's other observers: the progress bar, the record of what the
// disturbances did, and the summary.json writer.
#pragma once

#include <filesystem>
#include <vector>

#include "sim/run_observer.h"

namespace cablesim::sim {

// a progress bar on stderr: simulated over total time, 200 updates a run
class ProgressBar : public RunObserver {
 public:
  void on_start(const RunContext& c) override;
  void on_step(const StepView& v) override;
  void on_end(const RunSummary& r) override;

 private:
  double total_ = 0;  // s
  long every_ = 1;    // physics steps between updates
};

// what the disturbances did over the run: the summary's "disturbances", for a
// run with disturbances or an NMPC model mismatch
class DisturbanceRecord : public RunObserver {
 public:
  void on_start(const RunContext& c) override;
  void on_step(const StepView& v) override;
  void report(RunSummary& r) const override;

 private:
  const scenario::Scenario* s_ = nullptr;
  const ClosedLoop* loop_ = nullptr;
  long steps_ = 0;
  double wind_speed_sum_ = 0, wind_speed_max_ = 0;  // m/s
  long degraded_steps_ = 0;  // steps with a rotor below full effectiveness
};

// the flight controller's computation on the simulated clock (scenario
// timing), every step it made: the summary's "timing", for closed-loop runs
class TimingRecord : public RunObserver {
 public:
  void on_start(const RunContext& c) override;
  void on_step(const StepView& v) override;
  void report(RunSummary& r) const override;

 private:
  const scenario::Scenario* s_ = nullptr;
  const ClosedLoop* loop_ = nullptr;
  std::vector<double> compute_ms_, cpu_ms_, model_ms_;  // per step (reserved at the start)
};

// summary.json, written from the summary at the end
class SummaryWriter : public RunObserver {
 public:
  void on_start(const RunContext& c) override { path_ = c.dir / "summary.json"; }
  void on_end(const RunSummary& r) override;

 private:
  std::filesystem::path path_;
};

}  // namespace cablesim::sim
