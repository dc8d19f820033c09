// the run folder under failure: a write that fails ends the run (io_error)
// with whole rows only, a rerun that fails leaves nothing of the older run
// beside its own files, and a symlink planted in the folder is not followed.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scenarios/scenario.h"
#include "sim/json.h"
#include "sim/runner.h"
#include "tests/test_util.h"

using namespace cablesim;
namespace fs = std::filesystem;

namespace {

using cablesim::testing::slurp;

scenario::Scenario paper(const std::vector<std::string>& sets) {
  return scenario::load_file(std::string(CABLESIM_SOURCE_DIR) + "/scenarios/paper_4uav.yaml", sets);
}

fs::path fresh(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  return dir;
}

// f in a child whose files may grow to at most limit bytes (SIGXFSZ
// ignored: a write past it fails with EFBIG); the child's exit status
template <class F>
int with_file_size_limit(rlim_t limit, F f) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit lim{limit, limit};
    setrlimit(RLIMIT_FSIZE, &lim);
    _exit(f());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// every line of a CSV file complete: it ends in a newline and every row has
// the header's columns
void expect_whole_rows(const fs::path& p) {
  const std::string text = slurp(p);
  ASSERT_FALSE(text.empty()) << p;
  EXPECT_EQ(text.back(), '\n') << p;
  std::istringstream lines(text);
  std::string header, line;
  std::getline(lines, header);
  const long commas = std::count(header.begin(), header.end(), ',');
  while (std::getline(lines, line)) ASSERT_EQ(std::count(line.begin(), line.end(), ','), commas) << p;
}

}  // namespace

TEST(RunOutput, AFailedWriteEndsTheRunWithIoErrorAndWholeRows) {
  const auto s = paper({"duration=2"});
  const fs::path dir = fresh("cablesim_test_io_error");
  const int rc = with_file_size_limit(100 * 1024, [&] {
    try {
      sim::RunOptions o;
      o.out_dir = dir.string();
      return static_cast<int>(sim::run_scenario(s, o).status);
    } catch (const std::exception&) {
      return 100;
    }
  });
  EXPECT_EQ(rc, static_cast<int>(sim::RunStatus::io_error));
  const std::string summary = slurp(dir / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"io_error\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("File too large"), std::string::npos) << summary;
  for (const char* f : {"log.csv", "qpos.csv", "nmpc.csv", "prediction.csv"}) expect_whole_rows(dir / f);
}

TEST(RunOutput, WriteFileAtomicSaysWhyAndLeavesNoTemporary) {
  const fs::path dir = fresh("cablesim_test_atomic");
  fs::create_directories(dir);
  const std::string file = (dir / "big.txt").string();
  const int rc = with_file_size_limit(1024, [&] {
    try {
      sim::write_file_atomic(file, std::string(4096, 'x'));
      return 0;
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).find("big.txt.tmp: File too large") != std::string::npos ? 1 : 2;
    }
  });
  EXPECT_EQ(rc, 1);
  EXPECT_FALSE(fs::exists(file + ".tmp"));
  EXPECT_FALSE(fs::exists(file));
}

TEST(RunOutput, ARerunThatFailsLeavesNoFileOfTheOlderRun) {
  const fs::path dir = fresh("cablesim_test_rerun");
  sim::RunOptions o;
  o.out_dir = dir.string();
  ASSERT_EQ(sim::run_scenario(paper({"duration=0.05"}), o).status, sim::RunStatus::ok);
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  // moments MuJoCo's compiler refuses (the loader would too: set past it)
  auto bad = paper({"duration=0.05"});
  bad.load.inertia = {0.001, 0.001, 1.0};
  EXPECT_THROW(sim::run_scenario(bad, o), std::runtime_error);
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"scenario.yaml"});
  EXPECT_NE(slurp(dir / "scenario.yaml").find("0.001"), std::string::npos);
  // and no temporary folder stays beside it
  for (const auto& e : fs::directory_iterator(dir.parent_path())) {
    EXPECT_EQ(e.path().filename().string().rfind(".cablesim_test_rerun.partial-", 0), std::string::npos);
  }
}

TEST(RunOutput, ASymlinkPlantedInTheFolderIsNotFollowed) {
  const fs::path dir = fresh("cablesim_test_symlink"), target = fresh("cablesim_test_symlink_target");
  fs::create_directories(dir);
  std::ofstream(target) << "keep\n";
  fs::create_symlink(target, dir / "log.csv");
  fs::create_symlink(target, dir / "summary.json");
  sim::RunOptions o;
  o.out_dir = dir.string();
  ASSERT_EQ(sim::run_scenario(paper({"duration=0.05"}), o).status, sim::RunStatus::ok);
  EXPECT_EQ(slurp(target), "keep\n");
  EXPECT_FALSE(fs::is_symlink(dir / "log.csv"));
  EXPECT_FALSE(fs::is_symlink(dir / "summary.json"));
  EXPECT_NE(slurp(dir / "log.csv").find("t,"), std::string::npos);
}
