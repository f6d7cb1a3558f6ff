"""Removing the camera's yaw from the optical flow before tau (thesis 3.1, eq. 3.8).

A feature's image velocity is a translational part, which depends on depth and carries the
time-to-transit, plus a rotational part that depends on the camera's rotation alone (eq. 3.8).
The thesis avoids the rotational part by sensing only while driving straight (the
Sense-Perceive-Act cycle, 3.2); with a measured yaw rate it can instead be predicted and
subtracted, so that the robot can sense while it turns (:attr:`Derotation.IMU`).

Conventions (those of :mod:`taunav.sim.camera` and the pipeline): pixel offsets from the
principal point ``x = col - cx`` (right) and ``y = row - cy`` (down); the yaw rate omega is the
robot's, counter-clockwise seen from above (z up, a left turn positive), about the camera's
vertical axis (the camera sits level at the robot's centre). A left turn sweeps the scene to the
right of the image, so to first order (eq. 3.8's R_y terms in pixels with R_y = -omega, the
camera's y axis pointing down)

    u_rot = omega (fx + x^2 / fx),    v_rot = omega x y / fx

(:func:`rotational_flow`). Over one frame interval of a real turn the rotation is not
infinitesimal: at 1 rad/s and 60 Hz it is 17 mrad, and the second-order term at the edge of a
122-degree image is a tenth of a pixel, as much as the translational flow of a wall 2 m
ahead. :func:`derotate_flow` therefore uses the exact rotation: the feature's previous position
``p0 = p1 - v dt`` is rotated by ``dtheta = omega dt`` (the pure-rotation homography, which
depends on fx only) and the derotated velocity is ``(p1 - R p0) / dt``: the flow the feature
would have had if the camera had kept its orientation of the current frame. A pure rotation
then gives exactly zero flow; with omega = 0 the field is returned unchanged.

A feature whose flow is exactly zero is kept at zero: the tracker reports a feature whose
displacement was within LK's noise with zero flow (no tau), and subtracting the predicted
rotation would invent a flow, and so a tau, where none was measured (a robot at rest with a
biased gyro would see walls at a few hundred seconds).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from taunav.errors import InputError
from taunav.types import FlowField

if TYPE_CHECKING:
    import numpy.typing as npt

    from taunav.types import FloatArray

__all__ = ["derotate_flow", "rotational_flow"]


def _finite(name: str, value: object) -> float:
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float | np.floating):
        number = float(value)
    if not math.isfinite(number):
        msg = f"{name}: expected a finite number, got {value!r}"
        raise InputError(msg)
    return number


def _focal(focal_px: object) -> float:
    fx = _finite("focal_px", focal_px)
    if fx <= 0.0:
        msg = f"focal_px: expected a focal length > 0 px, got {focal_px!r}"
        raise InputError(msg)
    return fx


def _point(principal_point_px: object) -> tuple[float, float]:
    if not isinstance(principal_point_px, tuple | list) or len(principal_point_px) != 2:
        msg = f"principal_point_px: expected (cx, cy) in pixels, got {principal_point_px!r}"
        raise InputError(msg)
    return (
        _finite("principal_point_px[0]", principal_point_px[0]),
        _finite("principal_point_px[1]", principal_point_px[1]),
    )


def rotational_flow(
    x_px: npt.ArrayLike,
    y_px: npt.ArrayLike,
    *,
    yaw_rate_radps: float,
    focal_px: float,
    principal_point_px: tuple[float, float],
) -> tuple[FloatArray, FloatArray]:
    """The first-order image velocity a yaw rate gives each pixel (eq. 3.8, module docstring).

    Args:
        x_px: Columns, OpenCV pixel coordinates.
        y_px: Rows, same shape.
        yaw_rate_radps: The camera's yaw rate, rad/s, counter-clockwise from above positive.
        focal_px: Horizontal focal length fx, pixels.
        principal_point_px: (cx, cy), pixels.

    Returns:
        (u, v) in pixels per second, float64, shape of the input.

    Raises:
        InputError: For a non-finite yaw rate or point, or a focal length <= 0.
    """
    omega = _finite("yaw_rate_radps", yaw_rate_radps)
    fx = _focal(focal_px)
    cx, cy = _point(principal_point_px)
    x = np.asarray(x_px, dtype=np.float64) - cx
    y = np.asarray(y_px, dtype=np.float64) - cy
    return omega * (fx + x * x / fx), omega * x * y / fx


def derotate_flow(
    field: FlowField,
    *,
    yaw_rate_radps: float,
    focal_px: float,
    principal_point_px: tuple[float, float],
) -> FlowField:
    """The flow with the camera's yaw over the field's interval removed (module docstring).

    Args:
        field: Sparse flow; points in the current frame, velocities (current - previous) / dt.
        yaw_rate_radps: Mean yaw rate over the field's interval (``field.dt_s``), rad/s,
            counter-clockwise from above positive.
        focal_px: Horizontal focal length fx of the field's image, pixels.
        principal_point_px: (cx, cy) of the field's image, pixels.

    Returns:
        A field with the same points, dt and stamp and derotated velocities; velocities that
        were exactly zero stay zero (no measurement), and a feature the rotation would carry
        behind the camera (impossible below 90 degrees per frame) gets zero flow too. With a
        yaw rate of 0 the field itself.

    Raises:
        InputError: If ``field`` is not a FlowField, or for a non-finite yaw rate or point, or a
            focal length <= 0.
    """
    given: object = field
    if not isinstance(given, FlowField):
        msg = f"derotate_flow: expected a FlowField, got {type(given).__name__}"
        raise InputError(msg)
    omega = _finite("yaw_rate_radps", yaw_rate_radps)
    fx = _focal(focal_px)
    cx, cy = _point(principal_point_px)
    if omega == 0.0 or field.size == 0:
        return field
    dt = field.dt_s
    angle = omega * dt
    cos, sin = math.cos(angle), math.sin(angle)
    # Previous positions, normalised: a = x / fx; rows keep pixels (fy cancels, see below).
    a0 = (field.x_px - field.vx_pxps * dt - cx) / fx
    y0 = field.y_px - field.vy_pxps * dt - cy
    # A left turn by dtheta moves a ray (a, b, 1) of the old frame to (a cos + sin, b, cos -
    # a sin) in the new one (the scene turns right): a' = (a cos + sin) / (cos - a sin) and,
    # since row = cy + fy b, y' = y / (cos - a sin).
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        depth = cos - a0 * sin
        ahead = depth > 0.0
        safe = np.where(ahead, depth, 1.0)
        x_rot = cx + fx * (a0 * cos + sin) / safe
        y_rot = cy + y0 / safe
        vx = (field.x_px - x_rot) / dt
        vy = (field.y_px - y_rot) / dt
    measured = (field.vx_pxps != 0.0) | (field.vy_pxps != 0.0)
    keep = measured & ahead & np.isfinite(vx) & np.isfinite(vy)
    return FlowField(
        width_px=field.width_px,
        height_px=field.height_px,
        dt_s=field.dt_s,
        x_px=field.x_px,
        y_px=field.y_px,
        vx_pxps=np.where(keep, vx, 0.0),
        vy_pxps=np.where(keep, vy, 0.0),
        stamp_s=field.stamp_s,
    )
