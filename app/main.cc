// cablesim: the command line tool.
//   cablesim run FILE [--out DIR] [--set key.path=value ...]
//   cablesim check FILE [--set key.path=value ...]
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/runner.h"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop = true; }

int usage() {
  std::fprintf(stderr,
               "usage:\n"
               "  cablesim run FILE [--out DIR] [--set key.path=value ...]\n"
               "  cablesim check FILE [--set key.path=value ...]\n");
  return 2;
}

struct Args {
  std::string file, out;
  std::vector<std::string> sets;
};

// parses FILE and the options shared by the subcommands; false on bad usage
bool parse(int argc, char** argv, Args& a) {
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    if ((s == "--out" || s == "--set") && i + 1 < argc) {
      (s == "--out" ? a.out : a.sets.emplace_back()) = argv[++i];
    } else if (s.rfind("--set=", 0) == 0) {
      a.sets.push_back(s.substr(6));
    } else if (s.rfind("--out=", 0) == 0) {
      a.out = s.substr(6);
    } else if (!s.empty() && s[0] != '-' && a.file.empty()) {
      a.file = s;
    } else {
      std::fprintf(stderr, "cablesim: unexpected argument '%s'\n", s.c_str());
      return false;
    }
  }
  if (a.file.empty()) std::fprintf(stderr, "cablesim: missing scenario FILE\n");
  return !a.file.empty();
}

int cmd_check(const Args& a) {
  const auto s = cablesim::scenario::load_file(a.file, a.sets);
  std::cout << "# " << a.file << ": valid\n" << cablesim::scenario::to_yaml(s);
  return 0;
}

int cmd_run(const Args& a) {
  const auto s = cablesim::scenario::load_file(a.file, a.sets);
  cablesim::sim::RunOptions opt;
  opt.out_dir = a.out.empty() ? "out/" + s.name : a.out;
  opt.progress = true;
  opt.stop = &g_stop;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto r = cablesim::sim::run_scenario(s, opt);
  std::fprintf(stderr, "%s: %s%s%s, %.2f s simulated in %.2f s, %d MuJoCo warnings, results in %s\n",
               s.name.c_str(), cablesim::sim::status_name(r.status), r.reason.empty() ? "" : " (",
               r.reason.empty() ? "" : (r.reason + ")").c_str(), r.simulated_time, r.wall_time,
               r.warnings.total(), opt.out_dir.c_str());
  if (r.status == cablesim::sim::RunStatus::interrupted) return 130;
  return r.status == cablesim::sim::RunStatus::ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  Args a;
  if (cmd != "run" && cmd != "check") {
    std::fprintf(stderr, "cablesim: unknown command '%s'\n", cmd.c_str());
    return usage();
  }
  if (!parse(argc, argv, a)) return usage();
  try {
    return cmd == "run" ? cmd_run(a) : cmd_check(a);
  } catch (const cablesim::scenario::ScenarioError& e) {
    std::fprintf(stderr, "cablesim: error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cablesim: error: %s\n", e.what());
    return 4;
  }
}
