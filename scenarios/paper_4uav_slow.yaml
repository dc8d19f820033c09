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
  # the paper's nominal limits: tension [5, 40] N, thrust [2, 40] N, s_z <= -0.3,
  # sigma <= -10 N, UAV-cable distance >= 1 m, jerk 50 rad/s^3. the slow scheme
  # needs larger back-offs than the fast one: the NMPC bounds thrust and sigma at
  # its nodes (0.1 s apart) only, and at 10 Hz the whole first interval is flown,
  # along which the plan's thrust rises by up to 4.5 N past its node value. with
  # the fast scheme's back-offs (thrust 39 N, s_z -0.3, sigma -10 N) the truth
  # reached thrust 43.2 N, s_z -0.19 and sigma -8.4 N. here: thrust max 34 N,
  # s_z -0.4, sigma -12 N (truth: 38.6 N, -0.311, -10.5 N); tension min 7 N and
  # distance 1.03 m as in the fast scheme. the price is speed: peak vertical
  # load speed 3.5 m/s instead of 4.
  constraints: {tension: [7, 40], thrust: [2, 34], s_z_max: -0.4, sigma_max: -12,
                min_distance: 1.03, cable_jerk_max: 50}
# the safety limits the simulated truth is judged by: the paper's values
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: position, rate: 500}
video: {enabled: true, width: 1280, height: 720, fps: 30, camera: follow}
