#include "campaign/falsify.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "campaign/executor.h"
#include "sim/json.h"

namespace cablesim::campaign {

namespace fs = std::filesystem;

namespace {

// an interrupted simulation ends the search
struct Interrupted {};

const char* form_name(MarginSpec::Form f) {
  switch (f) {
    case MarginSpec::Form::margin: return "margin";
    case MarginSpec::Form::at_least: return "at_least";
    case MarginSpec::Form::at_most: return "at_most";
  }
  return "margin";
}

void worst_json(sim::Json& j, const std::string& key, const RunRecord* r, double margin, int simulations,
                const std::string& file) {
  j.begin(key).num("simulations", simulations).num("margin", r ? margin : NAN).num("run", r ? r->run : NAN);
  j.str("status", r ? r->status : "").str("reason", r ? r->reason : "").str("scenario", r ? file : "");
  j.begin("parameters");
  if (r) {
    for (const auto& [k, v] : r->parameters) j.str(k, v);
  }
  j.end();
}

// the search box: every parameter uniform with lo < hi
void search_bounds(const Campaign& c, std::vector<double>& lo, std::vector<double>& hi) {
  if (c.parameters.empty()) {
    throw scenario::ScenarioError(c.file, 1, 1, "parameters", "falsify needs at least one uniform parameter");
  }
  for (const auto& p : c.parameters) {
    if (p.dist != Distribution::uniform || !(p.lo < p.hi)) {
      throw scenario::ScenarioError(c.file, p.line, p.column, "parameters." + p.key,
                                    "falsify searches uniform parameters with lo < hi only");
    }
    lo.push_back(p.lo);
    hi.push_back(p.hi);
  }
}

// the search for the smallest margin, each simulation a run in search_dir
void search(const Campaign& c, const Campaign& fixed, const FalsifyOptions& opt, const std::string& search_dir,
            const std::vector<double>& lo, const std::vector<double>& hi, FalsifyReport& rep) {
  std::vector<std::vector<double>> points;  // of the search runs
  const Objective objective = [&](const std::vector<double>& x) {
    const RunPlan plan = plan_at(fixed, static_cast<int>(rep.search_runs.size()), x);
    auto r = execute_run(fixed, plan, run_dir(search_dir, plan.index), opt.exe, false, opt.stop);
    if (!r) throw Interrupted{};
    const double m = run_margin(c.margin, *r);
    r->metrics["margin"] = m;
    write_record(search_dir, *r);
    rep.search_runs.push_back(*r);
    points.push_back(x);
    if (opt.on_run) opt.on_run("search", *r, m);
    return m;
  };
  bool cut = false;
  try {
    rep.search = minimise(lo, hi, objective, c.search, opt.stop);
  } catch (const Interrupted&) {
    cut = true;
  }
  rep.interrupted = cut || rep.search.stopped;
  // a simulation cut short ends the search inside NLopt: its evaluations are the search runs
  if (cut) {
    rep.search = SearchResult{};
    for (size_t k = 0; k < rep.search_runs.size(); ++k) {
      rep.search.history.push_back({points[k], rep.search_runs[k].metric("margin"), false});
      if (rep.search.best < 0 || rep.search.history[k].value < rep.search.value()) rep.search.best = static_cast<int>(k);
    }
    rep.search.stopped = true;
  }
}

// n runs of the campaign drawn at random, their margins and the worst of them
void sample_randomly(const Campaign& c, const Campaign& fixed, const ExecOptions& eo, int n,
                     const FalsifyOptions& opt, FalsifyReport& rep) {
  Campaign rnd = fixed;
  rnd.runs = n;
  const auto outcome = run_campaign(rnd, eo);
  rep.interrupted = outcome.interrupted;
  rep.random_runs = read_records(eo.out_dir, rnd.fingerprint());
  for (size_t k = 0; k < rep.random_runs.size(); ++k) {
    const double m = run_margin(c.margin, rep.random_runs[k]);
    rep.random_margins.push_back(m);
    if (rep.random_worst < 0 || m < rep.random_margins[rep.random_worst]) rep.random_worst = static_cast<int>(k);
    if (opt.on_run) opt.on_run("random", rep.random_runs[k], m);
  }
}

// a run as a standalone scenario file (none without a run)
void write_replay(const Campaign& fixed, const RunRecord* r, const std::string& file) {
  if (!r) return;
  RunPlan p;
  p.index = r->run;
  for (const auto& kv : r->parameters) p.values.push_back(kv.second);
  sim::write_file_atomic(file, run_yaml(fixed, p));
}

// falsify.json: the margin, the search and the random sample with their worst runs sw and rw
std::string report_json(const Campaign& c, const Campaign& fixed, const FalsifyReport& rep, const RunRecord* sw,
                        const RunRecord* rw, int n) {
  int violating = 0;
  for (double m : rep.random_margins) violating += m < 0;
  int search_violating = 0;
  for (const auto& e : rep.search.history) search_violating += e.value < 0;

  sim::Json j;
  j.begin().str("campaign", c.name).str("fingerprint", fixed.fingerprint()).num("interrupted", rep.interrupted);
  j.begin("margin").str("metric", c.margin.metric).str("form", form_name(c.margin.form)).num("bound", c.margin.bound);
  j.num("scale", c.margin.scale).num("failure_margin", c.margin.failure).end();
  j.num("budget", c.search.budget);
  worst_json(j, "search", sw, rep.search.value(), n, "worst_case.yaml");
  j.str("global", c.search.global).str("local", c.search.local).num("global_simulations", rep.search.global_evaluations);
  j.num("local_simulations", rep.search.local_evaluations).str("global_result", rep.search.global_result);
  j.str("local_result", rep.search.local_result).num("violating", search_violating).end();
  worst_json(j, "random", rw, rw ? rep.random_margins[rep.random_worst] : NAN,
             static_cast<int>(rep.random_runs.size()), "random_worst_case.yaml");
  j.num("violating", violating).end().end();
  return j.text();
}

}  // namespace

double run_margin(const MarginSpec& m, const RunRecord& r) {
  if (r.status == "error") throw std::runtime_error("run " + std::to_string(r.run) + ": " + r.reason);
  const double v = r.metric(m.metric);
  const double margin = m.form == MarginSpec::Form::margin     ? v
                        : m.form == MarginSpec::Form::at_least ? (v - m.bound) / m.scale
                                                               : (m.bound - v) / m.scale;
  if (r.status != "ok") return std::isfinite(margin) ? std::min(margin, m.failure) : m.failure;
  if (!std::isfinite(margin)) {
    throw std::runtime_error("run " + std::to_string(r.run) + " ended ok but its summary has no value of '" +
                             m.metric + "'");
  }
  return margin;
}

FalsifyReport falsify(const Campaign& c, const FalsifyOptions& opt) {
  std::vector<double> lo, hi;
  search_bounds(c, lo, hi);
  // one fixed scenario seed: the margin depends on the parameters only
  Campaign fixed = c;
  fixed.seed_per_run = false;
  const fs::path out(opt.out_dir);
  ExecOptions eo;  // the random sample's campaign, checked before any simulation
  eo.out_dir = (out / "random").string();
  eo.exe = opt.exe;
  eo.jobs = opt.jobs;
  eo.stop = opt.stop;
  eo.validate();
  fs::remove_all(out / "search");
  fs::remove_all(out / "random");
  fs::create_directories(out);

  FalsifyReport rep;
  search(c, fixed, opt, (out / "search").string(), lo, hi, rep);
  const int n = rep.search.evaluations();
  // plain random sampling with as many simulations
  if (n > 0 && !rep.interrupted) sample_randomly(c, fixed, eo, n, opt, rep);

  // the worst cases as standalone scenarios, and the report
  const RunRecord* sw = rep.search.best >= 0 ? &rep.search_runs[rep.search.best] : nullptr;
  const RunRecord* rw = rep.random_worst >= 0 ? &rep.random_runs[rep.random_worst] : nullptr;
  write_replay(fixed, sw, (out / "worst_case.yaml").string());
  write_replay(fixed, rw, (out / "random_worst_case.yaml").string());
  sim::write_file_atomic((out / "search.csv").string(), results_csv(rep.search_runs));
  sim::write_file_atomic((out / "falsify.json").string(), report_json(c, fixed, rep, sw, rw, n));
  return rep;
}

}  // namespace cablesim::campaign
