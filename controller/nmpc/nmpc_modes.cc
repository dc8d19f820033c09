// the solver modes (SolverParams::mode) as strategies: what prepare() does
// once the reference is set and how feedback() solves.
#include <memory>

#include "controller/nmpc/nmpc_impl.h"

namespace cablesim::nmpc::detail {

namespace {

// rti: the real-time iteration with one interior-point Newton step per
// control step, prepared before the measurement. cold multipliers (the
// first step, after a failure) solve the QP instead.
class RtiMode final : public ModeStrategy {
 public:
  void prepare(NmpcCore& m) override {
    if (m.warmth == Warmth::warm)
      m.prepare_step(true);  // the linearisation fused into its backward pass
    else
      m.linearize_timed();
  }
  bool solve(NmpcCore& m, SolvePoint& at) override {
    if (m.qp == QpState::stale) m.linearize();
    const bool real_time = m.warmth == Warmth::warm;
    if (real_time && m.qp != QpState::step_prepared) m.prepare_step(false);
    m.measure_point(at);
    return real_time ? m.real_time_step() : m.solve_qp();
  }
};

// rti_qp: one QP solved to qp_tol per control step
class RtiQpMode final : public ModeStrategy {
 public:
  void prepare(NmpcCore& m) override { m.linearize_timed(); }
  bool solve(NmpcCore& m, SolvePoint& at) override {
    if (m.qp == QpState::stale) m.linearize();
    m.measure_point(at);
    return m.solve_qp();
  }
};

// sqp: Gauss-Newton SQP, re-linearised after every QP, until the KKT
// residual is below tol_kkt or max_iterations QPs were solved
class SqpMode final : public ModeStrategy {
 public:
  void prepare(NmpcCore& m) override { m.linearize_timed(); }
  bool solve(NmpcCore& m, SolvePoint& at) override {
    if (m.qp == QpState::stale) m.linearize();
    m.measure_point(at);
    for (;;) {
      if (at.kkt <= m.p.solver.tol_kkt) return true;
      if (m.stats.sqp_iterations == m.p.solver.max_iterations) {
        at.status = SolveStatus::max_iterations;
        return true;
      }
      if (!m.solve_qp()) return false;
      // re-linearise at the new iterate for the next iteration and the check
      m.linearize();
      m.measure_point(at);
    }
  }
};

}  // namespace

std::unique_ptr<ModeStrategy> make_strategy(SolverMode mode) {
  switch (mode) {
    case SolverMode::rti: return std::make_unique<RtiMode>();
    case SolverMode::rti_qp: return std::make_unique<RtiQpMode>();
    case SolverMode::sqp: return std::make_unique<SqpMode>();
  }
  return std::make_unique<RtiMode>();
}

}  // namespace cablesim::nmpc::detail
