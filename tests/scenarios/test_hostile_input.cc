// input that must not escape the loader: each test is one finding of a
// hostile user's session (the names say which), refused with an error that
// names the file (or the --set argument), the line, the column and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "tests/test_util.h"

using namespace cablesim::scenario;
using cablesim::testing::error_of;

namespace {

const std::string kBase = "name: t\nduration: 1.0\nuavs: {ring: {count: 3, radius: 0.5, height: 0.1}}\n";

ScenarioError file_error(const std::string& path) {
  try {
    load_file(path);
  } catch (const ScenarioError& e) {
    return e;
  }
  ADD_FAILURE() << path << " loaded but should not";
  return ScenarioError("", 0, 0, "", "");
}

bool says(const ScenarioError& e, const std::string& what) { return std::string(e.what()).find(what) != std::string::npos; }

std::filesystem::path scratch(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / "hostile";
  std::filesystem::create_directories(d);
  return d / name;
}

}  // namespace

TEST(HostileInput, NamesAreWordsOnly) {
  for (const std::string bad : {"..", ".", "a/b", "a b", "\"a\\nb\"", "\"a\\tb\"", "\"a\\0b\"", "''"}) {
    const ScenarioError e = error_of("name: " + bad + "\nuavs: {ring: {radius: 0.5, height: 0.1}}\n");
    EXPECT_EQ(e.key, "name") << bad;
  }
  EXPECT_EQ(load_string("name: run-2.a_b\nuavs: {ring: {radius: 0.5, height: 0.1}}\n", "s.yaml").name, "run-2.a_b");
  EXPECT_EQ(error_of(kBase, {"name=.."}).key, "name");
}

TEST(HostileInput, FilesAreRegularAndSmall) {
  EXPECT_TRUE(says(file_error("/dev/zero"), "not a regular file"));
  EXPECT_TRUE(says(file_error(::testing::TempDir()), "not a regular file"));
  const ScenarioError missing = file_error(scratch("missing.yaml").string());
  EXPECT_TRUE(says(missing, "cannot open file: No such file or directory")) << missing.what();
  const auto big = scratch("big.yaml");
  std::ofstream(big) << kBase << std::string(kMaxFileBytes, '#');
  const ScenarioError e = file_error(big.string());
  EXPECT_TRUE(says(e, "larger than the limit of 1048576 bytes")) << e.what();
}

TEST(HostileInput, SetArgumentsFollowTheKeyPathGrammar) {
  // each refused, naming the argument, instead of being dropped or misread
  for (const std::string bad : {"load.mass.=abc", "load.=5", ".load=5", "load..mass=1", "uavs[0x1].mass=2",
                                "uavs[1abc].mass=2", "uavs[1.9].mass=2", "uavs[-1].mass=2", "uavs[].mass=2",
                                "uavs[0=1", "load mass=4", "=4"}) {
    const ScenarioError e = error_of(kBase, {bad});
    EXPECT_NE(e.file.find("--set " + bad), std::string::npos) << bad << ": " << e.what();
  }
  // a null or empty value would silently reset the key to its default
  for (const std::string bad : {"nmpc.weights.v=", "load=null", "load=~", "duration=~"}) {
    const ScenarioError e = error_of(kBase, {bad});
    EXPECT_TRUE(says(e, "needs a value")) << bad << ": " << e.what();
  }
  EXPECT_EQ(load_string(kBase, "s.yaml", {"load.mass=5", "uav.mass=2"}).uavs[2].mass, 2);
}

TEST(HostileInput, TheFileIsOneDocumentOfTypedValues) {
  EXPECT_TRUE(says(error_of(kBase + "---\ngarbage: 1\n"), "a second YAML document"));
  EXPECT_TRUE(says(error_of(kBase + "---\n[unclosed\n"), "YAML syntax error"));
  const ScenarioError null = error_of(kBase + "load: {mass: ~}\n");
  EXPECT_EQ(null.key, "load.mass");
  EXPECT_TRUE(says(null, "got null"));
  const ScenarioError quoted = error_of(kBase + "load: {mass: '4'}\n");
  EXPECT_EQ(quoted.key, "load.mass");
  EXPECT_TRUE(says(quoted, "got the string '4'"));
  EXPECT_EQ(error_of(kBase + "video: {enabled: 'true'}\n").key, "video.enabled");
  EXPECT_EQ(error_of(kBase + "initial_cable_directions: []\n").key, "initial_cable_directions");
  // a section left empty is a section of defaults
  EXPECT_EQ(load_string(kBase + "disturbances:\n", "s.yaml").disturbances.any(), false);
}

TEST(HostileInput, MessagesNameTheUsersKeyAndSource) {
  // a value the inner loop cannot take is refused at the UAV's key, naming the --set
  const ScenarioError yaw = error_of(kBase, {"uav.yaw_moment_coefficient=0"});
  EXPECT_EQ(yaw.key, "uav.yaw_moment_coefficient");
  EXPECT_NE(yaw.file.find("--set uav.yaw_moment_coefficient=0"), std::string::npos) << yaw.what();
  // the NMPC's rule for s_z_max, with the scenario's key path
  const ScenarioError sz = error_of(kBase + "nmpc: {constraints: {s_z_max: 0}}\n");
  EXPECT_EQ(sz.key, "nmpc.constraints.s_z_max");
  EXPECT_FALSE(says(sz, "cable_z")) << sz.what();
  // a key that only the --set made is blamed on the --set, not on line 1 of the file
  const ScenarioError unknown = error_of(kBase, {"nonexistent.key=1"});
  EXPECT_NE(unknown.file.find("--set nonexistent.key=1"), std::string::npos) << unknown.what();
  // nesting and an unclosed quote get their own words
  const ScenarioError deep = error_of(kBase + "x: " + std::string(1000, '[') + std::string(1000, ']') + "\n");
  EXPECT_TRUE(says(deep, "nested deeper than 64")) << deep.what();
  EXPECT_EQ(deep.line, 4);
  const ScenarioError quote = error_of("name: 'abc\nduration: 3\n");
  EXPECT_TRUE(says(quote, "a quote that is never closed")) << quote.what();
  EXPECT_EQ(quote.line, 1);
  EXPECT_EQ(quote.column, 7);
}
