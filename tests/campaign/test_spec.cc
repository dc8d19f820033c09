// the campaign file: loading, errors, sampling; the JSON reader; records,
// statistics and the aggregate on synthetic runs in the full summary format.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "campaign/json_value.h"
#include "campaign/results.h"
#include "campaign/spec.h"

namespace cablesim::campaign {
namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(CABLESIM_SOURCE_DIR) + "/tests/campaign/";

// a fresh folder for one test
fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("cablesim_spec_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// a campaign file next to the test scenario's absolute path
std::string write_campaign(const fs::path& dir, const std::string& body) {
  const std::string path = (dir / "c.yaml").string();
  std::ofstream(path) << "scenario: " << kDir << "hover_base.yaml\n" << body;
  return path;
}

// the message of the ScenarioError that loading throws
std::string load_error(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    load_campaign(path, sets);
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CampaignJson, ParsesNestedValuesInOrder) {
  const JsonValue v = parse_json(R"({"a": {"b": [1, -2.5e3, true, null]}, "s": "x\"\u00e9\n", "z": false})", "t");
  ASSERT_EQ(v.type, JsonValue::Type::object);
  EXPECT_EQ(v.keys, (std::vector<std::string>{"a", "s", "z"}));
  EXPECT_EQ(v.find("s")->string, "x\"\xc3\xa9\n");
  std::map<std::string, double> flat;
  flatten_numbers(v, "", flat);
  EXPECT_EQ(flat.at("a.b[0]"), 1);
  EXPECT_EQ(flat.at("a.b[1]"), -2500);
  EXPECT_EQ(flat.at("a.b[2]"), 1);
  EXPECT_TRUE(std::isnan(flat.at("a.b[3]")));
  EXPECT_EQ(flat.at("z"), 0);
  EXPECT_EQ(flat.count("s"), 0u);
}

TEST(CampaignJson, IsStrictAndNamesLineAndColumn) {
  auto error = [](const std::string& text) {
    try {
      parse_json(text, "f.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("{\"a\": 1,\n }"), "f.json:2:2: expected a key in quotes");
  EXPECT_EQ(error("{\"a\": 1, \"a\": 2}"), "f.json:1:10: duplicate key 'a'");
  EXPECT_EQ(error("[01]"), "f.json:1:3: expected ',' or ']'");
  EXPECT_EQ(error("[1.]"), "f.json:1:4: malformed number");
  EXPECT_EQ(error("\"a\tb\""), "f.json:1:3: raw control character in a string");
  EXPECT_EQ(error("{} x"), "f.json:1:4: unexpected text after the value");
  EXPECT_EQ(error("[nan]"), "f.json:1:2: unexpected character 'n'");
  EXPECT_EQ(error(""), "f.json:1:1: unexpected end of text");
}

TEST(CampaignFile, LoadsEveryDistribution) {
  const Campaign c = load_campaign(kDir + "small.yaml");
  EXPECT_EQ(c.name, "small");
  EXPECT_EQ(c.runs, 8);
  EXPECT_EQ(c.seed, 11u);
  ASSERT_EQ(c.parameters.size(), 4u);
  EXPECT_EQ(c.parameters[0].dist, Distribution::uniform);
  EXPECT_TRUE(c.parameters[0].relative);
  EXPECT_EQ(c.parameters[0].base, 2.0);  // load.mass of the base scenario
  EXPECT_EQ(c.parameters[1].dist, Distribution::normal);
  EXPECT_EQ(c.parameters[2].dist, Distribution::choice);
  EXPECT_EQ(c.parameters[2].weights, (std::vector<double>{3, 1}));
  EXPECT_EQ(c.parameters[3].dist, Distribution::grid);
  EXPECT_EQ(c.grid_points(), 2);
  EXPECT_EQ(c.sets, (std::vector<std::pair<std::string, std::string>>{{"duration", "0.2"}}));
  EXPECT_EQ(c.scenario, kDir + "hover_base.yaml");
  EXPECT_EQ(c.fingerprint(), load_campaign(kDir + "small.yaml").fingerprint());
  EXPECT_NE(c.fingerprint(), load_campaign(kDir + "small.yaml", {"seed=12"}).fingerprint());
}

TEST(CampaignFile, ShippedCampaignsLoad) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(std::string(CABLESIM_SOURCE_DIR) + "/campaigns")) {
    if (e.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_campaign(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 2);
}

TEST(CampaignFile, RelativeBaseComesFromDefaultsToo) {
  const fs::path d = scratch("relative");
  // the base file does not give physics.timestep: its default (1 ms) is the base
  const std::string f = write_campaign(d, "runs: 2\nparameters:\n  physics.timestep: {grid: [-0.5, 0], relative: true}\n");
  const Campaign c = load_campaign(f);
  EXPECT_EQ(c.parameters[0].base, 0.001);
  EXPECT_EQ(c.parameters[0].values, (std::vector<std::string>{"0.0005", "0.001"}));
  // a key the base scenario cannot take (its UAVs are a ring, not a list)
  const std::string g = write_campaign(d, "runs: 2\nparameters:\n  uavs[1].cable_length: {uniform: [0.9, 1.1]}\n");
  EXPECT_THROW(
      {
        try {
          load_campaign(g);
        } catch (const scenario::ScenarioError& e) {
          const std::string expected = g + ":4:3: parameters.uavs[1].cable_length: the scenario is invalid: " +
                                       "--set uavs[1].cable_length=1:1:1: uavs[1]: no such list element";
          EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u) << e.what();
          throw;
        }
      },
      scenario::ScenarioError);
}

TEST(CampaignSampling, IsAPureFunctionOfSeedAndRun) {
  const Campaign c = load_campaign(kDir + "small.yaml");
  std::set<unsigned> seeds;
  int rigid = 0;
  double mass_sum = 0, uav_sum = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const RunPlan p = plan_run(c, k), q = plan_run(c, k);
    EXPECT_EQ(p.values, q.values);
    ASSERT_TRUE(p.seed.has_value());
    EXPECT_EQ(*p.seed, *q.seed);
    EXPECT_LE(*p.seed, 2147483647u);
    seeds.insert(*p.seed);
    const double mass = std::stod(p.values[0]), uav = std::stod(p.values[1]);
    EXPECT_GE(mass, 1.4);
    EXPECT_LE(mass, 2.6);
    EXPECT_GE(uav, 0.8);
    EXPECT_LE(uav, 1.2);
    mass_sum += mass;
    uav_sum += uav;
    rigid += p.values[2] == "rigid";
    EXPECT_EQ(p.values[3], k % 2 == 0 ? "50" : "100");  // grid points in run order
  }
  EXPECT_EQ(static_cast<int>(seeds.size()), n);
  EXPECT_NEAR(mass_sum / n, 2.0, 0.02);
  EXPECT_NEAR(uav_sum / n, 1.0, 0.005);
  EXPECT_NEAR(static_cast<double>(rigid) / n, 0.75, 0.025);
  // another campaign seed draws other values
  const Campaign other = load_campaign(kDir + "small.yaml", {"seed=12"});
  EXPECT_NE(plan_run(c, 3).values[0], plan_run(other, 3).values[0]);
}

TEST(CampaignSampling, GridsEnumerateEveryCombination) {
  const fs::path d = scratch("grid");
  const std::string f = write_campaign(
      d, "runs: 12\nparameters:\n  load.mass: {grid: {from: 1, to: 3, count: 3}}\n  uav.mass: {grid: [0.9, 1.1]}\n");
  const Campaign c = load_campaign(f);
  std::set<std::vector<std::string>> seen;
  for (int k = 0; k < 6; ++k) seen.insert(plan_run(c, k).values);
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(plan_run(c, 0).values, (std::vector<std::string>{"1", "0.9"}));
  EXPECT_EQ(plan_run(c, 1).values, (std::vector<std::string>{"1", "1.1"}));
  EXPECT_EQ(plan_run(c, 5).values, (std::vector<std::string>{"3", "1.1"}));
  EXPECT_EQ(plan_run(c, 7).values, plan_run(c, 1).values);
}

TEST(CampaignSampling, RunYamlLoadsToExactlyTheRunsScenario) {
  const Campaign c = load_campaign(kDir + "small.yaml");
  for (int k = 0; k < 8; ++k) {
    const RunPlan p = plan_run(c, k);
    const std::string direct = scenario::to_yaml(load_run(c, p));
    const std::string replayed = scenario::to_yaml(scenario::load_string(run_yaml(c, p), "replay.yaml"));
    EXPECT_EQ(direct, replayed);
    EXPECT_NE(direct.find("seed: " + std::to_string(*p.seed)), std::string::npos);
  }
}

// a nested map under set: means its leaves; it must not replace the base
// scenario's section (the load's shape and the uav's arm length stay)
TEST(CampaignFile, NestedSetKeysMergeIntoTheBaseScenario) {
  const fs::path d = scratch("nested_set");
  const Campaign c = load_campaign(write_campaign(d, "runs: 1\nset:\n  load: {mass: 2.5}\n  uav: {mass: 1.25}\n"));
  ASSERT_EQ(c.sets.size(), 2u);
  EXPECT_EQ(c.sets[0].first, "load.mass");
  EXPECT_EQ(c.sets[1].first, "uav.mass");
  const scenario::Scenario s = load_run(c, plan_run(c, 0));
  EXPECT_EQ(s.load.mass, 2.5);
  EXPECT_EQ(s.load.size[0], 0.3);  // from the base file
  EXPECT_EQ(s.uavs[0].mass, 1.25);
  EXPECT_EQ(s.uavs[0].arm_length, 0.05);  // from the base file
  // the same through the command line's --set on the campaign file
  const Campaign e = load_campaign(write_campaign(d, "runs: 1\n"), {"set.uav.arm_length=0.06"});
  const scenario::Scenario t = load_run(e, plan_run(e, 0));
  EXPECT_EQ(t.uavs[0].arm_length, 0.06);
  EXPECT_EQ(t.uavs[0].rotor_max_thrust, 12.0);
  EXPECT_EQ(t.load.mass, 2.0);
}

TEST(CampaignSampling, PlanAtTakesChosenDraws) {
  const Campaign c = load_campaign(kDir + "falsify_hover.yaml");
  const RunPlan p = plan_at(c, 4, {5.5, 4.25});
  EXPECT_EQ(p.values, (std::vector<std::string>{"5.5", "4.25"}));
  EXPECT_THROW(plan_at(c, 4, {7.0, 4.25}), std::invalid_argument);
  EXPECT_THROW(plan_at(load_campaign(kDir + "small.yaml"), 0, {0, 1, 0, 0}), std::invalid_argument);
}

TEST(CampaignFile, ErrorsNameFileLineColumnAndKey) {
  const fs::path d = scratch("errors");
  struct Case {
    std::string body, expected;
  };
  const std::vector<Case> cases = {
      {"runs: 8\nrunz: 3\n", ":3:1: runz: unknown key"},
      {"seed: 3\n", ":1:1: runs: required key is missing"},
      {"runs: 0\n", ":2:7: runs: value 0 out of range [1, 1e+06]"},
      {"runs: 8\nparameters:\n  load.mass: {unifrom: [1, 2]}\n", ":4:15: parameters.load.mass.unifrom: unknown key"},
      {"runs: 8\nparameters:\n  load.mass: {uniform: [1, 2], normal: [1, 2]}\n",
       ":4:24: parameters.load.mass.uniform: needs exactly one of uniform, normal, choice, grid"},
      {"runs: 8\nparameters:\n  load.mass: {uniform: [2, 1]}\n",
       ":4:24: parameters.load.mass.uniform: needs [lo, hi] with lo <= hi"},
      {"runs: 8\nparameters:\n  load.mass: {uniform: [1]}\n", ":4:24: parameters.load.mass.uniform: expected a list of 2 numbers"},
      {"runs: 8\nparameters:\n  load.mass: {normal: [1, 0.1], within: [5, 6]}\n",
       ":4:41: parameters.load.mass.within: holds less than 0.1 % of the distribution"},
      {"runs: 8\nparameters:\n  load.mass: {uniform: [1, 2], weights: [1, 2]}\n",
       ":4:41: parameters.load.mass.weights: only choice distributions take weights"},
      {"runs: 8\nparameters:\n  cable.model: {choice: [rigid, elastic], relative: true}\n",
       ":4:26: parameters.cable.model.choice[0]: expected a number, got 'rigid'"},
      {"runs: 8\nparameters:\n  load.mas: {uniform: [1, 2]}\n",
       ":4:3: parameters.load.mas: the scenario is invalid: "},
      {"runs: 8\nparameters:\n  load.mass: {uniform: [-1, 2]}\n",
       ":4:3: parameters.load.mass: at load.mass = -1 the scenario is invalid: "},
      {"runs: 8\nset:\n  load.mass: -3\n", ":4:3: set.load.mass: the scenario is invalid: "},
      {"runs: 8\nset:\n  seed: 3\n", ":4:3: set.seed: the campaign derives each run's seed from its own seed"},
      {"runs: 8\nset: {load.mass: 3}\nparameters:\n  load.mass: {uniform: [1, 2]}\n",
       ":5:3: parameters.load.mass: is also fixed in set"},
      {"runs: 7\nparameters:\n  load.mass: {grid: [1, 2]}\n", ":2:7: runs: must be a multiple of the number of grid points (2)"},
      {"runs: 8\nfalsify: {global: GN_NOPE}\n", ":3:19: falsify.global: global algorithm 'GN_NOPE' is not one of "},
      {"runs: 8\nfalsify: {margin: {metric: x, at_least: 1, at_most: 2}}\n",
       ":3:53: falsify.margin.at_most: give at_least or at_most, not both"},
      {"runs: 8\nparameters: [1, 2]\n", ":3:13: parameters: expected a map of keys"},
      {"runs: [8\n", ":3:1: YAML syntax error: "},
  };
  for (const auto& k : cases) {
    const std::string f = write_campaign(d, k.body);
    const std::string msg = load_error(f);
    EXPECT_EQ(msg.rfind(f + k.expected, 0), 0u) << "body:\n" << k.body << "gave: " << msg;
  }
  // the base scenario's own error names the override that caused it
  EXPECT_NE(load_error(write_campaign(d, "runs: 8\nparameters:\n  load.mass: {uniform: [-1, 2]}\n"))
                .find("hover_base.yaml (--set load.mass=-1):1:1: load.mass: value -1 out of range"),
            std::string::npos);
  // a missing base scenario, and an override of the campaign file itself
  {
    const std::string f = (d / "m.yaml").string();
    std::ofstream(f) << "scenario: nowhere.yaml\nruns: 8\n";
    EXPECT_EQ(load_error(f).rfind(f + ":1:11: scenario: cannot open the base scenario", 0), 0u) << load_error(f);
  }
  const std::string ok = write_campaign(d, "runs: 8\n");
  EXPECT_EQ(load_error(ok, {"runs=x"}), ok + " (--set runs=x):1:1: runs: expected a number, got 'x'");
  EXPECT_EQ(load_error(ok), "no error");
}

RunRecord synthetic(int run, const std::string& status, double margin, bool tension_violated, double pos_err) {
  RunRecord r;
  r.run = run;
  r.seed = 100 + run;
  r.fingerprint = "f";
  r.status = status;
  r.parameters = {{"load.mass", std::to_string(run)}};
  r.metrics = {{"constraints.margin_min", margin},
               {"constraints.violated.tension", tension_violated ? 1.0 : 0.0},
               {"constraints.violated.thrust", 0},
               {"constraints.violated.s_z", 0},
               {"constraints.violated.sigma", 0},
               {"constraints.violated.distance", 0},
               {"constraints.tension_min_N", 10 - run},
               {"constraints.tension_max_N", 20 + run},
               {"tracking.position_error_m.final", pos_err},
               {"nmpc.fallbacks", run % 3 == 0 ? 1.0 : 0.0},
               {"nmpc.status_counts.ok", 100},
               {"wall_time", 0.5 + run}};
  return r;
}

TEST(CampaignResults, RecordsRoundTrip) {
  RunRecord r = synthetic(3, "crashed", -0.25, true, 0.1);
  r.reason = "'uav0' hit the floor, \"badly\"";
  r.metrics["nan"] = NAN;
  const RunRecord back = parse_record(record_json(r), "r.json");
  EXPECT_EQ(record_json(back), record_json(r));
  EXPECT_EQ(back.reason, r.reason);
  EXPECT_TRUE(std::isnan(back.metric("nan")));
  EXPECT_TRUE(std::isnan(back.metric("absent")));
  std::string bad = record_json(r);
  bad.replace(bad.find("crashed"), 7, "melted");
  EXPECT_THROW(parse_record(bad, "r.json"), std::runtime_error);
  // control characters in a reason (a worker's log line) keep the record readable
  r.reason = "a\tb\x1b[0m\nc";
  EXPECT_EQ(parse_record(record_json(r), "r.json").reason, "a b [0m\nc");
}

TEST(CampaignResults, WilsonAndPercentiles) {
  const Interval a = wilson95(0, 10), b = wilson95(5, 10), c = wilson95(10, 10);
  EXPECT_NEAR(a.low, 0.0, 1e-12);
  EXPECT_NEAR(a.high, 0.27753, 1e-5);
  EXPECT_NEAR(b.low, 0.23659, 1e-5);
  EXPECT_NEAR(b.high, 0.76341, 1e-5);
  EXPECT_NEAR(c.low, 0.72247, 1e-5);
  EXPECT_NEAR(c.high, 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(wilson95(0, 0).low));
  EXPECT_EQ(percentile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_EQ(percentile({4, 1, 3, 2}, 0.0), 1);
  EXPECT_EQ(percentile({4, 1, 3, 2}, 1.0), 4);
  EXPECT_NEAR(percentile({1, 2, 3, 4, 5}, 0.95), 4.8, 1e-12);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(CampaignResults, AggregateOfFullSummaries) {
  Campaign c = load_campaign(kDir + "small.yaml");
  c.runs = 6;
  std::vector<RunRecord> rs;
  for (int k = 0; k < 6; ++k) rs.push_back(synthetic(k, k == 4 ? "crashed" : "ok", 0.5 - 0.2 * k, k >= 3, 0.1 * k));
  const JsonValue j = parse_json(campaign_json(c, rs), "campaign.json");
  auto num = [&](std::vector<std::string> path) -> double {
    const JsonValue* v = &j;
    for (const auto& p : path) {
      v = v->find(p);
      if (!v) return NAN;
    }
    return v->type == JsonValue::Type::number ? v->number : NAN;
  };
  EXPECT_EQ(num({"finished"}), 6);
  EXPECT_EQ(num({"status", "ok"}), 5);
  EXPECT_EQ(num({"status", "crashed"}), 1);
  // runs 0, 1, 2 ended ok without violations
  EXPECT_EQ(num({"success", "count"}), 3);
  EXPECT_NEAR(num({"success", "ci95_low"}), wilson95(3, 6).low, 1e-9);
  EXPECT_EQ(num({"constraints", "tension", "violated", "count"}), 3);
  EXPECT_EQ(num({"constraints", "thrust", "violated", "count"}), 0);
  EXPECT_EQ(num({"constraints", "any_violated", "count"}), 3);
  EXPECT_EQ(num({"constraints", "tension", "worst_low", "value"}), 5);
  EXPECT_EQ(num({"constraints", "tension", "worst_low", "run"}), 5);
  EXPECT_EQ(num({"constraints", "tension", "worst_high", "value"}), 25);
  EXPECT_TRUE(std::isnan(num({"constraints", "s_z", "worst_high", "run"})));  // not reported by any run
  EXPECT_NEAR(num({"constraints", "margin_min", "min"}), -0.5, 1e-12);
  EXPECT_EQ(num({"constraints", "margin_min", "min_run"}), 5);
  EXPECT_NEAR(num({"tracking", "position_error_m.final", "p50"}), 0.25, 1e-12);
  EXPECT_EQ(num({"tracking", "position_error_m.final", "max_run"}), 5);
  EXPECT_EQ(num({"nmpc", "fallbacks", "total"}), 2);
  EXPECT_EQ(num({"nmpc", "fallbacks", "runs_with_fallbacks"}), 2);
  EXPECT_EQ(num({"nmpc", "status_counts", "ok"}), 600);
  EXPECT_NEAR(num({"timing", "wall_time", "mean"}), 3.0, 1e-12);
  // timing is the last section
  const std::string text = campaign_json(c, rs);
  EXPECT_GT(text.find("\"timing\""), text.find("\"nmpc\""));
}

TEST(CampaignResults, TablesDoNotDependOnCompletionOrder) {
  Campaign c = load_campaign(kDir + "small.yaml");
  const fs::path a = scratch("order_a"), b = scratch("order_b");
  std::vector<RunRecord> rs;
  for (int k = 0; k < 8; ++k) rs.push_back(synthetic(k, "ok", 0.1 * k - 0.3, k % 2 == 0, 0.01 * k));
  for (auto& r : rs) r.fingerprint = c.fingerprint();
  for (const auto& r : rs) write_record(a.string(), r);
  for (int k = 7; k >= 0; --k) write_record(b.string(), rs[(k * 3) % 8]);
  write_tables(c, a.string());
  write_tables(c, b.string());
  auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(text(a / "campaign.json"), text(b / "campaign.json"));
  EXPECT_EQ(text(a / "results.csv"), text(b / "results.csv"));
  EXPECT_EQ(text(a / "results.csv").substr(0, 46), "run,seed,status,load.mass,wall_time,tracking.p");
}

TEST(CampaignResults, MergeChecksFingerprintsAndConflicts) {
  const Campaign c = load_campaign(kDir + "small.yaml");
  const fs::path s1 = scratch("merge1"), s2 = scratch("merge2"), out = scratch("merge_out"), whole = scratch("merge_whole");
  for (int k = 0; k < 8; ++k) {
    RunRecord r = synthetic(k, "ok", 0.1 * k, false, 0.01);
    r.fingerprint = c.fingerprint();
    write_record((k % 2 ? s2 : s1).string(), r);
    write_record(whole.string(), r);
  }
  EXPECT_EQ(merge_shards(c, {s1.string(), s2.string()}, out.string()), 8);
  write_tables(c, whole.string());
  auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(text(out / "campaign.json"), text(whole / "campaign.json"));
  // a run that differs between shards (other than in timing) is refused
  RunRecord r = synthetic(1, "crashed", 0.1, false, 0.01);
  r.fingerprint = c.fingerprint();
  write_record(s1.string(), r);
  EXPECT_THROW(merge_shards(c, {s1.string(), s2.string()}, scratch("merge_out2").string()), std::runtime_error);
  // so is another campaign's shard
  const Campaign other = load_campaign(kDir + "small.yaml", {"seed=99"});
  EXPECT_THROW(merge_shards(other, {s2.string()}, scratch("merge_out3").string()), std::runtime_error);
}

}  // namespace
}  // namespace cablesim::campaign

namespace cablesim::campaign {
namespace {

TEST(CampaignSpec, FilesHaveTheScenariosSizeLimitAndNames) {
  const fs::path d = scratch("limits");
  // a campaign file, and a base scenario, past the limit: refused before parsing
  const std::string big(scenario::kMaxFileBytes + 16, '#');
  const std::string f = (d / "big.yaml").string();
  std::ofstream(f) << "scenario: " << kDir << "hover_base.yaml\nruns: 1\n" << big << "\n";
  EXPECT_NE(load_error(f).find("big.yaml:0:0: larger than the limit of 1048576 bytes"), std::string::npos)
      << load_error(f);
  const std::string base = (d / "base.yaml").string();
  std::ofstream(base) << "name: base\n" << big << "\n";
  const std::string c = (d / "c2.yaml").string();
  std::ofstream(c) << "scenario: " << base << "\nruns: 1\n";
  EXPECT_NE(load_error(c).find("scenario: cannot open the base scenario '" + base + "': larger than the limit"),
            std::string::npos)
      << load_error(c);
  // a name is a folder of out/: .. and control characters are refused
  for (const char* name : {"..", "a\tb", "a\nb"}) {
    const std::string n = write_campaign(d, "runs: 1\nname: \"" + std::string(name) + "\"\n");
    EXPECT_NE(load_error(n).find("name: must be a word"), std::string::npos) << name << ": " << load_error(n);
  }
}

}  // namespace
}  // namespace cablesim::campaign
