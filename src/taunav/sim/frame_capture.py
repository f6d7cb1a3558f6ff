"""How the environment makes a camera frame: the renderer, the sensor effects and camera faults.

`FrameCapture` is the part of `taunav.sim.env.NavEnv` between the robot's pose and the image
it returns: it asks the renderer for the light at a pose (several poses along the exposure when
the sensor blurs), applies the camera faults active at the frame's stamp (`taunav.sim.faults`)
and the sensor's seeded effects (`taunav.sim.sensor.Sensor`), and keeps the last delivered
image for dropped and frozen frames. `render_options` gives a `Renderer` the sensor's shading.
"""

from __future__ import annotations

import dataclasses
import inspect
from typing import TYPE_CHECKING, Any, Protocol, cast

import numpy as np
import numpy.typing as npt

from taunav.errors import InputError
from taunav.sim.faults import ActiveFaults, active_faults
from taunav.sim.renderer import RenderOptions
from taunav.sim.robot import RobotConfig, RobotState, advance_pose, body_velocity
from taunav.sim.sensor import (
    FrameEffects,
    Sensor,
    SensorConfig,
    SensorEffects,
    average_exposure,
    resolve_sensor,
)

if TYPE_CHECKING:
    from taunav.sim.camera import CameraConfig
    from taunav.sim.ground_truth import GroundTruth
    from taunav.sim.world import Pose2D

__all__ = [
    "FrameCapture",
    "FrameRenderer",
    "TimedFrameRenderer",
    "UInt8Image",
    "render_options",
    "takes_time",
]

UInt8Image = npt.NDArray[np.uint8]

#: No camera fault active.
NO_FAULTS = ActiveFaults()


class FrameRenderer(Protocol):
    """What the environment needs from a renderer (`taunav.sim.camera.Renderer` is one)."""

    def render(self, pose: Pose2D) -> UInt8Image:
        """Camera frame at `pose`, uint8 shape (H, W)."""
        ...

    def ground_truth(self, pose: Pose2D) -> GroundTruth:
        """Depth, surface ids and world points of the frame at `pose`."""
        ...


class TimedFrameRenderer(Protocol):
    """A renderer of a world with movers: frames and ground truth at a time (`Renderer` is one)."""

    def render(self, pose: Pose2D, *, t_s: float | None = ...) -> UInt8Image:
        """Camera frame at `pose` with the movers where they are at `t_s`."""
        ...

    def ground_truth(self, pose: Pose2D, *, t_s: float | None = ...) -> GroundTruth:
        """Depth, surface ids and world points of the frame at `pose` and `t_s`."""
        ...


def takes_time(renderer: object) -> bool:
    """Whether a renderer's `render` and `ground_truth` take the keyword ``t_s``."""
    for name in ("render", "ground_truth"):
        try:
            parameters = inspect.signature(getattr(renderer, name)).parameters
        except (AttributeError, TypeError, ValueError):
            return False
        if "t_s" not in parameters:
            return False
    return True


def render_options(sensor: SensorConfig | SensorEffects | None, **options: Any) -> RenderOptions:
    """Renderer options with the sensor's shading (`RenderOptions(**options)` otherwise).

    Args:
        sensor: The sensor section or effects whose ``shading`` and ``shading_falloff_m`` the
            renderer applies; None = none.
        **options: Other `RenderOptions` fields, e.g. ``mip_filter``.
    """
    effects = resolve_sensor(sensor)
    return RenderOptions(
        shading=effects.shading, shading_falloff_m=effects.shading_falloff_m, **options
    )


def _check_image(image: object, *, what: str) -> UInt8Image:
    array = np.asarray(image)
    if array.dtype != np.uint8 or array.ndim != 2 or array.size == 0:
        msg = (
            f"{what}: expected a non-empty uint8 (H, W) frame, "
            f"got {array.dtype} shape {array.shape}"
        )
        raise InputError(msg)
    return array


class FrameCapture:
    """The frames of one environment: render, fault and sensor effects, the last image kept.

    Args:
        renderer: Makes the light at a pose.
        sensor: The resolved sensor effects (faults included).
        camera: The camera (the sensor's noise is per pixel of its image).
        robot: The robot (its velocity limits give the arc the exposure blurs along).
        timed: Whether the world has movers: the renderer is then a `TimedFrameRenderer`
            and each render is at its time (the frame's stamp, earlier along the exposure).
    """

    def __init__(
        self,
        renderer: FrameRenderer,
        *,
        sensor: SensorEffects,
        camera: CameraConfig,
        robot: RobotConfig,
        timed: bool = False,
    ) -> None:
        self._renderer = renderer
        self._timed = timed
        self._sensor = sensor
        self._robot = robot
        self._stage = Sensor(sensor, camera)
        self._rng: np.random.Generator | None = None
        self._last_frame: UInt8Image | None = None
        self._faults = NO_FAULTS  # active at the latest frame
        self._frame_stamp_s = 0.0

    @property
    def last_frame(self) -> UInt8Image | None:
        """The image delivered last (not a copy); None before the episode's first frame."""
        return self._last_frame

    @property
    def faults(self) -> ActiveFaults:
        """The camera faults active at the latest frame."""
        return self._faults

    @property
    def frame_stamp_s(self) -> float:
        """Stamp at which the image delivered last was taken."""
        return self._frame_stamp_s

    def start(self, rng: np.random.Generator) -> None:
        """Begin an episode: the sensor effects draw from `rng`; no image yet."""
        self._rng = rng
        self._last_frame = None

    def skip(self, *, stamp_s: float) -> UInt8Image:
        """The last frame again (read-only), with this frame's sensor draws taken and dropped.

        Raises:
            InputError: Before the episode's first frame.
        """
        if self._sensor.enabled and self._rng is not None:
            self._stage.draw(self._rng, can_drop=self._last_frame is not None)
        self._faults = self._active_faults(stamp_s)
        last = self._last_frame
        if last is None:  # reset always renders; kept for type narrowing
            msg = "NavEnv.step: no frame yet; call reset() first"
            raise InputError(msg)
        view = last.view()
        view.setflags(write=False)
        return view

    def capture(
        self, state: RobotState, *, stamp_s: float, can_drop: bool
    ) -> tuple[UInt8Image, bool]:
        """The frame at `state`, stamped `stamp_s`: (a copy of the image, whether dropped)."""
        faults = self._faults = self._active_faults(stamp_s)
        if not faults.any and (not self._sensor.enabled or self._rng is None):
            frame = self._render(state.pose, stamp_s)
        else:
            effects = FrameEffects()
            if self._sensor.enabled and self._rng is not None:
                # Drawn at every frame, faulty or not, so a fault shifts no later draw.
                effects = self._stage.draw(
                    self._rng, can_drop=can_drop and self._last_frame is not None
                )
            last = self._last_frame
            if last is not None and (effects.dropped or faults.dropped):
                return last.copy(), True
            if last is not None and faults.frozen:
                # A stuck driver: the same image again, stamped now.
                self._frame_stamp_s = stamp_s
                return last.copy(), False
            if self._sensor.blurs:
                # The exposure ends at the frame stamp; poses before it follow the arc of the
                # last applied velocity backwards (exact within the last physics step).
                velocity = body_velocity(state.command, config=self._robot)
                count = self._sensor.blur_samples
                back_s = [-self._sensor.exposure_s * i / (count - 1) for i in range(count)]
                renders = [
                    self._render(advance_pose(state.pose, velocity, dt_s), stamp_s + dt_s)
                    for dt_s in back_s
                ]
                exposure: npt.NDArray[np.floating[Any]] | UInt8Image = average_exposure(renders)
            else:
                exposure = self._render(state.pose, stamp_s)
            if faults.changes_light:
                exposure = faults.expose(exposure)
                effects = dataclasses.replace(effects, gain=effects.gain * faults.gain)
            frame = self._stage.expose(exposure, effects)
        self._last_frame = frame
        self._frame_stamp_s = stamp_s
        return frame.copy(), False

    def _active_faults(self, stamp_s: float) -> ActiveFaults:
        if not self._sensor.faults:
            return NO_FAULTS
        return active_faults(self._sensor.faults, stamp_s)

    def _render(self, pose: Pose2D, t_s: float) -> UInt8Image:
        if self._timed:
            image = cast("TimedFrameRenderer", self._renderer).render(pose, t_s=t_s)
        else:
            image = self._renderer.render(pose)
        return _check_image(image, what="renderer.render")
