// OCP QP solver timings at the NMPC sizes of n = 2..10 UAVs, N = 20:
// nx = 13 + 9n, nu = 4n, ng = 5n + n(n-1) soft rows per stage, each row touching
// a few variables. cold start and warm start (previous solution, slightly
// moved initial state, as in consecutive control steps). second argument:
// 0 = dense A, B; 1 = the structure of the load-cable model (the 13 load rows
// depend on everything, the 9 rows of cable i only on cable i and its 4 inputs).
// run: bench_qp --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// counters: Mflop_fact, Mflop_sweep, Mflop_res, the flops of one
// iteration by phase (OcpQpFlops: factorisation, vector sweeps, residuals
// and update); GFLOPs, the flop rate of the solves (OcpQpSolver::iteration_flops
// times the iterations, over the thread's CPU time of the solves: on a shared
// machine the wall time also counts other processes), and peak, that rate as
// a fraction of one core's peak; the header line "peak" says how that is
// made (clock, vector width, FMA).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <random>
#include <string>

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

// ---------------------------------------------------------------- the machine's peak

// doubles per vector register and flops per vector instruction (2 with FMA)
// of the instructions this file is compiled for; Eigen's kernels use the same
int vector_doubles() {
#if defined(__AVX512F__)
  return 8;
#elif defined(__AVX__)
  return 4;
#else
  return 2;  // SSE2, the x86-64 baseline
#endif
}
int flops_per_lane() {
#if defined(__FMA__)
  return 2;
#else
  return 1;
#endif
}
#if defined(__AVX2__)
constexpr bool kAvx2 = true;
#else
constexpr bool kAvx2 = false;
#endif
// vector floating-point pipes per core that can each start one such
// instruction per cycle (2 on the x86 cores of the last decade; an assumption)
constexpr int kFmaPipes = 2;

// the highest "cpu MHz" of /proc/cpuinfo (0 if unreadable)
double cpuinfo_mhz() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  double best = 0;
  while (std::getline(f, line))
    if (line.rfind("cpu MHz", 0) == 0) {
      const size_t c = line.find(':');
      if (c != std::string::npos) best = std::max(best, std::stod(line.substr(c + 1)));
    }
  return best;
}

// the thread's CPU time in seconds
double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// the clock measured: a chain of dependent integer additions (one per cycle
// on x86) over the thread's CPU time, so turbo clocks count and time taken
// by other processes does not
double measured_mhz() {
  constexpr long kRounds = 20000000;
  long x = 0;
  const double t0 = cpu_seconds();
  for (long i = 0; i < kRounds; ++i) {
#if defined(__x86_64__)
    asm volatile(
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\t"
        "add $1, %0\n\tadd $1, %0\n\tadd $1, %0\n\tadd $1, %0"
        : "+r"(x));
#else
    return 0;
#endif
  }
  const double t = cpu_seconds() - t0;
  return t > 0 ? 8.0 * static_cast<double>(kRounds) / t / 1e6 : 0.0;
}

struct Peak {
  double mhz = 0, gflops = 0;
  std::string how;
};

// peak of one core: clock x doubles per vector x flops per lane x pipes.
// the clock: the measured one, else /proc/cpuinfo's
Peak machine_peak() {
  Peak p;
  const double listed = cpuinfo_mhz(), measured = measured_mhz();
  p.mhz = measured > 0 ? measured : listed;
  p.gflops = p.mhz * 1e-3 * vector_doubles() * flops_per_lane() * kFmaPipes;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "%.1f GFLOP/s per core = %.0f MHz (measured by dependent additions; /proc/cpuinfo lists %.0f) x %d "
                "doubles per vector (compiled for %s) x %d (%s) x %d vector pipes (assumed)",
                p.gflops, p.mhz, listed, vector_doubles(),
                vector_doubles() == 8 ? "AVX-512" : vector_doubles() == 2 ? "SSE2" : kAvx2 ? "AVX2" : "AVX", flops_per_lane(),
                flops_per_lane() == 2 ? "FMA" : "no FMA", kFmaPipes);
  p.how = buf;
  return p;
}

Peak g_peak;

// ---------------------------------------------------------------- benchmarks


void report(benchmark::State& state, const OcpQpSolver& solver, long iters, long solves, double seconds) {
  state.counters["ipm_iters"] = static_cast<double>(iters) / static_cast<double>(solves);
  // the flops of an iteration by phase (millions), and their rate
  const cablesim::qp::OcpQpFlops f = solver.iteration_flops();
  state.counters["Mflop_fact"] = 1e-6 * f.factorization;
  state.counters["Mflop_sweep"] = 1e-6 * f.sweeps;
  state.counters["Mflop_res"] = 1e-6 * f.residuals;
  const double flops = f.total() * static_cast<double>(iters);
  const double gflops = seconds > 0 ? flops / seconds * 1e-9 : 0.0;
  state.counters["GFLOPs"] = gflops;
  state.counters["peak"] = g_peak.gflops > 0 ? gflops / g_peak.gflops : 0.0;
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
  double seconds = 0;
  for (auto _ : state) {
    const double t0 = cpu_seconds();
    const OcpQpStatus st = solver.solve(qp, sol);
    seconds += cpu_seconds() - t0;
    if (st != OcpQpStatus::success) state.SkipWithError(cablesim::qp::to_string(st));
    iters += solver.stats().iterations;
    ++solves;
  }
  report(state, solver, iters, solves, seconds);
}

// warm solves with the options o (warm_start set)
void warm_solves(benchmark::State& state, OcpQpOptions o) {
  const OcpQpDims d = uav_dims(static_cast<int>(state.range(0)));
  OcpQpData qp(d);
  fill(d, qp, 1, state.range(1) != 0);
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
  double seconds = 0;
  for (auto _ : state) {
    qp.x0 = x0[solves % 2];
    const double t0 = cpu_seconds();
    const OcpQpStatus st = solver.solve(qp, sol);
    seconds += cpu_seconds() - t0;
    if (st != OcpQpStatus::success) state.SkipWithError(cablesim::qp::to_string(st));
    iters += solver.stats().iterations;
    ++solves;
  }
  report(state, solver, iters, solves, seconds);
}

// the default warm start: the previous solution's pairs kept central
// (raised to products of at least warm_start_mu = 1e-5)
void BM_QpWarm(benchmark::State& state) { warm_solves(state, OcpQpOptions{}); }

// the previous solution's pairs left on the boundary, lifted to at least
// 1e-4 (the NMPC's qp_warm_start)
void BM_QpWarmBoundary(benchmark::State& state) {
  OcpQpOptions o;
  o.warm_start_min = 1e-4;
  o.warm_start_mu = 0.0;
  warm_solves(state, o);
}

BENCHMARK(BM_QpCold)->ArgsProduct({{2, 4, 6, 8, 10}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QpWarm)->ArgsProduct({{2, 4, 6, 8, 10}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_QpWarmBoundary)->ArgsProduct({{2, 4, 6, 8, 10}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  g_peak = machine_peak();
  benchmark::AddCustomContext("peak", g_peak.how);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
