#include "campaign/results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include "campaign/json_value.h"
#include "sim/json.h"

namespace cablesim::campaign {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kStatuses[] = {"ok", "crashed", "diverged", "error"};
const char* const kConstraints[] = {"tension", "thrust", "s_z", "sigma", "distance"};

// summary fields first in the CSV, in this order; every other field follows, sorted
const std::vector<std::string> kPreferred = {
    "simulated_time", "duration", "wall_time", "real_time_factor", "warnings.total",
    "tracking.position_error_m.initial", "tracking.position_error_m.t5", "tracking.position_error_m.t10",
    "tracking.position_error_m.final", "tracking.attitude_error_deg.initial", "tracking.attitude_error_deg.t5",
    "tracking.attitude_error_deg.t10", "tracking.attitude_error_deg.final", "tracking.max_speed_horizontal",
    "tracking.max_speed_vertical", "constraints.margin_min", "constraints.violation_fraction",
    "constraints.violated.tension", "constraints.violated.thrust", "constraints.violated.s_z",
    "constraints.violated.sigma", "constraints.violated.distance", "constraints.tension_min_N",
    "constraints.tension_max_N", "constraints.thrust_min_N", "constraints.thrust_max_N", "constraints.s_z_max",
    "constraints.sigma_max_N", "constraints.distance_min_m", "constraints.slack_events", "constraints.slack_time_s",
    "constraints.slack_longest_s", "constraints.slack_depth_max_m",
    "nmpc.solves", "nmpc.fallbacks", "nmpc.time_ms.median", "nmpc.time_ms.p99", "nmpc.time_ms.max"};

std::string bad(const std::string& name, const std::string& what) { return name + ": " + what; }

const JsonValue& member(const JsonValue& v, const std::string& key, JsonValue::Type type, const std::string& name) {
  const JsonValue* m = v.find(key);
  if (!m || m->type != type) throw std::runtime_error(bad(name, "missing or mistyped field '" + key + "'"));
  return *m;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_cell(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof(b), "%.10g", v);
  return b;
}

// every metric name present in any record, preferred ones first
std::vector<std::string> metric_columns(const std::vector<RunRecord>& rs) {
  std::set<std::string> all;
  for (const auto& r : rs) {
    for (const auto& [k, v] : r.metrics) all.insert(k);
  }
  std::vector<std::string> cols;
  for (const auto& k : kPreferred) {
    if (all.erase(k)) cols.push_back(k);
  }
  cols.insert(cols.end(), all.begin(), all.end());
  return cols;
}

bool violated_any(const RunRecord& r) {
  for (const char* c : kConstraints) {
    const double v = r.metric(std::string("constraints.violated.") + c);
    if (std::isfinite(v) && v != 0) return true;
  }
  return false;
}

void rate(sim::Json& j, const std::string& key, int k, int n) {
  const Interval ci = wilson95(k, n);
  j.begin(key).num("count", k).num("of", n).num("rate", n > 0 ? static_cast<double>(k) / n : kNaN);
  j.num("ci95_low", ci.low).num("ci95_high", ci.high).end();
}

// percentiles of a metric over the runs that have it, with the runs of its extremes
void distribution(sim::Json& j, const std::string& key, const std::vector<RunRecord>& rs, const std::string& metric) {
  std::vector<double> v;
  double sum = 0, lo = kNaN, hi = kNaN, lo_run = kNaN, hi_run = kNaN;
  for (const auto& r : rs) {
    const double x = r.metric(metric);
    if (!std::isfinite(x)) continue;
    if (v.empty() || x < lo) {
      lo = x;
      lo_run = r.run;
    }
    if (v.empty() || x > hi) {
      hi = x;
      hi_run = r.run;
    }
    v.push_back(x);
    sum += x;
  }
  j.begin(key).num("n", static_cast<double>(v.size())).num("mean", v.empty() ? kNaN : sum / v.size());
  j.num("min", lo).num("min_run", lo_run).num("p05", percentile(v, 0.05)).num("p50", percentile(v, 0.5));
  j.num("p95", percentile(v, 0.95)).num("p99", percentile(v, 0.99)).num("max", hi).num("max_run", hi_run).end();
}

// the run with the lowest (or highest) value of a metric
void worst(sim::Json& j, const std::string& key, const std::vector<RunRecord>& rs, const std::string& metric, bool lowest) {
  double best = kNaN, run = kNaN;
  for (const auto& r : rs) {
    const double x = r.metric(metric);
    if (!std::isfinite(x)) continue;
    if (std::isnan(best) || (lowest ? x < best : x > best)) {
      best = x;
      run = r.run;
    }
  }
  j.begin(key).str("metric", metric).num("value", best).num("run", run).end();
}

// control characters other than newlines would make the record unreadable
std::string printable(std::string s) {
  for (char& ch : s) {
    if (static_cast<unsigned char>(ch) < 0x20 && ch != '\n') ch = ' ';
  }
  return s;
}

// the text of a record without its machine-dependent metrics
std::string comparable(RunRecord r) {
  std::erase_if(r.metrics, [](const auto& kv) { return is_machine_metric(kv.first); });
  return record_json(r);
}

// runs per status, and the rates of success (the run ended ok and violated no
// constraint) and of ending ok
void status_json(sim::Json& j, const std::vector<RunRecord>& rs) {
  const int n = static_cast<int>(rs.size());
  j.begin("status");
  for (const char* s : kStatuses) {
    j.num(s, static_cast<double>(std::count_if(rs.begin(), rs.end(), [&](const RunRecord& r) { return r.status == s; })));
  }
  j.end();
  int ok = 0, success = 0;
  for (const auto& r : rs) {
    ok += r.status == "ok";
    success += r.status == "ok" && !violated_any(r);
  }
  rate(j, "success", success, n);
  rate(j, "ended_ok", ok, n);
}

// one constraint: how often it was violated, and its worst values
void constraint_json(sim::Json& j, const std::vector<RunRecord>& rs, const char* name) {
  const std::string flag = std::string("constraints.violated.") + name;
  int k = 0, m = 0;
  for (const auto& r : rs) {
    const double v = r.metric(flag);
    if (!std::isfinite(v)) continue;
    ++m;
    k += v != 0;
  }
  j.begin(name);
  rate(j, "violated", k, m);
  const std::string s(name);
  if (s == "tension" || s == "thrust") {
    worst(j, "worst_low", rs, "constraints." + s + "_min_N", true);
    worst(j, "worst_high", rs, "constraints." + s + "_max_N", false);
  } else if (s == "s_z") {
    worst(j, "worst_high", rs, "constraints.s_z_max", false);
  } else if (s == "sigma") {
    worst(j, "worst_high", rs, "constraints.sigma_max_N", false);
  } else {
    worst(j, "worst_low", rs, "constraints.distance_min_m", true);
  }
  j.end();
}

// violations of any and of each constraint, margins and slack cables
void constraints_json(sim::Json& j, const std::vector<RunRecord>& rs) {
  j.begin("constraints");
  int any_k = 0, any_n = 0;
  for (const auto& r : rs) {
    bool seen = false;
    for (const char* c2 : kConstraints) seen |= std::isfinite(r.metric(std::string("constraints.violated.") + c2));
    any_n += seen;
    any_k += violated_any(r);
  }
  rate(j, "any_violated", any_k, any_n);
  for (const char* name : kConstraints) constraint_json(j, rs, name);
  distribution(j, "margin_min", rs, "constraints.margin_min");
  distribution(j, "violation_fraction", rs, "constraints.violation_fraction");
  distribution(j, "slack_events", rs, "constraints.slack_events");
  distribution(j, "slack_time_s", rs, "constraints.slack_time_s");
  distribution(j, "slack_longest_s", rs, "constraints.slack_longest_s");
  distribution(j, "slack_depth_max_m", rs, "constraints.slack_depth_max_m");
  j.end();
}

// every metric name with this prefix that any run reported, sorted
std::set<std::string> reported(const std::vector<RunRecord>& rs, const std::string& prefix) {
  std::set<std::string> names;
  for (const auto& r : rs) {
    for (const auto& [k, v] : r.metrics) {
      if (k.rfind(prefix, 0) == 0) names.insert(k);
    }
  }
  return names;
}

// every tracking field any run reported
void tracking_json(sim::Json& j, const std::vector<RunRecord>& rs) {
  j.begin("tracking");
  for (const auto& k : reported(rs, "tracking.")) distribution(j, k.substr(9), rs, k);
  j.end();
}

// a metric summed over the runs that have it
double total(const std::vector<RunRecord>& rs, const std::string& k) {
  double s = 0;
  for (const auto& r : rs) {
    if (std::isfinite(r.metric(k))) s += r.metric(k);
  }
  return s;
}

// NMPC solves, fallbacks and status counts over all runs
void nmpc_json(sim::Json& j, const std::vector<RunRecord>& rs) {
  j.begin("nmpc");
  j.num("solves", total(rs, "nmpc.solves"));
  j.begin("fallbacks").num("total", total(rs, "nmpc.fallbacks"));
  const auto with_fallbacks =
      std::count_if(rs.begin(), rs.end(), [](const RunRecord& r) { return r.metric("nmpc.fallbacks") > 0; });
  j.num("runs_with_fallbacks", static_cast<double>(with_fallbacks));
  j.end();
  distribution(j, "fallbacks_per_run", rs, "nmpc.fallbacks");
  j.begin("status_counts");
  for (const auto& k : reported(rs, "nmpc.status_counts.")) j.num(k.substr(19), total(rs, k));
  j.end().end();
}

// machine-dependent: last, and the only part that differs between reruns
void timing_json(sim::Json& j, const std::vector<RunRecord>& rs) {
  j.begin("timing");
  distribution(j, "solve_time_ms_median", rs, "nmpc.time_ms.median");
  distribution(j, "solve_time_ms_p99", rs, "nmpc.time_ms.p99");
  distribution(j, "solve_time_ms_max", rs, "nmpc.time_ms.max");
  distribution(j, "step_cpu_ms_median", rs, "controller.step_cpu_ms.median");
  distribution(j, "step_cpu_ms_p99", rs, "controller.step_cpu_ms.p99");
  distribution(j, "wall_time", rs, "wall_time");
  distribution(j, "real_time_factor", rs, "real_time_factor");
  j.end();
}

}  // namespace

double RunRecord::metric(const std::string& name) const {
  const auto it = metrics.find(name);
  return it == metrics.end() ? kNaN : it->second;
}

std::string record_json(const RunRecord& r) {
  sim::Json j;
  j.begin().num("run", r.run).num("seed", r.seed).str("fingerprint", r.fingerprint);
  j.str("status", r.status).str("reason", printable(r.reason));
  j.begin("parameters");
  for (const auto& [k, v] : r.parameters) j.str(printable(k), printable(v));
  j.end().begin("metrics");
  for (const auto& [k, v] : r.metrics) j.num(printable(k), v);
  j.end().end();
  return j.text();
}

RunRecord parse_record(const std::string& text, const std::string& name) {
  const JsonValue v = parse_json(text, name);
  if (v.type != JsonValue::Type::object) throw std::runtime_error(bad(name, "expected an object"));
  using T = JsonValue::Type;
  RunRecord r;
  const double run = member(v, "run", T::number, name).number, seed = member(v, "seed", T::number, name).number;
  if (run < 0 || run != std::floor(run) || seed < 0 || seed != std::floor(seed)) {
    throw std::runtime_error(bad(name, "run and seed must be non-negative integers"));
  }
  r.run = static_cast<int>(run);
  r.seed = static_cast<unsigned>(seed);
  r.fingerprint = member(v, "fingerprint", T::string, name).string;
  r.status = member(v, "status", T::string, name).string;
  if (std::find(std::begin(kStatuses), std::end(kStatuses), r.status) == std::end(kStatuses)) {
    throw std::runtime_error(bad(name, "unknown status '" + r.status + "'"));
  }
  r.reason = member(v, "reason", T::string, name).string;
  const JsonValue& p = member(v, "parameters", T::object, name);
  for (size_t k = 0; k < p.keys.size(); ++k) {
    if (p.items[k].type != T::string) throw std::runtime_error(bad(name, "parameter values must be strings"));
    r.parameters.emplace_back(p.keys[k], p.items[k].string);
  }
  const JsonValue& m = member(v, "metrics", T::object, name);
  for (size_t k = 0; k < m.keys.size(); ++k) {
    if (m.items[k].type != T::number && m.items[k].type != T::null) {
      throw std::runtime_error(bad(name, "metric values must be numbers or null"));
    }
    r.metrics[m.keys[k]] = m.items[k].type == T::number ? m.items[k].number : kNaN;
  }
  if (v.keys.size() != 7) throw std::runtime_error(bad(name, "unexpected fields"));
  return r;
}

std::string record_path(const std::string& out_dir, int run) {
  char b[32];
  std::snprintf(b, sizeof(b), "run-%06d.json", run);
  return (fs::path(out_dir) / "results" / b).string();
}

void write_record(const std::string& out_dir, const RunRecord& r) {
  fs::create_directories(fs::path(out_dir) / "results");
  sim::write_file_atomic(record_path(out_dir, r.run), record_json(r));
}

std::vector<RunRecord> read_records(const std::string& out_dir, const std::string& fingerprint) {
  std::vector<RunRecord> out;
  const fs::path dir = fs::path(out_dir) / "results";
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    // run-NNNNNN.json only: temporaries of an interrupted write are skipped
    const std::string f = e.path().filename().string();
    if (f.size() < 10 || f.rfind("run-", 0) != 0 || f.substr(f.size() - 5) != ".json") continue;
    const std::string digits = f.substr(4, f.size() - 9);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream buf;
    buf << in.rdbuf();
    RunRecord r = parse_record(buf.str(), e.path().string());
    if (r.run != std::stoi(digits)) throw std::runtime_error(bad(e.path().string(), "holds run " + std::to_string(r.run)));
    if (r.fingerprint != fingerprint) {
      throw std::runtime_error(bad(e.path().string(), "belongs to another campaign (fingerprint " + r.fingerprint +
                                                          ", this one is " + fingerprint + ")"));
    }
    out.push_back(std::move(r));
  }
  std::sort(out.begin(), out.end(), [](const RunRecord& a, const RunRecord& b) { return a.run < b.run; });
  return out;
}

bool is_machine_metric(const std::string& name) {
  return name == "wall_time" || name == "real_time_factor" || name.rfind("nmpc.time_ms.", 0) == 0 ||
         name.rfind("controller.step_cpu_ms.", 0) == 0 || name.rfind("timing.cpu_ms.", 0) == 0 ||
         name.rfind("memory.", 0) == 0;
}

Interval wilson95(int k, int n) {
  if (n <= 0) return {kNaN, kNaN};
  const double z = 1.959963984540054, p = static_cast<double>(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z / (1 + z2n) * std::sqrt(p * (1 - p) / n + z2n / (4 * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double h = (v.size() - 1) * p;
  const size_t i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (h - i) * (v[i + 1] - v[i]);
}

std::string results_csv(const std::vector<RunRecord>& rs) {
  std::vector<std::string> params;
  for (const auto& r : rs) {
    for (const auto& [k, v] : r.parameters) {
      if (std::find(params.begin(), params.end(), k) == params.end()) params.push_back(k);
    }
  }
  const std::vector<std::string> metrics = metric_columns(rs);
  std::string out = "run,seed,status";
  for (const auto& k : params) out += "," + csv_cell(k);
  for (const auto& k : metrics) out += "," + csv_cell(k);
  out += ",reason\n";
  for (const auto& r : rs) {
    out += std::to_string(r.run) + "," + std::to_string(r.seed) + "," + r.status;
    for (const auto& k : params) {
      std::string v;
      for (const auto& [pk, pv] : r.parameters) {
        if (pk == k) v = pv;
      }
      out += "," + csv_cell(v);
    }
    for (const auto& k : metrics) out += "," + number_cell(r.metric(k));
    out += "," + csv_cell(r.reason) + "\n";
  }
  return out;
}

namespace {

// the aggregates of the runs rs but their timing
void aggregates_json(sim::Json& j, const std::vector<RunRecord>& rs) {
  status_json(j, rs);
  constraints_json(j, rs);
  tracking_json(j, rs);
  nmpc_json(j, rs);
}

// "by": the aggregates of the runs at each value of every grid parameter
// (a grid over controller compares the controllers)
void by_grid_value_json(sim::Json& j, const Campaign& c, const std::vector<RunRecord>& rs) {
  if (c.grid_points() == 1) return;
  j.begin("by");
  for (const auto& p : c.parameters) {
    if (p.dist != Distribution::grid) continue;
    j.begin(p.key);
    for (const auto& v : p.values) {
      std::vector<RunRecord> at;
      for (const auto& r : rs) {
        for (const auto& [k, value] : r.parameters) {
          if (k == p.key && value == v) at.push_back(r);
        }
      }
      j.begin(v).num("finished", static_cast<double>(at.size()));
      aggregates_json(j, at);
      timing_json(j, at);
      j.end();
    }
    j.end();
  }
  j.end();
}

}  // namespace

std::string campaign_json(const Campaign& c, const std::vector<RunRecord>& rs) {
  const int n = static_cast<int>(rs.size());
  sim::Json j;
  j.begin().str("campaign", c.name).str("fingerprint", c.fingerprint());
  j.num("runs", c.runs).num("finished", n).num("missing", c.runs - n);
  aggregates_json(j, rs);
  by_grid_value_json(j, c, rs);
  timing_json(j, rs);  // machine-dependent: last
  j.end();
  return j.text();
}

void write_tables(const Campaign& c, const std::string& out_dir) {
  const std::vector<RunRecord> rs = read_records(out_dir, c.fingerprint());
  fs::create_directories(out_dir);
  sim::write_file_atomic((fs::path(out_dir) / "results.csv").string(), results_csv(rs));
  sim::write_file_atomic((fs::path(out_dir) / "campaign.json").string(), campaign_json(c, rs));
}

int merge_shards(const Campaign& c, const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  const std::string fp = c.fingerprint();
  std::map<int, std::pair<std::string, std::string>> have;  // run -> (folder, comparable text)
  for (const auto& r : read_records(out_dir, fp)) have[r.run] = {out_dir, comparable(r)};
  for (const auto& dir : shard_dirs) {
    if (fs::exists(out_dir) && fs::exists(dir) && fs::equivalent(dir, out_dir)) continue;
    if (!fs::is_directory(dir)) throw std::runtime_error(dir + ": not a folder");
    for (const auto& r : read_records(dir, fp)) {
      const std::string text = comparable(r);
      const auto it = have.find(r.run);
      if (it != have.end()) {
        if (it->second.second != text) {
          throw std::runtime_error("run " + std::to_string(r.run) + " differs between " + it->second.first + " and " + dir);
        }
        continue;
      }
      write_record(out_dir, r);
      have[r.run] = {dir, text};
    }
  }
  write_tables(c, out_dir);
  return static_cast<int>(have.size());
}

}  // namespace cablesim::campaign
