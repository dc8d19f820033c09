# the paper's team (four 1 kg UAVs, the 4 kg load on 4 m cables) on a figure
# eight of 8 m x 4 m at constant height, 12 s a lap, reached from rest by a
# ramp of the speed over the first lap; the attitude held level. the NMPC's
# reference is consistent with the load's dynamics at every node
# (docs/reference.md).
name: track_figure_eight
duration: 48.0
seed: 1
physics: {timestep: 0.001, integrator: RK4}
ground_height: -3.0
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  inertia: [0.68, 0.68, 1.33]
uav: {mass: 1.0, inertia: [0.01, 0.01, 0.02], arm_length: 0.2, rotor_max_thrust: 12.0,
      yaw_moment_coefficient: 0.016}
uavs:
  - {attach: [0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, 0.707, 0], cable_length: 4.0}
  - {attach: [-0.707, -0.707, 0], cable_length: 4.0}
  - {attach: [0.707, -0.707, 0], cable_length: 4.0}
cable: {model: rigid}
reference:
  figure_eight: {center: [0, 0, 0], size: [8, 4], period: 12, start: 0, ramp: 12, attitude: fixed}
nmpc:
  rate: 100
  horizon: 2.0
  nodes: 20
  constraints: {tension: [7, 40], thrust: [2, 39], s_z_max: -0.3, sigma_max: -10,
                min_distance: 1.03, cable_jerk_max: 50}
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: attitude, rate: 500}
video: {enabled: false, width: 1280, height: 720, fps: 30, camera: follow}
