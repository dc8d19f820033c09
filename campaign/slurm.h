// a campaign on a Slurm cluster (docs/campaign.md, "Clusters"): plain sbatch files, a job
// array whose task i runs shard i/N into OUT/tasks/task-i (resumable: a task run again
// continues where it stopped), and a merge job after the whole array; and the state of a
// campaign read from its folders alone.
#pragma once

#include <string>
#include <vector>

#include "campaign/spec.h"

namespace cablesim::campaign {

struct SlurmOptions {
  std::string exe;                 // the cablesim binary, absolute (a shared file system is assumed)
  std::string file;                // the campaign file, absolute
  std::vector<std::string> sets;   // its --set overrides
  std::string out_dir;             // the campaign folder, absolute
  int tasks = 4;                   // array tasks (shards)
  int jobs_per_task = 1;           // workers (and CPUs) per task
  std::string partition, time;     // empty: the cluster's defaults
  std::vector<int> only;           // tasks to submit (empty: all)
  void validate() const;           // throws std::invalid_argument
};

// OUT/tasks/task-i, OUT/slurm
std::string task_dir(const std::string& out_dir, int task);
std::string slurm_dir(const std::string& out_dir);

// the job array's and the merge job's batch files
std::string array_script(const Campaign& c, const SlurmOptions& o);
std::string merge_script(const Campaign& c, const SlurmOptions& o);

// the runs of a campaign folder: OUT/results and every OUT/tasks/task-*/results
struct CampaignState {
  int planned = 0, done = 0, failed = 0, missing = 0;  // done: ended ok; failed: crashed, diverged, error
  std::vector<int> missing_runs;                       // sorted
  std::vector<int> incomplete_tasks;                   // tasks (of `tasks`) with a missing run
};
CampaignState campaign_state(const Campaign& c, const std::string& out_dir, int tasks);

}  // namespace cablesim::campaign
