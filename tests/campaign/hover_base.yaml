# a short open-loop hover: four light UAVs hold a small box 0.2 m above the
# floor. when the box is too heavy for the rotors (rotor_max_thrust), all
# rotors saturate and the whole system falls onto the floor.
name: hover_base
duration: 0.2
seed: 1
controller: hover
ground_height: -0.25
load:
  mass: 2.0
  shape: {type: box, size: [0.3, 0.3, 0.1]}
uav:
  mass: 1.0
  arm_length: 0.05
  rotor_max_thrust: 12.0
uavs: {ring: {count: 4, radius: 0.15, height: 0.05, cable_length: 1.0}}
cable: {model: rigid}
log: {rate: 50}
video: {enabled: false}
