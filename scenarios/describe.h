// one description per setting: every section of a scenario is described
// once, here, key by key (name, unit, range, doc line; the default is the
// struct's own). three visitors walk these descriptions: the reader
// (read.cc: strict loading with located errors), the writer (write.cc: the
// resolved scenario.yaml of a run) and the key tables of docs/scenario.md
// (docs.cc). a visitor V provides:
//   number(key, double&[, applies])   integer(key, int&[, applies])
//   flag(key, bool&)                  word(key, std::string&)
//   vec3(key, Arr3&)                  quaternion(key, Arr4&)  (unit norm)
//   choice(key, E&, names)            bounds(key, BoundPair&) / bound(key, Bound&)
//   spread(key, Arr3&)   a number for every component, or 3 numbers
//   optional(key, std::optional<T>&)  (double or Arr3; absent: unset)
//   per_uav(key, std::vector<T>&, n)  (double or Arr3; absent: empty)
//   section(name, doc, T&)            list(name, doc, std::vector<T>&)
//   optional_section(name, doc, bool& present, T&)
//   compute(f): the reader runs f (a default computed from keys read before)
//   custom(key, field): a key of irregular form, read and written by
//     read_field / write_field overloads for the field's type (read.cc,
//     write.cc); the docs take its key
// keys are visited in their order in the file, so a default may depend on
// any key before it.
#pragma once

#include <vector>

#include "scenarios/keys.h"

namespace cablesim::scenario {

inline constexpr double kPi = 3.14159265358979323846;

// the default text of a key that must be given (the reader refuses its absence)
inline constexpr char kRequired[] = "required";

// principal moments of a solid body of the load's shape and mass (kg m^2)
Arr3 solid_inertia(const LoadSpec& l);

template <class V>
void describe(V& v, PhysicsSpec& p) {
  v.number({"timestep", "s", {1e-5, 0.01}, "physics step"}, p.timestep);
  v.choice({"integrator", "", {}, "MuJoCo's integrator"}, p.integrator, kIntegrators);
}

struct ShapeSection {
  LoadShape& type;
  Arr3& size;
};

template <class V>
void describe(V& v, ShapeSection s) {
  v.choice({"type", "", {}, ""}, s.type, kLoadShapes);
  v.vec3({"size", "m", {1e-3, 100}, "full extents: box x y z; cylinder [d, d, h]; sphere [d, d, d]"}, s.size);
}

template <class V>
void describe(V& v, LoadSpec& l) {
  v.number({"mass", "kg", {0.01, 1e4}, ""}, l.mass);
  ShapeSection shape{l.shape, l.size};
  v.section("shape", "", shape);
  v.compute([&] { l.inertia = solid_inertia(l); });
  v.vec3({"inertia", "kg m²", {1e-6, 1e5}, "principal moments about the CoM, load axes; triangle inequality",
          "solid body of the shape"},
         l.inertia);
  v.vec3({"com_offset", "m", {-50, 50}, "CoM in the load frame"}, l.com_offset);
  v.vec3({"position", "m", {-1e4, 1e4}, "initial load frame origin, world"}, l.position);
  v.quaternion({"quaternion", "", {-1.5, 1.5}, "initial attitude (unit norm within 1e-3, then normalised)"},
               l.quaternion);
}

// the keys of a UAV, in `uav` (the defaults of every UAV: attach is not
// one) and in each entry of `uavs`
struct UavSection {
  UavSpec& u;
  bool entry;  // an entry of uavs (attach required)
};

template <class V>
void describe(V& v, UavSection s) {
  UavSpec& u = s.u;
  v.number({"mass", "kg", {0.05, 100}, ""}, u.mass);
  v.vec3({"inertia", "kg m²", {1e-6, 100}, "principal, body axes; triangle inequality"}, u.inertia);
  v.number({"arm_length", "m", {0.02, 5}, "centre to rotor; UAVs may not start closer than the sum of their arms"},
           u.arm_length);
  v.number({"rotor_max_thrust", "N", {0.1, 1e4}, "per rotor; 4 rotors in X layout"}, u.rotor_max_thrust);
  v.number({"rotor_time_constant", "s", {0, 1}, "first-order motor lag; 0 = ideal"}, u.rotor_time_constant);
  v.number({"yaw_moment_coefficient", "N m/N", {0, 1, true}, "reaction yaw torque per N of thrust"},
           u.yaw_moment_coefficient);
  v.number({"heading", "rad", {-2 * kPi, 2 * kPi}, "reference yaw of the UAV"}, u.heading);
  v.vec3({"attach", "m", {-100, 100}, "attach point of its cable, load frame (uavs entries only)", kRequired},
         u.attach, Applies{s.entry, "the defaults of every UAV have no attach point"});
  v.number({"cable_length", "m", {0.05, 100}, ""}, u.cable_length);
}

// the ring shorthand of uavs: attach points on a horizontal circle
struct RingSpec {
  int count = 4;
  double radius = 0;
  double cable_length = 4.0;
  double height = 0;
  double angle_offset = 45;  // deg; default 180 / count
};

template <class V>
void describe(V& v, RingSpec& r) {
  v.integer({"count", "", {2, 10}, "UAVs"}, r.count);
  v.number({"radius", "m", {0, 100}, "radius of the attach points' circle", kRequired}, r.radius);
  v.number({"cable_length", "m", {0.05, 100}, "", "uav.cable_length"}, r.cable_length);
  v.number({"height", "m", {-100, 100}, "z of the circle, load frame"}, r.height);
  v.compute([&] { r.angle_offset = 180.0 / r.count; });
  v.number({"angle_offset", "deg", {-360, 360}, "angle of the first attach point", "180 / count"}, r.angle_offset);
}

template <class V>
void describe(V& v, CableSpec& c) {
  v.choice({"model", "", {}, "rigid tendon, elastic tendon, or a chain of massive segments"}, c.model, kCableModels);
  const Applies springy{c.model != CableModel::rigid, "only elastic and rope cables take stiffness and damping"};
  const Applies rope{c.model == CableModel::rope, "only rope cables take mass and segments"};
  v.number({"stiffness", "N/m", {1.0, 1e8}, "elastic, rope (whole cable)"}, c.stiffness, springy);
  v.number({"damping", "N s/m", {0.0, 1e6}, "elastic, rope"}, c.damping, springy);
  v.number({"mass", "kg", {0.0, 100}, "rope only, per cable, > 0"}, c.mass, rope);
  v.integer({"segments", "", {2, 50}, "rope only"}, c.segments, rope);
}

template <class V>
void describe(V& v, LogSpec& l) {
  v.number({"rate", "Hz", {1, 10000}, "rows per second of log.csv"}, l.rate);
}

template <class V>
void describe(V& v, WeightsSpec& w) {
  v.number({"p", "1/m²", {0, 1e8}, "load position"}, w.p);
  v.number({"v", "s²/m²", {0, 1e8}, "load velocity"}, w.v);
  v.number({"q", "1/rad²", {0, 1e8}, "load attitude (rotation vector of q_ref⁻¹ q)"}, w.q);
  v.number({"w", "s²/rad²", {0, 1e8}, "load angular velocity"}, w.w);
  v.number({"s", "", {0, 1e8}, "cable directions"}, w.s);
  v.number({"r", "s²/rad²", {0, 1e8}, "cable angular velocities"}, w.r);
  v.number({"rdot", "s⁴/rad²", {0, 1e8}, "cable angular accelerations"}, w.rdot);
  v.number({"c", "s⁶/rad²", {1e-9, 1e8}, "cable angular jerk (input)"}, w.c);
  v.number({"t", "1/N²", {1e-9, 1e8}, "cable tension (input)"}, w.t);
}

// nmpc.constraints (planning) and limits (not planning); backoff: the
// planning section's back-offs (a family backed off takes no bound here)
struct ConstraintsSection {
  ConstraintsSpec& k;
  bool planning;
  const BackoffSpec* backoff = nullptr;
};

template <class V>
void describe(V& v, ConstraintsSection s) {
  ConstraintsSpec& k = s.k;
  const BackoffSpec none;
  const BackoffSpec& b = s.backoff ? *s.backoff : none;
  const char* why = "nmpc.backoff sets this family's bound from limits; give one of the two";
  v.bounds({"tension", "N", {0, 1e5, true}, "cable tension [min, max], min < max, or false"}, k.tension,
           Applies{!b.tension, why});
  v.bounds({"thrust", "N", {0, 1e5}, "collective thrust of each UAV [min, max], min < max, or false"}, k.thrust,
           Applies{!b.thrust, why});
  v.bound({"s_z_max", "", {-1, 0, true, true}, "z of each cable direction in the load frame, or false"}, k.s_z_max,
          Applies{!b.s_z, why});
  v.bound({"sigma_max", "N", {-1e5, 0, false, true}, "thrust along the cable f_i · s_i, or false"}, k.sigma_max,
          Applies{!b.sigma, why});
  v.bound({"min_distance", "m", {0, 100, true}, "distance of each UAV from every other cable, or false"},
          k.min_distance, Applies{!b.distance, why});
  if (!s.planning) return;
  v.bound({"cable_jerk_max", "rad/s³", {0, 1e6, true}, "every component of the cable angular jerk, or false"},
          k.cable_jerk_max);
  v.bound({"tension_rate_max", "N/s", {0, 1e7, true},
           "how fast a new plan may move the commanded tension from the plan in effect, or false"},
          k.tension_rate_max);
  v.number({"state_free_time", "s", {0, 100}, "the state-only rows are free on the nodes before it"},
           k.state_free_time);
}

// nmpc.backoff (BackoffSpec): each family's margin from its limit
template <class V>
void describe(V& v, BackoffSpec& b) {
  v.optional({"tension", "N", {0, 1e5}, "plans tension in [limits min + b, limits max − b]", "none"}, b.tension);
  v.optional({"thrust", "N", {0, 1e5}, "plans thrust in [limits min + b, limits max − b]", "none"}, b.thrust);
  v.optional({"s_z", "", {0, 1, false, true}, "plans s_z ≤ limits.s_z_max − b", "none"}, b.s_z);
  v.optional({"sigma", "N", {0, 1e5}, "plans sigma ≤ limits.sigma_max − b", "none"}, b.sigma);
  v.optional({"distance", "m", {0, 100}, "plans distance ≥ limits.min_distance + b", "none"}, b.distance);
}

template <class V>
void describe(V& v, SlackSpec& s) {
  v.number({"l1", "", {0, 1e9}, "linear penalty of every soft constraint's slack"}, s.l1);
  v.number({"quadratic", "", {0, 1e9, true}, "quadratic penalty of every slack"}, s.quadratic);
}

template <class V>
void describe(V& v, SolverSpec& o) {
  v.choice({"mode", "", {}, "real-time iteration, one QP per step, or SQP"}, o.mode, kSolverModes);
  v.integer({"max_iterations", "", {1, 1000}, "SQP iterations (sqp)"}, o.max_iterations);
  v.number({"tol_kkt", "", {1e-14, 1}, "NLP KKT residual (sqp)"}, o.tol_kkt);
  v.integer({"rk4_substeps", "", {1, 20}, "RK4 steps per shooting interval"}, o.rk4_substeps);
  v.integer({"qp_max_iterations", "", {1, 1000}, "interior-point iterations per QP"}, o.qp_max_iterations);
  v.number({"qp_tol", "", {1e-14, 1}, "QP tolerances"}, o.qp_tol);
  v.flag({"qp_warm_start", "", {}, "start each QP from the shifted multipliers"}, o.qp_warm_start);
  v.integer({"fallback_steps", "", {0, 1000}, "steps on the shifted plan after a failure, then hold the pose"},
            o.fallback_steps);
  v.number({"barrier_min", "", {1e-12, 1e3}, "rti: floor of the barrier parameter"}, o.barrier_min);
  v.number({"restart_step", "", {0, 1}, "rti: a shorter Newton step restarts"}, o.restart_step);
  v.integer({"newton_steps", "", {1, 100}, "rti: Newton systems of a preparation before a restart"},
            o.newton_steps);
  v.number({"restart_floor", "", {0, 100}, "rti: 0 restarts cold (with a budget warm from 0.1); > 0 warm, "
                                           "multipliers raised to it"},
           o.restart_floor);
  v.integer({"restart_iterations", "", {1, 1000}, "rti, under a budget, steps <= half a node: a restart's "
                                                  "interior-point iterations per step, the rest in the next ones"},
            o.restart_iterations);
  v.number({"budget", "", {0, 100}, "rti: a step's computation at most this share of the period (timing measured "
                                    "or modelled); 0: none"},
           o.budget);
}

template <class V>
void describe(V& v, TimingSpec& t) {
  v.choice({"mode", "", {}, "the controller's computation takes no simulated time, its measured CPU time, or its "
                            "modelled cost"},
           t.mode, kTimingModes);
  v.number({"cpu_scale", "", {0, 1e4, true}, "simulated over measured or modelled cost (10: a computer ten times "
                                             "slower)"},
           t.cpu_scale);
}

template <class V>
void describe(V& v, IntegralAction& ia) {
  v.number({"gain", "1/s", {0, 100}, "integral action on the load position; 0 = off"}, ia.gain);
  v.number({"radius", "m", {1e-3, 1e3}, "integrates only while the error is shorter"}, ia.radius);
  v.number({"limit", "m", {0, 1e3}, "largest shift of the aim"}, ia.limit);
}

template <class V>
void describe(V& v, InnerLoopGains& g) {
  v.number({"kx", "N/m", {0, 1e6, true}, "position"}, g.kx);
  v.number({"kv", "N s/m", {0, 1e6, true}, "velocity"}, g.kv);
  v.number({"kR", "N m", {0, 1e6, true}, "attitude"}, g.kR);
  v.number({"kw", "N m s/rad", {0, 1e6, true}, "angular rate"}, g.kw);
}

template <class V>
void describe(V& v, InnerLoopSpec& il) {
  v.choice({"mode", "", {}, "position: the NMPC's position references; attitude: its thrust and attitude"},
           il.mode, kInnerLoopModes);
  v.number({"rate", "Hz", {1, 100000}, "not faster than the physics"}, il.rate);
  v.section("gains", "", il.gains);
  v.number({"max_tilt", "deg", {1, 89}, "position mode: largest tilt of the desired force"}, il.max_tilt);
}

template <class V>
void describe(V& v, VideoSpec& s) {
  v.flag({"enabled", "", {}, "render video.mp4 after the run"}, s.enabled);
  v.integer({"width", "px", {16, 7680}, "even"}, s.width);
  v.integer({"height", "px", {16, 4320}, "even"}, s.height);
  v.integer({"fps", "1/s", {1, 240}, "frames per second of simulated time"}, s.fps);
  v.choice({"camera", "", {}, "follow the formation, a fixed pose, from the top, or from the side"}, s.camera,
           kCameraModes);
  v.number({"azimuth", "deg", {-360, 360}, "follow camera heading (0: looking along world +x)"}, s.azimuth);
  v.number({"elevation", "deg", {-90, 90}, "follow camera pitch (negative: looking down)"}, s.elevation);
  const Applies fixed{s.camera == CameraMode::fixed, "only the fixed camera takes position and lookat"};
  v.vec3({"position", "m", {-1e4, 1e4}, "fixed camera eye, world"}, s.fixed_position, fixed);
  v.vec3({"lookat", "m", {-1e4, 1e4}, "fixed camera target, world"}, s.fixed_lookat, fixed);
  v.integer({"samples", "", {0, 16}, "multisample anti-aliasing (0: off)"}, s.samples);
  v.flag({"shadows", "", {}, "shadows of the lights (about half the frame rate)"}, s.shadows);
  v.integer({"crf", "", {0, 51}, "x264 constant rate factor (0: lossless)"}, s.crf);
  v.word({"preset", "", {}, "x264 preset, ultrafast … veryslow"}, s.preset);
}


// nmpc.delay: seconds, or `measured`
struct DelayField {
  NmpcSpec& n;
};

// nmpc.model: the NMPC's nominal values where they differ from the truth
struct ModelSection {
  ModelOverrides& o;
  size_t n;  // UAVs
};

template <class V>
void describe(V& v, ModelSection m) {
  ModelOverrides& o = m.o;
  v.optional({"load_mass", "kg", {0.01, 1e4}, "the NMPC's load mass (or load_mass_scale)", "truth"}, o.load_mass);
  v.optional({"load_mass_scale", "", {0.1, 10}, "the NMPC's load mass, times the truth", "1"}, o.load_mass_scale);
  v.optional({"load_inertia", "kg m²", {1e-6, 1e5}, "principal moments about the CoM; triangle inequality", "truth"},
             o.load_inertia);
  v.optional({"load_inertia_scale", "", {0.1, 10}, "the NMPC's load inertia, times the truth", "1"},
             o.load_inertia_scale);
  v.optional({"com_offset", "m", {-50, 50}, "the CoM the NMPC believes, load frame", "truth"}, o.com_offset);
  v.per_uav({"cable_length", "m", {0.05, 100}, "the NMPC's cable lengths, one per UAV", "truth"}, o.cable_length, m.n);
  v.optional({"cable_length_scale", "", {0.5, 2}, "every cable length, times the truth", "1"}, o.cable_length_scale);
  v.per_uav({"attach", "m", {-100, 100}, "the attach points the NMPC believes, load frame, one per UAV", "truth"},
            o.attach, m.n);
}

// the nmpc section; n: UAVs
struct NmpcSection {
  NmpcSpec& n;
  size_t uavs;
};

template <class V>
void describe(V& v, NmpcSection s) {
  NmpcSpec& n = s.n;
  v.number({"rate", "Hz", {0.1, 10000}, "solves per second"}, n.rate);
  v.number({"horizon", "s", {0.01, 60}, "prediction horizon h"}, n.horizon);
  v.integer({"nodes", "", {1, 200}, "shooting intervals N over the horizon"}, n.nodes);
  v.custom({"delay", "s", {0, 10}, "a solution takes effect this long after its measurement, or `measured`: after "
                                   "its feedback phase's real time", "0"},
           DelayField{n});
  v.choice({"reference_input", "", {},
            "the input of the UAV references between nodes: each node's own, or the interval's at both ends"},
           n.reference_input, kReferenceInputs);
  v.section("weights", "", n.weights);
  v.section("backoff", "margins from `limits:` the NMPC plans with (docs/scenario.md, Back-offs)", n.backoff);
  v.section("constraints", "", ConstraintsSection{n.constraints, true, &n.backoff});
  v.section("slack", "", n.slack);
  v.section("solver", "", n.solver);
  v.section("integral", "", n.integral);
  v.section("model", "", ModelSection{n.model, s.uavs});
}

// disturbances.actuators
struct RotorsField {
  std::vector<int>& rotors;
};

template <class V>
void describe(V& v, RotorLoss& l) {
  v.integer({"uav", "", {-1e6, 1e6}, "index of the UAV", kRequired}, l.uav);
  v.custom({"rotors", "", {0, 3}, "its rotors that lose thrust (0..3, docs/conventions.md), each in one entry only",
            kRequired},
           RotorsField{l.rotors});
  v.number({"effectiveness", "", {0, 1}, "share of the commanded thrust they give", kRequired}, l.effectiveness);
  v.number({"start", "s", {0, 3600}, "from this time on, before the end of the run", kRequired}, l.start);
}

template <class V>
void describe(V& v, Dropout& d) {
  v.integer({"uav", "", {-1e6, 1e6}, "index of the UAV", kRequired}, d.uav);
  v.number({"start", "s", {0, 3600}, "before the end of the run", kRequired}, d.start);
  v.number({"duration", "s", {0, 3600}, "every rotor commanded to zero on [start, start + duration); at least a "
                                         "physics step", kRequired},
           d.duration);
}

template <class V>
void describe(V& v, ActuatorDisturbances& a) {
  v.list("loss_of_effectiveness", "", a.loss_of_effectiveness);
  v.list("dropout", "", a.dropout);
}

// disturbances.aerodynamics
template <class V>
void describe(V& v, Gust& g) {
  v.number({"start", "s", {0, 3600}, "before the end of the run", kRequired}, g.start);
  v.number({"duration", "s", {0, 60}, "at least two physics steps, ending by the end of the run", kRequired},
           g.duration);
  v.vec3({"amplitude", "m/s", {-100, 100}, "peak wind, world, not zero", kRequired}, g.amplitude);
}

template <class V>
void describe(V& v, Turbulence& t) {
  v.spread({"intensity", "m/s", {0, 50}, "standard deviation per world axis, not all zero", kRequired}, t.intensity);
  v.spread({"length_scale", "m", {0.1, 1e4}, "Dryden length scale per axis", kRequired}, t.length_scale);
  v.number({"airspeed", "m/s", {0.1, 200}, "carries the frozen field past the vehicle", kRequired}, t.airspeed);
}

template <class V>
void describe(V& v, AeroDisturbances& a) {
  v.number({"density", "kg/m³", {0, 2000}, "medium density (air: 1.2)"}, a.density);
  v.number({"viscosity", "Pa s", {0, 1}, "medium viscosity (air: 1.8e-5)"}, a.viscosity);
  v.vec3({"wind", "m/s", {-100, 100}, "constant wind, world"}, a.wind);
  v.list("gusts", "1-cosine gusts", a.gusts);
  v.optional_section("turbulence", "Dryden-type turbulence; absent: off", a.turbulence.enabled, a.turbulence);
}

// disturbances.sensing
struct NoiseField {
  std::array<NoiseSpec, kMeasuredStates>& noise;
};

template <class V>
void describe(V& v, SensingDisturbances& sn) {
  v.number({"delay", "s", {0, 1}, "age of every measurement, whole physics steps (at least one if not 0)"},
           sn.delay);
  v.custom({"noise", "", {}, "`{STATE: {bias, std}}`, see below", "off"}, NoiseField{sn.noise});
}

template <class V>
void describe(V& v, ComputationDisturbances& c) {
  v.number({"skip_probability", "", {0, 1, false, true}, "chance that a due NMPC update is skipped"},
           c.skip_probability);
}

template <class V>
void describe(V& v, Disturbances& d) {
  v.section("actuators", "", d.actuators);
  v.section("aerodynamics", "", d.aerodynamics);
  v.section("sensing", "", d.sensing);
  v.section("computation", "", d.computation);
}


// a section whose checks need the rest of the scenario (the reader's
// check_read overloads); the keys are the section's own
template <class T>
struct InScenario {
  T& x;
  const Scenario& s;
};

template <class V, class T>
void describe(V& v, InScenario<T> c) {
  describe(v, c.x);
}

template <class V>
void describe(V& v, InScenario<NmpcSpec> c) {
  describe(v, NmpcSection{c.x, c.s.uavs.size()});
}

template <class V>
void describe(V& v, InScenario<Disturbances> d) {
  v.section("actuators", "", InScenario<ActuatorDisturbances>{d.x.actuators, d.s});
  v.section("aerodynamics", "", InScenario<AeroDisturbances>{d.x.aerodynamics, d.s});
  v.section("sensing", "", InScenario<SensingDisturbances>{d.x.sensing, d.s});
  v.section("computation", "", InScenario<ComputationDisturbances>{d.x.computation, d.s});
}

// the top level's keys of irregular form
struct SeedField {
  unsigned& seed;
};
struct UavsField {
  Scenario& s;
};
struct DirectionsField {
  Scenario& s;
};
struct ReferenceField {
  Scenario& s;
};
// controller: a word, or a map of its type and that controller's settings
struct ControllerField {
  Scenario& s;
};

template <class V>
void describe(V& v, GeometricGainsSpec& g) {
  v.number({"position_frequency", "rad/s", {0.01, 100}, "natural frequency of the load's translation"},
           g.position_frequency);
  v.number({"position_damping", "", {0.05, 10}, "damping ratio of the load's translation"}, g.position_damping);
  v.number({"attitude_frequency", "rad/s", {0.01, 100}, "natural frequency of the load's rotation"},
           g.attitude_frequency);
  v.number({"attitude_damping", "", {0.05, 10}, "damping ratio of the load's rotation"}, g.attitude_damping);
  v.number({"max_position_error", "m", {0.01, 1e3}, "the load's position error is clipped to this length"},
           g.max_position_error);
}

// the keys of controller: {type: geometric, ...} besides type
template <class V>
void describe(V& v, GeometricSpec& g) {
  v.number({"rate", "Hz", {1, 10000}, "steps of the controller"}, g.rate);
  v.number({"tension_floor", "N", {0, 1e4, true}, "least vertical pull of every cable"}, g.tension_floor);
  v.section("gains", "", g.gains);
}

// the keys of controller: {type: python, ...} besides type
template <class V>
void describe(V& v, PythonSpec& p) {
  v.word({"module", "", {}, "the Python module of the controller (a dotted name)", kRequired}, p.module);
  v.word({"class", "", {}, "its class: made with the controller's info dict, its step(obs) returns the commands",
          kRequired},
         p.class_name);
  v.word({"path", "", {}, "folder put first on Python's path, relative to the scenario file",
          "the scenario file's folder"},
         p.path);
  v.number({"rate", "Hz", {1, 10000}, "steps of the controller"}, p.rate);
  v.choice({"mode", "", {}, "its commands: position (p, v, a, cable force) or attitude (thrust, attitude, body "
                            "rate)"},
           p.mode, kCommandKinds);
  v.number({"delay", "s", {0, 1}, "from the measurement (timing measured or modelled: from the end of the "
                                  "computation) to the command taking effect"},
           p.delay);
  v.integer({"preview", "", {1, 1000}, "nodes of the reference window given to each step"}, p.preview);
  v.number({"preview_dt", "s", {1e-4, 10}, "spacing of the reference window's nodes"}, p.preview_dt);
}

template <class V>
void describe(V& v, Scenario& s) {
  v.word({"name", "", {}, "a word (letters, digits, no / or spaces): names the default output folder out/NAME/"},
         s.name);
  v.number({"duration", "s", {1e-3, 3600}, "simulated time"}, s.duration);
  v.custom({"seed", "", {0, 2147483647}, "seeds every random number of the run", "1"}, SeedField{s.seed});
  v.section("physics", "", s.physics);
  v.optional({"ground_height", "m", {-1e4, 1e4}, "z of the floor plane; absent: no floor; the load starts above it",
              "none"},
             s.ground_height);
  v.section("load", "", s.load);
  v.custom({"uavs", "", {}, "2 to 10 UAVs: a list of `uav` keys with attach, or {ring: ...}; `uav`: the defaults "
                            "of every UAV", kRequired},
           UavsField{s});
  v.section("cable", "", s.cable);
  v.custom({"initial_cable_directions", "", {}, "`vertical` or one unit vector s_i per UAV (UAV to attach point, "
                                                "world); the cables start taut along them", "vertical"},
           DirectionsField{s});
  v.section("log", "", s.log);
  v.custom({"controller", "", {}, "`nmpc` (the NMPC and the inner loops), `hover` (every UAV holding its hover "
                                  "thrust), `geometric` (docs/geometric_controller.md), or {type: WORD, ...} with "
                                  "that controller's settings (controller.geometric, controller.python below)",
            "nmpc"},
           ControllerField{s});
  v.custom({"reference", "", {}, "the load's set point, waypoints, CSV file or shape, see below", "hold the initial pose"},
           ReferenceField{s});
  v.section("nmpc", "", InScenario<NmpcSpec>{s.nmpc, s});
  v.section("timing", "", s.timing);
  v.section("limits", "", ConstraintsSection{s.limits, false});
  v.compute([&] { apply_backoff(s.nmpc.backoff, s.limits, s.nmpc.constraints); });
  v.section("inner_loop", "", InScenario<InnerLoopSpec>{s.inner_loop, s});
  v.section("disturbances", "", InScenario<Disturbances>{s.disturbances, s});
  v.section("video", "", s.video);
}

}  // namespace cablesim::scenario
