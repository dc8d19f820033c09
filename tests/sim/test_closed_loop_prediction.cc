// the model-against-MuJoCo comparison in closed loop: the paper's manoeuvre
// without back-offs (the NMPC's bounds are the limits), per constraint
// family the truth's worst margin, the plans' own worst margins at and
// between their nodes, and how much the plan in effect overestimated the
// truth's margin of the same instant. integration test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/physics.h"
#include "sim/run_loop.h"
#include "tests/sim/prediction_probe.h"

using namespace cablesim;

namespace {

// paper_4uav for its manoeuvre (the first 3 s), no back-off, no tension
// rate bound (docs/prediction.md), and sets
std::vector<std::string> no_backoff(std::vector<std::string> sets) {
  for (const char* f : {"tension", "thrust", "s_z", "sigma", "distance"})
    sets.push_back(std::string("nmpc.backoff.") + f + "=0");
  sets.push_back("nmpc.constraints.tension_rate_max=false");
  sets.insert(sets.begin(), "video.enabled=false");
  sets.insert(sets.begin(), "duration=3");
  return sets;
}

void run(const std::vector<std::string>& sets, test::PredictionProbe& probe) {
  const auto s = scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml", no_backoff(sets));
  sim::Physics phys(s);
  sim::RunLoop loop(s, phys);
  loop.add(probe);
  // a folder of this process's own: tests run in parallel
  const auto dir = std::filesystem::temp_directory_path() / ("cablesim_test_prediction_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  loop.start(dir);
  while (loop.step(nullptr)) {
  }
  sim::RunSummary r;
  loop.report(r);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(r.status, sim::RunStatus::ok) << r.reason;
}

// per family: the truth's worst margin after the start (from 0.1 s) and its
// time, and what the plans predicted for that instant: the plan in effect,
// the plans made 0.1 and 0.2 s before it
void print(const char* what, test::PredictionProbe& p) {
  std::printf("%s\n  %-9s %-17s %-9s %-9s %-9s\n", what, "family", "truth (at s)", "now", "0.1 s", "0.2 s");
  for (int f = 0; f < test::kFamilies; ++f) {
    const test::Worst w = p.truth_worst(f, 0.1);
    size_t j = 0;
    while (p.t[j] < w.t) ++j;
    std::printf("  %-9s %+8.4f (%5.3f)  %+8.4f  %+8.4f  %+8.4f\n", test::family_name(f), w.margin, w.t,
                p.predicted[j][f], p.predicted_at(w.t - 0.1, w.t)[f], p.predicted_at(w.t - 0.2, w.t)[f]);
  }
  std::printf("  interpolated thrust vector off the model's by up to %.4f N (at %.3f s)\n", -p.interpolation_force.margin,
              p.interpolation_force.t);
}

}  // namespace

TEST(ClosedLoopPrediction, PaperManoeuvreWithoutBackoffs) {
  test::PredictionProbe probe;
  run({}, probe);
  print("paper_4uav, no back-off", probe);
  // the plans' own prediction of the present is the truth for the state
  // families (node 0 is the measurement): the probe pairs plans and instants
  // right
  for (int f : {test::kSz, test::kDistance}) {
    const test::Worst w = probe.truth_worst(f, 0.1);
    size_t j = 0;
    while (probe.t[j] < w.t) ++j;
    EXPECT_NEAR(probe.predicted[j][f], w.margin, 2e-3) << test::family_name(f);
  }
}

// nmpc.reference_input: interval makes the references the inner loops fly
// between the nodes follow the model's motion over the control period: the
// thrust vector off the model's by less than half as much as with each
// node's own input (whose next tension blends into the interval)
TEST(ClosedLoopPrediction, IntervalInputReferencesFollowTheModel) {
  test::PredictionProbe node, interval;
  run({"duration=1.5"}, node);
  run({"duration=1.5", "nmpc.reference_input=interval"}, interval);
  print("node", node);
  print("interval", interval);
  EXPECT_GT(-node.interpolation_force.margin, 1.0);
  EXPECT_LT(-interval.interpolation_force.margin, 0.5 * -node.interpolation_force.margin);
}
