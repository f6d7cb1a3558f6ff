"""The controller closing the loop on a kinematic unicycle in a 2-D ray-cast world.

No images: each region's tau is the trimmed mean of the geometric taus (eq. 3.2) of rays cast
across that region's horizontal extent for the default camera (122 deg hFOV, reference
layout), evaluated at the pose of the perceive step. This checks signs and the manoeuvres end
to end (a sign error drives into a wall) without the simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import pytest

from taunav.control import ControllerConfig, Scene, SpaConfig, SpaController
from taunav.types import FlowField, RoiTaus

HZ = 30.0

#: One feature with zero flow: the scripted pools ignore the flow, and a camera that sees
#: something (a flow field without any feature is a blind camera: SpaController.BLIND_FRAMES).
SEEN = ([1.0], [1.0], [0.0], [0.0])
SPEED_MPS = 0.5
# Horizontal extent of each reference region in degrees left of the optical axis, for a
# 122 deg hFOV pinhole: angle = atan((2 x - 1) tan(61 deg)) at column fraction x.
_T = math.tan(math.radians(61.0))
REGION_DEG = {
    name: tuple(-math.degrees(math.atan((2 * x - 1) * _T)) for x in xs)
    for name, xs in {
        "far_left": (0.0, 3 / 12),
        "left": (3 / 12, 5 / 12),
        "centre": (5.5 / 12, 6.5 / 12),
        "right": (7 / 12, 9 / 12),
        "far_right": (9 / 12, 1.0),
    }.items()
}
Segment = tuple[float, float, float, float]


def ray_distance_m(x: float, y: float, angle: float, segments: list[Segment]) -> float:
    dx, dy = math.cos(angle), math.sin(angle)
    best = math.inf
    for x1, y1, x2, y2 in segments:
        ex, ey = x2 - x1, y2 - y1
        den = dx * ey - dy * ex
        if abs(den) < 1e-12:
            continue
        t = ((x1 - x) * ey - (y1 - y) * ex) / den
        s = ((x1 - x) * dy - (y1 - y) * dx) / den
        if t > 1e-9 and 0.0 <= s <= 1.0:
            best = min(best, t)
    return best


@dataclass
class RayCastPool:
    """A TauPool whose result is the geometric region taus at the current pose."""

    segments: list[Segment]
    pose: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])
    n: int = 0

    def add(self, flow: FlowField) -> None:
        self.n += 1

    def reset(self) -> None:
        self.n = 0

    @property
    def n_frames(self) -> int:
        return self.n

    def result(self) -> RoiTaus:
        x, y, theta = self.pose
        taus = {}
        for name, (a0, a1) in REGION_DEG.items():
            values = []
            for k in range(9):
                psi = math.radians(a0 + (a1 - a0) * k / 8)
                d = ray_distance_m(x, y, theta + psi, self.segments)
                if d < 15.0:  # farther features give no usable flow
                    values.append(d * math.cos(psi) / SPEED_MPS)  # eq. 3.2
            values = sorted(values)[1:-1]  # trimmed, as the accumulator does
            taus[name] = sum(values) / len(values) if len(values) >= 3 else math.nan
        return RoiTaus(**taus)


def drive(
    segments: list[Segment], *, y0_m: float, config: ControllerConfig, duration_s: float = 40.0
) -> tuple[list[tuple[float, float, float]], list[Scene], RayCastPool]:
    pool = RayCastPool(segments, pose=[0.0, y0_m, 0.0])
    ctrl = SpaController(config, accumulator=pool, speed_mps=SPEED_MPS)
    dt = 1.0 / HZ
    poses, modes = [], []
    for k in range(int(duration_s * HZ)):
        out = ctrl.step(FlowField(752, 480, dt, *SEEN), k * dt)
        speed, yaw = out.command
        x, y, theta = pool.pose
        pool.pose[:] = [x + speed * math.cos(theta) * dt, y + speed * math.sin(theta) * dt,
                        theta + yaw * dt]  # fmt: skip
        poses.append(tuple(pool.pose))
        modes.append(out.mode)
    return poses, modes, pool


def walls(*ys: float) -> list[Segment]:
    return [(-5.0, y, 80.0, y) for y in ys]


SPA = ControllerConfig()
CONTINUOUS = ControllerConfig(spa=SpaConfig(enabled=False))


@pytest.mark.parametrize("config", [SPA, CONTINUOUS], ids=["spa", "continuous"])
def test_tau_balancing_centres_in_a_corridor(config: ControllerConfig) -> None:
    # Start 0.5 m right of the centre line of a 2 m corridor: it must end centred, straight.
    poses, modes, _ = drive(walls(1.0, -1.0), y0_m=-0.5, config=config)
    assert max(abs(y) for _, y, _ in poses) < 0.99  # never touched a wall
    assert all(abs(y) < 0.05 for _, y, _ in poses[-int(10 * HZ) :])
    assert abs(poses[-1][2]) < 0.05
    assert modes[-1] is Scene.CORRIDOR


@pytest.mark.parametrize(("wall_y", "mode"), [(-1.0, Scene.SINGLE_WALL_RIGHT),
                                              (1.0, Scene.SINGLE_WALL_LEFT)])  # fmt: skip
def test_single_wall_settles_where_the_far_tau_equals_c(wall_y: float, mode: Scene) -> None:
    # Eq. 7.4 rest point: heading along the wall, far-region tau = c (1.5 s by default).
    poses, modes, pool = drive(walls(wall_y), y0_m=0.0, config=SPA)
    assert modes[-1] is mode
    taus = pool.result()
    far = taus.far_right if wall_y < 0 else taus.far_left
    assert far == pytest.approx(SPA.laws.c_single_wall_s, abs=0.05)
    assert abs(poses[-1][2]) < 0.02


@pytest.mark.parametrize("obstacle_y_m", [-0.05, 0.0, 0.05])
def test_obstacle_in_the_centre_is_passed(obstacle_y_m: float) -> None:
    # A 0.5 m x 0.5 m box 6 m ahead in a 3 m corridor. Tau Balancing alone would meet it head on
    # (the sides stay balanced); the offset-and-pass manoeuvre goes round it.
    x0, y0, half = 6.0, obstacle_y_m, 0.25
    x1, lo, hi = x0 + 0.5, y0 - half, y0 + half
    box = [(x0, lo, x0, hi), (x0, lo, x1, lo), (x0, hi, x1, hi), (x1, lo, x1, hi)]
    poses, modes, _ = drive(walls(1.5, -1.5) + box, y0_m=0.0, config=SPA, duration_s=35.0)

    def clearance_m(x: float, y: float) -> float:
        cx, cy = min(max(x, x0), x0 + 0.5), min(max(y, y0 - half), y0 + half)
        return min(math.hypot(x - cx, y - cy), 1.5 - abs(y))

    # The Jackal's half width is 0.215 m: the centre must stay farther than that.
    assert min(clearance_m(x, y) for x, y, _ in poses) > 0.25
    assert poses[-1][0] > 12.0  # it went on past the box
    assert Scene.OBSTACLE in modes
