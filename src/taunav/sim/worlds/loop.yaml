# loop -- a closed rectangular corridor ring for soak runs (issue #14: a one-hour episode).
# Not from the thesis and not a navigation task: there is no goal, so an episode ends only by a
# collision or the time limit (an hour; sim.time_limit_s overrides it). Dimensions: Jackal
# scale, like l-turn: a 2.8 m wide corridor between an outer 16 m x 12 m wall and an inner
# 10.4 m x 6.4 m block, both closed polylines (their Bernoulli textures, p = 0.05 as the thesis's
# artificial worlds, wrap round without a seam). Driving counter-clockwise every corner is
# l-turn's 90 deg left turn; the straights (13.2 m and 9.2 m between corners on the centreline)
# leave Tau Balancing time to centre the robot before the next one. One lap on the centreline is
# 44.8 m: about two minutes at the default 0.5 m/s with the Sense-Perceive-Act cycle's pauses.
# The robot starts mid-way along the south straight heading east, at the ring's centre's
# angle -90 deg, so laps count as turns of the angle about (0, 0).
name: loop
description: 'Loop: a closed rectangular corridor ring 2.8 m wide (16 m x 12 m outside), Bernoulli walls p=0.05, no goal; for soak runs'
walls:
- points: [[-8.0, -6.0], [8.0, -6.0], [8.0, 6.0], [-8.0, 6.0], [-8.0, -6.0]]
  texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 1}
- points: [[-5.2, -3.2], [5.2, -3.2], [5.2, 3.2], [-5.2, 3.2], [-5.2, -3.2]]
  texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 2}
floor: {texture: {kind: uniform, gray: 90}}
ceiling: null
start: {x: 0.0, y: -4.6, theta_deg: 0.0}
start_noise: {xy_m: 0.25, theta_deg: 8.0}
goal: null
centreline: [[0.0, -4.6], [6.6, -4.6], [6.6, 4.6], [-6.6, 4.6], [-6.6, -4.6], [0.0, -4.6]]
time_limit_s: 3600.0
