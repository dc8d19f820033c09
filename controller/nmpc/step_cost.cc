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
    {184.7, 254.4, 0.0, 30.6},   // 2 UAVs
    {276.0, 425.5, 0.0, 44.6},   // 3
    {352.1, 582.0, 0.0, 61.4},   // 4
    {452.2, 814.6, 0.0, 75.1},   // 5
    {528.1, 1048.4, 0.0, 83.0},  // 6
    {746.4, 1337.8, 0.9, 109.7}, // 7
    {748.6, 1813.2, 0.0, 126.8}, // 8
    {1091.2, 2120.2, 0.0, 158.3},  // 9
    {1125.9, 2885.8, 0.0, 193.1},  // 10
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
