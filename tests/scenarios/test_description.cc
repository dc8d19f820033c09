// the one description of every section: the docs' key tables are made from
// it, and what the writer writes the reader reads back.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "scenarios/docs.h"
#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim::scenario;

namespace {

const char* kBase = R"(name: t
duration: 2.0
uavs: {ring: {count: 3, radius: 0.5, height: 0.1}}
)";

}  // namespace

TEST(Description, DocsKeyTablesAreCurrent) {
  const std::string path = std::string(CABLESIM_SOURCE_DIR) + "/docs/scenario.md";
  const std::string docs = cablesim::testing::slurp(path);
  ASSERT_FALSE(docs.empty()) << path;
  std::string unknown;
  const std::string updated = update_key_tables(docs, &unknown);
  EXPECT_EQ(unknown, "");
  EXPECT_EQ(updated, docs) << "docs/scenario.md is stale: run cablesim keys --update docs/scenario.md";
  // every described section has its table there
  for (const auto& section : described_sections()) {
    EXPECT_NE(docs.find("<!-- keys " + section + " -->"), std::string::npos) << section;
    EXPECT_NE(key_table(section).find("| `"), std::string::npos) << section;
  }
}

TEST(Description, TablesFollowTheStructsDefaults) {
  // a default changed in the struct changes the table: the row shows it
  EXPECT_NE(key_table("nmpc.slack").find("| `l1` |  | 1000 |"), std::string::npos) << key_table("nmpc.slack");
  EXPECT_NE(key_table("physics").find("| `timestep` | s | 0.001 | [1e-5, 0.01] |"), std::string::npos);
  EXPECT_NE(key_table("nmpc.constraints").find("| `tension` | N | [5, 40] |"), std::string::npos);
  EXPECT_EQ(key_table("no.such.section"), "");
  std::string unknown;
  update_key_tables("<!-- keys no.such -->\n<!-- /keys -->\n", &unknown);
  EXPECT_EQ(unknown, "no.such");
}

TEST(Description, EveryShippedScenarioWritesWhatItReads) {
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(CABLESIM_SOURCE_DIR) + "/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    const Scenario s = load_file(e.path().string());
    const std::string once = to_yaml(s);
    EXPECT_EQ(to_yaml(load_string(once, "resolved.yaml")), once) << e.path();
    ++files;
  }
  EXPECT_GE(files, 27);
}

TEST(Description, ConstraintsSwitchOffAndStayOff) {
  const Scenario s = load_string(std::string(kBase) +
                                     "limits: {tension: false, s_z_max: false}\n"
                                     "nmpc: {constraints: {min_distance: false, thrust: [1, 30]}}\n",
                                 "s.yaml");
  EXPECT_FALSE(s.limits.tension.enabled);
  EXPECT_FALSE(s.limits.s_z_max.enabled);
  EXPECT_TRUE(s.limits.thrust.enabled);
  EXPECT_FALSE(s.nmpc.constraints.min_distance.enabled);
  EXPECT_DOUBLE_EQ(s.nmpc.constraints.thrust.min, 1);
  const Scenario again = load_string(to_yaml(s), "resolved.yaml");
  EXPECT_FALSE(again.limits.tension.enabled);
  EXPECT_FALSE(again.nmpc.constraints.min_distance.enabled);
  EXPECT_EQ(to_yaml(again), to_yaml(s));
}

TEST(Description, ListEntriesNeedTheirRequiredKeys) {
  using cablesim::testing::error_of;
  const std::string aero = std::string(kBase) + "disturbances: {aerodynamics: {density: 1.2, gusts: [";
  const ScenarioError e = error_of(aero + "{start: 0.5, duration: 0.5}]}}\n");
  EXPECT_EQ(e.key, "disturbances.aerodynamics.gusts[0].amplitude");
  EXPECT_NE(std::string(e.what()).find("required key is missing"), std::string::npos);
  EXPECT_EQ(error_of(aero + "{start: 5, duration: 0.5, amplitude: [1, 0, 0]}]}}\n").key,
            "disturbances.aerodynamics.gusts[0].start");
  const std::string act = std::string(kBase) + "disturbances: {actuators: {loss_of_effectiveness: [";
  EXPECT_EQ(error_of(act + "{uav: 3, rotors: [0], effectiveness: 0.5, start: 1}]}}\n").key,
            "disturbances.actuators.loss_of_effectiveness[0].uav");
  const ScenarioError twice = error_of(act + "{uav: 0, rotors: [1], effectiveness: 0.5, start: 1}, "
                                             "{uav: 0, rotors: [2, 1], effectiveness: 0.4, start: 1}]}}\n");
  EXPECT_EQ(twice.key, "disturbances.actuators.loss_of_effectiveness[1].rotors[1]");
}
