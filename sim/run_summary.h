// what a run reports: the typed figures that run_scenario returns and that
// summary.json is written from (summary_json). units in the names or beside
// them; positions and velocities are of the truth, in the world frame.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "controller/nmpc/nmpc.h"
#include "platform/huge_pages.h"
#include "sim/physics.h"

namespace cablesim::sim {

// ok: ran to the end; crashed: the load or a UAV hit the floor or UAVs collided;
// diverged: NaN or MuJoCo instability; interrupted: stopped by the user;
// io_error: a file of the run could not be written (the reason names it and
// why; the files keep their whole rows up to the failure)
enum class RunStatus { ok, crashed, diverged, interrupted, io_error };
const char* status_name(RunStatus s);

// which constraint a normalised margin belongs to
enum class Limit { tension, thrust, s_z, sigma, distance, count };
inline constexpr int kLimits = static_cast<int>(Limit::count);
const char* limit_name(Limit l);

// errors of the load's CoM pose to the reference at four instants: the first
// physics step, the first at or after 5 s and 10 s, the last (NaN if the run
// ended before)
struct ErrorSamples {
  double initial = 0, t5 = 0, t10 = 0, final = 0;
};

// summary.json "tracking"
// summary.json "tracking.moving": while the reference moves (sim/tracking_figures.h)
struct MovingTracking {
  double position_rms_m = 0, position_max_m = 0;      // m
  double attitude_rms_deg = 0, attitude_max_deg = 0;  // deg
  double lag_s = 0;                     // s, the delay that best aligns the load's path with the reference
  double after_stop_position_max_m = 0;  // m, largest error once it stopped for good (NaN: it never did)
};

struct TrackingSummary {
  ErrorSamples position_error_m;    // m
  ErrorSamples attitude_error_deg;  // deg, angle of the relative rotation
  double max_speed_horizontal = 0;  // m/s, load CoM, |(vx, vy)|
  double max_speed_vertical = 0;    // m/s, load CoM, |vz|
  // s, the first instant at which the position and the attitude error are both
  // at most 20 % of their initial values (NaN: never); the speed figure that
  // `cablesim calibrate` prices its back-offs in
  double time_to_20pct_s = 0;
  std::optional<MovingTracking> moving;  // a reference that moves (absent for a set point)
};

// summary.json "constraints": extremes over every physics step and cable, UAV
// or pair (+-inf when there was no step)
struct ConstraintSummary {
  double tension_min_N = 0, tension_max_N = 0;  // N, cable tensions
  double thrust_min_N = 0, thrust_max_N = 0;    // N, collective UAV thrusts
  double s_z_max = 0;                           // z of a cable direction in the load frame
  double sigma_max_N = 0;                       // N, thrust dotted with the cable direction
  double distance_min_m = 0;                    // m, UAV to another UAV's cable
  double violation_fraction = 0;                // of the steps, some margin < 0
  long slack_events = 0;                        // a cable going slack
  double slack_time_s = 0;                      // s with at least one slack cable
  double slack_longest_s = 0;                   // s, longest slack interval of a cable
  double slack_depth_max_m = 0;                 // m, cable length minus span of a slack cable
  double margin_min = 0;                        // smallest normalised margin (run_metrics.h)
  std::array<bool, kLimits> violated{};         // by Limit: some step's margin < 0
};

// summary.json "nmpc" (the solve count is RunSummary::nmpc_solves)
struct NmpcSummary {
  // ms, wall time of prepare + feedback over the solves (NaN without solves)
  double time_median_ms = 0, time_p99_ms = 0, time_max_ms = 0;
  std::array<long, 5> status_counts{};  // solves by nmpc::SolveStatus
  long fallbacks = 0;                   // solves whose plan was a fallback
};

// summary.json "controller": the flight controller and the measured thread
// CPU time of its steps (ms; NaN without steps)
struct ControllerSummary {
  std::string name;
  long steps = 0;
  double step_cpu_median_ms = 0, step_cpu_p99_ms = 0, step_cpu_max_ms = 0;
};

// summary.json "disturbances", for runs with disturbances or a model mismatch
struct DisturbanceSummary {
  bool nmpc_model_mismatch = false;  // scenario nmpc.model differs from the truth
  double wind_speed_mean = 0;        // m/s, over the physics steps
  double wind_speed_max = 0;         // m/s
  double actuator_fault_time = 0;    // s with a rotor below full effectiveness
  // closed-loop runs only (with nmpc_updates = RunSummary::nmpc_solves)
  struct ClosedLoopFigures {
    double measurement_delay = 0;  // s, of the controllers' measurements
    long skipped_updates = 0;      // NMPC updates that were due and skipped
  };
  std::optional<ClosedLoopFigures> closed_loop;
};

// median, p99 and max of a figure over the NMPC's steps
struct Quantiles {
  double median = 0, p99 = 0, max = 0;
};

// summary.json "timing": the flight controller's computation on the simulated
// clock (scenario timing; sim/compute_timing.h), for closed-loop runs
struct TimingSummary {
  std::string mode;               // ideal, measured or modelled
  double cpu_scale = 1;
  long steps = 0;                 // the flight controller's steps fed back
  long overruns = 0;              // periods whose feedback and next preparation took longer than the period
  long skipped_ticks = 0;         // control ticks that passed while the processor was busy
  double effective_rate_hz = 0;   // steps per simulated second
  Quantiles compute_ms;           // ms, a step's computation on the simulated clock (0 under ideal)
  Quantiles cpu_ms;               // ms, its thread CPU time on this computer
  Quantiles model_ms;             // ms, its modelled cost (nmpc::StepCostModel), before cpu_scale
};

struct RunSummary {
  RunStatus status = RunStatus::ok;
  std::string reason;          // what ended the run early, if anything
  double duration = 0;         // s, the scenario's
  double simulated_time = 0;   // s
  double wall_time = 0;        // s
  std::string mujoco_version;
  WarningCounts warnings;      // every MuJoCo warning of the run
  // summary.json "memory": RunOptions::huge_pages, and what it gave (a
  // default report when it is off)
  bool huge_pages = false;
  platform::HugePageReport pages;
  TrackingSummary tracking;
  ConstraintSummary constraints;
  // NMPC solves, and those whose status was not success (0 for the open-loop hover)
  long nmpc_solves = 0, nmpc_failures = 0;
  NmpcSummary nmpc;
  ControllerSummary controller;
  std::optional<DisturbanceSummary> disturbances;
  std::optional<TimingSummary> timing;

  // simulated over wall time (0 without wall time)
  double real_time_factor() const { return wall_time > 0 ? simulated_time / wall_time : 0; }
};

// the text of summary.json
std::string summary_json(const RunSummary& r);

}  // namespace cablesim::sim
