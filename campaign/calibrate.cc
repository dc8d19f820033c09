#include "campaign/calibrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sim/adapters.h"

namespace cablesim::campaign {

const char* const kFamilyNames[kFamilies] = {"tension", "thrust", "s_z", "sigma", "distance"};

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the resolution of each family's back-off (N, N, -, N, m): every value is a
// multiple of it, and each rise is at least one
constexpr FamilyValues kStep = {0.01, 0.01, 0.001, 0.01, 0.001};

std::optional<double>& backoff_of(scenario::BackoffSpec& b, int f) {
  std::optional<double>* all[kFamilies] = {&b.tension, &b.thrust, &b.s_z, &b.sigma, &b.distance};
  return *all[f];
}

bool limit_on(const scenario::ConstraintsSpec& l, int f) {
  const bool on[kFamilies] = {l.tension.enabled, l.thrust.enabled, l.s_z_max.enabled, l.sigma_max.enabled,
                              l.min_distance.enabled};
  return on[f];
}

std::vector<std::string> fixed_of(const Campaign& c) {
  std::vector<std::string> o;
  for (const auto& [k, v] : c.sets) o.push_back(k + "=" + v);
  return o;
}

// the campaign with the back-offs as fixed sets (replacing any it had)
Campaign with_backoff(const Campaign& base, const FamilyValues& b) {
  Campaign c = base;
  c.sets.erase(std::remove_if(c.sets.begin(), c.sets.end(),
                              [](const auto& kv) { return kv.first.rfind("nmpc.backoff.", 0) == 0; }),
               c.sets.end());
  for (int f = 0; f < kFamilies; ++f) {
    if (!std::isnan(b[f])) c.sets.emplace_back(std::string("nmpc.backoff.") + kFamilyNames[f], format_number(b[f]));
  }
  return c;
}

// the base scenario loads and passes the NMPC's checks with these sets;
// else the error, in words
std::string load_problem(const Campaign& c) {
  try {
    sim::check(scenario::load_string(c.scenario_text, c.scenario, fixed_of(c)));
  } catch (const scenario::ScenarioError& e) {
    return e.what();
  }
  return "";
}

// the smallest multiple of the family's step at or above x
double round_up(double x, int f) {
  const double k = std::ceil(x / kStep[f] - 1e-9);
  return std::stod(format_number(k * kStep[f]));
}

// an iteration's figures from its records
Iteration evaluate(const std::vector<RunRecord>& records, const scenario::ConstraintsSpec& limits, double target) {
  Iteration it;
  it.runs = static_cast<int>(records.size());
  std::array<std::vector<double>, kFamilies> m;
  std::vector<double> times;
  for (const RunRecord& r : records) {
    if (r.status != "ok") continue;
    ++it.ok;
    const FamilyValues fm = family_margins(r, limits);
    bool keeps = true;
    for (int f = 0; f < kFamilies; ++f) {
      if (std::isnan(fm[f])) continue;
      m[f].push_back(fm[f]);
      keeps &= fm[f] >= 0;
    }
    it.kept += keeps;
    const double t = r.metric("tracking.time_to_20pct_s");
    if (std::isnan(t)) ++it.never_reached;
    else times.push_back(t);
  }
  it.needed = runs_needed(it.runs, target);
  it.wilson_low = it.runs > 0 ? wilson95(it.kept, it.runs).low : 0;
  it.time_to_20pct_median_s = percentile(times, 0.5);
  // the share of runs each family may lose: what the target allows,
  // divided among the families that lose any (so that their union keeps it)
  int losing = 0;
  for (int f = 0; f < kFamilies; ++f) {
    losing += !m[f].empty() && *std::min_element(m[f].begin(), m[f].end()) < 0;
  }
  const double allowed = it.runs > 0 && it.needed > 0 ? 1.0 - static_cast<double>(it.needed) / it.runs : 0;
  for (int f = 0; f < kFamilies; ++f) {
    it.worst[f] = m[f].empty() ? kNaN : *std::min_element(m[f].begin(), m[f].end());
    it.quantile[f] = percentile(m[f], allowed / std::max(losing, 1));
  }
  return it;
}

// the magnitude of each family's limit (N, N, -, N, m): tension its lower
// end (a slack cable is its usual crossing), thrust its upper end
FamilyValues limit_scale(const scenario::ConstraintsSpec& l) {
  return {std::abs(l.tension.min > 0 ? l.tension.min : l.tension.max), std::abs(l.thrust.max),
          std::abs(l.s_z_max.value), std::abs(l.sigma_max.value), std::abs(l.min_distance.value)};
}

// the back-offs after an iteration: each family whose quantile is negative
// rises by gain x its deficit and at least one step, at most max_rise x its
// limit's magnitude (a cable that went slack says little about how much
// back-off it needs)
FamilyValues next_backoff(const Iteration& it, const CalibrateOptions& o, const FamilyValues& scale) {
  FamilyValues b = it.backoff;
  for (int f = 0; f < kFamilies; ++f) {
    if (std::isnan(b[f]) || std::isnan(it.quantile[f]) || it.quantile[f] >= 0) continue;
    const double rise = std::min(o.gain * -it.quantile[f], std::max(o.max_rise * scale[f], kStep[f]));
    b[f] = round_up(b[f] + rise + kStep[f], f);
  }
  return b;
}

std::string values_text(const FamilyValues& b) {
  std::string s;
  for (int f = 0; f < kFamilies; ++f) {
    if (!std::isnan(b[f])) s += std::string(s.empty() ? "" : ", ") + kFamilyNames[f] + ": " + format_number(b[f]);
  }
  return s;
}

// the back-offs a calibration starts from: the scenario's own, else 0, for
// every family whose limit is on
FamilyValues initial_backoff(const Campaign& c, scenario::ConstraintsSpec& limits) {
  scenario::Scenario s = scenario::load_string(c.scenario_text, c.scenario, fixed_of(c));
  limits = s.limits;
  FamilyValues b;
  for (int f = 0; f < kFamilies; ++f) {
    b[f] = limit_on(s.limits, f) ? backoff_of(s.nmpc.backoff, f).value_or(0.0) : kNaN;
  }
  return b;
}

// one iteration's campaign; false when interrupted
bool run_iteration(const Campaign& c, const CalibrateOptions& opt, const std::string& folder) {
  ExecOptions e = opt.exec;
  e.out_dir = folder;
  const CampaignOutcome out = run_campaign(c, e);
  return !out.interrupted && out.missing == 0;
}

}  // namespace

FamilyValues family_margins(const RunRecord& r, const scenario::ConstraintsSpec& l) {
  FamilyValues m;
  m.fill(kNaN);
  auto g = [&](const char* k) { return r.metric(std::string("constraints.") + k); };
  if (l.tension.enabled) m[0] = std::min(g("tension_min_N") - l.tension.min, l.tension.max - g("tension_max_N"));
  if (l.thrust.enabled) m[1] = std::min(g("thrust_min_N") - l.thrust.min, l.thrust.max - g("thrust_max_N"));
  if (l.s_z_max.enabled) m[2] = l.s_z_max.value - g("s_z_max");
  if (l.sigma_max.enabled) m[3] = l.sigma_max.value - g("sigma_max_N");
  if (l.min_distance.enabled) m[4] = g("distance_min_m") - l.min_distance.value;
  // a two-UAV team has no other cable to keep a distance from (+inf extremes)
  for (double& x : m) {
    if (!std::isfinite(x)) x = std::isinf(x) && x > 0 ? kNaN : x;
  }
  return m;
}

int runs_needed(int n, double target) {
  if (n == 1) return 1;
  for (int k = 0; k <= n; ++k) {
    if (wilson95(k, n).low >= target) return k;
  }
  return -1;
}

void CalibrateOptions::validate() const {
  if (!(target > 0 && target <= 1)) throw std::invalid_argument("--target must be in (0, 1]");
  if (max_iterations < 1 || max_iterations > 100) throw std::invalid_argument("--max-iterations must be in [1, 100]");
  if (!(gain >= 1 && gain <= 10)) throw std::invalid_argument("--gain must be in [1, 10]");
  if (!(max_rise > 0 && max_rise <= 10)) throw std::invalid_argument("--max-rise must be in (0, 10]");
}

const char* end_name(CalibrationEnd e) {
  static const char* names[] = {"reached", "infeasible", "cap", "stalled", "unreachable", "interrupted", "failed_runs"};
  return names[static_cast<int>(e)];
}

Campaign scenario_campaign(const std::string& path, const std::vector<std::string>& sets) {
  Campaign c;
  c.file = path;
  c.scenario = path;
  c.scenario_text = scenario::read_scenario_file(path);
  c.seed_per_run = false;
  c.runs = 1;
  for (const auto& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--set needs key.path=value, got '" + s + "'");
    c.sets.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  c.name = scenario::load_string(c.scenario_text, c.scenario, fixed_of(c)).name;
  return c;
}

Calibration calibrate(const Campaign& base, const CalibrateOptions& opt) {
  opt.validate();
  Calibration cal;
  cal.source = base.file + " (" + std::to_string(base.runs) + (base.runs == 1 ? " run" : " runs");
  for (const auto& [key, value] : base.sets) cal.source += ", " + key + "=" + value;
  cal.source += ")";
  if (runs_needed(base.runs, opt.target) < 0) {
    cal.end = CalibrationEnd::unreachable;
    cal.why = "even " + std::to_string(base.runs) + " of " + std::to_string(base.runs) +
              " runs keeping every limit give a Wilson lower bound below the target: the campaign needs more runs";
    return cal;
  }
  scenario::ConstraintsSpec limits;
  FamilyValues b = initial_backoff(base, limits);
  // the starting back-offs must load: an error there is the scenario's
  // (a family given in nmpc.constraints too), thrown as it is
  sim::check(scenario::load_string(base.scenario_text, base.scenario, fixed_of(with_backoff(base, b))));
  for (int k = 0; k < opt.max_iterations; ++k) {
    const Campaign c = with_backoff(base, b);
    if (const std::string why = load_problem(c); !why.empty()) {
      cal.end = CalibrationEnd::infeasible;
      cal.why = "the back-offs {" + values_text(b) + "} make the problem infeasible: " + why;
      return cal;
    }
    const std::string folder = (fs::path(opt.exec.out_dir) / ("iter-" + std::to_string(k))).string();
    if (!run_iteration(c, opt, folder)) {
      cal.end = opt.exec.stop && *opt.exec.stop ? CalibrationEnd::interrupted : CalibrationEnd::failed_runs;
      cal.why = cal.end == CalibrationEnd::interrupted ? "interrupted: the same command resumes"
                                                       : "runs of " + folder + " have no record";
      return cal;
    }
    Iteration it = evaluate(read_records(folder, c.fingerprint()), limits, opt.target);
    it.backoff = b;
    it.folder = folder;
    cal.iterations.push_back(it);
    if (it.kept >= it.needed) {
      cal.end = CalibrationEnd::reached;
      cal.why = std::to_string(it.kept) + " of " + std::to_string(it.runs) + " runs keep every limit";
      return cal;
    }
    const FamilyValues next = next_backoff(it, opt, limit_scale(limits));
    if (values_text(next) == values_text(b)) {
      cal.end = CalibrationEnd::stalled;
      cal.why = std::to_string(it.runs - it.ok) + " runs did not end ok and no family's margins ask for more back-off";
      return cal;
    }
    b = next;
  }
  cal.end = CalibrationEnd::cap;
  cal.why = "the target was not reached in " + std::to_string(opt.max_iterations) + " iterations";
  return cal;
}

std::string backoff_fragment(const Calibration& cal, const CalibrateOptions& opt) {
  std::ostringstream o;
  o.precision(4);
  if (cal.iterations.empty()) return "# cablesim calibrate: no iteration ran (" + cal.why + ")\n";
  const Iteration& it = cal.iterations.back();
  o << "# nmpc.backoff calibrated by `cablesim calibrate` on " << cal.source << ", target " << opt.target
    << ": " << end_name(cal.end) << " after " << cal.iterations.size() << " iterations; ";
  if (it.runs == 1) o << (it.kept ? "the run keeps" : "the run does not keep") << " every limit";
  else o << it.kept << " of " << it.runs << " runs keep every limit (Wilson 95 % lower bound " << it.wilson_low << ")";
  o << ", time to 20 % of the initial error " << it.time_to_20pct_median_s << " s (median)\n";
  o << "nmpc:\n  backoff: {" << values_text(it.backoff) << "}\n";
  return o.str();
}

std::string calibration_csv(const Calibration& cal) {
  std::ostringstream o;
  o << "iteration";
  for (const char* f : kFamilyNames) o << ",backoff_" << f;
  o << ",runs,ok,kept,needed,wilson_low";
  for (const char* f : kFamilyNames) o << ",quantile_" << f;
  for (const char* f : kFamilyNames) o << ",worst_" << f;
  o << ",time_to_20pct_median_s,never_reached,folder\n";
  auto num = [](double v) { return std::isnan(v) ? std::string() : format_number(v); };
  for (size_t k = 0; k < cal.iterations.size(); ++k) {
    const Iteration& it = cal.iterations[k];
    o << k;
    for (double v : it.backoff) o << "," << num(v);
    o << "," << it.runs << "," << it.ok << "," << it.kept << "," << it.needed << "," << num(it.wilson_low);
    for (double v : it.quantile) o << "," << num(v);
    for (double v : it.worst) o << "," << num(v);
    o << "," << num(it.time_to_20pct_median_s) << "," << it.never_reached << "," << it.folder << "\n";
  }
  return o.str();
}

}  // namespace cablesim::campaign
