# Robustness: worlds nobody tuned for. Generated corridors of three widths, bends of four
# angles (up to the family's 150 degrees) and a U- and a Z-turn in 2.2 m corridors, crossed
# with cruising speeds over the 0.3-1.0 m/s range and two camera fields of view.
# 13 worlds x 4 speeds x 2 FOVs x 2 seeds = 208 episodes. examples/sweeps/hard-geometry.yaml
# is the narrow-camera (64 and 90 degrees) study of the hard ones.
#
#   taunav sweep examples/sweeps/robustness.yaml --out out/robustness --jobs 2
#   taunav sweep plot out/robustness --x robot.speed_mps --metric success
#
# Half resolution (376x240 at 30 Hz) keeps it to a few minutes per core.
name: robustness
description: success over corridor widths, bend angles, speeds 0.3-1.0 m/s and two FOVs
worlds:
  - {family: corridor, width_m: [2.0, 3.0, 4.5]}
  - {family: bend, width_m: [2.2, 3.2], bend_deg: [45, 90, 135, 150]}
  - {family: bend, label: u-turn, width_m: 2.2, bend_deg: 90, then_deg: 90, gap_m: 3.2}
  - {family: bend, label: z-turn, width_m: 2.2, bend_deg: 90, then_deg: -90, gap_m: 3.2}
seeds: 2
config:
  camera.width_px: 376
  camera.height_px: 240
  camera.rate_hz: 30
grid:
  robot.speed_mps: [0.3, 0.5, 0.75, 1.0]
  camera.hfov_deg: [90, 122]
