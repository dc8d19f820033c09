#include "app/commands.h"
#include "app/report.h"

#include <algorithm>
#include <csignal>
#include <cstdio>

namespace cablesim::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {
      {"run", "FILE [--out DIR] [--set key.path=value ...] [--no-video] [--plot] [--small-pages]",
       "Simulates the scenario FILE headless and writes its run folder (logs, summary.json, video.mp4).\n"
       "  --out DIR              the run folder (default out/NAME, NAME the scenario's name)\n"
       "  --set key.path=value   overrides one scenario key (repeatable), e.g. --set duration=5\n"
       "  --no-video             skips the video\n"
       "  --plot                 also draws the figures into DIR/plots/ (as cablesim plot DIR)\n"
       "  --small-pages          leaves the run's memory in the kernel's default pages (no 2 MiB pages)\n",
       cmd_run},
      {"check", "FILE [--set key.path=value ...]",
       "Validates the scenario FILE and prints it resolved, every default filled in.\n"
       "  --set key.path=value   overrides one scenario key (repeatable)\n",
       cmd_check},
      {"render", "RUN_DIR [--width W] [--height H] [--fps F] [--camera follow|fixed|top|side] [--out FILE]",
       "Renders the video of a run folder again from its qpos.csv (defaults: the run's scenario.yaml).\n"
       "  --width W, --height H  frame size in pixels\n"
       "  --fps F                frames per second\n"
       "  --camera MODE          follow, fixed, top or side\n"
       "  --out FILE             the video file (default RUN_DIR/video.mp4)\n",
       cmd_render},
      {"plot", "RUN_DIR... [--solve-time FILE.png] | --bench BENCH.csv OUT.png",
       "Draws the figures of one or more run folders into RUN_DIR/plots/.\n"
       "  --solve-time FILE.png  also the box plot of NMPC solve time against the number of UAVs,\n"
       "                         over all the given runs\n"
       "  --bench BENCH.csv OUT.png\n"
       "                         box plots of step times from the csv of bench_nmpc --csv\n",
       cmd_plot},
      {"campaign", "FILE [--out DIR] [--jobs N] [--shard K/N] [--keep-logs] [--set key.path=value ...]"
                   " | merge FILE --out DIR SHARD_DIR... | replay FILE --run K [--out DIR] [--no-video]"
                   " | submit FILE --slurm [--tasks N] [--partition P] [--time T] [--jobs-per-task J] [--dry-run]"
                   " | status DIR",
       "Runs the Monte Carlo campaign FILE in worker processes (docs/campaign.md); an interrupted\n"
       "campaign resumes with the same command.\n"
       "  --out DIR              the campaign folder (default out/NAME)\n"
       "  --jobs N               worker processes (default: one per core)\n"
       "  --shard K/N            runs only the runs k with k mod N = K - 1\n"
       "  --keep-logs            keeps every run's log.csv and qpos.csv\n"
       "  --set key.path=value   overrides one campaign key (repeatable)\n"
       "merge FILE --out DIR SHARD_DIR...\n"
       "                         merges the folders of the shards of one campaign\n"
       "replay FILE --run K [--out DIR] [--no-video]\n"
       "                         writes run K's scenario (run.yaml) and runs it with cablesim run\n"
       "submit FILE --slurm [--tasks N] [--partition P] [--time T] [--jobs-per-task J] [--dry-run]\n"
       "                         writes sbatch files (a job array of N shards, a merge job) and submits them\n"
       "status DIR               counts the done, failed and missing runs of a campaign folder\n",
       cmd_campaign},
      {"falsify", "FILE [--out DIR] [--jobs N] [--set key.path=value ...]",
       "Searches the campaign FILE's parameters for the worst constraint margin (NLopt), against\n"
       "random sampling with as many simulations; writes falsify.json and worst_case.yaml.\n"
       "  --out DIR              the report's folder (default out/NAME-falsify)\n"
       "  --jobs N               worker processes\n"
       "  --set key.path=value   overrides one campaign key (repeatable)\n",
       cmd_falsify},
      {"calibrate", "CAMPAIGN_OR_SCENARIO [--target P] [--out DIR] [--jobs N] [--max-iterations K] [--gain G] [--max-rise R] "
                    "[--set key.path=value ...]",
       "Finds the back-offs (nmpc.backoff) with which the simulated truth keeps every limit in a\n"
       "share P of the campaign's runs (Wilson 95 % lower bound; a scenario: its one run keeps them):\n"
       "runs the campaign, raises each family's back-off by what its margin quantile lacks, repeats\n"
       "(docs/calibrate.md). Writes backoff.yaml (a scenario fragment) and calibration.csv (every\n"
       "iteration); exit 0 when the target holds, 1 when infeasible, capped or unreachable.\n"
       "  --target P             share of runs keeping every limit, in (0, 1] (default 0.95)\n"
       "  --out DIR              the calibration's folder, one campaign folder iter-K per iteration\n"
       "                         (default out/NAME-calibrate); the same command resumes\n"
       "  --jobs N               worker processes (default: one per core)\n"
       "  --max-iterations K     campaigns run at most (default 12)\n"
       "  --gain G               a back-off rises by G x its deficit, and one step (default 1.25)\n"
       "  --max-rise R           but by at most R x its limit's magnitude per iteration (default 0.25)\n"
       "  --set key.path=value   a campaign: overrides one campaign key; a scenario: one scenario key\n",
       cmd_calibrate},
      {"keys", "[--update FILE.md]",
       "Prints the key tables of the scenario format, made from the one description of every\n"
       "section (scenarios/describe.h).\n"
       "  --update FILE.md       rewrites the tables between <!-- keys SECTION --> and <!-- /keys -->\n"
       "                         in FILE.md (docs/scenario.md)\n",
       cmd_keys},
      {"report", kReportUsage, kReportHelp, cmd_report},
  };
  return all;
}

bool wants_help(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(), [](const std::string& a) { return a == "-h" || a == "--help"; });
}

void print_help(const Command& c) {
  std::printf("usage: cablesim %s %s\n\n%s", c.name, c.usage, c.help);
}

bool parse_common(const std::vector<std::string>& args, const std::vector<std::string>& known_flags,
                  CommonArgs& a) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    if ((s == "--out" || s == "--set") && i + 1 < args.size()) {
      (s == "--out" ? a.out : a.sets.emplace_back()) = args[++i];
    } else if (s == "--set" || s == "--out") {
      // the option is last, its value missing
      std::fprintf(stderr, "cablesim: %s\n", s == "--set" ? "--set needs key.path=value" : "--out needs a folder");
      return false;
    } else if (s.rfind("--set=", 0) == 0) {
      a.sets.push_back(s.substr(6));
    } else if (s.rfind("--out=", 0) == 0) {
      a.out = s.substr(6);
    } else if (std::find(known_flags.begin(), known_flags.end(), s) != known_flags.end()) {
      a.flags.push_back(s);
    } else if (!s.empty() && s[0] != '-' && a.file.empty()) {
      a.file = s;
    } else {
      std::fprintf(stderr, "cablesim: unexpected argument '%s'\n", s.c_str());
      return false;
    }
  }
  if (a.file.empty()) std::fprintf(stderr, "cablesim: missing FILE\n");
  return !a.file.empty();
}

bool take_value(std::vector<std::string>& args, const std::string& name, std::optional<std::string>& value) {
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == name) {
      if (i + 1 >= args.size()) {
        std::fprintf(stderr, "cablesim: %s needs a value\n", name.c_str());
        return false;
      }
      value = args[i + 1];
      args.erase(args.begin() + i, args.begin() + i + 2);
      return true;
    }
    if (args[i].rfind(name + "=", 0) == 0) {
      value = args[i].substr(name.size() + 1);
      args.erase(args.begin() + i);
      return true;
    }
  }
  return true;
}

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }
}  // namespace

const std::atomic<bool>* stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return &g_stop;
}

}  // namespace cablesim::app
