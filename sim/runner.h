// headless runs: simulate a scenario and write its results into a folder
// (scenario.yaml, model.xml, log.csv, qpos.csv, nmpc.csv and prediction.csv
// for the closed loop, summary.json).
#pragma once

#include <atomic>
#include <string>

#include "scenarios/scenario.h"
#include "sim/run_summary.h"

namespace cablesim::sim {

struct RunOptions {
  std::string out_dir;                          // created if missing
  bool progress = false;                        // progress bar on stderr (a terminal only)
  const std::atomic<bool>* stop = nullptr;      // set asynchronously to interrupt
  // once the run's memory is allocated, put the process's memory in 2 MiB
  // pages (platform::use_huge_pages; summary.json "memory"). the results do
  // not depend on it; a library caller leaves the process's memory alone
  bool huge_pages = false;
};

// what a run returns: its summary (run_summary.h), the figures of summary.json
using RunResult = RunSummary;

// runs the scenario; throws std::runtime_error only if the output cannot be written
RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt);

}  // namespace cablesim::sim
