// derivative-free search for the minimum of a black-box function over a box:
// an NLopt global algorithm, then an NLopt local algorithm started at the
// global phase's best point. the function is pluggable (a simulation, or a
// plain formula in tests); every distinct point counts against the budget.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace cablesim::campaign {

struct SearchOptions {
  int budget = 40;                      // evaluations at distinct points, both phases together
  std::string global = "GN_DIRECT_L";   // GN_DIRECT, GN_DIRECT_L, GN_DIRECT_L_RAND, GN_CRS2_LM, GN_ISRES, GN_ESCH
  std::string local = "LN_SBPLX";       // LN_SBPLX, LN_NELDERMEAD, LN_BOBYQA, LN_COBYLA, LN_NEWUOA_BOUND
  double global_share = 0.7;            // (0, 1]: share of the budget for the global phase
  double local_step = 0.1;              // initial local step, fraction of each range
  double local_xtol = 1e-4;             // the local phase ends when its steps fall below this fraction of the ranges
  std::optional<double> stop_below;     // end the search at the first value below this
  unsigned seed = 1;                    // seeds NLopt's stochastic algorithms
  void validate() const;                // throws std::invalid_argument
};

// the value to minimise at a point x (one entry per dimension, in the box);
// must be finite; may throw (the search ends and rethrows)
using Objective = std::function<double(const std::vector<double>& x)>;

struct Evaluation {
  std::vector<double> x;
  double value = 0;
  bool local = false;                   // evaluated by the local phase
};

struct SearchResult {
  std::vector<Evaluation> history;      // every distinct point, in evaluation order
  int best = -1;                        // index of the lowest value in history (first of equals)
  int global_evaluations = 0, local_evaluations = 0;
  std::string global_result, local_result;  // NLopt's reason for ending each phase ("" = phase not run)
  bool stopped = false;                 // ended by the caller's stop flag

  int evaluations() const { return static_cast<int>(history.size()); }
  double value() const { return best < 0 ? std::numeric_limits<double>::quiet_NaN() : history[best].value; }
};

// minimise f over [lo, hi] (lo < hi in every dimension); stop is polled
// before each evaluation. throws std::invalid_argument for bad options.
SearchResult minimise(const std::vector<double>& lo, const std::vector<double>& hi, const Objective& f,
                      const SearchOptions& opt, const std::atomic<bool>* stop = nullptr);

// n points drawn uniformly in the box (a pure function of seed and point
// index), for comparison with minimise at the same number of evaluations
SearchResult random_search(const std::vector<double>& lo, const std::vector<double>& hi, const Objective& f,
                           int n, unsigned seed, const std::atomic<bool>* stop = nullptr);

}  // namespace cablesim::campaign
