// timing of the NMPC control step for 2..10 UAVs (default N = 20, h = 2 s,
// 100 Hz), single-threaded, over a closed loop on the nominal model that flies
// the load from rest to the paper's set point (UAVs on a ring, see
// ring_params in controller/nmpc/paper_problem.h): every step the plan is
// shifted by 1 / rate, the plant moves as far with the first input, and the
// NMPC is prepared and fed back.
// per size: median and p99 of the full step (shift + prepare + feedback), the
// median of its thread cpu time (the wall time also counts the time the
// thread waited for a core: on a loaded machine that grows faster than the
// work with the step's length), median and p99 of the preparation and of the
// feedback (measurement to command), the mean number of Newton systems
// (interior-point iterations) per step, the share of steps restarted with a
// full QP, the share of steps longer than the control period 1 / rate (late:
// in a real-time loop they miss their deadline), failures, and the median
// full step (wall and cpu) over the steps that took one Newton system (the
// fast path, its cost per node interval is what is linear in N) with their
// share. a second table splits those steps into phases: linearisation, the
// Newton system's backward pass, the preparation's vector sweeps and the
// feedback. a third, with several horizons, gives the cost per node interval
// of those steps and the marginal cost of a node interval from one horizon
// to the next: linear cost means a constant marginal cost (the intercept,
// the median less marginal times N, is why a ratio of two horizons' medians
// differs from the ratio of N).
//
//   bench_nmpc [--steps S] [--nodes N[,N2...]] [--rate HZ] [--mode rti|rti_qp|sqp] [--evict MB]
//              [--restart-floor F] [--restart-step S] [--newton-steps K] [--budget MS]
//              [--restart-iterations K]
//              [--budget-clock measured|modelled] [--small-pages] [--csv FILE] [sizes ...]
//
// several horizons (--nodes 20,40) fly side by side: one NMPC per horizon,
// their steps interleaved in blocks of kBlock steps (each NMPC's memory stays
// warm within a block as in a lone run), so a change of the machine's speed
// hits every horizon alike; each row gives the ratio of its medians to the
// first horizon's, and the median over the blocks of the ratio of its
// block's median step to the first horizon's block next to it (robust to
// the machine's speed changing from block to block).
//
// --evict MB: before each timed step (untimed) a buffer of MB megabytes is
// written and read, as other tasks of a flight computer would between two
// control steps: the step starts with none of its data in the caches (with
// MB above the last-level cache). the default, 0, times steps back to back,
// so a horizon whose data fit the caches finds them there from the step before.
//
// --restart-floor F sets solver.restart_floor (default 0: restarts from a
// cold start), --restart-step and --newton-steps theirs (0.9 and 3),
// --restart-iterations solver.restart_iterations (2; binds with a budget).
// --budget MS bounds every step's computation (solver.budget; default 0:
// none) on the thread cpu clock, or with --budget-clock modelled on the
// cost model's (nmpc::StepCostModel).
//
// the NMPCs' memory is put in 2 MiB pages once they are built, as
// `cablesim run` does (platform::use_huge_pages; the last table gives the
// result). --small-pages leaves it in the kernel's default pages: a sweep
// over a long horizon then misses the TLB at many stages.
//
// --csv writes every timed step (uavs, nodes, step_ms, prepare_ms,
// feedback_ms, iterations, restarted; the thread cpu time of the preparation
// (with the shift) and of the feedback; the linearisations and Newton systems
// of each, as nmpc::SolveStats counts them) for render/plots.py --bench and
// the calibration of nmpc::StepCostModel (tools/calibrate_step_cost.py).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "controller/nmpc/model.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/paper_problem.h"
#include "platform/huge_pages.h"

using namespace cablesim;
using namespace cablesim::nmpc;

namespace {

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - 1);
  return v[i];
}

// writes and reads every cache line of buf; returns a value the caller keeps
// so the loop is not optimised away
double evict(std::vector<double>& buf) {
  double sum = 0.0;
  for (size_t i = 0; i < buf.size(); i += 8) {
    buf[i] += 1.0;
    sum += buf[i];
  }
  return sum;
}

int usage(const char* msg) {
  std::fprintf(stderr,
               "bench_nmpc: %s\nusage: bench_nmpc [--steps S] [--nodes N[,N2...]] [--rate HZ] "
               "[--mode rti|rti_qp|sqp] [--evict MB] [--restart-floor F] [--restart-step S] [--newton-steps K] "
               "[--budget MS] [--budget-clock measured|modelled] [--restart-iterations K] [--small-pages] [--csv FILE] "
               "[sizes 2..10 ...]\n",
               msg);
  return 2;
}

// cpu time of the calling thread (ms): unlike the wall time it does not count
// the time the thread waits for a core on a shared machine
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// strictly parsed integer in [lo, hi]
bool parse_double(const char* s, double lo, double hi, double& out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !(v >= lo && v <= hi)) return false;
  out = v;
  return true;
}

bool parse_int(const char* s, int lo, int hi, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < lo || v > hi) return false;
  out = static_cast<int>(v);
  return true;
}

constexpr int kBlock = 50;

// one closed loop of the bench: an NMPC with its reference and plant, and
// the timings of its steps
struct Loop {
  Loop(const NmpcParams& p, int n)
      : nmpc(p),
        ref(paper_reference(p, p.model.load_mass * 9.81 / n)),
        model(p.model),
        plant(model, 4),
        x(rest_state(n)),
        xn(layout::nx(n)) {}
  Nmpc nmpc;
  Reference ref;
  const LoadCableModel model;  // plant: the nominal model driven by the first input
  Rk4 plant;
  Eigen::VectorXd x, xn;
  std::vector<double> step_ms, cpu_ms, fb_ms, prep_ms, one_ms, one_cpu_ms;
  std::vector<double> block_ms;  // median step of every block
  // phases of the one-Newton steps: linearisation, backward pass, the
  // preparation's vector sweeps (the rest of prepare), feedback
  std::vector<double> lin_ms, fac_ms, swp_ms, fbo_ms;
  double iters = 0;
  int failures = 0, restarts = 0, late = 0;
};

// strictly parsed comma-separated list of integers in [lo, hi]
bool parse_list(const char* s, int lo, int hi, std::vector<int>& out) {
  out.clear();
  std::string item;
  for (const char* c = s;; ++c) {
    if (*c == ',' || *c == '\0') {
      int v = 0;
      if (!parse_int(item.c_str(), lo, hi, v)) return false;
      out.push_back(v);
      item.clear();
      if (*c == '\0') return true;
    } else {
      item += *c;
    }
  }
}

// the command line
struct Options {
  int steps = 2000, rate = 100, evict_mb = 0;
  double restart_floor = 0.0, restart_step = 0.9, budget_ms = 0.0;
  int newton_steps = 3, restart_iterations = 2;
  SolverParams::BudgetClock budget_clock = SolverParams::BudgetClock::measured;
  bool huge_pages = true;
  std::vector<int> horizons = {20};
  SolverMode mode = SolverMode::rti;
  const char* csv_path = nullptr;
  std::vector<int> sizes;
};

// an option with a value at argv[a] (a moved past the value); false: not one
// of them. status: 0, or the usage's exit code
bool parse_valued(int argc, char** argv, int& a, Options& o, int& status) {
  const std::string arg = argv[a];
  if (arg != "--steps" && arg != "--nodes" && arg != "--rate" && arg != "--mode" && arg != "--evict" &&
      arg != "--restart-floor" && arg != "--csv" && arg != "--budget" && arg != "--budget-clock" &&
      arg != "--restart-step" && arg != "--newton-steps" && arg != "--restart-iterations")
    return false;
  status = 0;
  if (a + 1 >= argc) {
    status = usage((arg + " needs a value").c_str());
    return true;
  }
  const char* v = argv[++a];
  if (arg == "--steps" && !parse_int(v, 1, 1000000, o.steps)) status = usage("--steps: 1..1000000");
  else if (arg == "--nodes" && !parse_list(v, 2, 1000, o.horizons))
    status = usage("--nodes: 2..1000, several comma-separated");
  else if (arg == "--rate" && !parse_int(v, 1, 10000, o.rate)) status = usage("--rate: 1..10000 Hz");
  else if (arg == "--evict" && !parse_int(v, 0, 4096, o.evict_mb)) status = usage("--evict: 0..4096 MB");
  else if (arg == "--restart-floor" && !parse_double(v, 0, 100, o.restart_floor))
    status = usage("--restart-floor: 0..100");
  else if (arg == "--budget" && !parse_double(v, 0, 1e4, o.budget_ms)) status = usage("--budget: 0..10000 ms");
  else if (arg == "--restart-step" && !parse_double(v, 0, 1, o.restart_step)) status = usage("--restart-step: 0..1");
  else if (arg == "--newton-steps" && !parse_int(v, 1, 100, o.newton_steps)) status = usage("--newton-steps: 1..100");
  else if (arg == "--restart-iterations" && !parse_int(v, 1, 1000, o.restart_iterations))
    status = usage("--restart-iterations: 1..1000");
  if (arg == "--budget-clock") {
    const std::string c = v;
    if (c == "modelled") o.budget_clock = SolverParams::BudgetClock::modelled;
    else if (c == "measured") o.budget_clock = SolverParams::BudgetClock::measured;
    else status = usage("--budget-clock: modelled or measured");
  }
  if (arg == "--csv") o.csv_path = v;
  if (arg == "--mode") {
    const std::string m = v;
    if (m == "rti") o.mode = SolverMode::rti;
    else if (m == "rti_qp") o.mode = SolverMode::rti_qp;
    else if (m == "sqp") o.mode = SolverMode::sqp;
    else status = usage("--mode: rti, rti_qp or sqp");
  }
  return true;
}

// 0, or the usage's exit code
int parse_options(int argc, char** argv, Options& o) {
  for (int a = 1; a < argc; ++a) {
    int status = 0;
    if (parse_valued(argc, argv, a, o, status)) {
      if (status != 0) return status;
      continue;
    }
    const std::string arg = argv[a];
    if (arg == "--small-pages") {
      o.huge_pages = false;
      continue;
    }
    int n = 0;
    if (!parse_int(argv[a], 2, 10, n)) return usage(("not a size in 2..10: " + arg).c_str());
    o.sizes.push_back(n);
  }
  if (o.sizes.empty()) o.sizes = {2, 4, 6, 8, 10};
  return 0;
}

void print_header(const Options& o) {
  if (o.evict_mb > 0)
    std::printf("caches evicted before every timed step: %d MB written and read (untimed)\n", o.evict_mb);
  if (o.restart_floor > 0)
    std::printf("restarts from the multipliers raised to %g (solver.restart_floor)\n", o.restart_floor);
  if (o.restart_step != 0.9 || o.newton_steps != 3)
    std::printf("solver.restart_step %g, solver.newton_steps %d\n", o.restart_step, o.newton_steps);
  if (o.budget_ms > 0)
    std::printf("budget %g ms per step (solver.budget) on the %s clock, restarts of at most %d iterations per step "
                "(solver.restart_iterations)\n",
                o.budget_ms, o.budget_clock == SolverParams::BudgetClock::measured ? "thread cpu" : "modelled",
                o.restart_iterations);
  std::printf("mode %s, %d Hz, %d timed steps per size and horizon (ms; newton: mean Newton "
              "systems per step; cpu: thread cpu time; late: steps longer than 1 / rate; one: "
              "steps with one Newton system, median and share; ratio: medians of step and "
              "one-Newton step over the first horizon's; paired: median over the blocks of %d steps of the ratio "
              "of the block medians)\n",
              to_string(o.mode), o.rate, o.steps, kBlock);
  std::printf("%4s %4s %5s | %8s %8s %8s | %8s %8s | %8s %8s | %6s %8s %6s %8s | %8s %8s %6s | %5s %5s %6s\n",
              "uavs", "N", "ntx", "step med", "step p99", "cpu med", "prep med", "prep p99",
              "fb med", "fb p99", "newton", "restart%", "late%", "failures", "one med", "one cpu", "share",
              "ratio", "one", "paired");
}

using Loops = std::vector<std::unique_ptr<Loop>>;

// one NMPC per horizon for n UAVs, each through its untimed initialisation step
Loops make_loops(int n, const Options& o) {
  Loops loops;
  for (const int nodes : o.horizons) {
    NmpcParams p = ring_params(n);  // the test problem, also used by the tests
    p.horizon = 2.0;
    p.nodes = nodes;
    p.solver.mode = o.mode;
    p.solver.restart_floor = o.restart_floor;
    p.solver.restart_step = o.restart_step;
    p.solver.newton_steps = o.newton_steps;
    p.solver.restart_iterations = o.restart_iterations;
    p.solver.budget = 1e-3 * o.budget_ms;
    p.solver.budget_clock = o.budget_clock;
    loops.push_back(std::make_unique<Loop>(p, n));
    Loop& l = *loops.back();
    l.nmpc.prepare(l.ref);
    l.nmpc.feedback(l.x);  // initialisation step, not timed
  }
  return loops;
}

// the row of the memory table for n UAVs
std::string memory_row(int n) {
  const platform::HugePageReport hp = platform::use_huge_pages();
  char line[160];
  std::snprintf(line, sizeof line, "%4d | %12s %8.1f %8.1f\n", n, to_string(hp.status),
                hp.huge_bytes / 1048576.0, hp.anonymous_bytes / 1048576.0);
  return line;
}

// the cache-evicting buffer of --evict and the sink that keeps its reads
struct Evictor {
  std::vector<double> buf;
  volatile double sink = 0.0;
};

// one timed step of loop l (n UAVs, the given horizon), its timings recorded
void timed_step(Loop& l, int n, int nodes, const Options& o, Evictor& ev, FILE* csv) {
  const int rate = o.rate;
  l.plant.integrate(l.x, l.nmpc.input(0), 1.0 / rate, l.xn);
  l.x = l.xn;
  if (o.evict_mb > 0) ev.sink = ev.sink + evict(ev.buf);
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = thread_cpu_ms();
  l.nmpc.shift(1.0 / rate);
  l.nmpc.prepare(l.ref);
  const double c1 = thread_cpu_ms();
  const SolveStats st = l.nmpc.feedback(l.x);
  const double c2 = thread_cpu_ms(), cpu = c2 - c0;
  const double total =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  l.step_ms.push_back(total);
  l.cpu_ms.push_back(cpu);
  l.prep_ms.push_back(1e3 * st.prepare_time_s);
  l.fb_ms.push_back(1e3 * st.feedback_time_s);
  l.iters += st.qp_iterations;
  if (st.qp_iterations == 1 && !st.restarted) {
    l.one_ms.push_back(total);
    l.one_cpu_ms.push_back(cpu);
    l.lin_ms.push_back(1e3 * st.linearize_time_s);
    l.fac_ms.push_back(1e3 * st.factor_time_s);
    l.swp_ms.push_back(1e3 * (st.prepare_time_s - st.linearize_time_s - st.factor_time_s));
    l.fbo_ms.push_back(1e3 * st.feedback_time_s);
  }
  l.restarts += st.restarted;
  l.late += total > 1e3 / rate;
  l.failures += st.status != SolveStatus::success;
  if (csv)
    std::fprintf(csv, "%d,%d,%d,%.6f,%.6f,%.6f,%d,%d,%.6f,%.6f,%d,%d,%d,%d\n", n, nodes, rate, total,
                 l.prep_ms.back(), l.fb_ms.back(), st.qp_iterations, st.restarted ? 1 : 0, c1 - c0, c2 - c1,
                 st.prepare_linearizations, st.prepare_newton, st.feedback_linearizations, st.feedback_newton);
}

// the timed steps of every horizon, interleaved in blocks of kBlock steps
void run_blocks(Loops& loops, int n, const Options& o, Evictor& ev, FILE* csv) {
  for (int k0 = 0; k0 < o.steps; k0 += kBlock)
    for (size_t h = 0; h < loops.size(); ++h) {
      const int k1 = std::min(o.steps, k0 + kBlock);
      Loop& l = *loops[h];
      for (int k = k0; k < k1; ++k) timed_step(l, n, o.horizons[h], o, ev, csv);
      l.block_ms.push_back(quantile({l.step_ms.end() - (k1 - k0), l.step_ms.end()}, 0.5));
    }
}

// the rows of the phase table for n UAVs
std::string phase_rows(const Loops& loops, int n, const std::vector<int>& horizons) {
  std::string rows;
  double ph0[4] = {0, 0, 0, 0};
  char line[256];
  for (size_t h = 0; h < loops.size(); ++h) {
    const Loop& l = *loops[h];
    if (l.one_ms.empty()) continue;
    const double ph[4] = {quantile(l.lin_ms, 0.5), quantile(l.fac_ms, 0.5), quantile(l.swp_ms, 0.5),
                          quantile(l.fbo_ms, 0.5)};
    if (h == 0) std::copy(ph, ph + 4, ph0);
    const auto r = [&](int i) { return ph0[i] > 0 ? ph[i] / ph0[i] : 0.0; };
    std::snprintf(line, sizeof line, "%4d %4d | %8.3f %5.2f | %8.3f %5.2f | %8.3f %5.2f | %8.3f %5.2f\n", n,
                  horizons[h], ph[0], r(0), ph[1], r(1), ph[2], r(2), ph[3], r(3));
    rows += line;
  }
  return rows;
}

// the rows of the marginal-cost table for n UAVs: cost per node interval, and
// the marginal cost from the previous horizon (of the medians, and the median
// over the blocks of their difference)
std::string marginal_rows(const Loops& loops, int n, const std::vector<int>& horizons) {
  std::string rows;
  char line[256];
  double marg0 = std::nan("");  // the first marginal cost
  for (size_t h = 0; h < loops.size(); ++h) {
    const Loop& l = *loops[h];
    if (l.one_ms.empty()) continue;
    const double one = quantile(l.one_ms, 0.5);
    std::snprintf(line, sizeof line, "%4d %4d | %8.4f", n, horizons[h], one / horizons[h]);
    rows += line;
    const int dn = h > 0 ? horizons[h] - horizons[h - 1] : 0;
    if (dn == 0 || loops[h - 1]->one_ms.empty()) {
      rows += " |        -        -        - |     -\n";
      continue;
    }
    const Loop& prev = *loops[h - 1];
    const double marg = (one - quantile(prev.one_ms, 0.5)) / dn;
    std::vector<double> dblock(l.block_ms.size());
    for (size_t b = 0; b < dblock.size(); ++b) dblock[b] = (l.block_ms[b] - prev.block_ms[b]) / dn;
    if (std::isnan(marg0)) marg0 = marg;
    std::snprintf(line, sizeof line, " | %8.4f %8.4f %8.3f | %5.2f\n", marg, quantile(dblock, 0.5),
                  one - marg * horizons[h], marg / marg0);
    rows += line;
  }
  return rows;
}

// median, p99, max and late share (of steps over 1 / rate) of the steps
// [k0, k1) of loop l, printed into a table cell
std::string flight_cell(const Loop& l, size_t k0, size_t k1, int rate) {
  char cell[96];
  k1 = std::min(k1, l.step_ms.size());
  if (k0 >= k1) return "        -        -        -      -";
  const std::vector<double> v(l.step_ms.begin() + k0, l.step_ms.begin() + k1);
  const long late = std::count_if(v.begin(), v.end(), [&](double x) { return x > 1e3 / rate; });
  std::snprintf(cell, sizeof cell, "%8.3f %8.3f %8.3f %5.1f%%", quantile(v, 0.5), quantile(v, 0.99),
                *std::max_element(v.begin(), v.end()), 100.0 * late / v.size());
  return cell;
}

// the rows of the flight-phase table for n UAVs: the first 2 s of the
// manoeuvre (the start, where the active set changes) and the rest
std::string flight_rows(const Loops& loops, int n, const Options& o) {
  std::string rows;
  const size_t first = static_cast<size_t>(2 * o.rate);
  for (size_t h = 0; h < loops.size(); ++h) {
    char head[32];
    std::snprintf(head, sizeof head, "%4d %4d | ", n, o.horizons[h]);
    rows += head + flight_cell(*loops[h], 0, first, o.rate) + " | " +
            flight_cell(*loops[h], first, loops[h]->step_ms.size(), o.rate) + "\n";
  }
  return rows;
}

// the rows of the main table for n UAVs
void print_rows(const Loops& loops, int n, const Options& o) {
  const int steps = o.steps;
  double step0 = 0, one0 = 0;
  for (size_t h = 0; h < loops.size(); ++h) {
    const Loop& l = *loops[h];
    const double step = quantile(l.step_ms, 0.5);
    const double one = l.one_ms.empty() ? 0.0 : quantile(l.one_ms, 0.5);
    if (h == 0) step0 = step, one0 = one;
    std::vector<double> pair(l.block_ms.size());
    for (size_t b = 0; b < pair.size(); ++b) pair[b] = l.block_ms[b] / loops[0]->block_ms[b];
    std::printf("%4d %4d %5d | %8.3f %8.3f %8.3f | %8.3f %8.3f | %8.3f %8.3f | %6.2f %7.1f%% %5.1f%% %8d | "
                "%8.3f %8.3f %5.1f%% | %5.2f %5.2f %6.3f\n",
                n, o.horizons[h], layout::ntx(n), step, quantile(l.step_ms, 0.99),
                quantile(l.cpu_ms, 0.5), quantile(l.prep_ms, 0.5), quantile(l.prep_ms, 0.99),
                quantile(l.fb_ms, 0.5), quantile(l.fb_ms, 0.99), l.iters / steps,
                100.0 * l.restarts / steps, 100.0 * l.late / steps, l.failures, one,
                l.one_cpu_ms.empty() ? 0.0 : quantile(l.one_cpu_ms, 0.5),
                100.0 * l.one_ms.size() / steps, step / step0, one0 > 0 ? one / one0 : 0.0,
                quantile(pair, 0.5));
  }
  std::fflush(stdout);
}

// the phase, marginal-cost and memory tables, after the main one
void print_tables(const Options& o, const std::string& flight, const std::string& phases,
                  const std::string& marginal, const std::string& memory) {
  std::printf("\nthe step over the first 2 s of the manoeuvre and over the rest (ms): median, p99, "
              "max, late share\n%4s %4s | %8s %8s %8s %6s | %8s %8s %8s %6s\n%s",
              "uavs", "N", "0-2 s med", "p99", "max", "late", "rest med", "p99", "max", "late", flight.c_str());
  std::printf("\nphases of the one-Newton steps (medians in ms, each with its ratio to the first "
              "horizon's): linearisation, the backward pass of the Newton system (data, "
              "factorisation, backward sweep), the preparation's vector sweeps, feedback\n");
  std::printf("%4s %4s | %14s | %14s | %14s | %14s\n%s", "uavs", "N", "linearise", "factorise",
              "sweeps", "feedback", phases.c_str());
  if (o.horizons.size() > 1) {
    std::printf("\ncost per node interval of the one-Newton steps (ms): median / N; marginal: from the "
                "previous horizon, of the medians and the median over the blocks (all steps), "
                "intercept (median - marginal N), and the marginal over the first marginal\n");
    std::printf("%4s %4s | %8s | %8s %8s %8s | %5s\n%s", "uavs", "N", "per node", "marginal",
                "paired", "intcpt", "ratio", marginal.c_str());
  }
  if (o.huge_pages)
    std::printf("\nmemory once the NMPCs of a size are built (platform::use_huge_pages; "
                "--small-pages: not done): status, MB of the process's anonymous memory in 2 MiB "
                "pages, and in all\n%4s | %12s %8s %8s\n%s",
                "uavs", "huge pages", "in 2 MiB", "all", memory.c_str());
  else
    std::printf("\nmemory in the kernel's default pages (--small-pages)\n");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int status = parse_options(argc, argv, o)) return status;
  FILE* csv = nullptr;
  if (o.csv_path) {
    csv = std::fopen(o.csv_path, "w");
    if (!csv) return usage((std::string("cannot write ") + o.csv_path).c_str());
    std::fprintf(csv, "uavs,nodes,rate_hz,step_ms,prepare_ms,feedback_ms,iterations,restarted,prepare_cpu_ms,"
                 "feedback_cpu_ms,prepare_linearizations,prepare_newton,feedback_linearizations,feedback_newton\n");
  }
  // the buffer that evicts the step's data from the caches (--evict)
  Evictor ev;
  ev.buf.assign(static_cast<size_t>(o.evict_mb) << 17, 0.0);
  print_header(o);
  // the phase, marginal-cost and memory tables, printed after the main one
  std::string flight, phases, marginal, memory;
  for (const int n : o.sizes) {
    Loops loops = make_loops(n, o);
    if (o.huge_pages) memory += memory_row(n);
    run_blocks(loops, n, o, ev, csv);
    flight += flight_rows(loops, n, o);
    phases += phase_rows(loops, n, o.horizons);
    marginal += marginal_rows(loops, n, o.horizons);
    print_rows(loops, n, o);
  }
  print_tables(o, flight, phases, marginal, memory);
  if (csv) std::fclose(csv);
  return 0;
}
