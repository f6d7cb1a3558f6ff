# bridge -- trees on the right, then a truss bridge (thesis fig. 8.9).
# Dimensions: bridge_tree.world (tests/data/gazebo-worlds), its state poses: pine trees at
# their positions (radius 0.3 m, mesh not available), three filler trees in the bend so the outer
# side has no gap; the truss_bridge mesh at (-1.726, 6.173), yaw 0.820 rad, is approximated by two
# 2 m railings 3.2 m apart along the model's y axis (heading 137 deg; the tree line leads into it),
# 16.5 m long. The railings are boxes 0.1 m thick (inner faces 3.2 m apart), not walls: a wall
# has no thickness, so its end seen edge-on has no image at all, and a robot standing on the
# railing's line behind its end saw nothing there and hit it (indoor suite, seed 6). The two
# people (person_standing, person_walking) are left out: moving people are future work in the
# thesis. Floor uniform.
name: bridge
description: 'Realistic: a row of trees on the right only, bending left into a truss bridge (two 2 m railings, 0.1 m thick, 3.2 m apart) (thesis fig. 8.9; positions of bridge_tree.world)'
boxes:
- {center: [-0.4179, 7.2096], size_m: [16.5, 0.1], yaw_deg: 136.994, height_m: 2.0, texture: {kind: noise, scale_m: 0.12, seed: 14}}
- {center: [-2.6686, 4.7964], size_m: [16.5, 0.1], yaw_deg: 136.994, height_m: 2.0, texture: {kind: noise, scale_m: 0.12, seed: 15}}
pillars:
- {center: [9.003, -9.845], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 1}}
- {center: [9.024, -7.961], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 2}}
- {center: [9.075, -5.967], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 3}}
- {center: [9.172, -3.908], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 4}}
- {center: [9.02, -2.023], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 5}}
- {center: [8.139, -0.725], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 6}}
- {center: [7.013, 0.614], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 7}}
- {center: [5.942, 1.337], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 8}}
- {center: [4.898, -9.939], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 9}}
- {center: [4.73, -8.018], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 10}}
- {center: [8.6, -1.37], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 11}}
- {center: [7.58, -0.06], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 12}}
- {center: [6.48, 0.98], radius_m: 0.3, height_m: 4.5, texture: {kind: noise, scale_m: 0.08, seed: 13}}
floor: {texture: {kind: uniform, gray: 95}}
ceiling: null
start: {x: 7.0, y: -8.5, theta_deg: 90.0}
start_noise: {xy_m: 0.2, theta_deg: 6.0}
goal: {x: -6.48, y: 10.607, radius_m: 1.0}
centreline: [[7.0, -8.5], [7.0, -1.965], [-6.48, 10.607]]
time_limit_s: 130.0
