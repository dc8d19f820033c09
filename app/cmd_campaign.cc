// cablesim campaign FILE | campaign merge | campaign replay, and cablesim
// falsify FILE (docs/campaign.md).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/cluster.h"
#include "app/commands.h"
#include "app/report.h"
#include "campaign/executor.h"
#include "campaign/falsify.h"
#include "campaign/json_value.h"
#include "campaign/spec.h"
#include "sim/json.h"

namespace cablesim::app {

namespace {

namespace fs = std::filesystem;
using namespace cablesim::campaign;


// a whole number in [lo, hi]
bool to_int(const std::string& s, int lo, int hi, const char* what, int& out) {
  size_t used = 0;
  try {
    out = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty() || out < lo || out > hi) {
    std::fprintf(stderr, "cablesim: %s must be a whole number in [%d, %d], got '%s'\n", what, lo, hi, s.c_str());
    return false;
  }
  return true;
}

bool has_flag(const CommonArgs& a, const char* flag) {
  for (const auto& f : a.flags) {
    if (f == flag) return true;
  }
  return false;
}

std::string values_of(const RunRecord& r) {
  std::string s;
  for (const auto& [k, v] : r.parameters) s += (s.empty() ? "" : ", ") + k + "=" + v;
  return s;
}

std::string outcome_of(const RunRecord& r) { return r.status + (r.reason.empty() ? "" : " (" + r.reason + ")"); }

// success.rate and its interval from a campaign.json
void print_success(const std::string& out_dir) {
  const JsonValue j = read_json_file((fs::path(out_dir) / "campaign.json").string());
  const JsonValue* s = j.find("success");
  const JsonValue* rate = s ? s->find("rate") : nullptr;
  const JsonValue* low = s ? s->find("ci95_low") : nullptr;
  const JsonValue* high = s ? s->find("ci95_high") : nullptr;
  if (!rate || rate->type != JsonValue::Type::number || !low || !high) return;
  std::fprintf(stderr, "success %.1f %% (95 %% interval %.1f to %.1f %%) of %d finished runs\n", 100 * rate->number,
               100 * low->number, 100 * high->number, static_cast<int>(s->find("of")->number));
}

int campaign_merge(std::vector<std::string> args) {
  std::optional<std::string> out;
  if (!take_value(args, "--out", out)) return 2;
  std::vector<std::string> sets, positional;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--set" && i + 1 < args.size()) sets.push_back(args[++i]);
    else if (args[i].rfind("--set=", 0) == 0) sets.push_back(args[i].substr(6));
    else if (!args[i].empty() && args[i][0] != '-') positional.push_back(args[i]);
    else {
      std::fprintf(stderr, "cablesim: unexpected argument '%s'\n", args[i].c_str());
      return 2;
    }
  }
  if (!out || positional.size() < 2) {
    std::fprintf(stderr, "cablesim: usage: campaign merge FILE --out DIR SHARD_DIR...\n");
    return 2;
  }
  const Campaign c = load_campaign(positional[0], sets);
  const int n = merge_shards(c, {positional.begin() + 1, positional.end()}, *out);
  std::fprintf(stderr, "campaign %s: %d of %d runs merged into %s\n", c.name.c_str(), n, c.runs, out->c_str());
  write_campaign_source(*out, positional[0], sets);
  print_success(*out);
  print_report_hint(*out);
  return 0;
}

int campaign_replay(std::vector<std::string> args) {
  std::optional<std::string> run;
  if (!take_value(args, "--run", run)) return 2;
  CommonArgs a;
  if (!parse_common(args, {"--no-video"}, a)) return 2;
  const Campaign c = load_campaign(a.file, a.sets);
  int k = 0;
  if (!run) {
    std::fprintf(stderr, "cablesim: campaign replay needs --run K\n");
    return 2;
  }
  if (!to_int(*run, 0, c.runs - 1, "--run", k)) return 2;
  const std::string out = a.out.empty() ? "out/" + c.name + "-run-" + std::to_string(k) : a.out;
  fs::create_directories(out);
  const std::string yaml = (fs::path(out) / "run.yaml").string();
  sim::write_file_atomic(yaml, run_yaml(c, plan_run(c, k)));
  std::fprintf(stderr, "run %d of campaign %s: scenario written to %s\n", k, c.name.c_str(), yaml.c_str());
  std::vector<std::string> run_args = {yaml, "--out", out};
  if (has_flag(a, "--no-video")) run_args.push_back("--no-video");
  return cmd_run(run_args);
}

}  // namespace

int cmd_campaign(const std::vector<std::string>& args_in) {
  if (!args_in.empty() && args_in[0] == "merge") return campaign_merge({args_in.begin() + 1, args_in.end()});
  if (!args_in.empty() && args_in[0] == "replay") return campaign_replay({args_in.begin() + 1, args_in.end()});
  if (!args_in.empty() && args_in[0] == "submit") return campaign_submit({args_in.begin() + 1, args_in.end()});
  if (!args_in.empty() && args_in[0] == "status") return campaign_status({args_in.begin() + 1, args_in.end()});
  std::vector<std::string> args = args_in;
  std::optional<std::string> jobs, shard;
  if (!take_value(args, "--jobs", jobs) || !take_value(args, "--shard", shard)) return 2;
  CommonArgs a;
  if (!parse_common(args, {"--keep-logs"}, a)) return 2;
  ExecOptions o;
  if (jobs && !to_int(*jobs, 1, 4096, "--jobs", o.jobs)) return 2;
  if (shard) {
    const size_t slash = shard->find('/');
    if (slash == std::string::npos || !to_int(shard->substr(slash + 1), 1, 1000000, "--shard N", o.shards) ||
        !to_int(shard->substr(0, slash), 1, o.shards, "--shard K", o.shard)) {
      std::fprintf(stderr, "cablesim: --shard needs K/N with 1 <= K <= N\n");
      return 2;
    }
  }
  const Campaign c = load_campaign(a.file, a.sets);
  o.out_dir = !a.out.empty() ? a.out
              : o.shards > 1 ? "out/" + c.name + "-shard-" + std::to_string(o.shard) + "-of-" + std::to_string(o.shards)
                             : "out/" + c.name;
  o.exe = self_executable();
  o.keep_logs = has_flag(a, "--keep-logs");
  o.stop = stop_on_signals();
  o.on_run = [](const RunRecord& r, int done, int total) {
    std::fprintf(stderr, "[%d/%d] run %d: %s\n", done, total, r.run, outcome_of(r).c_str());
  };
  const CampaignOutcome res = run_campaign(c, o);
  write_campaign_source(o.out_dir, a.file, a.sets);
  std::fprintf(stderr, "campaign %s: %d of %d runs recorded (%d now, %d before)%s; results in %s\n", c.name.c_str(),
               res.skipped + res.recorded, res.planned, res.recorded, res.skipped,
               res.interrupted ? ", interrupted: the same command resumes" : "", o.out_dir.c_str());
  print_success(o.out_dir);
  if (res.interrupted) return 130;
  // runs without a record (none should be: a worker stopped by a signal is recorded)
  if (res.missing > 0) {
    std::fprintf(stderr, "campaign %s: %d runs have no record; the same command runs them again\n", c.name.c_str(),
                 res.missing);
    return 1;
  }
  print_report_hint(o.out_dir);
  return 0;
}

int cmd_falsify(const std::vector<std::string>& args_in) {
  std::vector<std::string> args = args_in;
  std::optional<std::string> jobs;
  if (!take_value(args, "--jobs", jobs)) return 2;
  CommonArgs a;
  if (!parse_common(args, {}, a)) return 2;
  FalsifyOptions o;
  if (jobs && !to_int(*jobs, 1, 4096, "--jobs", o.jobs)) return 2;
  const Campaign c = load_campaign(a.file, a.sets);
  o.out_dir = a.out.empty() ? "out/" + c.name + "-falsify" : a.out;
  o.exe = self_executable();
  o.stop = stop_on_signals();
  o.on_run = [](const std::string& phase, const RunRecord& r, double m) {
    std::fprintf(stderr, "%s %d: margin %.6g, %s; %s\n", phase.c_str(), r.run, m, outcome_of(r).c_str(),
                 values_of(r).c_str());
  };
  const FalsifyReport rep = falsify(c, o);
  write_campaign_source(o.out_dir, a.file, a.sets);
  if (rep.search.best >= 0) {
    const RunRecord& w = rep.search_runs[rep.search.best];
    std::fprintf(stderr, "search (%s + %s): worst margin %.6g after %d simulations, at %s\n", c.search.global.c_str(),
                 c.search.local.c_str(), rep.search.value(), rep.search.evaluations(), values_of(w).c_str());
  }
  if (rep.random_worst >= 0) {
    std::fprintf(stderr, "random sampling: worst margin %.6g after %d simulations, at %s\n",
                 rep.random_margins[rep.random_worst], static_cast<int>(rep.random_runs.size()),
                 values_of(rep.random_runs[rep.random_worst]).c_str());
  }
  std::fprintf(stderr, "report in %s/falsify.json; replay the worst case with: cablesim run %s/worst_case.yaml\n",
               o.out_dir.c_str(), o.out_dir.c_str());
  return rep.interrupted ? 130 : 0;
}

}  // namespace cablesim::app
