// falsification: search the campaign's uniform parameters (within their
// bounds) for the run with the smallest robustness margin, then sample as
// many runs uniformly at random for comparison. every simulation keeps the
// base scenario's seed, so the margin is a deterministic function of the
// parameters. writes into OUT:
//   falsify.json            both worst cases, their margins, simulation counts
//   worst_case.yaml         the search's worst run as a standalone scenario
//   random_worst_case.yaml  the random sample's worst run
//   search.csv, search/     every search simulation (with its margin)
//   random/                 the random sample as a campaign (results.csv, campaign.json)
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "campaign/results.h"
#include "campaign/search.h"
#include "campaign/spec.h"

namespace cablesim::campaign {

struct FalsifyOptions {
  std::string out_dir;
  std::string exe;                          // the cablesim binary the workers run
  int jobs = 0;                             // workers of the random sample; 0 = one per core
  const std::atomic<bool>* stop = nullptr;  // set asynchronously to interrupt
  // after each simulation: "search" or "random", its record and margin
  std::function<void(const std::string& phase, const RunRecord& r, double margin)> on_run;
};

struct FalsifyReport {
  SearchResult search;                      // x = the parameters' drawn numbers, in campaign order
  std::vector<RunRecord> search_runs;       // the simulation of each search evaluation, same order
  std::vector<RunRecord> random_runs;       // the random sample, by run index
  std::vector<double> random_margins;
  int random_worst = -1;                    // index into random_runs (-1: none)
  bool interrupted = false;
};

// the margin of a run under m; a run that did not end ok scores
// min(margin, m.failure). throws std::runtime_error if a run that ended ok
// lacks the metric, or a run's scenario did not load.
double run_margin(const MarginSpec& m, const RunRecord& r);

// search, then random sampling with as many simulations as the search used;
// throws scenario::ScenarioError if a parameter is not uniform with lo < hi
FalsifyReport falsify(const Campaign& c, const FalsifyOptions& opt);

}  // namespace cablesim::campaign
