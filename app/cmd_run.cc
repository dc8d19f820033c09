// cablesim run FILE: simulate headless; cablesim check FILE: validate and print.
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "app/commands.h"
#include "scenarios/scenario.h"
#include "sim/adapters.h"
#include "sim/runner.h"

namespace cablesim::app {

namespace {


}  // namespace

int cmd_check(const std::vector<std::string>& args) {
  CommonArgs a;
  if (!parse_common(args, {}, a)) return 2;
  const auto s = sim::load_scenario(a.file, a.sets);
  std::cout << "# " << a.file << ": valid\n" << scenario::to_yaml(s);
  return 0;
}

int cmd_run(const std::vector<std::string>& args) {
  CommonArgs a;
  if (!parse_common(args, {"--no-video", "--plot", "--small-pages"}, a)) return 2;
  const auto flag = [&](const char* f) { return std::find(a.flags.begin(), a.flags.end(), f) != a.flags.end(); };
  auto s = sim::load_scenario(a.file, a.sets);
  if (flag("--no-video")) s.video.enabled = false;
  sim::RunOptions opt;
  opt.out_dir = a.out.empty() ? "out/" + s.name : a.out;
  opt.progress = true;
  opt.stop = stop_on_signals();
  opt.huge_pages = !flag("--small-pages");
  const auto r = sim::run_scenario(s, opt);
  std::fprintf(stderr, "%s: %s%s%s, %.2f s simulated in %.2f s, %d MuJoCo warnings, results in %s\n",
               s.name.c_str(), sim::status_name(r.status), r.reason.empty() ? "" : " (",
               r.reason.empty() ? "" : (r.reason + ")").c_str(), r.simulated_time, r.wall_time, r.warnings.total(),
               opt.out_dir.c_str());
  if (opt.huge_pages)
    std::fprintf(stderr, "%s: memory: %.0f of %.0f MB in 2 MiB pages (%s)\n", s.name.c_str(),
                 r.pages.huge_bytes / 1048576.0, r.pages.anonymous_bytes / 1048576.0, platform::to_string(r.pages.status));
  else
    std::fprintf(stderr, "%s: memory in the kernel's default pages (--small-pages)\n", s.name.c_str());
  // a run whose NMPC did not always succeed says so
  if (r.nmpc_failures > 0)
    std::fprintf(stderr, "%s: the NMPC did not succeed in %ld of %ld solves (nmpc.status_counts in summary.json)\n",
                 s.name.c_str(), r.nmpc_failures, r.nmpc_solves);
  if (r.status == sim::RunStatus::interrupted) return 130;
  int rc = r.status == sim::RunStatus::ok ? 0 : 1;
  if (s.video.enabled && render_video(opt.out_dir, s.video, "") != 0) rc = 1;
  if (flag("--plot") && cmd_plot({opt.out_dir}) != 0) rc = 1;
  return rc;
}

}  // namespace cablesim::app
