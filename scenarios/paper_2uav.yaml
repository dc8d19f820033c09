# the paper's manoeuvre with 2 UAVs: attach points on a ring of radius 1.0 m
# (wide enough that neighbouring UAVs start 1.2 m apart, above the 1 m
# UAV-cable distance limit), load mass scaled so that each UAV carries 1 kg.
name: paper_2uav
duration: 20.0
seed: 1
physics: {timestep: 0.001, integrator: RK4}
ground_height: -3.0
load:
  mass: 2.0
  shape: {type: cylinder, size: [2.0, 2.0, 0.2]}
uav: {mass: 1.0, inertia: [0.01, 0.01, 0.02], arm_length: 0.2, rotor_max_thrust: 12.0,
      yaw_moment_coefficient: 0.016}
uavs: {ring: {count: 2, radius: 1.0, cable_length: 4.0}}
cable: {model: rigid}
reference:
  position: [10, 3, 5]
  quaternion: [0.6533, 0.2706, -0.2706, 0.6533]
  tension: 9.8
nmpc:
  rate: 100
  horizon: 2.0
  nodes: 20
  weights: {p: 200, v: 200, q: 500, w: 50, s: 50, r: 100, rdot: 10, c: 1, t: 1}
  # the margins the plan keeps from the limits below, calibrated by
  # `cablesim calibrate scenarios/paper_2uav.yaml` (portable build) from no
  # back-offs in 3 iterations: the run keeps every limit; time to 20 % of the
  # initial error 2.33 s (docs/calibrate.md)
  backoff: {tension: 0, thrust: 0.63, s_z: 0, sigma: 0.05, distance: 0}
  constraints: {cable_jerk_max: 50}
# the paper's limits, which the simulated truth is judged by and the NMPC's
# bounds are backed off from
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: attitude, rate: 500}
video: {enabled: true, width: 1280, height: 720, fps: 30, camera: follow}
