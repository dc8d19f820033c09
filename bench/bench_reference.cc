// the cost of the NMPC's consistent reference per control step against the
// NMPC step itself, both in one run: for 4 and 6 UAVs (N = 20, h = 2 s,
// 100 Hz, the problem of bench_nmpc: ring_params) two closed loops on the
// nominal model fly side by side, their steps interleaved in blocks of 50:
//   set point: bench_nmpc's loop (from rest to the paper's set point);
//   moving: the load from the origin to [5, 0, 2] m in 6 s and on to
//     [5, 5, 4] m by 12 s (minimum-jerk blends, yawing 90 deg), its reference
//     built at every step over the horizon as the closed loop builds it
//     (sim::consistent_horizon, docs/reference.md).
// per size: median and p99 (ms) of the reference's building, of the moving
// loop's NMPC step (shift + prepare + feedback) and of the set-point loop's,
// and the ratio of the reference's median and p99 to the set-point median.
//
//   bench_reference [--steps S] [sizes 2..10 ...]   (default 1200 steps: 12 s)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "controller/nmpc/consistent_reference.h"
#include "controller/nmpc/model.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/paper_problem.h"
#include "sim/horizon_reference.h"
#include "sim/reference.h"

using namespace cablesim;
using namespace cablesim::nmpc;

namespace {

constexpr int kRate = 100, kBlock = 50;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1);
  return v[i];
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// the waypoint transfer of the moving loop, n UAVs sharing the load's weight
scenario::ReferenceSpec transfer(const NmpcParams& p) {
  scenario::ReferenceSpec r;
  r.waypoints = {{0, {0, 0, 0}, {1, 0, 0, 0}, {}, {}},
                 {6, {5, 0, 2}, {0.92388, 0, 0, 0.38268}, {}, {}},
                 {12, {5, 5, 4}, {0.70711, 0, 0, 0.70711}, {}, {}}};
  r.tension = p.model.load_mass * 9.81 / p.model.num_cables();
  return r;
}

// one closed loop on the nominal model: its NMPC, reference and plant
struct Loop {
  explicit Loop(const NmpcParams& p)
      : nmpc(p), ref(paper_reference(p, p.model.load_mass * 9.81 / p.model.num_cables())), model(p.model),
        plant(model, 4), x(rest_state(p.model.num_cables())), xn(x.size()) {
    nmpc.prepare(ref);
    nmpc.feedback(x);  // initialisation step, not timed
  }
  Nmpc nmpc;
  Reference ref;
  const LoadCableModel model;
  Rk4 plant;
  Eigen::VectorXd x, xn;
  std::vector<double> step_ms;
  // the plant moves by one period with the first input, then one timed NMPC step
  void step() {
    plant.integrate(x, nmpc.input(0), 1.0 / kRate, xn);
    x = xn;
    const auto t0 = std::chrono::steady_clock::now();
    nmpc.shift(1.0 / kRate);
    nmpc.prepare(ref);
    nmpc.feedback(x);
    step_ms.push_back(ms_since(t0));
  }
};

// the rows of one size: both loops, interleaved in blocks
void run_size(int n, int steps) {
  NmpcParams p = ring_params(n);
  p.horizon = 2.0;
  p.nodes = 20;
  Loop fixed(p), moving(p);
  const sim::ReferenceTrajectory traj(transfer(p));
  // the nominal forces: the static tensions along vertical cables (load frame)
  const double t_rest = p.model.load_mass * 9.81 / n;
  ConsistentReference cr(p.model, std::vector<Vec3>(n, Vec3(0, 0, t_rest)));
  std::vector<double> ref_ms;
  const double h = p.horizon / p.nodes;
  for (int k0 = 0; k0 < steps; k0 += kBlock) {
    const int k1 = std::min(steps, k0 + kBlock);
    for (int k = k0; k < k1; ++k) fixed.step();
    for (int k = k0; k < k1; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      sim::consistent_horizon(traj, cr, static_cast<double>(k) / kRate, h, Vec3::Zero(), moving.ref);
      ref_ms.push_back(ms_since(t0));
      moving.step();
    }
  }
  const double ref_med = quantile(ref_ms, 0.5), ref_p99 = quantile(ref_ms, 0.99);
  const double fix_med = quantile(fixed.step_ms, 0.5);
  std::printf("%4d %4d | %9.4f %9.4f | %8.3f %8.3f | %8.3f %8.3f | %7.2f%% %7.2f%%\n", n, p.nodes, ref_med,
              ref_p99, quantile(moving.step_ms, 0.5), quantile(moving.step_ms, 0.99), fix_med,
              quantile(fixed.step_ms, 0.99), 100 * ref_med / fix_med, 100 * ref_p99 / fix_med);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 1200;
  std::vector<int> sizes;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    char* end = nullptr;
    const long v = std::strtol(a + 1 < argc && arg == "--steps" ? argv[a + 1] : argv[a], &end, 10);
    if (*end != '\0' || v < (arg == "--steps" ? 1 : 2) || v > (arg == "--steps" ? 1000000 : 10)) {
      std::fprintf(stderr, "usage: bench_reference [--steps S] [sizes 2..10 ...]\n");
      return 2;
    }
    if (arg == "--steps") steps = static_cast<int>(v), ++a;
    else sizes.push_back(static_cast<int>(v));
  }
  if (sizes.empty()) sizes = {4, 6};
  std::printf("%d Hz, %d timed steps per loop (ms): reference: the consistent reference over the horizon "
              "(moving loop); moving, set point: the NMPC step (shift + prepare + feedback) of each loop; "
              "ratio: the reference's median and p99 over the set point's median step\n",
              kRate, steps);
  std::printf("%4s %4s | %9s %9s | %8s %8s | %8s %8s | %8s %8s\n", "uavs", "N", "ref med", "ref p99",
              "mov med", "mov p99", "set med", "set p99", "med/step", "p99/step");
  for (const int n : sizes) run_size(n, steps);
  return 0;
}
