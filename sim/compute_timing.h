// the controller's computation on the simulated clock (scenario section
// timing). a controller step is a preparation, which needs no measurement,
// and a feedback, from the measurement at a control tick to the plan; on one
// core the preparation of step k + 1 runs after the feedback of step k:
//
//   tick t_k: measurement, feedback k   [t_k, t_k + f_k]   plan k takes effect at its end
//   preparation k + 1                   p_{k+1} seconds, after it (run as late as it can)
//   tick t_{k+1}: the first tick at which the preparation is done
//
// the ticks that pass meanwhile are skipped (the UAVs keep flying the last
// plan). the closed loop asks at every control tick whether a step may be
// prepared (due: the processor would be free again, as predicted from the
// last preparation's cost), prepares it and then asks whether its
// preparation is done (ready): if not, the feedback waits for the first tick
// at which it is, and the step is prepared again for that tick as part of
// its feedback (a preparation that misses its tick). ideal: every cost is
// 0, so every tick is due and ready (computation takes no simulated time).
// never allocates; times in s on the simulated clock.
#pragma once

#include "scenarios/scenario.h"

namespace cablesim::sim {

// thread CPU time of the calling thread (s; CLOCK_THREAD_CPUTIME_ID): not the
// time it waited for a core
double thread_cpu_seconds();

class ComputeTiming {
 public:
  // the scenario's timing section; period: s between control ticks
  ComputeTiming(const scenario::TimingSpec& spec, double period);

  scenario::TimingMode mode() const { return mode_; }
  // the simulated cost (s) of a phase that took cpu_s of thread CPU time and
  // whose modelled cost is model_s: 0 (ideal), cpu_s or model_s times cpu_scale
  double cost(double cpu_s, double model_s) const;

  // a step's preparation is waiting for its feedback
  bool pending() const { return pending_; }
  // control tick t: may a step be prepared for it? false: the processor is
  // still busy with the last step (feedback and the next preparation, as
  // predicted from the last one's cost), the tick is skipped
  bool due(double t);
  // the step prepared at tick t, its preparation costing cost_s
  void prepared(double t, double cost_s);
  // control tick t with a step pending: is its preparation done? false: the
  // tick is skipped
  bool ready(double t);
  // the feedback at tick t, costing cost_s (a preparation made again for
  // this tick included): the time its computation ends, when its plan can
  // take effect. the next preparation is predicted to cost as much as the
  // last one, at most next_prepare_max (s: a controller that bounds its
  // work per period says how much is left for it)
  double fed_back(double t, double cost_s, double next_prepare_max = 1e300);

  // simulated start of the pending (or last) step's preparation
  double step_start() const { return start_; }
  // steps fed back; overruns: control periods whose work on the core (a
  // step's feedback and the next step's preparation) took longer than the
  // period, so that the next step missed its tick; control ticks skipped
  // (not due or not ready)
  long steps() const { return steps_; }
  long overruns() const { return overruns_; }
  long skipped_ticks() const { return skipped_; }

 private:
  scenario::TimingMode mode_;
  double scale_, period_;
  bool pending_ = false;
  double free_at_ = -1e300;      // end of the last feedback
  double last_tick_ = -1e300;    // tick of the last feedback
  double next_prepare_ = 0;      // predicted cost of the next preparation (the last one's)
  double start_ = 0, prepared_at_ = 0, prepare_cost_ = 0, last_feedback_ = 0;
  long steps_ = 0, overruns_ = 0, skipped_ = 0;
};

}  // namespace cablesim::sim
