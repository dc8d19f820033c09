# the paper's manoeuvre (scenarios/paper_4uav.yaml) flown by the NMPC, to
# compare with paper_4uav_geometric.yaml: the same team, load, reference and
# limits. campaigns/compare_controllers.yaml flies both through the same
# sampled disturbances.
name: compare_paper_4uav_nmpc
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
controller: nmpc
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
  # the paper's nominal limits: tension [5, 40] N, thrust [2, 40] N, s_z <= -0.3,
  # sigma <= -10 N, UAV-cable distance >= 1 m, jerk 50 rad/s^3. the NMPC plans
  # with back-offs so that the simulated truth (inner-loop lag during the
  # aggressive start) keeps its margins: tension min 5 -> 7 N (truth dipped to
  # 0 N at 0.9 s), thrust max 40 -> 39 N (truth peaked at 40.2 N), distance
  # 1 -> 1.03 m (truth dipped to 0.94 m at 0.55 s); s_z and sigma as in the
  # paper. the state-only rows (s_z, distance) are enforced from 0.2 s (node 2) on
  # (NmpcParams default constraints.state_free_time = 0.2 s).
  constraints: {tension: [7, 40], thrust: [2, 39], s_z_max: -0.3, sigma_max: -10,
                min_distance: 1.03, cable_jerk_max: 50}
# the safety limits the simulated truth is judged by: the paper's values
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: attitude, rate: 500}
video: {enabled: true, width: 1280, height: 720, fps: 30, camera: follow}
