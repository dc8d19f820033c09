#include "campaign/slurm.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "campaign/results.h"

namespace cablesim::campaign {

namespace fs = std::filesystem;

namespace {

// a word for the shell: single-quoted unless plain
std::string sh(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=+,:@") ==
                        std::string::npos) {
    return s;
  }
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string sets_args(const SlurmOptions& o) {
  std::string s;
  for (const auto& v : o.sets) s += " --set " + sh(v);
  return s;
}

// the #SBATCH lines every job shares
std::string header(const std::string& job, const SlurmOptions& o, const std::string& log, int cpus) {
  std::string s = "#!/bin/bash\n#SBATCH --job-name=" + job + "\n#SBATCH --output=" + log + "\n";
  s += "#SBATCH --open-mode=append\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  return s;
}

std::string array_range(const SlurmOptions& o) {
  if (o.only.empty() || static_cast<int>(o.only.size()) == o.tasks) return "1-" + std::to_string(o.tasks);
  std::string s;
  for (int t : o.only) s += (s.empty() ? "" : ",") + std::to_string(t);
  return s;
}

}  // namespace

void SlurmOptions::validate() const {
  if (tasks < 1 || tasks > 1000000) throw std::invalid_argument("--tasks must be in [1, 1000000]");
  if (jobs_per_task < 1 || jobs_per_task > 4096) throw std::invalid_argument("--jobs-per-task must be in [1, 4096]");
  if (!fs::path(exe).is_absolute() || !fs::path(file).is_absolute() || !fs::path(out_dir).is_absolute()) {
    throw std::invalid_argument("the binary, campaign file and folder of a cluster job must be absolute paths");
  }
  for (int t : only) {
    if (t < 1 || t > tasks) throw std::invalid_argument("task " + std::to_string(t) + " outside 1.." + std::to_string(tasks));
  }
}

std::string task_dir(const std::string& out_dir, int task) {
  return (fs::path(out_dir) / "tasks" / ("task-" + std::to_string(task))).string();
}

std::string slurm_dir(const std::string& out_dir) { return (fs::path(out_dir) / "slurm").string(); }

std::string array_script(const Campaign& c, const SlurmOptions& o) {
  const std::string n = std::to_string(o.tasks);
  std::string s = header("cablesim-" + c.name, o, slurm_dir(o.out_dir) + "/task-%a.log", o.jobs_per_task);
  s += "#SBATCH --array=" + array_range(o) + "\n#SBATCH --requeue\n";
  s += "# task i runs the runs k with k mod " + n + " = i - 1 of campaign " + c.name + " into its own folder;\n";
  s += "# run again (requeued, or resubmitted) it continues where it stopped\n";
  s += "set -eu\nexec " + sh(o.exe) + " campaign " + sh(o.file) + sets_args(o) + " --shard \"$SLURM_ARRAY_TASK_ID/" + n +
       "\" --jobs " + std::to_string(o.jobs_per_task) + " --out " + sh(o.out_dir + "/tasks") + "/task-\"$SLURM_ARRAY_TASK_ID\"\n";
  return s;
}

std::string merge_script(const Campaign& c, const SlurmOptions& o) {
  std::string s = header("cablesim-" + c.name + "-merge", o, slurm_dir(o.out_dir) + "/merge.log", 1);
  s += "# after the whole array: merges the task folders into the campaign folder, then reports\n";
  s += "# the runs that are missing (exit status 1 when there are any)\nset -eu\ntasks=()\n";
  s += "for d in " + sh(o.out_dir + "/tasks") + "/task-*; do [ -d \"$d/results\" ] && tasks+=(\"$d\"); done\n";
  s += sh(o.exe) + " campaign merge " + sh(o.file) + sets_args(o) + " --out " + sh(o.out_dir) + " \"${tasks[@]}\"\n";
  s += "exec " + sh(o.exe) + " campaign status " + sh(o.out_dir) + "\n";
  return s;
}

CampaignState campaign_state(const Campaign& c, const std::string& out_dir, int tasks) {
  std::map<int, std::string> status;  // run -> its status
  std::vector<std::string> dirs = {out_dir};
  const fs::path task_root = fs::path(out_dir) / "tasks";
  if (fs::is_directory(task_root)) {
    for (const auto& e : fs::directory_iterator(task_root)) dirs.push_back(e.path().string());
  }
  for (const auto& d : dirs) {
    if (!fs::is_directory(fs::path(d) / "results")) continue;
    for (const auto& r : read_records(d, c.fingerprint())) status.emplace(r.run, r.status);
  }
  CampaignState s;
  s.planned = c.runs;
  for (const auto& [run, st] : status) (st == "ok" ? s.done : s.failed)++;
  for (int k = 0; k < c.runs; ++k) {
    if (status.count(k)) continue;
    s.missing_runs.push_back(k);
    s.incomplete_tasks.push_back(k % tasks + 1);
  }
  s.missing = static_cast<int>(s.missing_runs.size());
  std::sort(s.incomplete_tasks.begin(), s.incomplete_tasks.end());
  s.incomplete_tasks.erase(std::unique(s.incomplete_tasks.begin(), s.incomplete_tasks.end()), s.incomplete_tasks.end());
  return s;
}

}  // namespace cablesim::campaign
