"""Camera faults in time (``sensor.faults``): which are active at a frame, and what they do.

The simulated clock decides: a fault is active at the frame with stamp t when
``at_s <= t < at_s + duration_s`` (:class:`~taunav.config.sensor.SensorFault`). The environment
(:class:`taunav.sim.env.NavEnv`) asks :func:`active_faults` at every frame it captures and
applies the answer where a camera would go wrong:

- ``drop_burst``: no frame is delivered; the environment returns the last delivered one flagged
  ``frame_dropped`` (as for a random drop), and the stamp of the returned frame stays.
- ``freeze``: the last delivered frame is delivered again, bit for bit, with the new stamp (a
  stuck driver). Perception reads a repeated frame while the camera moves as blind
  (:class:`taunav.pipeline.stages.FlowStage`).
- ``blackout``, ``occlude_left``, ``occlude_right``, ``exposure_step`` change the light before
  the sensor: the exposure (the render, or the mean of the motion-blur renders) is zero
  (blackout), or half of it is a flat dark occluder at :data:`OCCLUDER_GRAY` (a hand or lens cap
  in front of the lens), or the frame's exposure gain is multiplied by the fault's ``gain``.
  The sensor's noise, gain and quantisation then apply as to any frame, so a black frame of a
  noisy camera is noise around zero, clipped at 0 (a real camera's dark frame), and the ideal
  camera's black frame is all zeros.

Precedence when faults overlap: drop_burst, then freeze, then the light faults together (gains
multiply). Faults draw nothing at random: the sensor's draws are taken at every frame as
without faults, so the frames after a fault are those of the fault-free run at the same pose.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import numpy.typing as npt

from taunav.config.sensor import FaultKind, SensorFault

if TYPE_CHECKING:
    from collections.abc import Iterable

__all__ = ["OCCLUDER_GRAY", "ActiveFaults", "FaultKind", "SensorFault", "active_faults"]

#: Gray level of an occluder (a hand or a cap close to the lens: dark, out of focus, flat).
OCCLUDER_GRAY: Final = 20.0

#: Frame stamps are k / rate_hz, not exact in binary: a fault starts and ends this close to its
#: bound (frames are milliseconds apart, so nothing else is this close).
_STAMP_EPS_S: Final = 1.0e-9

#: Bounds of the combined exposure-step gain.
_MIN_GAIN: Final = 1.0e-6
_MAX_GAIN: Final = 1.0e6


@dataclass(frozen=True)
class ActiveFaults:
    """The faults active at one frame.

    Attributes:
        kinds: The kinds active, in the order of ``sensor.faults``, each once.
        gain: Product of the active exposure steps' gains (1 = none).
    """

    kinds: tuple[FaultKind, ...] = ()
    gain: float = 1.0

    @property
    def any(self) -> bool:
        """Whether any fault is active."""
        return bool(self.kinds)

    @property
    def dropped(self) -> bool:
        """No frame is delivered (drop_burst)."""
        return FaultKind.DROP_BURST in self.kinds

    @property
    def frozen(self) -> bool:
        """The last delivered frame is repeated (freeze)."""
        return FaultKind.FREEZE in self.kinds

    @property
    def changes_light(self) -> bool:
        """Whether the exposure itself changes (blackout, occlusion, exposure step)."""
        return any(
            kind in self.kinds
            for kind in (
                FaultKind.BLACKOUT,
                FaultKind.OCCLUDE_LEFT,
                FaultKind.OCCLUDE_RIGHT,
                FaultKind.EXPOSURE_STEP,
            )
        )

    def expose(
        self, exposure: npt.NDArray[np.floating[Any]] | npt.NDArray[np.uint8]
    ) -> npt.NDArray[np.floating[Any]] | npt.NDArray[np.uint8]:
        """The exposure with blackout and occlusion applied (a new array; gain is separate).

        Args:
            exposure: Shape (H, W) linear image in gray levels (uint8 render or float mean).

        Returns:
            Same shape and dtype: all zero for a blackout; the left half (columns below W // 2)
            or the right half (columns from W // 2) at :data:`OCCLUDER_GRAY` when occluded.
        """
        image = np.array(exposure, copy=True)
        if FaultKind.BLACKOUT in self.kinds:
            image[...] = 0
            return image
        half = image.shape[1] // 2
        if FaultKind.OCCLUDE_LEFT in self.kinds:
            image[:, :half] = OCCLUDER_GRAY
        if FaultKind.OCCLUDE_RIGHT in self.kinds:
            image[:, half:] = OCCLUDER_GRAY
        return image


def active_faults(faults: Iterable[SensorFault], stamp_s: float) -> ActiveFaults:
    """The faults active at the frame with stamp ``stamp_s`` (module docstring).

    Args:
        faults: ``sensor.faults``.
        stamp_s: The frame's stamp, seconds of simulated time since the reset.
    """
    kinds: list[FaultKind] = []
    gain = 1.0
    for fault in faults:
        if fault.at_s - _STAMP_EPS_S <= stamp_s < fault.end_s - _STAMP_EPS_S:
            if fault.kind not in kinds:
                kinds.append(fault.kind)
            if fault.kind is FaultKind.EXPOSURE_STEP and fault.gain is not None:
                gain *= fault.gain
    # Overlapping steps multiply; kept within [1e-6, 1e6] so no product of finite gains can
    # overflow to inf (inf times a black pixel would be NaN).
    return ActiveFaults(tuple(kinds), min(max(gain, _MIN_GAIN), _MAX_GAIN))
