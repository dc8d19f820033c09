// campaign runs in worker processes: each run is
//   cablesim run OUT/runs/run-NNNNNN/run.yaml --out OUT/runs/run-NNNNNN --no-video
// in its own process, so a crash ends only that run. a worker stopped by a
// signal (killed, or its run interrupted while the campaign goes on) is
// started once more, then recorded as crashed with the signal; a worker
// ending without a summary is recorded as crashed; a run whose files cannot
// be written (status io_error) is recorded as error; a run
// whose scenario does not load is recorded as error without a worker; an
// interrupted run is never recorded (a restart runs it again).
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "campaign/results.h"

namespace cablesim::campaign {

struct ExecOptions {
  std::string out_dir;                      // results, tables and run folders
  std::string exe;                          // the cablesim binary the workers run
  int jobs = 0;                             // parallel workers; 0 = one per core
  int shard = 1, shards = 1;                // run the indices i with i % shards == shard - 1
  bool keep_logs = false;                   // keep each run's log.csv and qpos.csv
  const std::atomic<bool>* stop = nullptr;  // set asynchronously to interrupt
  std::function<void(const RunRecord&, int done, int total)> on_run;  // after each recorded run
  void validate() const;                    // throws std::invalid_argument
};

struct CampaignOutcome {
  int planned = 0;                          // runs of this shard
  int skipped = 0;                          // recorded before this call
  int recorded = 0;                         // recorded by this call
  int missing = 0;                          // planned and still without a record
  bool interrupted = false;                 // stopped with runs left
};

// run every planned run that has no record yet, then rebuild the tables;
// holds OUT/.lock (flock) meanwhile; throws std::runtime_error if out_dir
// holds another campaign's results or another process holds its lock
CampaignOutcome run_campaign(const Campaign& c, const ExecOptions& opt);

// one run in a worker process in run_dir, waiting for it; nullopt when interrupted
std::optional<RunRecord> execute_run(const Campaign& c, const RunPlan& p, const std::string& run_dir,
                                     const std::string& exe, bool keep_logs, const std::atomic<bool>* stop);

// OUT/runs/run-NNNNNN
std::string run_dir(const std::string& out_dir, int run);

// the running program's own binary (/proc/self/exe resolved)
std::string self_executable();

}  // namespace cablesim::campaign
