# Straight corridor of the thesis (fig. 8.2), after the reference implementation's Gazebo world
# tests/data/gazebo-worlds/corridor.world (model "Corridor", in its own frame): two rows of
# six 3 m x 0.15 m x 2.5 m walls, centred at x = -1.925 and x = +1.925 and at y = -7.125 ...
# +7.125 every 2.85 m, so each row runs from y = -8.625 to y = +8.625. Walls are planes here;
# they sit on the inner faces of the 0.15 m thick Gazebo walls (x = +-1.85), which is all the
# camera sees: a corridor 3.7 m wide and 17.25 m long. Both walls carry Bernoulli textures with
# p = 0.05 like the reference's BernoulliMix/Five material (50 px cells on a 1920 x 1080 image
# stretched over a 3 m x 2.5 m wall: cells of about 0.08 m).
name: corridor
description: Straight corridor 3.7 m x 17.25 m, Bernoulli walls p=0.05 (thesis fig. 8.2)
walls:
  - points: [[-1.85, -8.625], [-1.85, 8.625]]
    height_m: 2.5
    texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 1}
  - points: [[1.85, -8.625], [1.85, 8.625]]
    height_m: 2.5
    texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 2}
floor: {texture: {kind: uniform, gray: 100}}   # Gazebo/Grey ground plane
ceiling: null                                  # open sky, as in Gazebo (background 0.7 gray)
# The Jackal starts 1 m inside one end, on the centreline, heading up the corridor (+y); each
# seed shifts it by up to 0.4 m and turns it by up to 10 degrees, so Tau Balancing has an offset
# to correct (the thesis's run shows an initial overshoot towards the centre line).
start: {x: 0.0, y: -7.6, theta_deg: 90}
start_noise: {xy_m: 0.4, theta_deg: 10}
goal: {x: 0.0, y: 7.1, radius_m: 1.0}
centreline: [[0.0, -7.6], [0.0, 8.625]]   # from the start along the axis
# 14.7 m at the default 0.5 m/s is about 30 s; four times that leaves room for the
# Sense-Perceive-Act cycle and slower configurations.
time_limit_s: 120
