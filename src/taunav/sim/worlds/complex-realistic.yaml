# complex-realistic -- complex realistic garden (thesis fig. 8.14).
# Dimensions: house_garden_2.world (tests/data/gazebo-worlds), its state poses: pine trees
# (radius 0.3 m) and oak trees (0.4 m) as pillars with noise bark, the hedged garden block
# ("house_garden", Gazebo/Grass walls) as one noise-textured wall, prius_hybrid as a 4.5 m x
# 1.8 m box, fountain as a pillar (radius 0.5 m, guessed), person_walking as a pillar. The House 3
# mesh is approximated by a 9 m x 4 m box (footprint guessed; it lies beyond the goal). One
# filler tree closes the outer corner of the turn. Checkerboard planes lying on the ground are
# dropped. Floor uniform (the grass plane's texture would put features on the ground).
name: complex-realistic
description: 'Complex realistic garden: tree-lined path east, a left turn at the corner, then north between a tree row and a hedged garden (thesis fig. 8.14; house_garden_2.world)'
walls:
- points: [[-4.81, -5.66], [4.29, -5.66], [4.29, 0.19], [-4.81, 0.19], [-4.81, -5.66]]
  texture: {kind: noise, scale_m: 0.1, seed: 42}
pillars:
- {center: [-10.043, 0.154], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 1}}
- {center: [-10.104, -1.862], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 2}}
- {center: [-5.847, -1.507], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 3}}
- {center: [-5.92, -3.816], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 4}}
- {center: [-3.955, -6.776], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 5}}
- {center: [5.419, -4.164], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 6}}
- {center: [5.352, -1.45], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 7}}
- {center: [-7.888, -9.916], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 8}}
- {center: [-5.943, -9.934], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 9}}
- {center: [-3.938, -9.916], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 10}}
- {center: [-1.968, -9.959], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 11}}
- {center: [-0.068, -9.964], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 12}}
- {center: [2.067, -9.914], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 13}}
- {center: [9.963, -3.853], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 14}}
- {center: [9.986, -1.917], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 15}}
- {center: [10.026, 0.015], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 16}}
- {center: [9.994, 1.772], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 17}}
- {center: [9.99, 3.372], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 18}}
- {center: [-9.541, -9.843], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 19}}
- {center: [-9.949, 3.932], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 20}}
- {center: [-10.126, 1.899], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 21}}
- {center: [4.969, -9.966], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 22}}
- {center: [7.017, -9.815], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 23}}
- {center: [9.159, -9.944], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 24}}
- {center: [-9.943, -3.698], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 25}}
- {center: [-10.0, -6.0], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 26}}
- {center: [-10.012, -8.188], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 27}}
- {center: [10.07, -5.82], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 28}}
- {center: [10.051, -7.363], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 29}}
- {center: [9.992, -8.84], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 30}}
- {center: [-6.032, -5.82], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 31}}
- {center: [-5.276, -6.586], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 32}}
- {center: [-2.047, -6.816], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 33}}
- {center: [-0.586, -6.744], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 34}}
- {center: [2.646, -6.86], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 35}}
- {center: [3.724, -9.908], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 36}}
- {center: [9.72, -9.42], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 37}}
- {center: [-8.476, 7.231], radius_m: 0.4, height_m: 5.0, texture: {kind: noise, scale_m: 0.1, seed: 38}}
- {center: [8.809, 7.794], radius_m: 0.4, height_m: 5.0, texture: {kind: noise, scale_m: 0.1, seed: 39}}
- {center: [1.06, -6.947], radius_m: 0.5, height_m: 1.2, texture: {kind: noise, scale_m: 0.1, seed: 40}}
- {center: [-5.734, 4.326], radius_m: 0.25, height_m: 1.8, texture: {kind: noise, scale_m: 0.05, seed: 41}}
boxes:
- {center: [0.41, 1.985], size_m: [4.5, 1.8], yaw_deg: 2.42, height_m: 1.5, texture: {kind: noise, scale_m: 0.3, seed: 43}}
- {center: [1.868, 9.09], size_m: [9.0, 4.0], yaw_deg: 0.0, height_m: 4.0, texture: {kind: noise, scale_m: 0.25, seed: 44}}
floor: {texture: {kind: uniform, gray: 95}}
ceiling: null
start: {x: -6.5, y: -8.35, theta_deg: 0.0}
start_noise: {xy_m: 0.2, theta_deg: 6.0}
goal: {x: 7.0, y: 1.0, radius_m: 1.0}
centreline: [[-6.5, -8.35], [7.0, -8.35], [7.0, 1.0]]
time_limit_s: 122.0
