// cablesim campaign submit FILE --slurm [--tasks N] [--partition P] [--time T]
//   [--jobs-per-task J] [--dry-run] [--out DIR] [--set k=v ...], and campaign status DIR.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/cluster.h"
#include "app/report.h"
#include "campaign/executor.h"
#include "campaign/json_value.h"
#include "campaign/slurm.h"
#include "sim/json.h"

namespace cablesim::app {

namespace {

namespace fs = std::filesystem;
using namespace cablesim::campaign;

// runs args (found on PATH) and returns its stdout; status receives its exit status (-1: did not start)
std::string capture(std::vector<std::string> args, int& status) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fd[2];
  if (pipe(fd) != 0) return status = -1, "";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
  posix_spawn_file_actions_addclose(&fa, fd[0]);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fd[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; rc == 0 && (n = read(fd[0], buf, sizeof(buf))) != 0;) {
    if (n > 0) out.append(buf, static_cast<size_t>(n));
    else if (errno != EINTR) break;
  }
  close(fd[0]);
  status = -1;
  if (rc != 0) return out;
  int ws = 0;
  while (waitpid(pid, &ws, 0) < 0 && errno == EINTR) {
  }
  status = WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
  return out;
}

// sbatch --parsable ARGS...; the job id, empty on failure (sbatch's own message on stderr)
std::string sbatch(const std::vector<std::string>& args) {
  std::vector<std::string> a = {"sbatch", "--parsable"};
  a.insert(a.end(), args.begin(), args.end());
  int status = 0;
  std::string id = capture(a, status);
  if (status == -1) std::fprintf(stderr, "cablesim: cannot run sbatch (is slurm-client installed?)\n");
  if (status != 0) return "";
  id = id.substr(0, id.find_first_of(";\n"));
  return id;
}

int tasks_of(const std::string& out_dir, int fallback) {
  std::ifstream in(fs::path(slurm_dir(out_dir)) / "tasks");
  int n = 0;
  return in >> n && n > 0 ? n : fallback;
}

bool parse_number(const std::string& flag, const std::string& v, int lo, int hi, int& out) {
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < lo || n > hi) {
    std::fprintf(stderr, "cablesim: %s must be a whole number in [%d, %d], got '%s'\n", flag.c_str(), lo, hi, v.c_str());
    return false;
  }
  out = static_cast<int>(n);
  return true;
}

struct SubmitArgs {
  SlurmOptions o;
  std::string file, out;
  bool slurm = false, dry_run = false;
};

// false on bad usage (a message printed)
bool parse_submit(const std::vector<std::string>& args, SubmitArgs& s) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool valued = a == "--tasks" || a == "--partition" || a == "--time" || a == "--jobs-per-task" ||
                        a == "--out" || a == "--set";
    if (valued && i + 1 >= args.size()) {
      std::fprintf(stderr, "cablesim: %s needs a value\n", a.c_str());
      return false;
    }
    const std::string v = valued ? args[++i] : "";
    if (a == "--slurm") s.slurm = true;
    else if (a == "--dry-run") s.dry_run = true;
    else if (a == "--tasks" && !parse_number(a, v, 1, 1000000, s.o.tasks)) return false;
    else if (a == "--jobs-per-task" && !parse_number(a, v, 1, 4096, s.o.jobs_per_task)) return false;
    else if (a == "--partition") s.o.partition = v;
    else if (a == "--time") s.o.time = v;
    else if (a == "--out") s.out = v;
    else if (a == "--set") s.o.sets.push_back(v);
    else if (!valued && a.rfind("-", 0) != 0 && s.file.empty()) s.file = a;
    else if (!valued) {
      std::fprintf(stderr, "cablesim: unexpected argument '%s'\n", a.c_str());
      return false;
    }
  }
  if (s.file.empty() || !s.slurm) {
    std::fprintf(stderr, "cablesim: usage: campaign submit FILE --slurm [--tasks N] [--partition P] [--time T] "
                         "[--jobs-per-task J] [--dry-run] [--out DIR] (Slurm is the one engine)\n");
    return false;
  }
  return true;
}

}  // namespace

int campaign_submit(const std::vector<std::string>& args) {
  SubmitArgs s;
  if (!parse_submit(args, s)) return 2;
  const Campaign c = load_campaign(s.file, s.o.sets);
  SlurmOptions& o = s.o;
  o.exe = self_executable();
  o.file = fs::absolute(s.file).lexically_normal().string();
  o.out_dir = fs::absolute(s.out.empty() ? "out/" + c.name : s.out).lexically_normal().string();
  const int before = tasks_of(o.out_dir, o.tasks);
  if (before != o.tasks && fs::exists(fs::path(o.out_dir) / "tasks")) {
    std::fprintf(stderr, "cablesim: %s holds the tasks of a submission with --tasks %d\n", o.out_dir.c_str(), before);
    return 2;
  }
  const CampaignState st = campaign_state(c, o.out_dir, o.tasks);
  o.only = st.incomplete_tasks;
  o.validate();
  const std::string dir = slurm_dir(o.out_dir);
  fs::create_directories(dir);
  write_campaign_source(o.out_dir, o.file, o.sets);
  sim::write_file_atomic(dir + "/tasks", std::to_string(o.tasks) + "\n");
  sim::write_file_atomic(dir + "/array.sbatch", array_script(c, o));
  sim::write_file_atomic(dir + "/merge.sbatch", merge_script(c, o));
  std::string only;
  for (int t : o.only) only += (only.empty() ? "" : ",") + std::to_string(t);
  std::fprintf(stderr, "campaign %s: %d of %d runs recorded; batch files %s/array.sbatch (tasks %s of %d) and %s/merge.sbatch\n",
               c.name.c_str(), st.done + st.failed, c.runs, dir.c_str(), only.empty() ? "none" : only.c_str(), o.tasks,
               dir.c_str());
  if (s.dry_run) {
    std::fprintf(stderr, "dry run: submit with sbatch %s/array.sbatch, then sbatch --dependency=afterok:ID "
                         "--kill-on-invalid-dep=yes %s/merge.sbatch\n", dir.c_str(), dir.c_str());
    return 0;
  }
  std::string array_id;
  if (!o.only.empty() && (array_id = sbatch({dir + "/array.sbatch"})).empty()) return 4;
  std::vector<std::string> merge_args;
  if (!array_id.empty()) merge_args = {"--dependency=afterok:" + array_id, "--kill-on-invalid-dep=yes"};
  merge_args.push_back(dir + "/merge.sbatch");
  const std::string merge_id = sbatch(merge_args);
  if (merge_id.empty()) return 4;
  std::printf("%s %s\n", array_id.empty() ? "-" : array_id.c_str(), merge_id.c_str());
  std::fprintf(stderr, "submitted job array %s (%zu tasks) and merge job %s; follow with: cablesim campaign status %s\n",
               array_id.empty() ? "(none: every task complete)" : array_id.c_str(), o.only.size(), merge_id.c_str(),
               o.out_dir.c_str());
  return 0;
}

int campaign_status(const std::vector<std::string>& args) {
  if (args.size() != 1 || args[0].rfind("-", 0) == 0) {
    std::fprintf(stderr, "cablesim: usage: campaign status DIR\n");
    return 2;
  }
  const std::string dir = args[0];
  const Campaign c = campaign_from_source(dir);
  const int tasks = tasks_of(dir, 1);
  const CampaignState st = campaign_state(c, dir, tasks);
  std::printf("campaign %s: %d runs: %d done, %d failed, %d missing\n", c.name.c_str(), st.planned, st.done, st.failed,
              st.missing);
  if (st.missing == 0) return 0;
  std::string runs, incomplete;
  for (size_t i = 0; i < st.missing_runs.size() && i < 20; ++i) runs += (i ? ", " : "") + std::to_string(st.missing_runs[i]);
  if (st.missing_runs.size() > 20) runs += ", ...";
  for (int t : st.incomplete_tasks) incomplete += (incomplete.empty() ? "" : ", ") + std::to_string(t);
  std::printf("missing runs: %s\n", runs.c_str());
  if (tasks > 1) std::printf("incomplete tasks: %s of %d (the same submit command submits them again)\n", incomplete.c_str(), tasks);
  return 1;
}

}  // namespace cablesim::app
