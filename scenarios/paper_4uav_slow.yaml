# the paper's example in its slow scheme: a 10 Hz NMPC whose UAV position,
# velocity and acceleration references (with the cable force as feedforward)
# are tracked by position-mode geometric inner loops. otherwise as paper_4uav.yaml.
name: paper_4uav_slow
duration: 20.0
seed: 1
physics: {timestep: 0.001, integrator: RK4}
ground_height: -3.0
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  inertia: [0.68, 0.68, 1.33]
  com_offset: [0, 0, 0]
  position: [0, 0, 0]
  quaternion: [1, 0, 0, 0]
uav:
  mass: 1.0
  inertia: [0.01, 0.01, 0.02]
  arm_length: 0.2
  rotor_max_thrust: 12.0
  rotor_time_constant: 0.0
  yaw_moment_coefficient: 0.016
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
cable: {model: rigid}
initial_cable_directions: vertical
reference:
  position: [10, 3, 5]
  quaternion: [0.6533, 0.2706, -0.2706, 0.6533]
  tension: 9.8
nmpc:
  rate: 10
  horizon: 2.0
  nodes: 20
  delay: 0
  weights: {p: 200, v: 200, q: 500, w: 50, s: 50, r: 100, rdot: 10, c: 1, t: 1}
  # the margins the plan keeps from the limits below, calibrated by
  # `cablesim calibrate scenarios/paper_4uav_slow.yaml` (portable build) from no
  # back-offs, then once more with `--set timing.mode=modelled` (the NMPC's
  # computation charged to the clock delays each plan; thrust +0.58, s_z
  # +0.005): the run keeps every limit under both timings; time to 20 % of the
  # initial error 2.28 s (docs/calibrate.md). thrust, s_z and sigma need more
  # than in the fast scheme: the NMPC bounds them at its nodes only, 0.1 s
  # apart, and at 10 Hz the whole first interval is flown
  backoff: {tension: 1.26, thrust: 5.75, s_z: 0.099, sigma: 1.89, distance: 0.046}
  constraints: {cable_jerk_max: 50}
# the paper's limits, which the simulated truth is judged by and the NMPC's
# bounds are backed off from
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: position, rate: 500}
video: {enabled: true, width: 1280, height: 720, fps: 30, camera: follow}
