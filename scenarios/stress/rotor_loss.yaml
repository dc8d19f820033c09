# stress test of the paper's 4-UAV manoeuvre (scenarios/paper_4uav.yaml), one
# unmodelled effect added:
# actuators: rotor 0 of UAV 0 keeps 60 % of its thrust from t = 3 s
name: stress_rotor_loss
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
  weights: {p: 200, v: 200, q: 500, w: 50, s: 50, r: 100, rdot: 10, c: 1, t: 1}
  constraints: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10,
                min_distance: 1.0, cable_jerk_max: 50}
inner_loop: {mode: attitude, rate: 500}
disturbances:
  actuators:
    loss_of_effectiveness:
      - {uav: 0, rotors: [0], effectiveness: 0.6, start: 3.0}
video: {enabled: true, width: 1280, height: 720, fps: 30, camera: follow}
