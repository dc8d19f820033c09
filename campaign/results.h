// the results of a campaign: one record file per finished run (written
// atomically as the run ends), and the tables rebuilt from them, sorted by
// run index so they never depend on completion order:
//   OUT/results/run-NNNNNN.json   one run: its values and summary metrics
//   OUT/results.csv               one row per run
//   OUT/campaign.json             the aggregate
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "campaign/spec.h"

namespace cablesim::campaign {

struct RunRecord {
  int run = -1;
  unsigned seed = 0;                  // its scenario seed
  std::string fingerprint;            // of its campaign
  std::string status;                 // ok, crashed, diverged or error (interrupted runs are never recorded)
  std::string reason;
  std::vector<std::pair<std::string, std::string>> parameters;  // key path, YAML value text, in campaign order
  std::map<std::string, double> metrics;  // number and boolean summary fields by dotted path (NaN = null)

  double metric(const std::string& name) const;  // NaN when absent
};

// the record file's text, and back (throws std::runtime_error naming `name`)
std::string record_json(const RunRecord& r);
RunRecord parse_record(const std::string& text, const std::string& name);

std::string record_path(const std::string& out_dir, int run);
// every record in OUT/results, sorted by run; throws if one is malformed or
// belongs to another campaign (fingerprint differs from `fingerprint`)
std::vector<RunRecord> read_records(const std::string& out_dir, const std::string& fingerprint);
void write_record(const std::string& out_dir, const RunRecord& r);

// summary fields that measure the machine, not the simulation (wall_time,
// real_time_factor, nmpc.time_ms.*, controller.step_cpu_ms.*, timing.cpu_ms.*, memory.*): in the CSV, and in
// campaign.json's "timing" section only (memory.*: the CSV only), so the
// rest is a pure function of the campaign
bool is_machine_metric(const std::string& name);

// Wilson score interval of k successes in n trials at 95 %
struct Interval {
  double low, high;
};
Interval wilson95(int k, int n);
// linear interpolation between order statistics, p in [0, 1]; NaN if empty
double percentile(std::vector<double> v, double p);

std::string results_csv(const std::vector<RunRecord>& records);
std::string campaign_json(const Campaign& c, const std::vector<RunRecord>& records);
// rebuild OUT/results.csv and OUT/campaign.json from OUT/results
void write_tables(const Campaign& c, const std::string& out_dir);

// copy the records of every shard folder into out_dir (which may be one of
// them) and rebuild its tables; throws if a shard belongs to another campaign
// or two shards disagree about a run. returns the number of runs now present.
int merge_shards(const Campaign& c, const std::vector<std::string>& shard_dirs, const std::string& out_dir);

}  // namespace cablesim::campaign
