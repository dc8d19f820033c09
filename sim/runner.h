// headless runs: simulate a scenario and write its results into a folder
// (scenario.yaml, model.xml, log.csv, qpos.csv, summary.json).
#pragma once

#include <atomic>
#include <string>

#include "platform/huge_pages.h"
#include "scenarios/scenario.h"
#include "sim/physics.h"

namespace cablesim::sim {

struct RunOptions {
  std::string out_dir;                          // created if missing
  bool progress = false;                        // progress bar on stderr
  const std::atomic<bool>* stop = nullptr;      // set asynchronously to interrupt
  // once the run's memory is allocated, put the process's memory in 2 MiB
  // pages (platform::use_huge_pages; summary.json "memory"). the results do
  // not depend on it; a library caller leaves the process's memory alone
  bool huge_pages = false;
};

// ok: ran to the end; crashed: the load or a UAV hit the floor or UAVs collided;
// diverged: NaN or MuJoCo instability; interrupted: stopped by the user
enum class RunStatus { ok, crashed, diverged, interrupted };
const char* status_name(RunStatus s);

struct RunResult {
  RunStatus status = RunStatus::ok;
  double simulated_time = 0;   // s
  double wall_time = 0;        // s
  WarningCounts warnings;
  std::string reason;          // what ended the run early, if anything
  // NMPC solves, and those whose status was not success (by status: summary.json)
  long nmpc_solves = 0, nmpc_failures = 0;
  // what RunOptions::huge_pages gave (a default report when it is off)
  platform::HugePageReport pages;
};

// runs the scenario; throws std::runtime_error only if the output cannot be written
RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt);

}  // namespace cablesim::sim
