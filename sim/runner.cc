#include "sim/runner.h"

#include <unistd.h>

#include <filesystem>

#include "platform/huge_pages.h"
#include "sim/json.h"
#include "sim/run_folder.h"

namespace cablesim::sim {

namespace {

// the run's start: its resolved scenario written first (it stays even if the
// model does not compile)
std::chrono::steady_clock::time_point write_scenario(const scenario::Scenario& s, const std::filesystem::path& dir) {
  const auto wall0 = std::chrono::steady_clock::now();
  write_file_atomic((dir / "scenario.yaml").string(), scenario::to_yaml(s));
  return wall0;
}

Physics& write_model(Physics& p, const std::filesystem::path& dir) {
  write_file_atomic((dir / "model.xml").string(), p.xml());
  return p;
}

}  // namespace

Run::Run(const scenario::Scenario& s, const RunOptions& opt, const std::filesystem::path& dir,
         std::unique_ptr<FlightController> controller)
    : wall0_(write_scenario(s, dir)),
      phys_(s),
      loop_(s, write_model(phys_, dir), std::move(controller)),
      metrics_(s),
      log_(metrics_) {
  loop_.add(metrics_);
  loop_.add(log_);
  loop_.add(qpos_);
  if (loop_.closed_loop()->nmpc()) {
    loop_.add(nmpc_);
    loop_.add(prediction_);
  }
  if (!loop_.closed_loop()->open_loop()) loop_.add(timing_);
  loop_.add(disturbances_);
  if (opt.progress && isatty(STDERR_FILENO)) loop_.add(bar_);
  loop_.add(summary_);
  loop_.start(dir);

  // the loop's memory is all allocated: the NMPC's sweeps over the horizon
  // then miss the TLB less
  r_.duration = s.duration;
  r_.mujoco_version = mj_versionString();
  r_.huge_pages = opt.huge_pages;
  if (opt.huge_pages) r_.pages = platform::use_huge_pages();
}

RunResult Run::finish() {
  if (finished_) return r_;
  finished_ = true;
  loop_.close();
  loop_.report(r_);
  r_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  loop_.end(r_);
  return r_;
}

RunResult run_scenario(const scenario::Scenario& s, const RunOptions& opt) {
  // a fresh folder, moved into place at the end; a run that fails on the way
  // still replaces the older run's files with what it wrote
  RunFolder folder(opt.out_dir);
  return folder.publish_after([&] {
    Run run(s, opt, folder.dir());
    while (run.loop().step(opt.stop)) {
    }
    return run.finish();
  });
}

}  // namespace cablesim::sim
