// a campaign: a base scenario, a number of runs, a seed, and a distribution
// for each varied scenario key (docs/campaign.md describes the file). each
// run's values and scenario seed are a pure function of (campaign, run
// index), so shards, resumes and reruns agree.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "campaign/search.h"
#include "scenarios/scenario.h"

namespace cablesim::campaign {

enum class Distribution { uniform, normal, choice, grid };

// one varied scenario key
struct Parameter {
  std::string key;                    // scenario key path, e.g. "load.mass" or "uavs[2].cable_length"
  Distribution dist = Distribution::uniform;
  double lo = 0, hi = 0;              // uniform: bounds; normal: truncation bounds (infinite when untruncated)
  double mean = 0, stddev = 0;        // normal
  std::vector<std::string> values;    // choice and grid: each value as YAML text
  std::vector<double> weights;        // choice: relative probabilities (empty: equal)
  bool relative = false;              // the drawn number x gives the value base * (1 + x)
  double base = 0;                    // relative: the key's value in the base scenario
  int line = 1, column = 1;           // where the campaign file defines it
};

// the robustness margin of a run, read from its summary (negative = violated)
struct MarginSpec {
  enum class Form { margin, at_least, at_most };
  std::string metric = "constraints.margin_min";  // dotted summary field
  Form form = Form::margin;           // margin: the field itself; at_least: (v - bound) / scale;
  double bound = 0;                   //   at_most: (bound - v) / scale
  double scale = 1;                   // > 0; defaults to |bound| (1 if bound is 0)
  double failure = -1;                // a run that did not end ok has margin min(its margin, failure)
};

struct Campaign {
  std::string name;
  std::string file;                   // the campaign file, as given
  std::string scenario;               // the base scenario file (relative to the campaign file's folder)
  std::string scenario_text;          // its contents, read once
  std::vector<std::pair<std::string, std::string>> sets;  // fixed overrides: key path, YAML value text
  int runs = 1;
  unsigned seed = 1;
  std::vector<Parameter> parameters;
  bool seed_per_run = true;           // true: run k's scenario seed derives from (seed, k); false: the base's
  bool paired = false;                // true: the grid points of a repetition share its draws and scenario seed
  SearchOptions search;               // falsify: the search
  MarginSpec margin;                  // falsify: what it minimises

  int grid_points() const;            // product of the grid sizes (1 without grids)
  // 16 hex digits over everything that decides the runs (not the name or falsify settings)
  std::string fingerprint() const;
};

// load and validate a campaign file (overrides are "key.path=value" strings
// applied to the campaign file); throws scenario::ScenarioError naming file,
// line, column and key path.
Campaign load_campaign(const std::string& path, const std::vector<std::string>& overrides = {});

// the values of one run
struct RunPlan {
  int index = 0;
  std::vector<std::string> values;    // one YAML value text per parameter, in parameter order
  std::optional<unsigned> seed;       // its scenario seed (none: the base scenario's)
};

RunPlan plan_run(const Campaign& c, int index);
// a run at chosen draws x, one per parameter, all parameters uniform with x
// in [lo, hi] (before relative scaling); throws std::invalid_argument otherwise
RunPlan plan_at(const Campaign& c, int index, const std::vector<double>& x);

// "key=value" overrides of a run: the fixed sets, its values, its seed
std::vector<std::string> run_overrides(const Campaign& c, const RunPlan& p);
// its scenario (throws scenario::ScenarioError)
scenario::Scenario load_run(const Campaign& c, const RunPlan& p);
// a standalone scenario file that loads to exactly load_run(c, p)
std::string run_yaml(const Campaign& c, const RunPlan& p);

// the text of every drawn number (9 significant digits)
std::string format_number(double v);

}  // namespace cablesim::campaign
