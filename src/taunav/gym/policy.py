"""`TauPolicy`: taunav's tau controller as a Gymnasium policy, ``action = policy(obs, info)``.

It runs the navigation pipeline of `taunav.experiments.run_episode` (`taunav.pipeline.Pipeline`:
flow, taus, Sense-Perceive-Act controller, built from the same RunConfig) on the observations of
a `TaunavEnv`, feeding it frames the way `run_episode` does.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from taunav.errors import InputError
from taunav.gym.env import resolve_run_config
from taunav.pipeline import Pipeline

if TYPE_CHECKING:
    from collections.abc import Mapping

    import numpy.typing as npt

    from taunav.config import RunConfig
    from taunav.control.spa import ControlOutput
    from taunav.gym.env import ActionArray
    from taunav.perception.roi import RoiLayout
    from taunav.pipeline import PipelineStep
    from taunav.types import FlowField, RoiTaus

__all__ = ["TauPolicy", "observation_image"]


def observation_image(observation: Any) -> npt.NDArray[np.uint8]:
    """The gray (H, W) frame of a `TaunavEnv` observation (array (H, W, 1) / (H, W) or dict).

    Raises:
        InputError: If it holds no uint8 image of that shape.
    """
    image = observation.get("image") if isinstance(observation, dict) else observation
    array = np.asarray(image)
    if array.ndim == 3 and array.shape[2] == 1:
        array = array[:, :, 0]
    if array.dtype != np.uint8 or array.ndim != 2 or array.size == 0:
        msg = (
            f"observation: expected a uint8 (H, W, 1) image or a dict with one under 'image', "
            f"got {array.dtype} shape {array.shape}"
        )
        raise InputError(msg)
    return array


class TauPolicy:
    """The Sense-Perceive-Act tau controller, fed by a `TaunavEnv`'s observations and info.

    Each call does what `run_episode` does with one frame: the pipeline steps at
    `info["stamp_s"]` with the frame, or without one when the frame is a repeat
    (`info["frame_dropped"]`), and the controller's command is returned as the action (float32
    [speed_mps, yaw_rate_radps], clipped to the robot's limits, hence inside the environment's
    action space). As in `run_episode` with `sim.skip_unused_frames` (the default), frames the
    controller cannot use (`Pipeline.needs_frame` is False: the act phase but its last frame)
    are not tracked, and the tracks start afresh after them (`Pipeline.reset_tracks`); the
    environment still renders every frame, but the controller sees the same flow as in
    `run_episode` (with `sim.skip_unused_frames=false`, every frame is tracked).

    A frame with `info["frame_index"] == 0` (a reset frame) starts the policy afresh, so calling
    `reset()` between episodes is optional (handy with vector-env autoreset, one policy per
    sub-environment).

    Args:
        config: The environment's RunConfig (`env.unwrapped.config`) or the same mapping of
            dotted overrides; None = defaults.

    Raises:
        ConfigError: On a bad config.
    """

    def __init__(self, *, config: RunConfig | Mapping[str, Any] | None = None) -> None:
        self._config = resolve_run_config(config)
        cfg = self._config
        self._pipeline = Pipeline(cfg.pipeline())
        self._skip = cfg.sim.skip_unused_frames and cfg.spa.enabled
        robot = cfg.robot
        self._high = np.array([robot.max_speed_mps, robot.max_yaw_rate_radps])
        self._after_gap = False
        self._last_step: PipelineStep | None = None
        self._last_taus: RoiTaus | None = None
        self.reset()

    @property
    def config(self) -> RunConfig:
        """The run configuration."""
        return self._config

    @property
    def pipeline(self) -> Pipeline:
        """The navigation pipeline (its stages, the controller's phase schedule)."""
        return self._pipeline

    @property
    def layout(self) -> RoiLayout:
        """The regions of interest the taus are reported for."""
        return self._pipeline.layout

    @property
    def last_step(self) -> PipelineStep | None:
        """What the pipeline made of the latest frame (flow, per-frame taus, decision)."""
        return self._last_step

    @property
    def last_output(self) -> ControlOutput | None:
        """The controller's decision at the latest call (phase, mode, perceived, command)."""
        return None if self._last_step is None else self._last_step.output

    @property
    def last_perceived_taus(self) -> RoiTaus | None:
        """Region taus of the latest perceive step of this episode; None before the first."""
        return self._last_taus

    @property
    def last_flow(self) -> FlowField | None:
        """Flow of the latest frame (None when there was none: first, untracked, dropped)."""
        return None if self._last_step is None else self._last_step.flow

    def reset(self) -> None:
        """Forget the episode: tracks, controller and the latest outputs."""
        self._pipeline.reset()
        self._after_gap = False
        self._last_step = None
        self._last_taus = None

    def __call__(self, observation: Any, info: Mapping[str, Any]) -> ActionArray:
        """The action for this frame.

        Args:
            observation: The `TaunavEnv` observation (image or dict with "image").
            info: Its info dict: "stamp_s" is required; "frame_dropped", "frame_rendered" and
                "frame_index" are used when present.

        Returns:
            float32 [speed_mps, yaw_rate_radps].

        Raises:
            InputError: If the observation holds no image or info has no "stamp_s".
        """
        if "stamp_s" not in info:
            msg = "info: expected a 'stamp_s' entry (the frame's simulation time, seconds)"
            raise InputError(msg)
        if int(info.get("frame_index", -1)) == 0:
            self.reset()
        image = observation_image(observation)
        stamp_s = float(info["stamp_s"])
        # Asked before this step, as run_episode asks right after the previous one.
        track = not self._skip or self._pipeline.needs_frame(stamp_s)
        frame = None
        if not (track and info.get("frame_rendered", True)):
            self._after_gap = True
        elif not info.get("frame_dropped", False):
            if self._after_gap:
                # Tracks cannot be followed across untracked frames: start afresh.
                self._pipeline.reset_tracks()
                self._after_gap = False
            frame = image
        step = self._pipeline.step(frame, stamp_s)
        self._last_step = step
        output = step.output
        if output.roi_taus is not None:
            self._last_taus = output.roi_taus
        pair = np.array([output.command.speed_mps, output.command.yaw_rate_radps])
        action: ActionArray = np.clip(pair, -self._high, self._high).astype(np.float32)
        return action
