# Hard geometry (issue: past the thesis): bends sharper than the thesis's 90 degrees up to the
# family's 150, a U-turn and a Z-turn, all in 2.2 m corridors; and a 1.5 m corridor, straight
# and with an L bend. Two cameras (64 and 90 degrees), two speeds (0.5 and 1 m/s).
# 8 worlds x 2 FOVs x 2 speeds x 3 seeds = 96 episodes.
#
#   taunav sweep examples/sweeps/hard-geometry.yaml --out out/hard-geometry --jobs 2
#   taunav sweep plot out/hard-geometry --x camera.hfov_deg --metric success
#
# U-turn: two left corners 3.2 m apart, a 1 m divider between the legs; Z-turn: left, then
# right 3.2 m on. Half resolution (376x240 at 30 Hz), as the robustness sweep.
name: hard-geometry
description: success in 105-150 degree bends, U and Z turns at 2.2 m and a 1.5 m corridor
worlds:
  - {family: bend, label: sharp-bend, width_m: 2.2, bend_deg: [105, 120, 135, 150]}
  - {family: bend, label: u-turn, width_m: 2.2, bend_deg: 90, then_deg: 90, gap_m: 3.2}
  - {family: bend, label: z-turn, width_m: 2.2, bend_deg: 90, then_deg: -90, gap_m: 3.2}
  - {family: corridor, label: narrow-corridor, width_m: 1.5}
  - {family: bend, label: narrow-l, width_m: 1.5, bend_deg: 90}
seeds: 3
config:
  camera.width_px: 376
  camera.height_px: 240
  camera.rate_hz: 30
grid:
  camera.hfov_deg: [64, 90]
  robot.speed_mps: [0.5, 1.0]
