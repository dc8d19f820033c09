// real campaigns through the cablesim binary: reruns, interruption and
// resume, shards and merge give the same aggregate; crashing workers and bad
// runs are recorded and the campaign goes on; runs and worst cases replay
// exactly; the falsifier finds the known falling region of the hover scenario
// and the load the closed-loop NMPC drops.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "campaign/executor.h"
#include "campaign/falsify.h"
#include "campaign/json_value.h"
#include "scenarios/scenario.h"

namespace cablesim::campaign {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(CABLESIM_SOURCE_DIR) + "/tests/campaign/";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cablesim_runs_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// campaign.json without its machine-dependent timing section
// without every "timing" object (the top level's and each grid value's under "by")
void drop_timing(JsonValue& j) {
  for (size_t k = 0; k < j.keys.size(); ++k) {
    if (j.keys[k] == "timing") {
      j.keys.erase(j.keys.begin() + k);
      j.items.erase(j.items.begin() + k);
      --k;
    } else {
      drop_timing(j.items[k]);
    }
  }
}

JsonValue deterministic_aggregate(const fs::path& dir) {
  JsonValue j = read_json_file((dir / "campaign.json").string());
  drop_timing(j);
  return j;
}

bool same(const JsonValue& a, const JsonValue& b) {
  if (a.type != b.type || a.keys != b.keys || a.items.size() != b.items.size()) return false;
  if (a.type == JsonValue::Type::number && a.number != b.number) return false;
  if (a.boolean != b.boolean || a.string != b.string) return false;
  for (size_t k = 0; k < a.items.size(); ++k) {
    if (!same(a.items[k], b.items[k])) return false;
  }
  return true;
}

// results.csv without the machine-dependent columns
std::string deterministic_csv(const fs::path& dir) {
  std::istringstream in(text(dir / "results.csv"));
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      if (ch == ',' && !quoted) {
        cells.push_back(cell);
        cell.clear();
      } else {
        cell += ch;
      }
    }
    cells.push_back(cell);
    if (keep.empty()) {
      for (const auto& c : cells) keep.push_back(!is_machine_metric(c));
    }
    for (size_t k = 0; k < cells.size(); ++k) {
      if (keep.at(k)) out += cells[k] + ",";
    }
    out += "\n";
  }
  return out;
}

ExecOptions options(const fs::path& out, int jobs) {
  ExecOptions o;
  o.out_dir = out.string();
  o.exe = CABLESIM_BINARY;
  o.jobs = jobs;
  return o;
}

TEST(CampaignRuns, SameAggregateTwiceAfterResumeAndFromShards) {
  const Campaign c = load_campaign(kDir + "small.yaml");
  // the reference, and a rerun with another number of workers
  const fs::path a = scratch("a"), b = scratch("b");
  const CampaignOutcome ra = run_campaign(c, options(a, 2));
  EXPECT_EQ(ra.planned, 8);
  EXPECT_EQ(ra.recorded, 8);
  EXPECT_FALSE(ra.interrupted);
  run_campaign(c, options(b, 1));
  const auto records = read_records(a.string(), c.fingerprint());
  ASSERT_EQ(records.size(), 8u);
  for (const auto& r : records) {
    EXPECT_EQ(r.status, "ok") << r.reason;
    EXPECT_EQ(r.seed, *plan_run(c, r.run).seed);
    EXPECT_NEAR(r.metric("simulated_time"), 0.2, 1e-9);
  }
  EXPECT_TRUE(same(deterministic_aggregate(a), deterministic_aggregate(b)));
  EXPECT_EQ(deterministic_csv(a), deterministic_csv(b));
  EXPECT_NE(text(a / "results.csv").find("load.mass"), std::string::npos);

  // interrupted after three runs, then resumed with the same call
  const fs::path r = scratch("resume");
  std::atomic<bool> stop{false};
  ExecOptions o = options(r, 2);
  o.stop = &stop;
  o.on_run = [&](const RunRecord&, int done, int) {
    if (done == 3) stop = true;
  };
  const CampaignOutcome first = run_campaign(c, o);
  EXPECT_TRUE(first.interrupted);
  const int kept = static_cast<int>(read_records(r.string(), c.fingerprint()).size());
  EXPECT_GE(kept, 3);
  EXPECT_LT(kept, 8);
  stop = false;
  o.on_run = nullptr;
  const CampaignOutcome second = run_campaign(c, o);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.skipped, kept);
  EXPECT_EQ(second.recorded, 8 - kept);
  EXPECT_TRUE(same(deterministic_aggregate(a), deterministic_aggregate(r)));
  EXPECT_EQ(deterministic_csv(a), deterministic_csv(r));
  // a finished campaign reruns nothing
  EXPECT_EQ(run_campaign(c, o).recorded, 0);

  // two shards, merged
  const fs::path s1 = scratch("shard1"), s2 = scratch("shard2"), m = scratch("merged");
  ExecOptions o1 = options(s1, 1), o2 = options(s2, 1);
  o1.shard = 1;
  o2.shard = 2;
  o1.shards = o2.shards = 2;
  EXPECT_EQ(run_campaign(c, o1).recorded, 4);
  EXPECT_EQ(run_campaign(c, o2).recorded, 4);
  EXPECT_FALSE(same(deterministic_aggregate(a), deterministic_aggregate(s1)));
  EXPECT_EQ(merge_shards(c, {s1.string(), s2.string()}, m.string()), 8);
  EXPECT_TRUE(same(deterministic_aggregate(a), deterministic_aggregate(m)));
  EXPECT_EQ(deterministic_csv(a), deterministic_csv(m));
  // the results of another campaign are refused
  EXPECT_THROW(run_campaign(load_campaign(kDir + "small.yaml", {"seed=3"}), options(a, 1)), std::runtime_error);
}

TEST(CampaignRuns, CrashedAndInvalidRunsAreRecordedAndTheCampaignGoesOn) {
  const fs::path d = scratch("crash");
  // a heavy load on weak rotors falls on the floor (status crashed); a mass
  // of normal spread goes negative in some runs (status error, no worker)
  const std::string f = (d / "c.yaml").string();
  std::ofstream(f) << "scenario: " << kDir << "hover_base.yaml\nruns: 12\nseed: 2\n"
                   << "set: {duration: 0.5, uav.rotor_max_thrust: 4}\n"
                   << "parameters:\n  load.mass: {normal: [0, 1.6], relative: true}\n";
  const Campaign c = load_campaign(f);
  run_campaign(c, options(d / "out", 2));
  int crashed = 0, error = 0, ok = 0;
  for (const auto& r : read_records((d / "out").string(), c.fingerprint())) {
    const double mass = std::stod(r.parameters[0].second);
    if (mass <= 0.01) {
      EXPECT_EQ(r.status, "error");
      EXPECT_NE(r.reason.find("load.mass"), std::string::npos);
    } else {
      // above 2.53 kg the rotors saturate: it falls 0.2 m within 0.5 s above 3.8 kg
      EXPECT_EQ(r.status, mass > 3.9 ? "crashed" : mass < 2.5 ? "ok" : r.status) << mass;
    }
    crashed += r.status == "crashed";
    error += r.status == "error";
    ok += r.status == "ok";
  }
  EXPECT_GT(crashed, 0);
  EXPECT_GT(error, 0);
  EXPECT_GT(ok, 0);
  EXPECT_EQ(crashed + error + ok, 12);

  // a worker that ends without a summary is recorded as crashed
  ExecOptions broken = options(d / "broken", 2);
  broken.exe = "/bin/false";
  EXPECT_EQ(run_campaign(load_campaign(kDir + "small.yaml"), broken).recorded, 8);
  for (const auto& r : read_records((d / "broken").string(), load_campaign(kDir + "small.yaml").fingerprint())) {
    EXPECT_EQ(r.status, "crashed");
    EXPECT_EQ(r.reason, "worker exited with status 1 without a summary");
  }
}

TEST(CampaignRuns, ARunReplaysAloneFromItsIndex) {
  const fs::path d = scratch("replay");
  const Campaign c = load_campaign(kDir + "small.yaml");
  ExecOptions o = options(d / "out", 2);
  o.shard = 4;
  o.shards = 8;  // run 3 only
  run_campaign(c, o);
  const auto recs = read_records((d / "out").string(), c.fingerprint());
  ASSERT_EQ(recs.size(), 1u);
  // the command line replay writes the run's scenario and runs it
  const std::string cmd = std::string(CABLESIM_BINARY) + " campaign replay " + kDir + "small.yaml --run 3 --out " +
                          (d / "again").string() + " --no-video 2> " + (d / "log.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << text(d / "log.txt");
  EXPECT_EQ(text(d / "again" / "run.yaml"), text(fs::path(run_dir((d / "out").string(), 3)) / "run.yaml"));
  std::map<std::string, double> replayed;
  flatten_numbers(read_json_file((d / "again" / "summary.json").string()), "", replayed);
  for (const auto& [k, v] : recs[0].metrics) {
    if (is_machine_metric(k) || std::isnan(v)) continue;
    EXPECT_EQ(replayed.at(k), v) << k;
  }
  EXPECT_EQ(text(d / "again" / "scenario.yaml"), text(fs::path(run_dir((d / "out").string(), 3)) / "scenario.yaml"));
}

// the falsification of c with two workers, written into d
FalsifyReport falsify_into(const Campaign& c, const fs::path& d) {
  FalsifyOptions o;
  o.out_dir = d.string();
  o.exe = CABLESIM_BINARY;
  o.jobs = 2;
  return falsify(c, o);
}

// the summary of d/worst_case.yaml run alone, which must end crashed (exit code 1)
JsonValue replay_crashed_worst_case(const fs::path& d) {
  const std::string cmd = std::string(CABLESIM_BINARY) + " run " + (d / "worst_case.yaml").string() + " --out " +
                          (d / "replay").string() + " --no-video 2> /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()) >> 8, 1);
  const JsonValue s = read_json_file((d / "replay" / "summary.json").string());
  EXPECT_EQ(s.find("status")->string, "crashed");
  return s;
}

TEST(CampaignFalsify, FindsTheKnownFallingRegionOfTheHoverScenario) {
  const fs::path d = scratch("falsify");
  const Campaign c = load_campaign(kDir + "falsify_hover.yaml");
  const FalsifyReport rep = falsify_into(c, d);
  ASSERT_GE(rep.search.best, 0);
  EXPECT_LE(rep.search.evaluations(), c.search.budget);
  const RunRecord& w = rep.search_runs[rep.search.best];
  const double m = std::stod(w.parameters[0].second), f = std::stod(w.parameters[1].second);
  // violated, inside the analytic region (falls before 0.49 s), near its worst corner
  EXPECT_LT(rep.search.value(), 0);
  EXPECT_EQ(w.status, "crashed");
  EXPECT_LT(w.metric("simulated_time"), 0.49);
  EXPECT_LT(f, (9.81 - 0.4 / (0.49 * 0.49)) * (4 + m) / 16);
  const double v_star = 0.4 / 0.49, v_corner = std::sqrt(0.4 * (9.81 - 16 * 4.0 / (4 + 6.0)));
  const double corner = (v_star - v_corner) / v_star;
  EXPECT_LT(rep.search.value(), 0.7 * corner);
  // random sampling had as many simulations
  EXPECT_EQ(static_cast<int>(rep.random_runs.size()), rep.search.evaluations());
  ASSERT_GE(rep.random_worst, 0);
  std::printf("hover falsification: search margin %.4f at m = %.3f kg, f = %.3f N after %d simulations; "
              "random margin %.4f; corner margin %.4f\n",
              rep.search.value(), m, f, rep.search.evaluations(), rep.random_margins[rep.random_worst],
              corner);
  // the report and the worst case, which replays exactly
  const JsonValue j = read_json_file((d / "falsify.json").string());
  EXPECT_NEAR(j.find("search")->find("margin")->number, rep.search.value(), 1e-9);
  EXPECT_EQ(j.find("random")->find("simulations")->number, rep.search.evaluations());
  const JsonValue s = replay_crashed_worst_case(d);
  EXPECT_EQ(s.find("simulated_time")->number, w.metric("simulated_time"));
}

// the paper's NMPC, closed loop, holding a load heavier than it believes
// (falsify_nmpc.yaml): within its 39 N thrust limit the team holds at most
// 4 (39 - 9.81) / 9.81 = 11.9 kg; heavier loads fall, the heaviest onto the
// floor within the 2 s run. the search must find that violation, every
// lighter load must keep every limit, and the worst case must replay exactly.
TEST(CampaignFalsify, FindsTheLoadTheNmpcDropsOntoTheFloor) {
  const fs::path d = scratch("falsify_nmpc");
  const Campaign c = load_campaign(kDir + "falsify_nmpc.yaml");
  const FalsifyReport rep = falsify_into(c, d);
  ASSERT_GE(rep.search.best, 0);
  EXPECT_EQ(rep.search.evaluations(), c.search.budget);
  const double holdable = 4 * (39 - scenario::kGravity) / scenario::kGravity;
  // violated, by a load the team cannot hold, which reached the floor
  const RunRecord& w = rep.search_runs[rep.search.best];
  const double m_worst = std::stod(w.parameters[0].second);
  EXPECT_LT(rep.search.value(), 0);
  EXPECT_EQ(w.status, "crashed");
  EXPECT_GT(m_worst, holdable);
  // every load the team can hold keeps every limit; every violation is of a load it cannot
  int violating = 0;
  for (size_t k = 0; k < rep.search_runs.size(); ++k) {
    const double m = std::stod(rep.search_runs[k].parameters[0].second), margin = rep.search.history[k].value;
    if (m < holdable) {
      EXPECT_GT(margin, 0) << "load " << m << " kg";
    }
    if (margin < 0) {
      EXPECT_GT(m, holdable) << "load " << m << " kg";
    }
    violating += margin < 0;
  }
  // the light end of the box clearly keeps every limit (at 4 kg by 41 %: the square
  // formation's UAV-cable distance, 1.414 m against 1 m)
  const auto lightest = std::min_element(rep.search_runs.begin(), rep.search_runs.end(), [](const auto& a, const auto& b) {
    return std::stod(a.parameters[0].second) < std::stod(b.parameters[0].second);
  });
  EXPECT_GT(lightest->metric("constraints.margin_min"), 0.3);
  // random sampling had as many simulations and found no lower margin
  ASSERT_EQ(static_cast<int>(rep.random_runs.size()), rep.search.evaluations());
  ASSERT_GE(rep.random_worst, 0);
  int random_violating = 0;
  for (double m : rep.random_margins) random_violating += m < 0;
  EXPECT_LE(rep.search.value(), rep.random_margins[rep.random_worst]);
  std::printf("nmpc falsification: search margin %.4f at %.3f kg after %d simulations (%d violating); "
              "random margin %.4f at %s kg (%d of %d violating)\n",
              rep.search.value(), m_worst, rep.search.evaluations(), violating,
              rep.random_margins[rep.random_worst], rep.random_runs[rep.random_worst].parameters[0].second.c_str(),
              random_violating, static_cast<int>(rep.random_runs.size()));
  // the worst case replays alone to the same margin and the same end
  const JsonValue s = replay_crashed_worst_case(d);
  EXPECT_EQ(s.find("simulated_time")->number, w.metric("simulated_time"));
  EXPECT_EQ(s.find("constraints")->find("margin_min")->number, w.metric("constraints.margin_min"));
  EXPECT_EQ(s.find("constraints")->find("tension_max_N")->number, w.metric("constraints.tension_max_N"));
  EXPECT_EQ(s.find("nmpc")->find("solves")->number, w.metric("nmpc.solves"));
}

}  // namespace
}  // namespace cablesim::campaign

namespace cablesim::campaign {
namespace {

// a worker script: a line in COUNT per start, then the body
std::string fake_worker(const fs::path& dir, const std::string& body) {
  const fs::path f = dir / "worker.sh";
  std::ofstream(f) << "#!/bin/sh\necho start >> " << (dir / "count").string() << "\n" << body << "\n";
  fs::permissions(f, fs::perms::owner_all);
  return f.string();
}

long starts(const fs::path& dir) {
  const std::string t = text(dir / "count");
  return std::count(t.begin(), t.end(), '\n');
}

TEST(CampaignRuns, AWorkerStoppedByASignalRunsOnceMoreThenIsRecordedCrashed) {
  const Campaign c = load_campaign(kDir + "small.yaml");
  // every first start is killed by SIGTERM (as a worker stopped from outside): the second runs
  const fs::path d = scratch("signal_once");
  ExecOptions once = options(d / "out", 2);
  once.exe = fake_worker(d, "mark=\"$4.first\"\nif mkdir \"$mark\" 2>/dev/null; then kill -TERM $$; fi\nexec " +
                                std::string(CABLESIM_BINARY) + " \"$@\"");
  const CampaignOutcome o = run_campaign(c, once);
  EXPECT_EQ(o.recorded, 8);
  EXPECT_EQ(o.missing, 0);
  EXPECT_EQ(starts(d), 16);
  for (const auto& r : read_records((d / "out").string(), c.fingerprint())) EXPECT_EQ(r.status, "ok") << r.reason;

  // a worker killed at every start: twice, then recorded with its signal
  const fs::path k = scratch("signal_always");
  ExecOptions always = options(k / "out", 2);
  always.exe = fake_worker(k, "kill -KILL $$");
  EXPECT_EQ(run_campaign(c, always).recorded, 8);
  EXPECT_EQ(starts(k), 16);
  for (const auto& r : read_records((k / "out").string(), c.fingerprint())) {
    EXPECT_EQ(r.status, "crashed");
    EXPECT_EQ(r.reason, "worker killed by signal 9 (Killed), twice");
  }
}

TEST(CampaignRuns, ASecondProcessOnTheFolderIsRefused) {
  const fs::path d = scratch("lock");
  const Campaign c = load_campaign(kDir + "small.yaml");
  // another process's lock (flock locks of two open files conflict, also within one process)
  const int fd = open((d / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  try {
    run_campaign(c, options(d, 2));
    ADD_FAILURE() << "a locked folder was used";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the folder " + d.string() + " is in use by another campaign process"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(d / "runs"));
  close(fd);
  // free again: the campaign runs
  EXPECT_EQ(run_campaign(c, options(d, 2)).recorded, 8);
}

}  // namespace
}  // namespace cablesim::campaign
