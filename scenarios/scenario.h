// the scenario: every input of a run, loaded from YAML and validated.
// units are SI; frames: world (z up), load body frame (origin at the load's
// geometric centre), UAV body frame (origin at its centre of mass, z = thrust).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/video_spec.h"

namespace cablesim::scenario {

using Arr3 = std::array<double, 3>;
using Arr4 = std::array<double, 4>;

enum class Integrator { euler, rk4, implicit };
enum class LoadShape { box, cylinder, sphere };
enum class CableModel { rigid, elastic, rope };

struct PhysicsSpec {
  double timestep = 0.001;            // s
  Integrator integrator = Integrator::rk4;
};

struct LoadSpec {
  double mass = 4.0;                  // kg
  LoadShape shape = LoadShape::box;
  Arr3 size{1.414, 1.414, 0.2};       // m, full extents (box: x y z; cylinder: diameter diameter height; sphere: diameter)
  Arr3 inertia{0, 0, 0};              // kg m^2, principal moments about the CoM (load axes)
  Arr3 com_offset{0, 0, 0};           // m, CoM in the load frame
  Arr3 position{0, 0, 0};             // m, world, initial position of the load frame origin
  Arr4 quaternion{1, 0, 0, 0};        // w x y z, initial attitude, load to world
};

struct UavSpec {
  double mass = 1.0;                  // kg
  Arr3 inertia{0.01, 0.01, 0.02};     // kg m^2, principal, body axes
  double arm_length = 0.2;            // m, centre to rotor
  double rotor_max_thrust = 12.0;     // N per rotor
  double rotor_time_constant = 0.0;   // s, first-order motor lag; 0 = ideal
  double yaw_moment_coefficient = 0.016;  // N m of yaw torque per N of thrust
  Arr3 attach{0, 0, 0};               // m, attach point of its cable, load frame
  double cable_length = 4.0;          // m
  double heading = 0.0;               // rad, reference yaw of the UAV (world)
};

struct CableSpec {
  CableModel model = CableModel::rigid;
  double stiffness = 20000;           // N/m, elastic and rope
  double damping = 50;                // N s/m, elastic and rope
  double mass = 0.0;                  // kg per cable, rope only
  int segments = 10;                  // rope only
};

struct LogSpec {
  double rate = 100;                  // Hz, rows per second of the time-series log
};

// how the UAVs are flown: the closed loop of the NMPC and the geometric inner
// loops, the open-loop hover stand-in (each UAV holds its static hover
// thrust), or the cooperative geometric controller of the load
// (docs/geometric_controller.md) over the inner loops in position mode, or
// a Python class (docs/python.md) over the inner loops in the mode it names
enum class ControllerKind { nmpc, hover, geometric, python };

// the settings of the cooperative geometric controller (controller: {type:
// geometric, ...}); its load and cables are the NMPC's nominal model (nmpc.model)
struct GeometricGainsSpec {
  double position_frequency = 1.2;    // rad/s, closed-loop load translation
  double position_damping = 1.0;
  double attitude_frequency = 1.5;    // rad/s, closed-loop load rotation
  double attitude_damping = 1.0;
  double max_position_error = 3.0;    // m, the position error is clipped to it
};

struct GeometricSpec {
  double rate = 100;                  // Hz, steps of the controller
  double tension_floor = 5;           // N, least vertical pull of every cable
  GeometricGainsSpec gains;
};

// which commands a Python controller returns, and so which inner loop flies them
enum class CommandKind { position, attitude };

// the settings of a Python controller (controller: {type: python, ...}) and
// of the lockstep loop's (docs/python.md): an object of class class_name of
// module, stepped at rate with the measured state, the reference over a
// preview window and the time, returning one command per UAV
struct PythonSpec {
  std::string module;                 // the module imported (a dotted name)
  std::string class_name;             // key `class`: made with the controller's info dict
  // the folder put first on Python's path (absolute once read: given
  // relative to the scenario file's folder, which is the default)
  std::string path;
  double rate = 100;                  // Hz, steps of the controller
  CommandKind mode = CommandKind::position;
  double delay = 0;                   // s, from the measurement (or the computation's end) to the command taking effect
  int preview = 1;                    // nodes of the reference window, at t + k preview_dt
  double preview_dt = 0.1;            // s
};

// a pose of the load's centre of mass to reach at time t (world), with the
// optional velocities there (unset: zero; min_jerk and hermite only)
struct Waypoint {
  double t = 0;                       // s
  Arr3 position{0, 0, 0};             // m, world, load CoM
  Arr4 quaternion{1, 0, 0, 0};        // w x y z, load to world
  std::optional<Arr3> velocity;       // m/s, world
  std::optional<Arr3> angular_velocity;  // rad/s, load frame
};

// how waypoints are joined: min_jerk: quintic blends with the waypoints'
// velocities and zero acceleration there; hermite: cubic blends through the
// waypoints' velocities (C1); spline: the C2 cubic spline with zero velocity
// at the ends (attitude: the spline of the rotation vectors from the first
// attitude, continuous angular velocity); min_snap: 7th-order blends between
// waypoints at rest, zero velocity, acceleration and jerk at both ends (no
// waypoint velocities)
enum class Interpolation { min_jerk, hermite, spline, min_snap };

// an analytic path at constant height center[2] (world), started from rest by
// a smooth ramp of its speed: circle of `radius` about center, starting at
// center + [radius, 0, 0]; figure_eight: Gerono's lemniscate x = a/2 sin(th),
// y = b/2 sin(2 th) about center, size [a, b]. th advances 2 pi per period.
enum class ShapeKind { none, circle, figure_eight };
struct ShapeSpec {
  ShapeKind kind = ShapeKind::none;
  Arr3 center{0, 0, 0};               // m, world
  double radius = 1;                  // m (circle)
  std::array<double, 2> size{2, 1};   // m, full extents in x and y (figure_eight)
  double period = 10;                 // s, one lap at full speed
  double start = 0;                   // s, time the ramp starts
  double ramp = 0;                    // s, smooth speed ramp from rest to full
  bool tangent = false;               // attitude: yaw along the path (else fixed)
  Arr4 quaternion{1, 0, 0, 0};        // w x y z, the fixed attitude, or the one yawed along the path
};

struct ReferenceSpec {
  std::vector<Waypoint> waypoints;    // one entry: a constant set point
  Interpolation interpolation = Interpolation::min_jerk;
  std::string file;                   // the CSV the waypoints were read from (absolute), or empty
  ShapeSpec shape;                    // a shape in place of the waypoints
  double tension = 0;                 // N, reference of every cable's tension
};

// the NMPC's nominal model where it differs from the simulated truth (model
// mismatch, key nmpc.model). an unset field is the truth; a value and its
// scale factor exclude each other. kept as given so that to_yaml writes it back.
struct ModelOverrides {
  std::optional<double> load_mass;           // kg
  std::optional<double> load_mass_scale;     // times the true mass
  std::optional<Arr3> load_inertia;          // kg m^2, principal moments about the CoM (load axes)
  std::optional<double> load_inertia_scale;  // times the true inertia
  std::optional<Arr3> com_offset;            // m, CoM in the load frame
  std::vector<double> cable_length;          // m, one per UAV; empty: the truth
  std::optional<double> cable_length_scale;  // times every true length
  std::vector<Arr3> attach;                  // m, load frame, one per UAV; empty: the truth
  bool any() const;
};

// integral action on the load's position (key nmpc.integral): the NMPC aims at
// the reference plus gain x the integral of (reference - measured position),
// world frame, so that a steady unmodelled force (wind, a wrong mass) leaves no
// steady offset. the error is integrated only while it is shorter than radius
// (not during the transit), and the shift is capped at limit (the integral
// held there: no windup). gain 0 turns it off.
struct IntegralAction {
  double gain = 0;                    // 1/s
  double radius = 0.5;                // m
  double limit = 1.0;                 // m
};

// weights of the NMPC's squared errors to the reference, one per block
// (nmpc.weights; the NMPC's WeightParams documents each block)
struct WeightsSpec {
  double p = 200, v = 200, q = 500, w = 50, s = 50, r = 100, rdot = 10;
  double c = 1, t = 1;  // inputs: cable angular jerk, tension
};

// a bound pair or a single bound that may be switched off (`false` in YAML)
struct BoundPair {
  bool enabled = true;
  double min = 0, max = 0;
};
struct Bound {
  bool enabled = true;
  double value = 0;
};

// the constraint keys shared by nmpc.constraints (what the NMPC plans with)
// and limits (what the truth is judged by); cable_jerk_max,
// tension_rate_max and state_free_time only plan
struct ConstraintsSpec {
  BoundPair tension{true, 5.0, 40.0};   // N, cable tension
  BoundPair thrust{true, 2.0, 40.0};    // N, collective thrust of each UAV
  Bound s_z_max{true, -0.3};            // z of the cable direction in the load frame, in (-1, 0)
  Bound sigma_max{true, -10.0};         // N, thrust along the cable, < 0
  Bound min_distance{true, 1.0};        // m, UAV to every other cable
  Bound cable_jerk_max{true, 50.0};     // rad/s^3, planning only
  Bound tension_rate_max{false, 0.0};   // N/s, planning only
  double state_free_time = 0.2;         // s, planning only
};

// nmpc.backoff: margins by which the NMPC's bounds of a family are tightened
// relative to `limits:` (absent: the family plans with nmpc.constraints).
// each margin is >= 0 and in the family's unit:
//   tension  N   plans [limits.tension.min + b, limits.tension.max - b]
//   thrust   N   plans [limits.thrust.min + b, limits.thrust.max - b]
//   s_z      -   plans s_z <= limits.s_z_max - b
//   sigma    N   plans sigma <= limits.sigma_max - b
//   distance m   plans distance >= limits.min_distance + b
struct BackoffSpec {
  std::optional<double> tension, thrust, s_z, sigma, distance;
  bool any() const;
};

// penalty of every soft constraint's slack: l1 sigma + quadratic sigma^2 / 2
struct SlackSpec {
  double l1 = 1000.0;
  double quadratic = 100.0;
};

enum class SolverMode { rti, rti_qp, sqp };

// nmpc.solver (the NMPC's SolverParams documents each field)
struct SolverSpec {
  SolverMode mode = SolverMode::rti;
  int max_iterations = 50;
  double tol_kkt = 1e-6;
  int rk4_substeps = 1;
  int qp_max_iterations = 50;
  double qp_tol = 1e-9;
  bool qp_warm_start = false;
  int fallback_steps = 3;
  double barrier_min = 1e-7;
  double restart_step = 0.9;
  int newton_steps = 3;
  double restart_floor = 0.0;
  int restart_iterations = 2;         // per step, under a budget
  double budget = 0.9;                // of the control period (timing measured or modelled); 0: none
};

enum class ReferenceInput { node, interval };

struct NmpcSpec {
  double rate = 100;                  // Hz
  bool delay_measured = false;        // apply each solution after its real solve time
  double delay = 0;                   // s, fixed delay (when not measured)
  double horizon = 2.0;               // s
  int nodes = 20;                     // shooting intervals over the horizon
  // the input the UAV references of a shooting interval are made with:
  // every node's own (node) or the interval's at both of its ends (interval)
  ReferenceInput reference_input = ReferenceInput::node;
  WeightsSpec weights;
  BackoffSpec backoff;
  // what the NMPC plans with; a family with a back-off holds the limits
  // tightened by it (apply_backoff)
  ConstraintsSpec constraints;
  SlackSpec slack;
  SolverSpec solver;
  IntegralAction integral;
  ModelOverrides model;               // as given in nmpc.model
};

enum class InnerLoopMode { position, attitude };

struct InnerLoopGains {
  double kx = 16.0;   // N/m, position
  double kv = 6.4;    // N s/m, velocity
  double kR = 2.5;    // N m, attitude
  double kw = 0.32;   // N m s/rad, angular rate
};

struct InnerLoopSpec {
  InnerLoopMode mode = InnerLoopMode::attitude;
  double rate = 500;                  // Hz
  InnerLoopGains gains;
  double max_tilt = 60;               // deg, position mode: largest tilt of the desired force
};

// ---- disturbances: unmodelled dynamics for stress tests, all off by default.
// times are simulated time (s); uav and rotor indices as in docs/conventions.md.

// rotors of one UAV that keep only a fraction of their thrust from `start` on
struct RotorLoss {
  int uav = 0;
  std::vector<int> rotors;            // 0..3, distinct
  double effectiveness = 1.0;         // thrust kept, [0, 1]
  double start = 0;                   // s
};

// every rotor of one UAV commanded to zero on [start, start + duration)
struct Dropout {
  int uav = 0;
  double start = 0;                   // s
  double duration = 0;                // s
};

struct ActuatorDisturbances {
  std::vector<RotorLoss> loss_of_effectiveness;
  std::vector<Dropout> dropout;
};

// a 1-cosine gust: amplitude (1 - cos(2 pi (t - start) / duration)) / 2 on
// [start, start + duration], zero outside
struct Gust {
  double start = 0;                   // s
  double duration = 1;                // s
  Arr3 amplitude{0, 0, 0};            // m/s, world, peak wind
};

// Dryden-type turbulence, per world axis a first-order Gauss-Markov process
// with standard deviation `intensity` and correlation time length_scale / airspeed
struct Turbulence {
  bool enabled = false;
  Arr3 intensity{0, 0, 0};            // m/s, standard deviation per world axis
  Arr3 length_scale{0, 0, 0};         // m, Dryden length scale per axis
  double airspeed = 0;                // m/s, airspeed that carries the frozen field past the vehicle
};

// MuJoCo's fluid model (inertia-box approximation of every body) in a medium
struct AeroDisturbances {
  double density = 0;                 // kg/m^3 (mjOption.density)
  double viscosity = 0;               // Pa s (mjOption.viscosity)
  Arr3 wind{0, 0, 0};                 // m/s, world, constant part
  std::vector<Gust> gusts;
  Turbulence turbulence;
};

// the measured states the bridge hands to the NMPC (load, cables) and the inner
// loops (UAVs). units and frames of the bias and std of each:
//   load_p m, load_v m/s (world); load_q rad (rotation vector, load frame);
//   load_omega rad/s (load frame); cable_s added to s before normalising
//   (world, rad for small values); cable_r rad/s, cable_rdot rad/s^2 (world);
//   uav_p m, uav_v m/s (world); uav_q rad (body frame); uav_omega rad/s (body)
enum class MeasuredState { load_p, load_v, load_q, load_omega, cable_s, cable_r, cable_rdot,
                           uav_p, uav_v, uav_q, uav_omega, count };
inline constexpr int kMeasuredStates = static_cast<int>(MeasuredState::count);
// the key of a measured state in disturbances.sensing.noise
const char* measured_state_name(MeasuredState m);

// Gaussian noise: every sample is bias + sigma * N(0, 1) per component, drawn
// independently every physics step
struct NoiseSpec {
  Arr3 bias{0, 0, 0};
  Arr3 sigma{0, 0, 0};                // standard deviation (key `std`)
  bool any() const;
};

struct SensingDisturbances {
  double delay = 0;                   // s, age of every measurement (rounded to whole physics steps)
  std::array<NoiseSpec, kMeasuredStates> noise{};  // by MeasuredState
};

struct ComputationDisturbances {
  double skip_probability = 0;        // chance that an NMPC update is skipped, [0, 1)
};

// how the controller's computation maps onto simulated time (timing): ideal,
// it takes none; measured, its thread CPU time times cpu_scale; modelled, a
// deterministic cost of its counted work (Newton systems, linearisations)
// calibrated per team size, times cpu_scale (sim/compute_timing.h)
enum class TimingMode { ideal, measured, modelled };

struct TimingSpec {
  TimingMode mode = TimingMode::ideal;
  double cpu_scale = 1.0;             // simulated cost over this computer's (measured) or the model's
};

struct Disturbances {
  ActuatorDisturbances actuators;
  AeroDisturbances aerodynamics;
  SensingDisturbances sensing;
  ComputationDisturbances computation;
  bool any() const;
};

// the position of every section in the file a scenario came from
// (Scenario::source), and the key paths that --set arguments gave
// ("key.path=value" by path)
struct Locations {
  struct Mark {
    int line = 1, column = 1;  // 1-based
  };
  std::map<std::string, Mark> sections;
  std::map<std::string, std::string> overridden;
};

struct Scenario {
  std::string name = "scenario";
  std::string source;                 // file it was loaded from
  double duration = 10.0;             // s
  unsigned seed = 1;
  PhysicsSpec physics;
  std::optional<double> ground_height;  // m, z of the floor; none = no floor
  LoadSpec load;
  std::vector<UavSpec> uavs;          // 2..10
  CableSpec cable;
  // unit vectors s_i from UAV to attach point (world); empty = vertical
  std::vector<Arr3> initial_cable_directions;
  LogSpec log;
  ControllerKind controller = ControllerKind::nmpc;
  GeometricSpec geometric;            // controller: geometric only
  PythonSpec python;                  // controller: python (and the lockstep loop)
  ReferenceSpec reference;
  NmpcSpec nmpc;
  TimingSpec timing;
  // safety limits the simulated truth is judged by (summary violations and
  // margins, plots, video colours): the paper's values unless given. the NMPC
  // plans with bounds tightened by nmpc.backoff. (cable_jerk_max and
  // state_free_time are unused here.)
  ConstraintsSpec limits;
  InnerLoopSpec inner_loop;
  Disturbances disturbances;
  VideoSpec video;
  // where each section was read from, for errors found by the consumers of
  // the scenario after loading (error_at)
  Locations locations;
};

// a scenario error: names the file, line, column (1-based) and key path.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(const std::string& file, int line, int column, const std::string& key,
                const std::string& what);
  std::string file, key;
  int line, column;
};

// the error of a check made after loading (by a consumer of a section, e.g.
// the NMPC's own parameter checks) at key path `path`: located at that
// section in the file, or at the --set argument that gave it
ScenarioError error_at(const Scenario& s, const std::string& path, const std::string& what);

// the families of `planned` that `b` backs off become the limits tightened by
// their margins (BackoffSpec); the others keep their values. the reader
// applies it to nmpc.constraints after reading `limits`.
void apply_backoff(const BackoffSpec& b, const ConstraintsSpec& limits, ConstraintsSpec& planned);

// the largest scenario (or campaign) file read, bytes
inline constexpr size_t kMaxFileBytes = 1 << 20;

// load, resolve defaults and validate; overrides are "key.path=value" strings
// applied before validation. throws ScenarioError.
Scenario load_file(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario load_string(const std::string& yaml, const std::string& name_for_errors,
                     const std::vector<std::string>& overrides = {});
// the text of a scenario or campaign file: a regular file of at most
// kMaxFileBytes; throws ScenarioError naming the file and why not
std::string read_scenario_file(const std::string& path);

// initial world positions of every attach point and every UAV (cables taut
// along initial_cable_directions; elastic cables stretched by their static
// tension over the stiffness, ropes in their static shape (static_rope), so
// the load starts at rest on them), m
std::vector<Arr3> initial_attach_positions(const Scenario& s);
std::vector<Arr3> initial_uav_positions(const Scenario& s);

// gravity of the simulated world (m/s^2, along -z; models/mjcf.cc writes it)
inline constexpr double kGravity = 9.81;

// cable tensions (N) that hold the load at rest under vertical cables: the
// least-norm solution of sum t_i = m g and zero moment about the CoM
std::vector<double> static_cable_tensions(const Scenario& s);
// collective thrust (N) of every UAV hovering with the load at rest: its
// weight plus its static cable tension (negative tensions taken as 0; a rope
// adds its own weight: the tension at its top)
std::vector<double> hover_thrusts(const Scenario& s);

// one segment of a massive rope at rest, holding its static cable tension at
// the load (along initial_cable_directions) and its own weight
struct RopeSegmentStatics {
  Arr3 axis{0, 0, -1};   // unit, world, along the segment from its top to its bottom end
  double tension = 0;    // N, axial force in the stretch joint at the segment's top
  double stretch = 0;    // m, of that joint: tension over the segment stiffness (stiffness x segments)
};
// rope cable i's segments from the UAV (index 0) down to the load: the tension
// grows toward the top by the weight of the segments below
std::vector<RopeSegmentStatics> static_rope(const Scenario& s, int i);

// the fully resolved scenario as YAML (every key, defaults filled in)
std::string to_yaml(const Scenario& s);

}  // namespace cablesim::scenario
