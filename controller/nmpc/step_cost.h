// a deterministic model of what one control step of the NMPC costs (s), from
// the work it counted (SolveStats: linearisations and Newton systems of the
// preparation and of the feedback): the same step costs the same on every
// machine and in every run, which the modelled timing of the closed loop
// (sim/compute_timing.h) and its tests need. the per-unit times are
// calibrated on bench_nmpc (docs/speed.md, "The cost model") at N = 20 for
// every team size and scale linearly with the horizon's nodes.
#pragma once

#include "controller/nmpc/nmpc.h"

namespace cablesim::nmpc {

struct StepCostModel {
  double linearization_s = 0;  // s, one linearisation of the horizon (QP data at the iterate)
  double newton_s = 0;         // s, one Newton system (factorisation and its sweeps)
  double prepare_s = 0;        // s, the rest of a preparation (shift, reference, vector sweeps)
  double feedback_s = 0;       // s, a feedback's fixed part (the real-time step's forward sweep)

  // calibrated for `uavs` cables (2..10, clamped) and `nodes` shooting intervals
  static StepCostModel calibrated(int uavs, int nodes);
  // modelled cost (s) of the last preparation and of the feedback of st
  double prepare_cost(const SolveStats& st) const;
  double feedback_cost(const SolveStats& st) const;
};

}  // namespace cablesim::nmpc
