# the paper's example: four 1 kg UAVs carry a 4 kg load on 4 m cables.
name: paper_4uav
duration: 20.0
seed: 1
physics: {timestep: 0.001, integrator: RK4}
ground_height: -3.0
load:
  mass: 4.0
  shape: {type: box, size: [1.414, 1.414, 0.2]}
  inertia: [0.68, 0.68, 1.33]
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
