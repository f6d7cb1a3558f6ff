"""TauValues messages as a Tau Computation node sends them: per-frame taus and their samples."""

from __future__ import annotations

import math

import numpy as np

from taunav.perception import FrameSamples, RoiLayout
from taunav.ros.core import TauValuesData, taus_to_wire
from taunav.types import REGION_NAMES, RoiTaus


def tau_values(
    taus: RoiTaus,
    *,
    stamp_s: float,
    dt_s: float = 1 / 30,
    per_region: int = 12,
    height: int = 480,
    width: int = 752,
    frame_id: str = "",
) -> TauValuesData:
    """A TauValues whose samples make ``taus`` exact, pooled over any number of frames.

    Each valid region carries ``per_region`` features all of its tau: after the 15 % trim
    (int(0.15 * 12) = 1 at each end) 10 remain, enough for tau.min_count = 10, so the frame's
    own taus and the trimmed mean of a pool of such frames are exactly the given ones.
    """
    names = RoiLayout.reference().names
    values = dict(zip(REGION_NAMES, taus.as_array(), strict=True))
    samples = FrameSamples(
        names,
        tuple(np.full(0 if math.isnan(values[n]) else per_region, values[n]) for n in names),
        stamp_s=stamp_s,
        dt_s=dt_s,
    )
    stamped = RoiTaus.from_array(taus.as_array(), stamp_s=stamp_s)
    return taus_to_wire(stamped, height=height, width=width, frame_id=frame_id, samples=samples)
