# l-turn -- L turn (thesis fig. 8.8), Bernoulli p = 0.05.
# Dimensions: corridor_L.world of the reference implementation (tests/data/gazebo-worlds),
# in its coordinates: 0.15 m walls with centres at x = 5.731 / 8.581 and y = 5.731 / 8.581,
# running to -8.594 m; the polylines here are the inner faces (corridor 2.70 m wide). Both ends
# closed (the Gazebo world leaves them open; its grey backing walls are hidden and dropped).
name: l-turn
description: 'L turn: 2.7 m corridor north then a 90 deg left turn, Bernoulli walls p=0.05 (thesis fig. 8.8; dimensions of corridor_L.world)'
walls:
- points: [[8.506, -8.594], [8.506, 8.506], [-8.594, 8.506]]
  texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 1}
- points: [[5.806, -8.594], [5.806, 5.806], [-8.594, 5.806]]
  texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 2}
- points: [[5.806, -8.594], [8.506, -8.594]]
  texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 3}
- points: [[-8.594, 5.806], [-8.594, 8.506]]
  texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 4}
floor: {texture: {kind: uniform, gray: 90}}
ceiling: null
start: {x: 7.156, y: -7.0, theta_deg: 90.0}
start_noise: {xy_m: 0.25, theta_deg: 8.0}
goal: {x: -6.6, y: 7.156, radius_m: 1.0}
centreline: [[7.156, -7.0], [7.156, 7.156], [-6.6, 7.156]]
time_limit_s: 142.0
