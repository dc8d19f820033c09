# a waypoint transfer with 6 UAVs: a 6 kg cylinder on 3.5 m cables, moving
# from the origin at t = 0 to [5, 0, 2] m in 6 s (yawing 45 deg and tilting
# 10 deg on the way) and on to [5, 5, 4] m in another 6 s (yaw 90 deg, level),
# minimum-snap blends (zero jerk at the start, so no hold is needed; peak
# reference speed about 1.8 m/s), NMPC at 50 Hz. the NMPC's reference is
# consistent with the load's dynamics at every node (docs/reference.md).
name: track_waypoints_6uav
duration: 16.0
seed: 1
physics: {timestep: 0.001, integrator: RK4}
ground_height: -3.0
load:
  mass: 6.0
  shape: {type: cylinder, size: [2.4, 2.4, 0.2]}
uav: {mass: 1.0, inertia: [0.01, 0.01, 0.02], arm_length: 0.2, rotor_max_thrust: 12.0,
      yaw_moment_coefficient: 0.016}
uavs: {ring: {count: 6, radius: 1.2, cable_length: 3.5}}
cable: {model: rigid}
reference:
  interpolation: min_snap
  waypoints:
    - {t: 0, position: [0, 0, 0], quaternion: [1, 0, 0, 0]}
    - {t: 6, position: [5, 0, 2], quaternion: [0.92036, 0.08052, 0.03335, 0.38123]}
    - {t: 12, position: [5, 5, 4], quaternion: [0.7071, 0, 0, 0.7071]}
nmpc:
  rate: 50
  horizon: 2.0
  nodes: 20
  constraints: {tension: [7, 39], thrust: [2, 39], s_z_max: -0.3, sigma_max: -10,
                min_distance: 1.03, cable_jerk_max: 50}
limits: {tension: [5, 40], thrust: [2, 40], s_z_max: -0.3, sigma_max: -10, min_distance: 1.0}
inner_loop: {mode: attitude, rate: 500}
video: {enabled: false, width: 1280, height: 720, fps: 30, camera: follow}
