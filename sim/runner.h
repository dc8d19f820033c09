// headless runs: simulate a scenario and write its results into a folder
// (scenario.yaml, model.xml, log.csv, qpos.csv, nmpc.csv and prediction.csv
// for the closed loop, summary.json). the files are written into a fresh
// temporary folder beside the run folder and moved into place at the end
// (run_folder.h), so that a rerun never leaves an older run's files beside
// its own; every write is checked (status io_error).
#pragma once

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "scenarios/scenario.h"
#include "sim/csv_observers.h"
#include "sim/flight_controller.h"
#include "sim/physics.h"
#include "sim/run_loop.h"
#include "sim/run_metrics.h"
#include "sim/run_observers.h"
#include "sim/run_summary.h"

namespace cablesim::sim {

struct RunOptions {
  std::string out_dir;                          // created if missing; an older run's files replaced
  bool progress = false;                        // progress bar on stderr (a terminal only)
  const std::atomic<bool>* stop = nullptr;      // set asynchronously to interrupt
  // once the run's memory is allocated, put the process's memory in 2 MiB
  // pages (platform::use_huge_pages; summary.json "memory"). the results do
  // not depend on it; a library caller leaves the process's memory alone
  bool huge_pages = false;
};

// what a run returns: its summary (run_summary.h), the figures of summary.json
using RunResult = RunSummary;

// runs the scenario; a write that fails during the run ends it with status
// io_error; throws std::runtime_error if a file cannot be written before or
// after the loop (the scenario, the model, the summary), or the model does not compile
RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt);

// a run in progress: its physics, loop and records writing into dir (a
// RunFolder's, which the caller publishes, also when the run fails), the
// loop stepped by the caller. run_scenario steps it to the end; the lockstep
// loop (sim/stepper.h) to each control tick. s must outlive it.
class Run {
 public:
  // writes scenario.yaml and model.xml into dir, starts the records (throws
  // std::runtime_error as run_scenario); controller: the caller's in place
  // of the scenario's (null: the scenario's)
  Run(const scenario::Scenario& s, const RunOptions& opt, const std::filesystem::path& dir,
      std::unique_ptr<FlightController> controller = nullptr);
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  RunLoop& loop() { return loop_; }
  // after the last step: closes the records and writes summary.json; once
  // (throws std::runtime_error)
  RunResult finish();
  bool finished() const { return finished_; }

 private:
  std::chrono::steady_clock::time_point wall0_;
  Physics phys_;
  RunLoop loop_;
  // the records: metrics first (the log shows their margin)
  RunMetrics metrics_;
  LogCsv log_;
  QposCsv qpos_;
  NmpcCsv nmpc_;
  PredictionCsv prediction_;
  DisturbanceRecord disturbances_;
  TimingRecord timing_;
  ProgressBar bar_;
  SummaryWriter summary_;
  RunSummary r_;
  bool finished_ = false;
};

}  // namespace cablesim::sim
