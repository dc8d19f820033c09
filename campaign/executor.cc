#include "campaign/executor.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "campaign/json_value.h"
#include "sim/json.h"

namespace cablesim::campaign {

namespace fs = std::filesystem;

namespace {

struct Worker {
  pid_t pid;
  RunPlan plan;
  std::string dir;
  unsigned seed;
  int attempts = 1;  // a worker stopped by a signal is started once more
};

// a worker that a signal ended while the campaign went on: killed, or its
// run interrupted by SIGINT or SIGTERM (cablesim run's exit status 130)
bool stopped_by_signal(int status) {
  return WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 130);
}

// the campaign folder's lock: OUT/.lock held with flock while a campaign
// process works in it (workers do not inherit it)
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir) {
    fs::create_directories(dir);
    const std::string path = (fs::path(dir) / ".lock").string();
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("campaign: cannot open " + path + ": " + std::strerror(errno));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      close(fd_);
      if (e == EWOULDBLOCK) {
        throw std::runtime_error("campaign: the folder " + dir + " is in use by another campaign process (" + path +
                                 " is locked); wait for it to end or use another --out");
      }
      throw std::runtime_error("campaign: cannot lock " + path + ": " + std::strerror(e));
    }
  }
  ~FolderLock() { close(fd_); }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

RunRecord skeleton(const Campaign& c, const RunPlan& p) {
  RunRecord r;
  r.run = p.index;
  r.fingerprint = c.fingerprint();
  for (size_t j = 0; j < c.parameters.size(); ++j) r.parameters.emplace_back(c.parameters[j].key, p.values.at(j));
  return r;
}

// a fresh run folder with the run's scenario file; a plan whose scenario
// does not load gives its error record instead
std::optional<RunRecord> prepare(const Campaign& c, const RunPlan& p, const std::string& dir, unsigned& seed) {
  try {
    seed = load_run(c, p).seed;
  } catch (const scenario::ScenarioError& e) {
    RunRecord r = skeleton(c, p);
    r.seed = p.seed.value_or(0);
    r.status = "error";
    r.reason = e.what();
    return r;
  }
  fs::remove_all(dir);
  fs::create_directories(dir);
  sim::write_file_atomic((fs::path(dir) / "run.yaml").string(), run_yaml(c, p));
  return std::nullopt;
}

pid_t spawn(const std::string& exe, const std::string& dir) {
  const std::string yaml = (fs::path(dir) / "run.yaml").string(), log = (fs::path(dir) / "worker.log").string();
  std::vector<std::string> args = {exe, "run", yaml, "--out", dir, "--no-video"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot start a worker: ") + std::strerror(errno));
  if (pid == 0) {
    // the worker: output to its log, no input, ends with the campaign
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_RDONLY);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    if (null >= 0) dup2(null, STDIN_FILENO);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    execv(exe.c_str(), argv.data());
    const char msg[] = "cablesim campaign: cannot execute the worker binary\n";
    if (write(STDERR_FILENO, msg, sizeof(msg) - 1) < 0) _exit(126);
    _exit(127);
  }
  return pid;
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    // the progress bar rewrites its line with carriage returns
    const size_t cr = line.find_last_of('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last.size() > 300 ? last.substr(0, 300) + "..." : last;
}

// the record of a finished worker; nullopt if it was interrupted
std::optional<RunRecord> collect(const Campaign& c, const Worker& w, int status, bool stopping, bool keep_logs) {
  RunRecord r = skeleton(c, w.plan);
  r.seed = w.seed;
  const fs::path dir(w.dir), summary = dir / "summary.json";
  const std::string tries = w.attempts > 1 ? ", twice" : "";
  if (WIFSIGNALED(status)) {
    if (stopping) return std::nullopt;
    r.status = "crashed";
    r.reason = "worker killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")" + tries;
  } else if (stopped_by_signal(status) && !stopping) {
    r.status = "crashed";
    r.reason = "worker stopped by a signal (its run interrupted)" + tries;
  } else if (!fs::exists(summary)) {
    if (stopping) return std::nullopt;
    r.status = "crashed";
    r.reason = "worker exited with status " + std::to_string(WEXITSTATUS(status)) + " without a summary";
    const std::string tail = last_line((dir / "worker.log").string());
    if (!tail.empty()) r.reason += ": " + tail;
  } else {
    try {
      const JsonValue s = read_json_file(summary.string());
      const JsonValue* st = s.find("status");
      if (!st || st->type != JsonValue::Type::string) throw std::runtime_error(summary.string() + ": no status");
      if (st->string == "interrupted") return std::nullopt;
      const std::set<std::string> known = {"ok", "crashed", "diverged", "error"};
      r.status = known.count(st->string) ? st->string : "crashed";
      if (const JsonValue* why = s.find("reason"); why && why->type == JsonValue::Type::string) r.reason = why->string;
      // a run whose files could not be written: an error of the campaign's machine
      if (st->string == "io_error") {
        r.status = "error";
        r.reason = "io_error: " + r.reason;
      } else if (!known.count(st->string)) {
        r.reason = "unknown status '" + st->string + "': " + r.reason;
      }
      flatten_numbers(s, "", r.metrics);
    } catch (const std::runtime_error& e) {
      r.status = "crashed";
      r.reason = std::string("unreadable summary: ") + e.what();
      r.metrics.clear();
    }
  }
  if (!keep_logs) {
    fs::remove(dir / "log.csv");
    fs::remove(dir / "qpos.csv");
  }
  return r;
}

void nap() { std::this_thread::sleep_for(std::chrono::milliseconds(10)); }

// starts w's run once more in a fresh folder
void restart(const Campaign& c, Worker& w, const std::string& exe) {
  unsigned seed = 0;
  prepare(c, w.plan, w.dir, seed);
  w.pid = spawn(exe, w.dir);
  ++w.attempts;
}

// the workers of running that ended: started once more if a signal stopped
// them (the campaign going on), else collected and recorded; true if any ended
template <class Record>
bool reap(const Campaign& c, std::vector<Worker>& running, bool stopping, const ExecOptions& opt, Record& record) {
  bool any = false;
  for (auto it = running.begin(); it != running.end();) {
    int status = 0;
    if (waitpid(it->pid, &status, WNOHANG) != it->pid) {
      ++it;
      continue;
    }
    any = true;
    if (!stopping && it->attempts == 1 && stopped_by_signal(status)) {
      restart(c, *it, opt.exe);
      ++it;
      continue;
    }
    if (const auto r = collect(c, *it, status, stopping, opt.keep_logs)) record(*r);
    it = running.erase(it);
  }
  return any;
}

}  // namespace

void ExecOptions::validate() const {
  if (out_dir.empty()) throw std::invalid_argument("campaign: no output folder");
  if (exe.empty() || access(exe.c_str(), X_OK) != 0) {
    throw std::invalid_argument("campaign: cannot execute the worker binary '" + exe + "'");
  }
  if (jobs < 0) throw std::invalid_argument("campaign: jobs must be >= 0");
  if (shards < 1 || shard < 1 || shard > shards) throw std::invalid_argument("campaign: shard K/N needs 1 <= K <= N");
}

std::string run_dir(const std::string& out_dir, int run) {
  char b[32];
  std::snprintf(b, sizeof(b), "run-%06d", run);
  return (fs::path(out_dir) / "runs" / b).string();
}

std::string self_executable() { return fs::read_symlink("/proc/self/exe").string(); }

CampaignOutcome run_campaign(const Campaign& c, const ExecOptions& opt) {
  opt.validate();
  const FolderLock lock(opt.out_dir);
  CampaignOutcome out;
  std::set<int> done;
  for (const auto& r : read_records(opt.out_dir, c.fingerprint())) done.insert(r.run);
  std::vector<int> todo;
  for (int i = opt.shard - 1; i < c.runs; i += opt.shards) {
    ++out.planned;
    if (done.count(i)) ++out.skipped;
    else todo.push_back(i);
  }
  const int jobs = opt.jobs > 0 ? opt.jobs : std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  auto record = [&](const RunRecord& r) {
    write_record(opt.out_dir, r);
    ++out.recorded;
    if (opt.on_run) opt.on_run(r, out.skipped + out.recorded, out.planned);
  };
  std::vector<Worker> running;
  bool stopping = false;
  size_t next = 0;
  try {
    while (true) {
      if (!stopping && opt.stop && opt.stop->load()) {
        stopping = true;
        for (const auto& w : running) kill(w.pid, SIGTERM);
      }
      while (!stopping && static_cast<int>(running.size()) < jobs && next < todo.size()) {
        const RunPlan plan = plan_run(c, todo[next++]);
        const std::string dir = run_dir(opt.out_dir, plan.index);
        unsigned seed = 0;
        if (const auto err = prepare(c, plan, dir, seed)) {
          record(*err);
          continue;
        }
        running.push_back({spawn(opt.exe, dir), plan, dir, seed});
      }
      if (running.empty() && (stopping || next >= todo.size())) break;
      if (!reap(c, running, stopping, opt, record)) nap();
    }
  } catch (...) {
    // never leave workers behind
    for (const auto& w : running) {
      kill(w.pid, SIGTERM);
      waitpid(w.pid, nullptr, 0);
    }
    throw;
  }
  out.missing = out.planned - out.skipped - out.recorded;
  out.interrupted = stopping && out.missing > 0;
  write_tables(c, opt.out_dir);
  return out;
}

std::optional<RunRecord> execute_run(const Campaign& c, const RunPlan& p, const std::string& dir,
                                     const std::string& exe, bool keep_logs, const std::atomic<bool>* stop) {
  Worker w{0, p, dir, 0};
  if (auto err = prepare(c, p, dir, w.seed)) return err;
  w.pid = spawn(exe, dir);
  bool stopping = false;
  int status = 0;
  while (true) {
    if (waitpid(w.pid, &status, WNOHANG) == w.pid) {
      // a worker stopped by a signal (the caller going on) runs once more
      if (stopping || w.attempts > 1 || !stopped_by_signal(status)) break;
      restart(c, w, exe);
    }
    if (!stopping && stop && stop->load()) {
      stopping = true;
      kill(w.pid, SIGTERM);
    }
    nap();
  }
  return collect(c, w, status, stopping, keep_logs);
}

}  // namespace cablesim::campaign
