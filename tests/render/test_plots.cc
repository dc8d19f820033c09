// the paper's figures from run folders with the documented columns (plots.py via plot_runs).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "render/plots.h"

namespace cablesim::render {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kRunFigures = {
    "path_3d.png",    "load_states.png",  "reference_tracking.png", "tension_thrust.png",
    "interference.png", "distances.png",  "uav_attitude.png",       "uav_body_rates.png"};

struct Column {
  std::string name;
  std::vector<double> v;
};

// a synthetic run of n UAVs in the format of the simulation runner: the load flies from
// the origin towards (10, 3, 5) while turning 90 deg about z, the UAVs ride 4 m above
// its corners; with_closed_loop adds the NMPC columns and files
void write_run(const fs::path& dir, int n, bool with_closed_loop, int solves = 50) {
  fs::create_directories(dir);
  const double pi = 3.14159265358979323846, T = 10.0;
  const int rows = 1001;
  std::deque<Column> cols;  // references to columns stay valid while more are added
  auto col = [&](const std::string& name) -> std::vector<double>& {
    cols.push_back({name, std::vector<double>(rows)});
    return cols.back().v;
  };
  auto& t = col("t");
  for (int k = 0; k < rows; ++k) t[k] = T * k / (rows - 1);
  // smooth 0 -> 1 progress and its rate
  auto s = [&](double x) { return x < 5 ? 0.5 - 0.5 * std::cos(pi * x / 5) : 1.0; };
  auto ds = [&](double x) { return x < 5 ? 0.5 * pi / 5 * std::sin(pi * x / 5) : 0.0; };
  const double goal[3] = {10, 3, 5};
  auto body = [&](const std::string& b, double ox, double oy, double oz) {
    auto *px = &col(b + "_px"), *py = &col(b + "_py"), *pz = &col(b + "_pz");
    auto *qw = &col(b + "_qw"), *qx = &col(b + "_qx"), *qy = &col(b + "_qy"), *qz = &col(b + "_qz");
    auto *vx = &col(b + "_vx"), *vy = &col(b + "_vy"), *vz = &col(b + "_vz");
    auto *wx = &col(b + "_wx"), *wy = &col(b + "_wy"), *wz = &col(b + "_wz");
    for (int k = 0; k < rows; ++k) {
      const double yaw = 0.5 * pi * s(t[k]), c = std::cos(yaw), sn = std::sin(yaw);
      (*px)[k] = goal[0] * s(t[k]) + c * ox - sn * oy;
      (*py)[k] = goal[1] * s(t[k]) + sn * ox + c * oy;
      (*pz)[k] = goal[2] * s(t[k]) + oz;
      (*qw)[k] = std::cos(yaw / 2);
      (*qx)[k] = 0.02 * std::sin(3 * t[k]);
      (*qy)[k] = 0.02 * std::cos(2 * t[k]);
      (*qz)[k] = std::sin(yaw / 2);
      (*vx)[k] = goal[0] * ds(t[k]);
      (*vy)[k] = goal[1] * ds(t[k]);
      (*vz)[k] = goal[2] * ds(t[k]);
      (*wx)[k] = 0.06 * std::cos(3 * t[k]);
      (*wy)[k] = -0.04 * std::sin(2 * t[k]);
      (*wz)[k] = 0.5 * pi * ds(t[k]);
    }
  };
  body("load", 0, 0, 0);
  std::vector<double> ax(n), ay(n);
  for (int i = 0; i < n; ++i) {
    ax[i] = std::cos(pi / 4 + 2 * pi * i / n);
    ay[i] = std::sin(pi / 4 + 2 * pi * i / n);
    body("uav" + std::to_string(i), ax[i], ay[i], 4.0);
  }
  for (int i = 0; i < n; ++i) {
    const std::string c = "cable" + std::to_string(i);
    auto& len = col(c + "_length");
    auto& ten = col(c + "_tension");
    for (int k = 0; k < rows; ++k) {
      len[k] = 4.0;
      ten[k] = 9.8 + 4 * std::sin(t[k] + i);
    }
  }
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 4; ++r) {
      auto& f = col("uav" + std::to_string(i) + "_rotor" + std::to_string(r));
      for (int k = 0; k < rows; ++k) f[k] = 5.0 + std::sin(t[k] + r);
    }
  if (with_closed_loop) {
    const double ref[7] = {10, 3, 5, 0.27, -0.27, 0.65, 0.65};
    const char* rn[7] = {"ref_px", "ref_py", "ref_pz", "ref_qw", "ref_qx", "ref_qy", "ref_qz"};
    for (int j = 0; j < 7; ++j) col(rn[j]).assign(rows, ref[j]);
    for (int i = 0; i < n; ++i) {
      const std::string u = std::to_string(i);
      auto& f = col("uav" + u + "_thrust");
      auto& sz = col("cable" + u + "_sz");
      auto& sg = col("cable" + u + "_sigma");
      for (int k = 0; k < rows; ++k) {
        f[k] = 20 + 3 * std::sin(t[k] + i);
        sz[k] = -0.9 + 0.05 * std::sin(t[k]);
        sg[k] = -15 + 2 * std::cos(t[k] + i);
      }
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j) col("dist_" + std::to_string(i) + "_" + std::to_string(j)).assign(rows, 1.2 + 0.1 * (i + j));
    for (const char* c : {"dist_min", "pos_err", "att_err_deg", "margin_min"}) col(c).assign(rows, 1.0);
  }
  std::ofstream log(dir / "log.csv");
  for (std::size_t c = 0; c < cols.size(); ++c) log << (c ? "," : "") << cols[c].name;
  log << "\n";
  char buf[32];
  for (int k = 0; k < rows; ++k) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      std::snprintf(buf, sizeof(buf), "%s%.9g", c ? "," : "", cols[c].v[k]);
      log << buf;
    }
    log << "\n";
  }

  std::ofstream sc(dir / "scenario.yaml");
  sc << "name: synthetic\nduration: " << T << "\nload:\n  mass: 4\n"
     << "  shape: {type: box, size: [1.414, 1.414, 0.2]}\n  com_offset: [0, 0, 0]\nuavs:\n";
  for (int i = 0; i < n; ++i)
    sc << "  - {attach: [" << ax[i] << ", " << ay[i] << ", 0], cable_length: 4}\n";
  sc << "nmpc:\n  constraints: {tension: [5, 40], thrust: [0, 48], s_z_max: -0.3, sigma_max: -10, "
        "min_distance: 1.0, cable_jerk_max: false}\n";
  if (with_closed_loop) {
    std::ofstream nm(dir / "nmpc.csv");
    nm << "t,apply_t,status,fallback,sqp_iterations,qp_iterations,kkt_residual,max_violation,cost,"
          "prepare_ms,feedback_ms,qp_ms\n";
    for (int k = 0; k < solves; ++k)
      nm << 0.1 * k << "," << 0.1 * k << ",0,0,1,8,1e-6,0,10," << 0.5 * n + 0.01 * (k % 7) << ","
         << 1.5 * n * n / 4.0 + 0.02 * (k % 5) << "," << n << "\n";
  }
}

bool written(const fs::path& p) { return fs::exists(p) && fs::file_size(p) > 1000; }

TEST(Plots, EveryFigureOfThePaperScenarioIsWritten) {
  const fs::path dir = fs::path(testing::TempDir()) / "plots_paper";
  fs::remove_all(dir);
  write_run(dir, 4, true);
  ASSERT_EQ(plot_runs({dir.string()}), 0);
  for (const auto& f : kRunFigures) EXPECT_TRUE(written(dir / "plots" / f)) << f;
}

TEST(Plots, OpenLoopRunSkipsTheClosedLoopFigures) {
  const fs::path dir = fs::path(testing::TempDir()) / "plots_open_loop";
  fs::remove_all(dir);
  write_run(dir, 3, false);
  ASSERT_EQ(plot_runs({dir.string()}), 0);
  for (const char* f : {"path_3d.png", "load_states.png", "tension_thrust.png", "uav_attitude.png",
                        "uav_body_rates.png"})
    EXPECT_TRUE(written(dir / "plots" / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "plots" / "interference.png"));
  EXPECT_FALSE(fs::exists(dir / "plots" / "distances.png"));
  EXPECT_FALSE(fs::exists(dir / "plots" / "reference_tracking.png"));
}

TEST(Plots, SetOfRunsGetsTheSolveTimeBoxPlot) {
  const fs::path set = fs::path(testing::TempDir()) / "plots_set";
  fs::remove_all(set);
  for (int n : {2, 5}) write_run(set / ("n" + std::to_string(n)), n, true, 30);
  ASSERT_EQ(plot_runs({set.string()}), 0);
  EXPECT_TRUE(written(set / "plots" / "solve_time_vs_uavs.png"));
  for (int n : {2, 5})
    EXPECT_TRUE(written(set / ("n" + std::to_string(n)) / "plots" / "path_3d.png")) << n;
  // the same box plot from a list of runs
  const fs::path out = set / "box.png";
  ASSERT_EQ(plot_runs({(set / "n2").string(), (set / "n5").string()}, out.string()), 0);
  EXPECT_TRUE(written(out));
}

// the timing box plots from bench_nmpc --csv; a CSV without the columns fails
TEST(Plots, BenchTimingsGetTheBoxPlots) {
  const fs::path dir = fs::path(testing::TempDir()) / "plots_bench";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream csv(dir / "bench.csv");
    csv << "uavs,nodes,rate_hz,step_ms,prepare_ms,feedback_ms,iterations,restarted\n";
    for (int n : {2, 4, 10})
      for (int k = 0; k < 50; ++k)
        csv << n << ",20,100," << 0.2 * n * n + 0.01 * k << "," << 0.2 * n * n << ","
            << 0.01 * n + 0.001 * k << ",1," << (k % 10 == 0) << "\n";
    std::ofstream bad(dir / "bad.csv");
    bad << "uavs,step_ms\n2,1.0\n";
  }
  ASSERT_EQ(plot_bench((dir / "bench.csv").string(), (dir / "bench.png").string()), 0);
  EXPECT_TRUE(written(dir / "bench.png"));
  EXPECT_EQ(plot_bench((dir / "bad.csv").string(), (dir / "bad.png").string()), 1);
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  EXPECT_EQ(plot_bench((dir / "missing.csv").string(), (dir / "m.png").string()), 1);
}

TEST(Plots, UnreadableFolderFails) {
  EXPECT_EQ(plot_runs({(fs::path(testing::TempDir()) / "no_such_run").string()}), 1);
}

}  // namespace
}  // namespace cablesim::render
