"""Frames, messages and a log collector shared by the node core tests."""

from __future__ import annotations

import math

import cv2
import numpy as np
from hypothesis import strategies as st

from taunav import RoiTaus
from taunav.ros.core import ImageData, TauValuesData, array_to_image
from tests.ros.wire_support import tau_values

NAN = math.nan
HZ = 30.0
W, H = 752, 480
# Robot 0.5 m from the right wall of a 2 m corridor (tests/control/test_laws): u = 0.2 rad/s.
CORRIDOR = RoiTaus(far_left=0.75, left=1.5, centre=NAN, right=0.5, far_right=0.25)


class Log(list[str]):
    """Collects what a core logs."""

    def __call__(self, text: str) -> None:
        self.append(text)


def texture(height: int = 120, width: int = 188, *, seed: int = 0) -> np.ndarray:
    noise = np.random.default_rng(seed).integers(0, 256, size=(height + 40, width + 40))
    return cv2.GaussianBlur(noise.astype(np.uint8), (5, 5), 1.5)


def shifted(frame: np.ndarray, k: int, *, height: int = 120, width: int = 188) -> np.ndarray:
    # The camera pans: the scene moves k px to the right.
    return np.ascontiguousarray(frame[20 : 20 + height, 20 - k : 20 - k + width])


def image(frame: np.ndarray, k: int, *, hz: float = HZ) -> ImageData:
    return array_to_image(frame, stamp_s=100.0 + k / hz, frame_id="front_camera")


def taus_msg(
    stamp_s: float, taus: RoiTaus = CORRIDOR, *, per_region: int = 12, dt_s: float = 1 / HZ
) -> TauValuesData:
    """A TauValues as the Tau node sends it, exact for ``taus`` (tests.ros.wire_support)."""
    return tau_values(taus, stamp_s=stamp_s, dt_s=dt_s, per_region=per_region, height=H, width=W)


finite_or_not = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.just(1.0))
