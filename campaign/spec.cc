#include "campaign/spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "campaign/random.h"
#include "sim/adapters.h"
#include "scenarios/yaml_reader.h"

namespace cablesim::campaign {

using scenario::fail;
using scenario::MapReader;
using scenario::ScenarioError;
using scenario::Source;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBig = 1e300;
constexpr double kTwoPi = 6.283185307179586476925;

// a YAML value as text that parses back to the same value
std::string value_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

// is `path` the key `key` itself or inside it?
bool covers(const std::string& key, const std::string& path) {
  return path == key || path.rfind(key + ".", 0) == 0 || path.rfind(key + "[", 0) == 0;
}

// the node at "a.b[2].c" in a tree, or an undefined node
YAML::Node lookup(const YAML::Node& root, const std::string& path) {
  YAML::Node cur = YAML::Clone(root);
  size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos || !cur.IsSequence()) return YAML::Node(YAML::NodeType::Undefined);
      const long k = std::strtol(path.substr(i + 1, close - i - 1).c_str(), nullptr, 10);
      if (k < 0 || k >= static_cast<long>(cur.size())) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node next = cur[static_cast<size_t>(k)];
      cur.reset(next);
      i = close + 1;
    } else {
      if (path[i] == '.') ++i;
      const size_t stop = path.find_first_of(".[", i);
      const std::string key = path.substr(i, stop == std::string::npos ? std::string::npos : stop - i);
      if (!cur.IsMap() || !cur[key].IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node next = cur[key];
      cur.reset(next);
      i = stop == std::string::npos ? path.size() : stop;
    }
  }
  return cur;
}

// a scalar that reads as a finite number
bool numeric(const YAML::Node& n, double& v) {
  if (!n.IsDefined() || !n.IsScalar()) return false;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(v);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

std::string hex16(uint64_t h) {
  char b[17];
  std::snprintf(b, sizeof(b), "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string number_text(const Parameter& p, double x) { return format_number(p.relative ? p.base * (1 + x) : x); }

// the run's scenario seed, when the campaign derives one
std::optional<unsigned> run_seed(const Campaign& c, int index) {
  if (!c.seed_per_run) return std::nullopt;
  return static_cast<unsigned>(random_bits(c.seed, index, hash64("scenario seed"), 0) & 0x7fffffffu);
}

// what the campaign file says, with the nodes error messages point at
struct Nodes {
  YAML::Node root;
  std::vector<YAML::Node> set_keys, parameter_keys;
};

// a distribution's keys: only known ones, and exactly one kind
void check_distribution_keys(const Source& src, const YAML::Node& spec, const MapReader& r) {
  for (const auto& kv : spec) {
    const std::string k = kv.first.Scalar();
    if (k != "uniform" && k != "normal" && k != "choice" && k != "grid" && k != "relative" && k != "within" &&
        k != "weights") {
      fail(src, kv.first, r.path_of(k),
           "unknown key (a distribution takes uniform, normal, choice or grid, and relative, within, weights)");
    }
  }
  int kinds = 0;
  for (const char* k : {"uniform", "normal", "choice", "grid"}) kinds += r.has(k) ? 1 : 0;
  if (kinds != 1) r.fail_at("uniform", "needs exactly one of uniform, normal, choice, grid");
}

// uniform: [lo, hi]
void read_uniform(const Source& src, MapReader& r, Parameter& p) {
  p.dist = Distribution::uniform;
  const auto b = scenario::as_numbers(src, r.take("uniform"), r.path_of("uniform"), 2, -kBig, kBig);
  if (!(b[0] <= b[1])) r.fail_at("uniform", "needs [lo, hi] with lo <= hi");
  p.lo = b[0];
  p.hi = b[1];
}

// normal: [mean, sd], optionally cut to within: [lo, hi]
void read_normal(const Source& src, MapReader& r, Parameter& p) {
  p.dist = Distribution::normal;
  const auto b = scenario::as_numbers(src, r.take("normal"), r.path_of("normal"), 2, -kBig, kBig);
  if (!(b[1] > 0)) r.fail_at("normal", "needs [mean, standard deviation] with a positive deviation");
  p.mean = b[0];
  p.stddev = b[1];
  p.lo = -kInf;
  p.hi = kInf;
  if (r.has("within")) {
    const auto w = scenario::as_numbers(src, r.take("within"), r.path_of("within"), 2, -kBig, kBig);
    if (!(w[0] < w[1])) r.fail_at("within", "needs [lo, hi] with lo < hi");
    // rejection sampling must end quickly
    const double mass = normal_cdf((w[1] - p.mean) / p.stddev) - normal_cdf((w[0] - p.mean) / p.stddev);
    if (!(mass >= 1e-3)) r.fail_at("within", "holds less than 0.1 % of the distribution");
    p.lo = w[0];
    p.hi = w[1];
  }
}

// choice or grid: a list of values (a grid also {from, to, count}); a choice may be weighted
void read_listed(const Source& src, MapReader& r, Parameter& p) {
  const bool choice = r.has("choice");
  p.dist = choice ? Distribution::choice : Distribution::grid;
  const std::string k = choice ? "choice" : "grid";
  const YAML::Node list = r.take(k);
  if (!choice && list.IsMap()) {
    MapReader g(src, list, r.path_of(k));
    const double from = g.required_number("from", -kBig, kBig), to = g.required_number("to", -kBig, kBig);
    const int count = g.integer("count", 2, 2, 100000);
    g.finish();
    for (int i = 0; i < count; ++i) p.values.push_back(format_number(from + (to - from) * i / (count - 1)));
  } else {
    if (!list.IsSequence() || list.size() == 0) {
      fail(src, list, r.path_of(k),
           choice ? "expected a non-empty list of values" : "expected a non-empty list of values or {from, to, count}");
    }
    for (size_t i = 0; i < list.size(); ++i) p.values.push_back(value_text(list[i]));
  }
  // relative values are fractions of the base value: checked here, scaled once the base is known
  if (p.relative && list.IsSequence()) {
    for (size_t i = 0; i < list.size(); ++i) {
      scenario::as_number(src, list[i], r.path_of(k) + "[" + std::to_string(i) + "]", -kBig, kBig);
    }
  }
  if (choice && r.has("weights")) {
    const YAML::Node w = r.take("weights");
    p.weights = scenario::as_numbers(src, w, r.path_of("weights"), p.values.size(), 0, kBig);
    double sum = 0;
    for (double v : p.weights) sum += v;
    if (!(sum > 0)) r.fail_at("weights", "needs a positive sum");
  }
}

// one campaign parameter: its key, where the file names it, and its distribution
Parameter read_parameter(const Source& src, const YAML::Node& key_node, const YAML::Node& spec,
                         const std::string& path) {
  Parameter p;
  p.key = key_node.Scalar();
  const YAML::Mark m = key_node.Mark();
  p.line = m.line + 1;
  p.column = m.column + 1;
  if (!spec.IsMap()) {
    fail(src, spec, path,
         "expected a distribution: {uniform: [lo, hi]}, {normal: [mean, sd]}, {choice: [...]} or {grid: [...]}");
  }
  MapReader r(src, spec, path);
  check_distribution_keys(src, spec, r);
  p.relative = r.boolean("relative", false);
  if (r.has("uniform")) read_uniform(src, r, p);
  else if (r.has("normal")) read_normal(src, r, p);
  else read_listed(src, r, p);
  if (p.dist != Distribution::normal && r.has("within")) r.fail_at("within", "only normal distributions take within");
  if (p.dist != Distribution::choice && r.has("weights")) r.fail_at("weights", "only choice distributions take weights");
  return p;
}

void read_falsify(MapReader& f, Campaign& c) {
  SearchOptions& s = c.search;
  // defaults are valid: checking after each field blames that field
  auto check = [&](const std::string& key) {
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      f.fail_at(key, e.what());
    }
  };
  s.budget = f.integer("budget", s.budget, 1, 1000000);
  s.global = f.text("global", s.global);
  check("global");
  s.local = f.text("local", s.local);
  check("local");
  s.global_share = f.number("global_share", s.global_share, 0, 1);
  check("global_share");
  s.local_step = f.number("local_step", s.local_step, 0, 1);
  check("local_step");
  s.local_xtol = f.number("local_xtol", s.local_xtol, 0, 1);
  check("local_xtol");
  if (f.has("stop_below")) s.stop_below = f.number("stop_below", 0, -kBig, kBig);
  else f.take("stop_below");
  s.seed = c.seed;
  MarginSpec& m = c.margin;
  m.failure = f.number("failure_margin", m.failure, -kBig, kBig);
  const YAML::Node mn = f.take("margin");
  if (mn.IsDefined() && !mn.IsNull()) {
    if (mn.IsScalar()) {
      m.metric = mn.Scalar();
    } else {
      MapReader r(f.source(), mn, f.path_of("margin"));
      if (!r.has("metric")) r.fail_at("metric", "required key is missing");
      m.metric = r.text("metric", "");
      if (r.has("at_least") && r.has("at_most")) r.fail_at("at_most", "give at_least or at_most, not both");
      if (r.has("at_least") || r.has("at_most")) {
        m.form = r.has("at_least") ? MarginSpec::Form::at_least : MarginSpec::Form::at_most;
        m.bound = r.number(r.has("at_least") ? "at_least" : "at_most", 0, -kBig, kBig);
      }
      m.scale = r.number("scale", m.bound != 0 ? std::abs(m.bound) : 1.0, 0, kBig);
      if (!(m.scale > 0)) r.fail_at("scale", "must be positive");
      if (m.form == MarginSpec::Form::margin && r.has("scale")) r.fail_at("scale", "only at_least and at_most take a scale");
      r.finish();
    }
    if (m.metric.empty()) f.fail_at("margin", "needs a summary field name");
  }
  f.finish();
}

// the campaign file's tree: a map
YAML::Node read_tree(const std::string& path) {
  // a regular file within the scenarios' size limit (throws ScenarioError why not)
  const std::string text = scenario::read_scenario_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw ScenarioError(path, 1, 1, "", "a campaign must be a map of keys");
  return root;
}

// name, base scenario path (relative to the campaign file), runs and seed
void read_header(MapReader& top, const std::string& path, Campaign& c) {
  namespace fs = std::filesystem;
  c.name = top.text("name", fs::path(path).stem().string());
  // a folder of out/, as a scenario's name: letters, digits, _, - and ., not . or .. alone
  const bool word = !c.name.empty() && c.name.size() <= 128 &&
                    c.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") ==
                        std::string::npos;
  if (!word || c.name == "." || c.name == "..") {
    top.fail_at("name", "must be a word of letters, digits, _, - and . (not . or .. alone), at most 128 characters");
  }
  if (!top.has("scenario")) top.fail_at("scenario", "required key is missing (the base scenario file)");
  const std::string given = top.text("scenario", "");
  const fs::path base(given);
  c.scenario = base.is_absolute() ? given : (fs::path(path).parent_path() / base).lexically_normal().string();
  if (!top.has("runs")) top.fail_at("runs", "required key is missing");
  c.runs = top.integer("runs", 1, 1, 1000000);
  c.seed = static_cast<unsigned>(top.integer("seed", 1, 0, 2147483647));
  c.paired = top.boolean("paired", false);
}

// set: scenario values every run shares
void read_sets(const Source& src, MapReader& top, Campaign& c, Nodes& nodes) {
  MapReader r(src, top.take("set"), "set");  // a map, without duplicate keys
  // nested maps mean their leaves (set: {nmpc: {delay: 0}} is set: {nmpc.delay: 0}):
  // a map value would otherwise replace the base scenario's whole section
  const std::function<void(const YAML::Node&, const std::string&)> add = [&](const YAML::Node& map,
                                                                             const std::string& prefix) {
    for (const auto& kv : map) {
      const std::string leaf = kv.first.Scalar();
      if (leaf.empty()) fail(src, kv.first, "set" + prefix, "expected scenario key paths as keys");
      const std::string key = prefix.empty() ? leaf : prefix.substr(1) + "." + leaf;
      if (key == "seed") fail(src, kv.first, "set.seed", "the campaign derives each run's seed from its own seed");
      if (kv.second.IsMap() && kv.second.size() > 0) {
        add(kv.second, "." + key);
        continue;
      }
      c.sets.emplace_back(key, value_text(kv.second));
      nodes.set_keys.push_back(kv.first);
    }
  };
  add(r.node(), "");
  for (const auto& kv : r.node()) r.take(kv.first.Scalar());
}

// parameters: the scenario keys each run draws, none of them also in set
void read_parameters(const Source& src, MapReader& top, Campaign& c, Nodes& nodes) {
  MapReader r(src, top.take("parameters"), "parameters");
  for (const auto& kv : r.node()) {
    const std::string key = kv.first.Scalar();
    const std::string p = "parameters." + key;
    if (key.empty()) fail(src, kv.first, "parameters", "expected scenario key paths as keys");
    if (key == "seed") fail(src, kv.first, p, "the campaign derives each run's seed from its own seed");
    for (const auto& [k, v] : c.sets) {
      if (k == key) fail(src, kv.first, p, "is also fixed in set");
    }
    c.parameters.push_back(read_parameter(src, kv.first, kv.second, p));
    nodes.parameter_keys.push_back(kv.first);
    r.take(key);
  }
}

// the base scenario, read once (its text is part of the fingerprint)
void read_base_scenario(const MapReader& top, Campaign& c) {
  try {
    c.scenario_text = scenario::read_scenario_file(c.scenario);
  } catch (const ScenarioError& e) {
    // the reason without the file's name, given here
    std::string why = e.what();
    if (why.rfind(c.scenario + ":0:0: ", 0) == 0) why = why.substr(c.scenario.size() + 6);
    top.fail_at("scenario", "cannot open the base scenario '" + c.scenario + "': " + why);
  }
}

// an error loading a run's scenario, blamed on the campaign key that caused it
[[noreturn]] void blame(const MapReader& top, const Campaign& c, const Nodes& nodes, const ScenarioError& e,
                        const std::string& with) {
  const Source& src = top.source();
  for (size_t j = 0; j < c.parameters.size(); ++j) {
    if (covers(c.parameters[j].key, e.key) || covers(e.key, c.parameters[j].key)) {
      fail(src, nodes.parameter_keys[j], "parameters." + c.parameters[j].key, with + "the scenario is invalid: " + e.what());
    }
  }
  for (size_t j = 0; j < c.sets.size(); ++j) {
    if (covers(c.sets[j].first, e.key) || covers(e.key, c.sets[j].first)) {
      fail(src, nodes.set_keys[j], "set." + c.sets[j].first, std::string("the scenario is invalid: ") + e.what());
    }
  }
  top.fail_at("scenario", std::string("the scenario is invalid: ") + e.what());
}

// relative parameters scale the key's value in the base scenario with the fixed values
void scale_relative(const Source& src, Campaign& c, const Nodes& nodes, const std::vector<std::string>& fixed) {
  for (size_t j = 0; j < c.parameters.size(); ++j) {
    Parameter& p = c.parameters[j];
    if (!p.relative) continue;
    YAML::Node tree = YAML::Load(c.scenario_text);
    Source quiet{c.scenario, {}};
    for (const auto& o : fixed) scenario::apply_override(tree, o, quiet);
    double base = 0;
    if (!numeric(lookup(tree, p.key), base)) {
      // a default: read it from the resolved scenario
      const YAML::Node resolved = YAML::Load(scenario::to_yaml(scenario::load_string(c.scenario_text, c.scenario, fixed)));
      if (!numeric(lookup(resolved, p.key), base)) {
        fail(src, nodes.parameter_keys[j], "parameters." + p.key,
             "relative needs a number at '" + p.key + "' in the base scenario");
      }
    }
    p.base = base;
    if (p.dist == Distribution::choice || p.dist == Distribution::grid) {
      for (auto& v : p.values) v = format_number(base * (1 + std::stod(v)));
    }
  }
}

// a parameter's typical value: the centre of its range, or its first listed value
std::string centre(const Parameter& p) {
  switch (p.dist) {
    case Distribution::uniform: return number_text(p, 0.5 * (p.lo + p.hi));
    case Distribution::normal: return number_text(p, std::isfinite(p.lo) ? 0.5 * (p.lo + p.hi) : p.mean);
    default: return p.values.front();
  }
}

// a typical run must load (every parameter at its centre), and so must each
// parameter at its bounds or every listed value
void check_runs_load(const MapReader& top, const Campaign& c, const Nodes& nodes) {
  RunPlan typical = plan_run(c, 0);
  for (size_t j = 0; j < c.parameters.size(); ++j) typical.values[j] = centre(c.parameters[j]);
  try {
    load_run(c, typical);
  } catch (const ScenarioError& e) {
    blame(top, c, nodes, e, "");
  }
  for (size_t j = 0; j < c.parameters.size(); ++j) {
    const Parameter& p = c.parameters[j];
    std::vector<std::string> tries = p.values;
    if (p.dist != Distribution::choice && p.dist != Distribution::grid && std::isfinite(p.lo)) {
      tries = {number_text(p, p.lo), number_text(p, p.hi)};
    }
    for (const auto& v : tries) {
      RunPlan t = typical;
      t.values[j] = v;
      try {
        load_run(c, t);
      } catch (const ScenarioError& e) {
        blame(top, c, nodes, e, "at " + p.key + " = " + v + " ");
      }
    }
  }
}

}  // namespace

std::string format_number(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.9g", v);
  return b;
}

int Campaign::grid_points() const {
  int g = 1;
  for (const auto& p : parameters) {
    if (p.dist == Distribution::grid) g *= static_cast<int>(p.values.size());
  }
  return g;
}

std::string Campaign::fingerprint() const {
  std::ostringstream o;
  o.precision(17);
  o << "cablesim campaign 1\nscenario\n" << scenario_text << "\nsets\n";
  for (const auto& [k, v] : sets) o << k << "=" << v << "\n";
  o << "runs " << runs << "\nseed " << seed << "\nseed_per_run " << seed_per_run << "\n";
  if (paired) o << "paired\n";
  for (const auto& p : parameters) {
    o << "parameter " << p.key << " " << static_cast<int>(p.dist) << " " << p.lo << " " << p.hi << " " << p.mean << " "
      << p.stddev << " " << p.relative << " " << p.base << "\n";
    for (const auto& v : p.values) o << " value " << v << "\n";
    for (double w : p.weights) o << " weight " << w << "\n";
  }
  return hex16(hash64(o.str()));
}

Campaign load_campaign(const std::string& path, const std::vector<std::string>& overrides) {
  Nodes nodes;
  nodes.root = read_tree(path);
  Source src{path, {}};
  for (const auto& o : overrides) scenario::apply_override(nodes.root, o, src);

  Campaign c;
  c.file = path;
  MapReader top(src, nodes.root, "");
  read_header(top, path, c);
  read_sets(src, top, c, nodes);
  read_parameters(src, top, c, nodes);
  {
    MapReader f(src, top.take("falsify"), "falsify");
    read_falsify(f, c);
  }
  top.finish();
  if (c.runs % c.grid_points() != 0) {
    top.fail_at("runs", "must be a multiple of the number of grid points (" + std::to_string(c.grid_points()) + ")");
  }
  read_base_scenario(top, c);

  // the base scenario with the fixed values must load
  std::vector<std::string> fixed;
  for (const auto& [k, v] : c.sets) fixed.push_back(k + "=" + v);
  try {
    sim::check(scenario::load_string(c.scenario_text, c.scenario, fixed));
  } catch (const ScenarioError& e) {
    blame(top, c, nodes, e, "");
  }
  scale_relative(src, c, nodes, fixed);
  check_runs_load(top, c, nodes);
  return c;
}

RunPlan plan_run(const Campaign& c, int index) {
  RunPlan plan;
  plan.index = index;
  // paired: every grid point of repetition index / G draws as that repetition
  const int draws = c.paired ? index / c.grid_points() : index;
  plan.seed = run_seed(c, draws);
  // grid points: the first grid parameter varies slowest
  int stride = c.grid_points();
  const int cell = index % stride;
  for (const auto& p : c.parameters) {
    const uint64_t stream = hash64(p.key);
    auto draw = [&](uint64_t k) { return unit_draw(c.seed, draws, stream, k); };
    switch (p.dist) {
      case Distribution::uniform:
        plan.values.push_back(number_text(p, p.lo + (p.hi - p.lo) * draw(0)));
        break;
      case Distribution::normal: {
        // Box-Muller, rejected outside [lo, hi]
        for (uint64_t k = 0;; ++k) {
          const double x = p.mean + p.stddev * std::sqrt(-2 * std::log(1 - draw(2 * k))) * std::cos(kTwoPi * draw(2 * k + 1));
          if (x >= p.lo && x <= p.hi) {
            plan.values.push_back(number_text(p, x));
            break;
          }
        }
        break;
      }
      case Distribution::choice: {
        size_t i = 0;
        if (p.weights.empty()) {
          i = std::min(p.values.size() - 1, static_cast<size_t>(draw(0) * p.values.size()));
        } else {
          double sum = 0;
          for (double w : p.weights) sum += w;
          double u = draw(0) * sum;
          for (i = 0; i + 1 < p.values.size() && u >= p.weights[i]; ++i) u -= p.weights[i];
        }
        plan.values.push_back(p.values[i]);
        break;
      }
      case Distribution::grid:
        stride /= static_cast<int>(p.values.size());
        plan.values.push_back(p.values[(cell / stride) % p.values.size()]);
        break;
    }
  }
  return plan;
}

RunPlan plan_at(const Campaign& c, int index, const std::vector<double>& x) {
  if (x.size() != c.parameters.size()) throw std::invalid_argument("plan_at: needs one value per parameter");
  RunPlan plan;
  plan.index = index;
  plan.seed = run_seed(c, index);
  for (size_t j = 0; j < x.size(); ++j) {
    const Parameter& p = c.parameters[j];
    if (p.dist != Distribution::uniform) throw std::invalid_argument("plan_at: parameter " + p.key + " is not uniform");
    if (!(x[j] >= p.lo && x[j] <= p.hi)) throw std::invalid_argument("plan_at: " + p.key + " outside its bounds");
    plan.values.push_back(number_text(p, x[j]));
  }
  return plan;
}

std::vector<std::string> run_overrides(const Campaign& c, const RunPlan& p) {
  std::vector<std::string> o;
  for (const auto& [k, v] : c.sets) o.push_back(k + "=" + v);
  for (size_t j = 0; j < c.parameters.size(); ++j) o.push_back(c.parameters[j].key + "=" + p.values.at(j));
  if (p.seed) o.push_back("seed=" + std::to_string(*p.seed));
  return o;
}

scenario::Scenario load_run(const Campaign& c, const RunPlan& p) {
  scenario::Scenario s = scenario::load_string(c.scenario_text, c.scenario, run_overrides(c, p));
  sim::check(s);
  return s;
}

std::string run_yaml(const Campaign& c, const RunPlan& p) {
  YAML::Node tree = YAML::Load(c.scenario_text);
  Source quiet{c.scenario, {}};
  for (const auto& o : run_overrides(c, p)) scenario::apply_override(tree, o, quiet);
  YAML::Emitter e;
  e << tree;
  return "# run " + std::to_string(p.index) + " of campaign " + c.name + " (" + c.fingerprint() +
         "): the base scenario with this run's values; `cablesim run` replays it exactly\n" + e.c_str() + "\n";
}

}  // namespace cablesim::campaign
