"""Pins of the derotation of optical flow (eq. 3.8's rotation term, exact over a frame)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.errors import InputError
from taunav.perception.derotation import derotate_flow, rotational_flow
from taunav.sim.camera import CameraConfig, project_points
from taunav.sim.world import Pose2D
from taunav.types import FlowField

CAMERA = CameraConfig(width_px=376, height_px=240)  # 122 deg: fx = 188 / tan(61 deg)
FX, POINT = CAMERA.fx_px, (CAMERA.cx_px, CAMERA.cy_px)
DT_S = 1.0 / 60.0


def points(seed: int = 3, n: int = 200) -> np.ndarray:
    """World points 1.5-6 m ahead, +-3 m to the side, 0-1 m high."""
    rng = np.random.default_rng(seed)
    world: np.ndarray = np.column_stack(
        [rng.uniform(1.5, 6.0, n), rng.uniform(-3.0, 3.0, n), rng.uniform(0.0, 1.0, n)]
    )
    return world


def flow_between(before: Pose2D, after: Pose2D, world: np.ndarray) -> FlowField:
    """The exact flow of ``world``'s points from the camera at ``before`` to ``after``."""
    x0, y0, _ = project_points(CAMERA, before, world)
    x1, y1, _ = project_points(CAMERA, after, world)
    ok = np.isfinite(x0) & np.isfinite(x1)
    return FlowField(
        CAMERA.width_px, CAMERA.height_px, DT_S, x1[ok], y1[ok],
        (x1 - x0)[ok] / DT_S, (y1 - y0)[ok] / DT_S, stamp_s=1.0,
    )  # fmt: skip


def test_rotational_flow_pins() -> None:
    # u = omega (fx + x^2 / fx), v = omega x y / fx with x, y from the principal point: at the
    # principal point u = omega fx; at x = fx (45 deg right) u = 2 omega fx; at (fx, 10),
    # v = omega fx 10 / fx = 10 omega.
    omega = 0.5
    cx, cy = POINT
    u, v = rotational_flow(
        [cx, cx + FX, cx + FX], [cy, cy, cy + 10.0],
        yaw_rate_radps=omega, focal_px=FX, principal_point_px=POINT,
    )  # fmt: skip
    assert u == pytest.approx([omega * FX, 2 * omega * FX, 2 * omega * FX], rel=1e-12)
    assert v == pytest.approx([0.0, 0.0, 10.0 * omega], abs=1e-12)


def test_pure_rotation_derotates_to_zero() -> None:
    # A left turn of 0.8 rad/s in place for one frame: the simulator's projection moves the
    # points (to the right); removing the rotation of the same rate leaves no flow at all.
    omega = 0.8
    field = flow_between(Pose2D(0, 0, 0.1), Pose2D(0, 0, 0.1 + omega * DT_S), points())
    assert field.size > 100
    assert np.all(field.vx_pxps > 0.0)  # a left turn sweeps the scene right: the sign pinned
    out = derotate_flow(field, yaw_rate_radps=omega, focal_px=FX, principal_point_px=POINT)
    assert np.max(np.abs(out.vx_pxps)) < 1e-6
    assert np.max(np.abs(out.vy_pxps)) < 1e-6
    np.testing.assert_array_equal(out.x_px, field.x_px)
    np.testing.assert_array_equal(out.y_px, field.y_px)


def test_first_order_rotation_is_the_small_angle_limit() -> None:
    # Over a 1000 times shorter interval the exact rotational flow tends to eq. 3.8's.
    omega, short = 0.8, DT_S / 1000.0
    world = points()
    x0, y0, _ = project_points(CAMERA, Pose2D(0, 0, 0), world)
    x1, y1, _ = project_points(CAMERA, Pose2D(0, 0, omega * short), world)
    ok = np.isfinite(x0) & np.isfinite(x1)
    u, v = rotational_flow(x1[ok], y1[ok], yaw_rate_radps=omega, focal_px=FX,
                           principal_point_px=POINT)  # fmt: skip
    np.testing.assert_allclose((x1 - x0)[ok] / short, u, rtol=2e-3, atol=1e-3)
    np.testing.assert_allclose((y1 - y0)[ok] / short, v, rtol=2e-3, atol=1e-3)


def test_translation_with_zero_yaw_rate_is_unchanged() -> None:
    field = flow_between(
        Pose2D(0, 0, 0.2),
        Pose2D(0.5 * DT_S * math.cos(0.2), 0.5 * DT_S * math.sin(0.2), 0.2),
        points(),
    )
    assert derotate_flow(field, yaw_rate_radps=0.0, focal_px=FX, principal_point_px=POINT) is field


def test_turning_while_driving_leaves_the_translational_flow() -> None:
    # Drive 0.5 m/s and turn 0.6 rad/s in one frame: derotated, the flow is that of the camera
    # moved to the new position with its old heading turned to the new one, i.e. p1 - R p0 =
    # (projection at the end) - (projection from the start position with the end heading).
    omega, theta0 = 0.6, -0.3
    theta1 = theta0 + omega * DT_S
    start, end = Pose2D(1.0, 2.0, theta0), Pose2D(1.0 + 0.5 * DT_S, 2.0, theta1)
    world = points() + np.array([1.0, 2.0, 0.0])
    field = flow_between(start, end, world)
    out = derotate_flow(field, yaw_rate_radps=omega, focal_px=FX, principal_point_px=POINT)
    translation = flow_between(Pose2D(1.0, 2.0, theta1), end, world)
    np.testing.assert_allclose(out.vx_pxps, translation.vx_pxps, atol=1e-6)
    np.testing.assert_allclose(out.vy_pxps, translation.vy_pxps, atol=1e-6)


def test_zero_flow_stays_zero_and_nothing_is_non_finite() -> None:
    # The tracker reports a still feature with zero flow: derotation must not invent one. A
    # feature the rotation would carry behind the camera (a = tan(80 deg) with a 20 deg turn
    # in one frame: cos - a sin < 0) gets zero flow instead of inf.
    cx, cy = POINT
    x = np.array([cx + 5.0, cx + FX * math.tan(math.radians(80.0))])
    field = FlowField(376, 240, DT_S, x, np.full(2, cy), np.array([0.0, 1.0]), np.zeros(2))
    omega = math.radians(20.0) / DT_S
    out = derotate_flow(field, yaw_rate_radps=omega, focal_px=FX, principal_point_px=POINT)
    assert out.vx_pxps.tolist() == [0.0, 0.0]
    assert out.vy_pxps.tolist() == [0.0, 0.0]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"yaw_rate_radps": math.nan}, "yaw_rate_radps"),
        ({"focal_px": 0.0}, "focal_px"),
        ({"principal_point_px": (1.0,)}, "principal_point_px"),
        ({"principal_point_px": (1.0, math.inf)}, "principal_point_px"),
    ],
)
def test_bad_arguments_are_input_errors(kwargs: dict[str, object], message: str) -> None:
    one = np.ones(1)
    field = FlowField(10, 10, DT_S, one, one, one, 0.0 * one)
    args: dict[str, object] = {
        "yaw_rate_radps": 0.1,
        "focal_px": 5.0,
        "principal_point_px": (4.5, 4.5),
    }
    args.update(kwargs)
    with pytest.raises(InputError, match=message):
        derotate_flow(field, **args)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="FlowField"):
        derotate_flow("field", yaw_rate_radps=0.1, focal_px=5.0, principal_point_px=(4.5, 4.5))  # type: ignore[arg-type]
