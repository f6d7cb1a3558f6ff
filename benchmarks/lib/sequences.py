"""The benchmark's frame sequences: seeded bundled worlds, fixed SPA-like paths.

Both sequences follow the Sense-Perceive-Act schedule of the default controller at 60 Hz:
sense = 24 frames (alpha = 0.4 s) driving straight at 0.5 m/s, act = 15 frames (beta =
0.25 s) at that cycle's yaw rate, forward speed unchanged. A sense phase starting at frame s
pools the flow fields of frames s+1 .. s+24 (each field covers (k-1, k], so all of them lie in
straight motion), exactly as :class:`taunav.control.SpaController` pools them.

- ``corridor``: the straight corridor (p = 0.05), 14 cycles straight up its axis from 1.1 m
  inside its end (yaw 0 in every phase, 547 frames, 4.55 m).
- ``l-turn``: the L turn (p = 0.05), 2 straight cycles towards the end wall, 7 cycles turning
  left in the act phases (6 x 1 rad/s and one of 0.28 rad/s: 90 degrees), 3 straight cycles
  down the second corridor (469 frames). Only sense phases are measured: straight segments.

The worlds' textures are seeded in their files, so the frames are the same on every machine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from taunav.sim.camera import CameraConfig
from taunav.sim.renderer import Renderer
from taunav.sim.world import Pose2D, load_world

if TYPE_CHECKING:
    import numpy as np

RATE_HZ = 60.0
SPEED_MPS = 0.5
SENSE_FRAMES = 24  # alpha = 0.4 s at 60 Hz
ACT_FRAMES = 15  # beta = 0.25 s


@dataclass(frozen=True)
class Sequence:
    """Frames along a fixed path, with the poses behind them and the sense windows.

    Attributes:
        name: Sequence id.
        world: Bundled world id.
        poses: Pose of frame k (stamp k / RATE_HZ).
        yaw_radps: Yaw rate held over (k, k+1], one per frame but the last.
        windows: Per sense phase, the frames whose flow fields it pools.
    """

    name: str
    world: str
    poses: tuple[Pose2D, ...]
    yaw_radps: tuple[float, ...]
    windows: tuple[tuple[int, ...], ...]

    @property
    def n_frames(self) -> int:
        return len(self.poses)

    def stamp_s(self, k: int) -> float:
        return k / RATE_HZ


def _integrate(start: Pose2D, yaws: list[float]) -> list[Pose2D]:
    """Exact unicycle arcs (eq. 3.1) at SPEED_MPS, one frame period per yaw rate."""
    dt = 1.0 / RATE_HZ
    x, y, theta = start.x_m, start.y_m, start.theta_rad
    poses = [start]
    for u in yaws:
        if u == 0.0:
            x += SPEED_MPS * dt * math.cos(theta)
            y += SPEED_MPS * dt * math.sin(theta)
        else:
            x += SPEED_MPS / u * (math.sin(theta + u * dt) - math.sin(theta))
            y -= SPEED_MPS / u * (math.cos(theta + u * dt) - math.cos(theta))
        theta += u * dt
        poses.append(Pose2D(x, y, theta))
    return poses


def spa_sequence(name: str, world: str, start: Pose2D, act_yaws: list[float]) -> Sequence:
    """A path of SPA cycles: straight sense phases, act phases at the given yaw rates."""
    yaws: list[float] = []
    windows = []
    for u in act_yaws:
        s = len(yaws)
        windows.append(tuple(range(s + 1, s + SENSE_FRAMES + 1)))
        yaws += [0.0] * SENSE_FRAMES + [u] * ACT_FRAMES
    poses = _integrate(start, yaws)
    return Sequence(name, world, tuple(poses), tuple(yaws), tuple(windows))


def corridor() -> Sequence:
    return spa_sequence("corridor", "corridor", Pose2D(0.0, -7.5, math.pi / 2), [0.0] * 14)


def l_turn() -> Sequence:
    # 6 act phases at 1 rad/s turn 1.5 rad; the seventh adds the rest of pi / 2.
    turn = [1.0] * 6 + [(math.pi / 2 - 1.5) / (ACT_FRAMES / RATE_HZ)]
    return spa_sequence("l-turn", "l-turn", Pose2D(7.156, 5.1, math.pi / 2),
                        [0.0] * 2 + turn + [0.0] * 3)  # fmt: skip


def sequences() -> tuple[Sequence, ...]:
    return corridor(), l_turn()


def camera(width_px: int, height_px: int) -> CameraConfig:
    """The default MYNT EYE S1030 camera (122 deg hFOV, 60 Hz) at another resolution."""
    return CameraConfig(width_px=width_px, height_px=height_px, rate_hz=RATE_HZ)


def render(sequence: Sequence, cam: CameraConfig) -> tuple[Renderer, list[np.ndarray]]:
    """The renderer of the sequence's world and its frames."""
    renderer = Renderer(load_world(sequence.world), cam)
    return renderer, [renderer.render(pose) for pose in sequence.poses]
