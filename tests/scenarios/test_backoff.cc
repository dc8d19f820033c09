// nmpc.backoff: the NMPC's bounds as margins from `limits:`, how they resolve,
// how they are written back, and every way a back-off is refused.
#include <gtest/gtest.h>

#include <string>

#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim::scenario;
using cablesim::testing::error_of;

namespace {

const std::string kBase = std::string(cablesim::testing::kFourUavScenario) +
                          "limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}\n";

std::string with(const std::string& extra) { return std::string(kBase) + extra; }

}  // namespace

TEST(Backoff, TightensEachFamilyFromTheLimits) {
  const Scenario s = load_string(
      with("nmpc:\n  backoff: {tension: 2, thrust: 1, s_z: 0.05, sigma: 0.5, distance: 0.03}\n"), "s.yaml");
  const ConstraintsSpec& c = s.nmpc.constraints;
  EXPECT_DOUBLE_EQ(c.tension.min, 7);
  EXPECT_DOUBLE_EQ(c.tension.max, 38);
  EXPECT_DOUBLE_EQ(c.thrust.min, 3);
  EXPECT_DOUBLE_EQ(c.thrust.max, 39);
  EXPECT_DOUBLE_EQ(c.s_z_max.value, -0.35);
  EXPECT_DOUBLE_EQ(c.sigma_max.value, -10.5);
  EXPECT_DOUBLE_EQ(c.min_distance.value, 1.03);
  // the limits themselves stay as given
  EXPECT_DOUBLE_EQ(s.limits.tension.min, 5);
}

TEST(Backoff, FollowsTheLimitsAndLeavesTheOtherFamiliesAlone) {
  const Scenario s = load_string(
      with("nmpc:\n  backoff: {thrust: 0.5}\n  constraints: {tension: [6, 30], s_z_max: -0.4}\n"), "s.yaml",
      {"limits.thrust=[1, 30]"});
  EXPECT_DOUBLE_EQ(s.nmpc.constraints.thrust.min, 1.5);
  EXPECT_DOUBLE_EQ(s.nmpc.constraints.thrust.max, 29.5);
  EXPECT_DOUBLE_EQ(s.nmpc.constraints.tension.min, 6);
  EXPECT_DOUBLE_EQ(s.nmpc.constraints.s_z_max.value, -0.4);
  EXPECT_FALSE(s.nmpc.backoff.tension.has_value());
}

TEST(Backoff, TheWrittenScenarioLoadsToTheSameBounds) {
  const Scenario s = load_string(with("nmpc:\n  backoff: {tension: 2, distance: 0.03}\n"), "s.yaml");
  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("backoff"), std::string::npos) << yaml;
  const Scenario again = load_string(yaml, "again.yaml");
  EXPECT_EQ(to_yaml(again), yaml);
  EXPECT_DOUBLE_EQ(again.nmpc.constraints.tension.min, 7);
  EXPECT_DOUBLE_EQ(again.nmpc.constraints.min_distance.value, 1.03);
  EXPECT_DOUBLE_EQ(*again.nmpc.backoff.tension, 2);
}

TEST(Backoff, ABoundGivenTwiceIsRefusedAtTheConstraint) {
  const ScenarioError e = error_of(with("nmpc:\n  backoff: {tension: 2}\n  constraints: {tension: [7, 40]}\n"));
  EXPECT_EQ(e.key, "nmpc.constraints.tension");
  EXPECT_EQ(e.line, 14);
  EXPECT_NE(std::string(e.what()).find("nmpc.backoff"), std::string::npos) << e.what();
  // switching the family off is giving it too
  EXPECT_EQ(error_of(with("nmpc:\n  backoff: {s_z: 0.1}\n  constraints: {s_z_max: false}\n")).key,
            "nmpc.constraints.s_z_max");
}

TEST(Backoff, ABackoffThatEmptiesItsRangeIsRefusedAtItsKey) {
  const ScenarioError t = error_of(with("nmpc:\n  backoff: {tension: 17.5}\n"));
  EXPECT_EQ(t.key, "nmpc.backoff.tension");
  EXPECT_EQ(t.line, 13);
  EXPECT_NE(std::string(t.what()).find("empties"), std::string::npos) << t.what();
  EXPECT_EQ(error_of(with("nmpc:\n  backoff: {thrust: 19}\n")).key, "nmpc.backoff.thrust");
  EXPECT_EQ(error_of(with("nmpc:\n  backoff: {s_z: 0.7}\n")).key, "nmpc.backoff.s_z");
  // just inside the range loads
  EXPECT_NO_THROW(load_string(with("nmpc:\n  backoff: {tension: 17.4, thrust: 18.9, s_z: 0.69}\n"), "s.yaml"));
  // from the command line: the error names the override
  const ScenarioError o = error_of(kBase, {"nmpc.backoff.thrust=20"});
  EXPECT_EQ(o.key, "nmpc.backoff.thrust");
  EXPECT_NE(o.file.find("--set"), std::string::npos) << o.file;
}

TEST(Backoff, ABackoffFromALimitThatIsOffOrOutOfRangeIsRefused) {
  const ScenarioError off = error_of(with("nmpc:\n  backoff: {distance: 0.1}\n"), {"limits.min_distance=false"});
  EXPECT_EQ(off.key, "nmpc.backoff.distance");
  EXPECT_NE(std::string(off.what()).find("off"), std::string::npos) << off.what();
  EXPECT_EQ(error_of(with("nmpc:\n  backoff: {sigma: -1}\n")).key, "nmpc.backoff.sigma");
  EXPECT_EQ(error_of(with("nmpc:\n  backoff: {s_z: 1}\n")).key, "nmpc.backoff.s_z");
  EXPECT_EQ(error_of(with("nmpc:\n  backoff: {tensoin: 1}\n")).key, "nmpc.backoff.tensoin");
}
