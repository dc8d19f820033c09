// cablesim calibrate CAMPAIGN_OR_SCENARIO (docs/calibrate.md).
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/commands.h"
#include "campaign/calibrate.h"
#include "sim/json.h"

namespace cablesim::app {

namespace {

namespace fs = std::filesystem;
using namespace cablesim::campaign;


// a number from an option's text; false (and a message) if it is not one
bool number_of(const std::optional<std::string>& text, const char* name, double& out) {
  if (!text) return true;
  size_t used = 0;
  try {
    out = std::stod(*text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text->size() || !std::isfinite(out)) {
    std::fprintf(stderr, "cablesim: %s needs a number, got '%s'\n", name, text->c_str());
    return false;
  }
  return true;
}

// a campaign file has a top-level `scenario` key; a scenario file has none
bool is_campaign_file(const std::string& path) {
  const YAML::Node root = YAML::Load(scenario::read_scenario_file(path));
  return root.IsMap() && root["scenario"].IsDefined();
}

void print_iteration(const Iteration& it, int k) {
  std::string b, q;
  for (int f = 0; f < kFamilies; ++f) {
    if (std::isnan(it.backoff[f])) continue;
    b += std::string(b.empty() ? "" : " ") + kFamilyNames[f] + "=" + format_number(it.backoff[f]);
    q += std::string(q.empty() ? "" : " ") + kFamilyNames[f] + "=" + format_number(it.quantile[f]);
  }
  std::fprintf(stderr, "iteration %d: back-offs %s\n  %d of %d runs keep every limit (%d needed, Wilson low %.3f); "
               "margin quantiles %s; time to 20 %%: %.3g s\n",
               k, b.c_str(), it.kept, it.runs, it.needed, it.wilson_low, q.c_str(), it.time_to_20pct_median_s);
}

}  // namespace

int cmd_calibrate(const std::vector<std::string>& args_in) {
  std::vector<std::string> args = args_in;
  std::optional<std::string> target, jobs, cap, gain, rise;
  if (!take_value(args, "--target", target) || !take_value(args, "--jobs", jobs) ||
      !take_value(args, "--max-iterations", cap) || !take_value(args, "--gain", gain) ||
      !take_value(args, "--max-rise", rise)) {
    return 2;
  }
  CommonArgs a;
  if (!parse_common(args, {}, a)) return 2;
  CalibrateOptions o;
  double jobs_n = 0, cap_n = o.max_iterations;
  if (!number_of(target, "--target", o.target) || !number_of(jobs, "--jobs", jobs_n) ||
      !number_of(cap, "--max-iterations", cap_n) || !number_of(gain, "--gain", o.gain) ||
      !number_of(rise, "--max-rise", o.max_rise)) {
    return 2;
  }
  o.exec.jobs = static_cast<int>(jobs_n);
  o.max_iterations = static_cast<int>(cap_n);
  try {
    o.validate();
    if (jobs_n < 0 || jobs_n != std::floor(jobs_n)) throw std::invalid_argument("--jobs must be a whole number >= 1");
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "cablesim: %s\n", e.what());
    return 2;
  }
  const Campaign c = is_campaign_file(a.file) ? load_campaign(a.file, a.sets) : scenario_campaign(a.file, a.sets);
  o.exec.out_dir = a.out.empty() ? "out/" + c.name + "-calibrate" : a.out;
  o.exec.exe = self_executable();
  o.exec.stop = stop_on_signals();
  const Calibration cal = calibrate(c, o);
  for (size_t k = 0; k < cal.iterations.size(); ++k) print_iteration(cal.iterations[k], static_cast<int>(k));
  fs::create_directories(o.exec.out_dir);
  sim::write_file_atomic((fs::path(o.exec.out_dir) / "calibration.csv").string(), calibration_csv(cal));
  sim::write_file_atomic((fs::path(o.exec.out_dir) / "backoff.yaml").string(), backoff_fragment(cal, o));
  std::fprintf(stderr, "calibration %s: %s (%s); back-offs in %s/backoff.yaml, every iteration in %s/calibration.csv\n",
               c.name.c_str(), end_name(cal.end), cal.why.c_str(), o.exec.out_dir.c_str(), o.exec.out_dir.c_str());
  if (cal.end == CalibrationEnd::interrupted) return 130;
  return cal.end == CalibrationEnd::reached ? 0 : 1;
}

}  // namespace cablesim::app
