#include "render/plots.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

namespace cablesim::render {

const char* plots_python() { return CABLESIM_PYTHON_EXE; }
const char* plots_script() { return CABLESIM_PLOTS_SCRIPT; }

namespace {

// runs the interpreter on args (argv[0] first); its exit status, -1 if it could not start
int run(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

int plot_runs(const std::vector<std::string>& run_dirs, const std::string& solve_time_png) {
  std::vector<std::string> args = {plots_python(), plots_script()};
  if (!solve_time_png.empty()) {
    args.push_back("--solve-time");
    args.push_back(solve_time_png);
  }
  args.insert(args.end(), run_dirs.begin(), run_dirs.end());
  return run(args);
}

int plot_bench(const std::string& bench_csv, const std::string& png) {
  return run({plots_python(), plots_script(), "--bench", bench_csv, png});
}

int campaign_report(const std::string& folder, const std::string& out_html, const std::string& extra_json) {
  std::string script = plots_script();
  script = script.substr(0, script.find_last_of('/') + 1) + "report.py";
  std::vector<std::string> args = {plots_python(), script, folder, out_html};
  if (!extra_json.empty()) {
    args.push_back("--extra");
    args.push_back(extra_json);
  }
  return run(args);
}

}  // namespace cablesim::render
