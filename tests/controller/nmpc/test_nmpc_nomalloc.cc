// no heap allocation in a control step: the NMPC, QP and rotation sources are
// compiled into this test with EIGEN_RUNTIME_NO_MALLOC (Eigen aborts on any
// allocation while it is forbidden), and operator new is counted to catch
// std::vector growth and any other allocation.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <limits>
#include <new>

#include "controller/nmpc/measured_state.h"
#include "controller/nmpc/nmpc.h"
#include "controller/nmpc/paper_problem.h"

// the replaced operators pair malloc with free on purpose
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
bool g_counting = false;
long g_news = 0;
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting) ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (g_counting) ++g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace cablesim;
using namespace cablesim::nmpc;
using namespace cablesim::nmpc::layout;
using Eigen::VectorXd;

namespace {

// forbids allocation for its lifetime, counts the operator new calls
struct NoAlloc {
  NoAlloc() {
    g_news = 0;
    g_counting = true;
    Eigen::internal::set_is_malloc_allowed(false);
  }
  ~NoAlloc() {
    Eigen::internal::set_is_malloc_allowed(true);
    g_counting = false;
  }
};

class NoMalloc : public ::testing::TestWithParam<int> {};

}  // namespace

TEST_P(NoMalloc, ControlStepsAllocateNothing) {
  const int n = GetParam();
  for (const SolverMode mode : {SolverMode::rti, SolverMode::rti_qp, SolverMode::sqp}) {
    NmpcParams p = ring_params(n);
    p.solver.mode = mode;
    p.solver.max_iterations = 3;
    p.solver.fallback_steps = 1;
    p.solver.qp_warm_start = mode == SolverMode::sqp;
    Nmpc nmpc(p);
    Reference ref(p);
    ref.set_constant(Vec3(2, 1, 1), Vec4(0.9, 0.1, -0.1, 0.4).normalized(), 9.81);
    VectorXd x = rest_state(n), bad = x;
    bad[kV] = std::numeric_limits<double>::quiet_NaN();
    ConstraintParams contradictory = p.constraints;
    contradictory.tension.min = contradictory.tension.max + 1.0;
    SolveStatus prep[12];
    SolveStats st[12];
    UavReference r{};
    MeasuredState measured(n);
    {
      NoAlloc guard;
      // the measurement through the typed state
      measured.unpack(x);
      measured.pack(x);
      // first step (initialisation from the measurement), normal steps
      prep[0] = nmpc.prepare(ref);
      st[0] = nmpc.feedback(x);
      for (int k = 1; k < 4; ++k) {
        nmpc.shift();
        prep[k] = nmpc.prepare(ref);
        x.segment<3>(kP) += Vec3(0.01, 0.0, 0.02);
        st[k] = nmpc.feedback(x);
        r = nmpc.uav_reference_at(n - 1, 0.37);
      }
      // failures: shifted previous, then hold, then infeasible bounds, recovery
      for (int k = 4; k < 6; ++k) {
        nmpc.shift();
        prep[k] = nmpc.prepare(ref);
        st[k] = nmpc.feedback(bad);
      }
      nmpc.set_constraint_bounds(contradictory);
      prep[6] = nmpc.prepare(ref);
      st[6] = nmpc.feedback(x);
      nmpc.set_constraint_bounds(p.constraints);
      // shifts of a node, half a node and (the multipliers staying, the
      // update of the feedback done by the next preparation) a quarter
      for (int k = 7; k < 12; ++k) {
        nmpc.shift(k == 8 ? 0.5 * nmpc.dt() : k == 9 ? 0.25 * nmpc.dt() : nmpc.dt());
        prep[k] = nmpc.prepare(ref);
        st[k] = nmpc.feedback(x);
        r = nmpc.uav_reference_at(0, 1.3);
      }
    }
    EXPECT_EQ(g_news, 0) << "operator new calls, n " << n;
    for (int k = 0; k < 12; ++k) EXPECT_EQ(prep[k], SolveStatus::success) << k;
    const bool sqp = mode == SolverMode::sqp;
    for (int k : {0, 1, 2, 3, 7, 8, 9, 10, 11}) {
      if (sqp)
        EXPECT_NE(st[k].status, SolveStatus::qp_failure) << k;
      else
        EXPECT_EQ(st[k].status, SolveStatus::success) << k;
    }
    // rti: the normal steps after the first are real-time Newton steps
    // (prepared and fed back), not restarts
    if (mode == SolverMode::rti) {
      int rt_steps = 0;
      for (int k : {1, 2, 3, 9, 10, 11}) rt_steps += !st[k].restarted && st[k].qp_iterations == 1;
      EXPECT_GE(rt_steps, 2) << "n " << n;
    }
    EXPECT_EQ(st[4].fallback, Fallback::shifted_previous);
    EXPECT_EQ(st[5].fallback, Fallback::hold_pose);
    EXPECT_EQ(st[6].status, SolveStatus::infeasible);
    EXPECT_EQ(st[11].fallback, Fallback::none);
    EXPECT_TRUE(r.p.allFinite());
  }
}

INSTANTIATE_TEST_SUITE_P(Cables, NoMalloc, ::testing::Values(2, 4, 10));
