# single-wall -- one wall on the left (thesis fig. 8.12), Bernoulli p = 0.05.
# Dimensions: one_wall.world (tests/data/gazebo-worlds): six 3 m x 0.15 m boxes centred on
# x = -0.995, y -8.63..8.62; the polyline is the face towards the robot (x = -0.92). The robot
# starts 0.92 m from it, as at the Gazebo origin.
name: single-wall
description: Single wall on the left, 17 m long, Bernoulli p=0.05 (thesis fig. 8.12; one_wall.world)
walls:
- points: [[-0.92, -8.629], [-0.92, 8.621]]
  texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 1}
floor: {texture: {kind: uniform, gray: 90}}
ceiling: null
start: {x: 0.0, y: -7.0, theta_deg: 90.0}
start_noise: {xy_m: 0.2, theta_deg: 6.0}
goal: {x: 0.0, y: 6.5, radius_m: 1.0}
centreline: [[0.0, -7.0], [0.0, 6.5]]
time_limit_s: 84.0
