#include "sim/runner.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "platform/huge_pages.h"
#include "sim/csv_observers.h"
#include "sim/json.h"
#include "sim/run_folder.h"
#include "sim/run_loop.h"
#include "sim/run_metrics.h"
#include "sim/run_observers.h"

namespace cablesim::sim {

namespace {

// the run itself, its files written into dir
RunResult run_in(const scenario::Scenario& s, const RunOptions& opt, const std::filesystem::path& dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  write_file_atomic((dir / "scenario.yaml").string(), scenario::to_yaml(s));
  Physics phys(s);
  write_file_atomic((dir / "model.xml").string(), phys.xml());

  // the loop and what records it: metrics first (the log shows their margin)
  RunLoop loop(s, phys);
  RunMetrics metrics(s);
  LogCsv log(metrics);
  QposCsv qpos;
  NmpcCsv nmpc;
  PredictionCsv prediction;
  DisturbanceRecord disturbances;
  TimingRecord timing;
  ProgressBar bar;
  SummaryWriter summary;
  loop.add(metrics);
  loop.add(log);
  loop.add(qpos);
  if (loop.closed_loop()->nmpc()) {
    loop.add(nmpc);
    loop.add(prediction);
    loop.add(timing);
  }
  loop.add(disturbances);
  if (opt.progress && isatty(STDERR_FILENO)) loop.add(bar);
  loop.add(summary);
  loop.start(dir);

  // the loop's memory is all allocated: the NMPC's sweeps over the horizon
  // then miss the TLB less
  RunSummary r;
  r.duration = s.duration;
  r.mujoco_version = mj_versionString();
  r.huge_pages = opt.huge_pages;
  if (opt.huge_pages) r.pages = platform::use_huge_pages();
  while (loop.step(opt.stop)) {
  }
  loop.close();
  loop.report(r);
  r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  loop.end(r);
  return r;
}

}  // namespace

RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt) {
  // a fresh folder, moved into place at the end; a run that fails on the way
  // still replaces the older run's files with what it wrote
  RunFolder folder(opt.out_dir);
  RunResult r;
  try {
    r = run_in(s, opt, folder.dir());
  } catch (...) {
    try {
      folder.publish();
    } catch (const std::exception&) {
    }
    throw;
  }
  folder.publish();
  return r;
}

}  // namespace cablesim::sim
