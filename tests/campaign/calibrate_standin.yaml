# a cheap stand-in for the calibration: the paper's team and NMPC starting
# the paper's manoeuvre, for 2 s, planning at the limits (no back-offs): the
# aggressive start crosses them
name: calibrate_standin
duration: 2.0
seed: 1
physics: {timestep: 0.001, integrator: RK4}
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  inertia: [0.68, 0.68, 1.33]
uav:
  mass: 1.0
  inertia: [0.01, 0.01, 0.02]
  arm_length: 0.2
  rotor_max_thrust: 12.0
  yaw_moment_coefficient: 0.016
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
cable: {model: rigid}
reference:
  position: [10, 3, 5]
  quaternion: [0.6533, 0.2706, -0.2706, 0.6533]
  tension: 9.8
nmpc:
  rate: 100
  horizon: 2.0
  nodes: 20
  weights: {p: 200, v: 150, q: 500, w: 50, s: 50, r: 100, rdot: 10, c: 1, t: 1}
  backoff: {tension: 0, thrust: 0, s_z: 0, sigma: 0, distance: 0}
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: attitude, rate: 500}
log: {rate: 50}
video: {enabled: false}
