// headless runs: simulate a scenario and write its results into a folder
// (scenario.yaml, model.xml, log.csv, qpos.csv, nmpc.csv and prediction.csv
// for the closed loop, summary.json). the files are written into a fresh
// temporary folder beside the run folder and moved into place at the end
// (run_folder.h), so that a rerun never leaves an older run's files beside
// its own; every write is checked (status io_error).
#pragma once

#include <atomic>
#include <string>

#include "scenarios/scenario.h"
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

}  // namespace cablesim::sim
