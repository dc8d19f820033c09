# the paper's example (Sun and Franchi): four 1 kg UAVs carry a 4 kg load on
# 4 m cables, attach points every 90 degrees at 1 m from the load's centre, from
# rest at the origin to [10, 3, 5] m with 90 deg yaw and 45 deg roll.
# values the paper leaves open: rotor limits (4 x 12 N per UAV), the load's box
# shape and inertia, the floor 3 m below the start, the inner-loop gains.
name: paper_4uav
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
  rate: 100
  horizon: 2.0
  nodes: 20
  delay: 0
  # velocity weight 200 -> 150: a faster manoeuvre (peak vertical speed 3.9 ->
  # 4.06 m/s); the other weights as in the paper
  weights: {p: 200, v: 150, q: 500, w: 50, s: 50, r: 100, rdot: 10, c: 1, t: 1}
  # the margins the plan keeps from the limits below, calibrated by
  # `cablesim calibrate scenarios/paper_4uav.yaml` (portable build) from no
  # back-offs in 4 iterations: the run keeps every limit; time to 20 % of the
  # initial error 2.23 s (docs/calibrate.md)
  backoff: {tension: 2.61, thrust: 0.4, s_z: 0.031, sigma: 0.58, distance: 0.089}
  # the plans' first tension moves at most 2 N per step from the plan in
  # effect: a step of the commanded tension rings an elastic cable (down to
  # 2.7 N of a 5 N limit at the start on 50 kN/m cables)
  constraints: {cable_jerk_max: 50, tension_rate_max: 200}
# the paper's limits, which the simulated truth is judged by and the NMPC's
# bounds are backed off from
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: attitude, rate: 500}
video: {enabled: true, width: 1280, height: 720, fps: 30, camera: follow}
