# the paper's NMPC (4 UAVs, its weights, constraints and limits) holding the
# load at rest where it starts, for 2 s, while the load is heavier than the
# NMPC believes (nmpc.model.load_mass: 4 kg; the truth load.mass is varied)
name: nmpc_hold_base
duration: 2.0
seed: 1
physics: {timestep: 0.001, integrator: RK4}
ground_height: -3.0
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
initial_cable_directions: vertical
reference: {position: [0, 0, 0], quaternion: [1, 0, 0, 0], tension: 9.81}
nmpc:
  rate: 100
  horizon: 2.0
  nodes: 20
  delay: 0
  weights: {p: 200, v: 150, q: 500, w: 50, s: 50, r: 100, rdot: 10, c: 1, t: 1}
  constraints: {tension: [7, 40], thrust: [2, 39], s_z_max: -0.3, sigma_max: -10,
                min_distance: 1.03, cable_jerk_max: 50}
  model: {load_mass: 4.0}
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: attitude, rate: 500}
log: {rate: 50}
video: {enabled: false}
