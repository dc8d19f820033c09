#include "controller/nmpc/step_cost.h"

#include <algorithm>

namespace cablesim::nmpc {

namespace {

// per-unit thread CPU times (us) at N = 20 by team size, 2..10 UAVs:
// linearisation, Newton system, the preparation's and the feedback's fixed
// parts. fitted by tools/calibrate_step_cost.py to bench_nmpc --csv (the
// native build, 2000 steps of the paper's manoeuvre per size) on the
// development machine (docs/speed.md, "The cost model")
struct Units {
  double linearization, newton, prepare, feedback;
};
constexpr Units kUnits[] = {
    {184.2, 199.3, 0.0, 27.9},  // 2 UAVs
    {265.1, 310.9, 0.0, 40.1},  // 3
    {335.1, 455.8, 0.0, 53.1},  // 4
    {429.6, 655.0, 0.0, 68.3},  // 5
    {530.7, 850.7, 0.0, 82.1},  // 6
    {646.6, 1167.9, 0.0, 99.0},  // 7
    {773.8, 1440.2, 0.0, 115.3},  // 8
    {913.0, 1707.7, 0.0, 134.2},  // 9
    {1057.8, 2071.8, 0.0, 154.6},  // 10
};
constexpr int kCalibratedNodes = 20;

}  // namespace

StepCostModel StepCostModel::calibrated(int uavs, int nodes) {
  const Units& u = kUnits[std::clamp(uavs, 2, 10) - 2];
  // every stage does the same work: linear in the nodes
  const double s = 1e-6 * nodes / kCalibratedNodes;
  return {s * u.linearization, s * u.newton, s * u.prepare, s * u.feedback};
}

double StepCostModel::prepare_cost(const SolveStats& st) const {
  return prepare_s + linearization_s * st.prepare_linearizations + newton_s * st.prepare_newton;
}

double StepCostModel::feedback_cost(const SolveStats& st) const {
  return feedback_s + linearization_s * st.feedback_linearizations + newton_s * st.feedback_newton;
}

}  // namespace cablesim::nmpc
