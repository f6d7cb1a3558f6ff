"""The Tau Computation core (taunav.ros.nodes.tau): pins, principal point, bad messages."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav import InputError
from taunav.perception import RoiLayout
from taunav.ros.core import OpticalFlowData, TauCore, TauValuesData

from .support import NAN, H, Log, W, finite_or_not


def looming_flow(
    taus_s: dict[str, float], *, principal_point: tuple[float, float], per_region: int = 20
) -> OpticalFlowData:
    """Features inside each reference region moving radially with |p| / |p_dot| = its tau."""
    rng = np.random.default_rng(5)
    cx, cy = principal_point
    columns: list[np.ndarray] = []
    for region in RoiLayout.reference().regions:
        if region.name not in taus_s:
            continue
        left, top, right, bottom = region.corners_px(width_px=W, height_px=H)
        x = rng.uniform(left + 3, right - 3, per_region)
        y = rng.uniform(top + 3, bottom - 3, per_region)
        tau_s = taus_s[region.name]
        columns.append(np.stack([x, y, (x - cx) / tau_s, (y - cy) / tau_s]))
    x, y, vx, vy = np.concatenate(columns, axis=1)
    return OpticalFlowData(7.0, "front_camera", H, W, 1 / 60, x, y, vx, vy)


def test_tau_values_pin() -> None:
    # Every feature of a region moves away from the principal point with |p| / |p_dot| equal
    # to the region's tau (a looming pattern): each region's trimmed mean is exactly that tau.
    # No centre features: it is missing (-1 on the wire).
    taus = {"far_left": 1.0, "left": 2.0, "right": 4.0, "far_right": 5.0}
    core = TauCore()
    out = core.on_flow(looming_flow(taus, principal_point=((W - 1) / 2, (H - 1) / 2)))
    assert isinstance(out, TauValuesData)
    assert (out.stamp_s, out.frame_id, out.height, out.width) == (7.0, "front_camera", H, W)
    got = (out.tau_fl, out.tau_l, out.tau_c, out.tau_r, out.tau_fr)
    assert got == pytest.approx((1.0, 2.0, -1.0, 4.0, 5.0), rel=1e-5)


def test_tau_uses_the_camera_principal_point() -> None:
    # The pattern looms from (300, 200), not the image centre: only with the camera's
    # intrinsics are the taus exact; CameraInfo at half size is scaled (and logged once).
    taus = {"far_left": 1.0, "left": 2.0, "right": 4.0, "far_right": 5.0}
    flow = looming_flow(taus, principal_point=(300.0, 200.0))
    log = Log()
    core = TauCore(log=log)
    off = core.on_flow(flow)
    assert off is not None
    assert off.tau_l != pytest.approx(2.0, rel=1e-3)
    half_k = [200.0, 0.0, 149.75, 0.0, 200.0, 99.75, 0.0, 0.0, 1.0]  # (300, 200) at half size
    assert core.on_camera_info(height=240, width=376, k=half_k, d=[])
    assert core.on_camera_info(height=240, width=376, k=half_k, d=[])  # repeats: no new log
    out = core.on_flow(dataclasses.replace(flow, stamp_s=8.0))
    assert out is not None
    assert (out.tau_fl, out.tau_l, out.tau_r, out.tau_fr) == pytest.approx((1, 2, 4, 5), rel=1e-5)
    assert core.principal_point_px(width=W, height=H) == pytest.approx((300.0, 200.0))
    assert len(log) == 2
    assert "principal point" in log[0]
    assert "scaled" in log[1]


def test_tau_core_bad_messages() -> None:
    log = Log()
    core = TauCore(log=log)
    good = looming_flow({"left": 2.0}, principal_point=((W - 1) / 2, (H - 1) / 2))
    assert core.on_flow(dataclasses.replace(good, dt=0.0)) is None
    assert core.on_flow(dataclasses.replace(good, x=good.x[:-1])) is None
    assert len(log) == 1  # one burst of bad flow
    assert core.on_flow(good) is not None
    assert core.on_flow(good) is None  # repeated stamp
    assert core.on_camera_info(height=H, width=W, k=[0.0] * 9, d=[]) is False
    assert "not calibrated" in log[-1]
    assert core.principal_point_px(width=W, height=H) == ((W - 1) / 2, (H - 1) / 2)  # centre


def test_tau_core_fixed_principal_point() -> None:
    flow = looming_flow({"right": 4.0}, principal_point=(300.0, 200.0))
    out = TauCore(principal_point_px=(300.0, 200.0)).on_flow(flow)
    assert out is not None
    assert out.tau_r == pytest.approx(4.0, rel=1e-5)
    with pytest.raises(InputError, match="principal_point_px"):
        TauCore(principal_point_px=(NAN, 1.0))


@settings(max_examples=60, deadline=None)
@given(
    n=st.integers(0, 30),
    extra=st.integers(0, 2),
    dt=finite_or_not,
    size=st.tuples(st.integers(-1, 800), st.integers(-1, 500)),
    coordinate=finite_or_not,
)
def test_tau_core_never_raises(
    n: int, extra: int, dt: float, size: tuple[int, int], coordinate: float
) -> None:
    rng = np.random.default_rng(n)
    x = np.append(rng.uniform(0, 752, n), [coordinate] * min(extra, 1))
    msg = OpticalFlowData(1.0, "", size[1], size[0], dt, x, rng.uniform(0, 480, x.size + extra),
                          rng.normal(0, 50, x.size), rng.normal(0, 50, x.size))  # fmt: skip
    out = TauCore(log=Log()).on_flow(msg)
    if out is not None:
        values = [out.tau_fl, out.tau_fr, out.tau_l, out.tau_r, out.tau_c]
        assert all(math.isfinite(v) and (v == -1.0 or v >= 0.0) for v in values)
