"""Per-feature time-to-transit from optical flow (thesis 3.1, eq. 3.7; 5.2).

For a feature at image position p (relative to the principal point) moving with image velocity
p_dot, the perceived time-to-transit is tau = d_i / d_i' (eq. 3.7); the thesis's Tau Computation
node uses its magnitude ``|tau| = |p| / |p_dot|`` (5.2), which is what is computed here.

Principal point convention: by default the image centre in OpenCV pixel coordinates, where pixel
centres sit at integer coordinates, so the centre of a W x H image is ``((W - 1) / 2, (H - 1) /
2)`` (e.g. (375.5, 239.5) for 752 x 480). The reference implementation uses ``(floor(W / 2),
floor(H / 2))``, half a pixel off; give ``principal_point_px`` (e.g. the camera's intrinsics
``(cx, cy)``) to use another point. The thesis's frame has y up (fig. 5.5); only magnitudes enter
``|tau|``, so the sign of y does not matter here.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import numpy.typing as npt

from taunav.config.perception import FeaturePosition
from taunav.errors import InputError

if TYPE_CHECKING:
    from taunav.types import FloatArray, FlowField

__all__ = [
    "MAX_TAU_S",
    "FeaturePosition",
    "FeatureTaus",
    "check_principal_point",
    "tau_from_flow",
]

#: Taus above this are treated like zero flow (the feature is still) and dropped; it also keeps
#: sums of many taus far from overflow.
MAX_TAU_S = 1.0e9


class FeatureTaus(NamedTuple):
    """Per-feature |tau| of a flow field.

    Attributes:
        tau_s: Shape (M,), |tau| in seconds of the valid features, finite and >= 0, in the order
            of ``field.x_px[valid]``.
        valid: Shape (N,) booleans over the field's features; False where tau is undefined
            (zero, non-finite or vanishing flow, or a non-finite position).
    """

    tau_s: FloatArray
    valid: npt.NDArray[np.bool_]

    @property
    def n_dropped(self) -> int:
        """Features without a tau (N - M)."""
        return int(self.valid.size - self.tau_s.size)


def check_principal_point(
    principal_point_px: tuple[float, float] | None, *, width_px: int, height_px: int
) -> tuple[float, float]:
    """The principal point to use, validated; None gives the image centre (module docstring).

    Returns:
        (cx, cy) in OpenCV pixel coordinates.

    Raises:
        InputError: If the point is not two finite numbers.
    """
    if principal_point_px is None:
        return (width_px - 1) / 2.0, (height_px - 1) / 2.0
    try:
        cx, cy = (float(v) for v in principal_point_px)
    except (TypeError, ValueError):
        msg = f"principal_point_px: expected (cx, cy) in pixels, got {principal_point_px!r}"
        raise InputError(msg) from None
    if not (math.isfinite(cx) and math.isfinite(cy)):
        msg = f"principal_point_px: expected finite (cx, cy) in pixels, got ({cx}, {cy})"
        raise InputError(msg)
    return cx, cy


def tau_from_flow(
    field: FlowField,
    *,
    principal_point_px: tuple[float, float] | None = None,
    position: FeaturePosition = FeaturePosition.CURRENT,
) -> FeatureTaus:
    """|tau| = |p| / |p_dot| per feature (thesis 5.2; magnitude of eq. 3.7).

    Args:
        field: Sparse flow; positions in OpenCV pixels of the current frame, velocities in px/s.
        principal_point_px: (cx, cy) origin of p in pixels; None = image centre
            ``((W - 1) / 2, (H - 1) / 2)``.
        position: Measure p in the current frame (thesis) or the previous one (no one-frame
            lag); see :class:`FeaturePosition`.

    Returns:
        The finite taus of the valid features and the validity mask. A feature with zero or
        non-finite flow, or with |tau| > :data:`MAX_TAU_S`, is dropped (never inf or NaN).

    Raises:
        InputError: If ``principal_point_px`` is not two finite numbers.
    """
    cx, cy = check_principal_point(
        principal_point_px, width_px=field.width_px, height_px=field.height_px
    )
    # Huge finite inputs may overflow to inf here; those features are dropped below, so the
    # floating-point warnings carry no information.
    with np.errstate(over="ignore", invalid="ignore"):
        x_px, y_px = field.x_px, field.y_px
        if position is FeaturePosition.PREVIOUS:
            x_px = x_px - field.vx_pxps * field.dt_s
            y_px = y_px - field.vy_pxps * field.dt_s
        radius_px = np.hypot(x_px - cx, y_px - cy)
        speed_pxps = np.hypot(field.vx_pxps, field.vy_pxps)
        valid = np.isfinite(radius_px) & np.isfinite(speed_pxps) & (speed_pxps > 0.0)
        tau_s = np.divide(radius_px[valid], speed_pxps[valid])
    slow = ~(tau_s <= MAX_TAU_S)
    if slow.any():
        where = np.flatnonzero(valid)
        valid[where[slow]] = False
        tau_s = tau_s[~slow]
    return FeatureTaus(np.asarray(tau_s, dtype=np.float64), valid)
