// cablesim calibrate: the back-offs (nmpc.backoff, docs/scenario.md) with
// which the simulated truth keeps every limit in a target share of a
// campaign's runs (docs/calibrate.md). an iteration runs the campaign with the
// current back-offs through the campaign machinery (workers, resume), reads
// each family's worst truth margin per run and raises each family's back-off
// by what its quantile lacks; it stops when the target holds, when a back-off
// would empty the range of the bound it plans (infeasible), or at an
// iteration cap.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "campaign/executor.h"
#include "campaign/spec.h"

namespace cablesim::campaign {

// the constraint families of nmpc.backoff, in its order
inline constexpr int kFamilies = 5;
extern const char* const kFamilyNames[kFamilies];  // tension, thrust, s_z, sigma, distance
using FamilyValues = std::array<double, kFamilies>;

// a run's worst truth margin of each family, in the back-off's unit (N, N,
// -, N, m; negative: the limit was crossed by that much): tension and thrust
// the nearer end of their range, s_z and sigma below their maximum, the
// distance above its minimum. NaN for a family whose limit is off or whose
// extreme the record lacks.
FamilyValues family_margins(const RunRecord& r, const scenario::ConstraintsSpec& limits);

// the fewest of n runs that must keep every limit for the Wilson 95 % lower
// bound to reach target; -1 if even n of n do not (n = 1: one deterministic
// run, which must keep them)
int runs_needed(int n, double target);

struct CalibrateOptions {
  double target = 0.95;     // share of runs keeping every limit, in (0, 1]
  int max_iterations = 12;  // campaigns run at most
  double gain = 1.25;       // a back-off rises by gain x its family's deficit + one step,
  double max_rise = 0.25;   // and at most this share of its limit's magnitude per iteration
  ExecOptions exec;         // exec.out_dir: the calibration's folder (OUT/iter-K per iteration)
  void validate() const;    // throws std::invalid_argument
};

struct Iteration {
  FamilyValues backoff{};      // the back-offs it ran with (NaN: family not calibrated, its limit off)
  std::string folder;          // its campaign folder
  int runs = 0, ok = 0, kept = 0, needed = 0;  // runs recorded, ending ok, ok and keeping every limit
  double wilson_low = 0;       // of kept in runs
  FamilyValues quantile{};     // each family's margin quantile the next step acts on
  FamilyValues worst{};        // each family's worst margin over the runs
  double time_to_20pct_median_s = 0;  // s, over the ok runs that reached it (NaN: none did)
  int never_reached = 0;       // ok runs that never reached 20 % of the initial error
};

// reached: the target holds; infeasible: the next back-offs empty a bound's
// range; cap: --max-iterations ran out; stalled: the target fails but no
// family's margins ask for more (runs that do not end ok); unreachable: too
// few runs for the target; interrupted; failed_runs: runs without a record
enum class CalibrationEnd { reached, infeasible, cap, stalled, unreachable, interrupted, failed_runs };
const char* end_name(CalibrationEnd e);

struct Calibration {
  std::vector<Iteration> iterations;
  CalibrationEnd end = CalibrationEnd::cap;
  std::string why;             // what ended it, in words
  std::string source;          // what was calibrated (file, runs)
};

// a campaign of one run of a scenario file (its own seed), with scenario
// overrides as fixed sets
Campaign scenario_campaign(const std::string& path, const std::vector<std::string>& sets);

Calibration calibrate(const Campaign& c, const CalibrateOptions& opt);

// the back-offs of the last iteration as a scenario fragment with a comment of
// what they were calibrated on; the table of every iteration as CSV
std::string backoff_fragment(const Calibration& cal, const CalibrateOptions& opt);
std::string calibration_csv(const Calibration& cal);

}  // namespace cablesim::campaign
