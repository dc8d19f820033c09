// OCP QP solver timings at the NMPC sizes of n = 2..10 UAVs, N = 20:
// nx = 13 + 9n, nu = 4n, ng = 5n + n(n-1) soft rows per stage, each row touching
// a few variables. cold start and warm start (previous solution, slightly
// moved initial state, as in consecutive control steps). second argument:
// 0 = dense A, B; 1 = the structure of the load-cable model (the 13 load rows
// depend on everything, the 9 rows of cable i only on cable i and its 4 inputs).
// run: bench_qp --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>

#include "controller/qp/ocp_qp.h"

namespace {

using cablesim::qp::OcpQpData;
using cablesim::qp::OcpQpDims;
using cablesim::qp::OcpQpOptions;
using cablesim::qp::OcpQpSolution;
using cablesim::qp::OcpQpSolver;
using cablesim::qp::OcpQpStatus;

constexpr int kHorizon = 20;

OcpQpDims uav_dims(int n) {
  const int ng = 5 * n + n * (n - 1);
  return OcpQpDims::uniform(kHorizon, 13 + 9 * n, 4 * n, ng, ng);
}

// tracking QP with Gauss-Newton (semi-definite) state weights, nearly
// integrating dynamics and sparse soft rows of which a part is active.
void fill(const OcpQpDims& d, OcpQpData& qp, unsigned seed, bool structured) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const double dt = 0.05;
  for (int k = 0; k <= d.N; ++k) {
    const int nx = d.nx[k], nu = d.nu[k];
    if (k < d.N) {
      qp.A[k].setIdentity();
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < nx; ++j) qp.A[k](i, j) += dt * 0.3 * uni(gen);
      for (int i = 0; i < nx; ++i)
        for (int j = 0; j < nu; ++j) qp.B[k](i, j) = dt * uni(gen);
      for (int i = 0; i < nx; ++i) qp.b[k][i] = 0.01 * uni(gen);
      if (structured) {
        for (int i = 13; i < nx; ++i) {
          const int cable = (i - 13) / 9;
          for (int j = 0; j < nx; ++j)
            if (j < 13 || (j - 13) / 9 != cable) qp.A[k](i, j) = 0.0;
          for (int j = 0; j < nu; ++j)
            if (j / 4 != cable) qp.B[k](i, j) = 0.0;
        }
      }
    }
    qp.Q[k].setZero();
    for (int i = 0; i < nx; ++i) qp.Q[k](i, i) = (i % 3 == 2) ? 0.0 : 1.0;  // semi-definite
    qp.R[k].setIdentity();
    qp.R[k] *= 1e-2;
    for (int i = 0; i < nx; ++i) qp.q[k][i] = -qp.Q[k](i, i) * uni(gen);
    qp.r[k].setZero();
    qp.C[k].setZero();
    qp.D[k].setZero();
    for (int i = 0; i < d.ng[k]; ++i) {
      // a row touches 3 state entries and (before the terminal stage) 2 inputs
      for (int e = 0; e < 3; ++e) qp.C[k](i, (i * 7 + e * 13 + k) % nx) = uni(gen);
      if (nu > 0)
        for (int e = 0; e < 2; ++e) qp.D[k](i, (i * 5 + e * 3) % nu) = uni(gen);
      qp.lg[k][i] = -1.2 - 1.8 * std::abs(uni(gen));
      qp.ug[k][i] = 1.2 + 1.8 * std::abs(uni(gen));
      qp.zl[k][i] = qp.zu[k][i] = 100.0;
      qp.Zl[k][i] = qp.Zu[k][i] = 10.0;
    }
  }
  for (int i = 0; i < d.nx[0]; ++i) qp.x0[i] = uni(gen);
}

void report(benchmark::State& state, const OcpQpSolver& solver, long iters, long solves) {
  state.counters["ipm_iters"] = static_cast<double>(iters) / static_cast<double>(solves);
  state.counters["nx"] = solver.dims().nx[0];
  state.counters["nu"] = solver.dims().nu[0];
  state.counters["ng"] = solver.dims().ng[0];
  state.SetLabel(state.range(1) ? "structured" : "dense");
}

void BM_QpCold(benchmark::State& state) {
  const OcpQpDims d = uav_dims(static_cast<int>(state.range(0)));
  OcpQpData qp(d);
  fill(d, qp, 1, state.range(1) != 0);
  OcpQpSolver solver(d);
  OcpQpSolution sol(d);
  long iters = 0, solves = 0;
  for (auto _ : state) {
    const OcpQpStatus st = solver.solve(qp, sol);
    if (st != OcpQpStatus::success) state.SkipWithError(cablesim::qp::to_string(st));
    iters += solver.stats().iterations;
    ++solves;
  }
  report(state, solver, iters, solves);
}

void BM_QpWarm(benchmark::State& state) {
  const OcpQpDims d = uav_dims(static_cast<int>(state.range(0)));
  OcpQpData qp(d);
  fill(d, qp, 1, state.range(1) != 0);
  OcpQpOptions o;
  o.warm_start = true;
  OcpQpSolver solver(d, o);
  OcpQpSolution sol(d);
  {
    // the first solve starts from the cold start point
    OcpQpSolver cold(d);
    cold.solve(qp, sol);
  }
  // the initial state alternates between two nearby values; each solve starts
  // from the previous solution
  std::mt19937 gen(2);
  std::uniform_real_distribution<double> uni(-1e-2, 1e-2);
  Eigen::VectorXd x0[2] = {qp.x0, qp.x0};
  for (int i = 0; i < d.nx[0]; ++i) x0[1][i] += uni(gen);
  long iters = 0, solves = 0;
  for (auto _ : state) {
    qp.x0 = x0[solves % 2];
    const OcpQpStatus st = solver.solve(qp, sol);
    if (st != OcpQpStatus::success) state.SkipWithError(cablesim::qp::to_string(st));
    iters += solver.stats().iterations;
    ++solves;
  }
  report(state, solver, iters, solves);
}

BENCHMARK(BM_QpCold)->ArgsProduct({{2, 4, 6, 8, 10}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QpWarm)->ArgsProduct({{2, 4, 6, 8, 10}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
