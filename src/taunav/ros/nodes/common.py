"""What the node cores share: problem logging, stamp checks, decoding, intrinsics, the watchdog.

The rules (bad input never raises, bursts are logged once, stamps must increase, zero speed
without valid perception) are in the docstring of :mod:`taunav.ros.nodes`.
"""

from __future__ import annotations

import abc
import logging
import math
import re
import time
from dataclasses import dataclass, replace
from enum import Enum, StrEnum
from typing import TYPE_CHECKING, Any, Final, Protocol, TypeAlias

from taunav.config import RunConfig
from taunav.errors import ConfigError, InputError
from taunav.perception.intrinsics import CameraIntrinsics, intrinsics_from_camera_info
from taunav.pipeline import YawRateIntegral
from taunav.ros.convert import (
    CompressedImageData,
    ImageData,
    TauValuesData,
    TwistData,
    compressed_to_array,
    image_to_array,
    taus_to_wire,
)

if TYPE_CHECKING:
    from collections.abc import Callable, Sequence

    import numpy as np
    import numpy.typing as npt

    from taunav.pipeline import TauStage, TauStageOutput

    #: What the cores log problems through (an adapter's logger's warn).
    LogFn: TypeAlias = Callable[[str], None]

__all__ = ["YawRateStatus"]


def _default_log(text: str) -> None:
    logging.getLogger("taunav.ros").warning("%s", text)


class _Problem(StrEnum):
    """The kinds of input problem a core reports (each throttled on its own)."""

    IMAGE = "image"  # an image that cannot be decoded or tracked
    STAMP = "stamp"  # a stamp that is not finite, repeated or earlier than the previous one
    RESTART = "restart"  # a stamp far earlier than the previous one: the clock restarted
    SIZE = "size"  # an image of another size than the previous one
    GAP = "gap"  # the stream resumed after a silence longer than safety.lost_timeout_s
    FLOW = "flow"  # an OpticalFlow message that cannot be read
    SAMPLES = "samples"  # TauValues without usable per-feature samples
    CAMERA_INFO = "camera_info"  # an unusable CameraInfo
    CLOCK = "clock"  # a timer tick at a time that is not finite
    YAW_RATE = "yaw_rate"  # derotation without a usable yaw rate (none, stale, unreadable)


#: At most one new line per kind of problem in this many seconds (of the wall clock: the
#: message stamps of a faulty stream are what cannot be trusted).
_THROTTLE_S: Final = 5.0
#: Numbers in a problem's text: masked, so one problem with other values is the same problem.
_NUMBERS: Final = re.compile(r"[-+]?\d+(?:\.\d+)?")


@dataclass
class _Burst:
    """The state of one kind of problem in :class:`_Problems`."""

    active: bool = False  # a burst is under way (no good message since it began)
    logged: bool = False  # its first message was logged
    pending: int = 0  # messages counted but not yet reported
    last_s: float | None = None  # when a line of this kind was last logged


class _Problems:
    """Logs problems once per burst of a kind, and each problem at most once per ``period_s``.

    The first message of a burst is logged and the rest counted until the stream recovers,
    when the count is logged. A stream alternating good and bad messages (a flaky camera at
    30 Hz) makes a burst of one message each time: a burst that begins with the problem (its
    kind and text, numbers aside) logged within the last ``period_s`` is counted instead, and
    the count is logged once ``period_s`` has passed (with the next line of that kind, or at a
    recovery), so no problem floods the log, none goes unreported, and another problem of the
    same kind is still seen.
    """

    def __init__(
        self,
        log: LogFn,
        *,
        period_s: float = _THROTTLE_S,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self._log = log
        self._period_s = period_s
        self._clock = clock
        self._bursts: dict[_Problem, _Burst] = {}
        self._logged_s: dict[tuple[_Problem, str], float] = {}  # when each problem was logged

    def _due(self, burst: _Burst, now_s: float) -> bool:
        return burst.last_s is None or now_s - burst.last_s >= self._period_s

    def report(self, kind: _Problem, text: str) -> None:
        burst = self._bursts.setdefault(kind, _Burst())
        if burst.active:
            burst.pending += 1
            return
        burst.active = True
        now_s = self._clock()
        key = (kind, _NUMBERS.sub("#", text))
        last_s = self._logged_s.get(key)
        if last_s is not None and now_s - last_s < self._period_s:
            burst.logged = False
            burst.pending += 1
            return
        earlier = f"; {burst.pending} more since the last report" if burst.pending else ""
        self._log(
            f"{text} (further {kind} problems are counted until the stream recovers{earlier})"
        )
        burst.logged, burst.pending, burst.last_s = True, 0, now_s
        self._logged_s[key] = now_s

    def recovered(self) -> None:
        now_s: float | None = None
        for kind, burst in self._bursts.items():
            burst.active = False
            if not burst.pending:
                continue
            now_s = self._clock() if now_s is None else now_s
            if burst.logged or self._due(burst, now_s):
                self._log(f"{kind}: {burst.pending} more message(s) were ignored before recovery")
                burst.pending, burst.last_s = 0, now_s
            burst.logged = False


class _Stamp(Enum):
    """Verdict on a message stamp."""

    NEXT = "next"  # after the previous one: use it
    INVALID = "invalid"  # not finite: ignore
    STALE = "stale"  # repeated or slightly earlier: ignore
    RESTART = "restart"  # far earlier: the clock restarted; start over


class _StampGuard:
    """Keeps message stamps increasing (module docstring)."""

    def __init__(self) -> None:
        self.last_s: float | None = None

    def check(self, stamp_s: float, *, clock_reset_s: float) -> _Stamp:
        if not math.isfinite(stamp_s):
            return _Stamp.INVALID
        if self.last_s is None or stamp_s > self.last_s:
            return _Stamp.NEXT
        if stamp_s <= self.last_s - clock_reset_s:
            return _Stamp.RESTART
        return _Stamp.STALE

    def accept(self, stamp_s: float) -> None:
        self.last_s = stamp_s

    def reset(self) -> None:
        self.last_s = None


def _stamp_problem(problems: _Problems, what: str, verdict: _Stamp, stamp_s: float,
                   last_s: float | None) -> None:  # fmt: skip
    if verdict is _Stamp.INVALID:
        problems.report(_Problem.STAMP, f"{what}: stamp {stamp_s} s is not a finite time: ignored")
    else:
        problems.report(
            _Problem.STAMP,
            f"{what}: stamp {stamp_s:.6f} s is not after the previous {last_s:.6f} s "
            "(out of order or repeated): ignored",
        )


def _resumed_after_gap(problems: _Problems, what: str, guard: _StampGuard, stamp_s: float,
                       lost_timeout_s: float) -> bool:  # fmt: skip
    """Whether an image comes more than ``lost_timeout_s`` after the previous one (logged).

    The view moved on while nobody looked (a camera driver that died and came back): flow
    tracked across the silence would divide its displacement by the whole gap, so the core
    starts new tracks instead.
    """
    last_s = guard.last_s
    if last_s is None or stamp_s - last_s <= lost_timeout_s:
        return False
    problems.report(
        _Problem.GAP,
        f"{what}: image {stamp_s - last_s:.2f} s after the previous one "
        f"(> safety.lost_timeout_s = {lost_timeout_s:g} s): tracks restart",
    )
    return True


def _decode(msg: ImageData | CompressedImageData) -> npt.NDArray[np.uint8]:
    given: object = msg  # object: adapters may pass anything
    if isinstance(given, ImageData):
        return image_to_array(given)
    if isinstance(given, CompressedImageData):
        return compressed_to_array(given)
    text = f"expected an ImageData or CompressedImageData, got {type(given).__name__}"
    raise InputError(text)


def _run_with(**sections: Any) -> RunConfig:  # RunConfig sections by name
    try:
        return replace(RunConfig(), **sections)
    except (TypeError, ValueError) as exc:
        raise ConfigError(str(exc)) from None


def _check_type(name: str, value: object, kind: type) -> None:
    if not isinstance(value, kind):
        msg = f"{name}: expected a {kind.__name__}, got {type(value).__name__}"
        raise ConfigError(msg)


#: A field of view within this of the one the controller's gains are scaled for keeps the
#: controller, degrees: CameraInfo repeats with every frame, and a recalibration by a fraction of
#: a pixel is no reason to start the cycle over.
_HFOV_TOLERANCE_DEG: Final = 0.05


def _rescaled(scaled_deg: float | None, hfov_deg: float) -> bool:
    """Whether a controller scaled for ``scaled_deg`` must be rebuilt for ``hfov_deg``."""
    return scaled_deg is None or abs(hfov_deg - scaled_deg) >= _HFOV_TOLERANCE_DEG


def _camera_info_intrinsics(
    problems: _Problems,
    owner: str,
    *,
    height: int,
    width: int,
    k: Sequence[float],
    d: Sequence[float],
) -> CameraIntrinsics | None:
    """The intrinsics of a sensor_msgs/CameraInfo; None (reported) if unusable."""
    try:
        return intrinsics_from_camera_info(height, width, k, d)
    except InputError as exc:
        problems.report(_Problem.CAMERA_INFO, f"{owner}: CameraInfo ignored: {exc}")
        return None


def _hfov_line(owner: str, hfov_deg: float, reference_deg: float) -> str:
    """The log line of a controller rescaled for a camera's field of view."""
    return (
        f"{owner}: camera field of view {hfov_deg:.1f} deg (CameraInfo): controller gains scaled "
        f"from laws.reference_hfov_deg {reference_deg:g} deg; the cycle starts over"
    )


class _Intrinsics:
    """The principal point source of a tau-computing core: CameraInfo / YAML intrinsics."""

    def __init__(self, log: LogFn, *, owner: str) -> None:
        self._log = log
        self.owner = owner  # the core's node name, for its log lines
        self.camera: CameraIntrinsics | None = None
        self._scaled_for: tuple[int, int] | None = None

    def set(self, intrinsics: CameraIntrinsics) -> None:
        given: object = intrinsics
        if not isinstance(given, CameraIntrinsics):
            msg = f"set_intrinsics: expected CameraIntrinsics, got {type(given).__name__}"
            raise InputError(msg)
        if intrinsics == self.camera:
            return  # CameraInfo repeats with every frame
        self.camera = intrinsics
        self._scaled_for = None
        self._log(
            f"camera intrinsics {intrinsics.width}x{intrinsics.height}: principal point "
            f"({intrinsics.cx:.2f}, {intrinsics.cy:.2f}) px replaces the image-centre default"
        )

    def principal_point(self, width: int, height: int) -> tuple[float, float] | None:
        camera = self.camera
        if camera is None:
            return None
        if (width, height) != (camera.width, camera.height) and self._scaled_for != (width, height):
            self._scaled_for = (width, height)
            cx, cy = camera.principal_point_px(width=width, height=height)
            self._log(
                f"images are {width}x{height} but the intrinsics are for "
                f"{camera.width}x{camera.height}: principal point scaled to ({cx:.2f}, {cy:.2f}) px"
            )
        return camera.principal_point_px(width=width, height=height)


class YawRateStatus(Enum):
    """Where the yaw rate a frame was derotated with came from (``perception.derotation=imu``)."""

    #: Derotation is off: no yaw rate is read.
    OFF = "off"
    #: The mean of the samples that arrived since the previous frame.
    MEASURED = "measured"
    #: No sample since the previous frame; the latest, at most ``node.yaw_rate_max_age_s`` old.
    HELD = "held"
    #: No sample has arrived yet: the frame is used without derotation.
    MISSING = "missing"
    #: The latest sample is older than ``node.yaw_rate_max_age_s``: used without derotation.
    STALE = "stale"


class _YawRates:
    """Yaw-rate samples (IMU or odometry) between frames -> each frame's mean rate.

    The samples go into the pipeline's accumulator (:class:`~taunav.pipeline.YawRateIntegral`,
    each sample the mean rate since the one before); at a frame, the mean since the previous
    frame is used if its latest sample is at most ``max_age_s`` older than the frame, else the
    latest sample alone if it is that recent (a source slower than the camera); otherwise the
    frame has no yaw rate and a throttled warning says why.
    """

    def __init__(self, problems: _Problems, *, owner: str) -> None:
        self._problems = problems
        self._owner = owner
        self.source = "the yaw-rate topic"  # for the warnings; the adapter names its topic
        self._integral = YawRateIntegral()
        self._guard = _StampGuard()
        self._latest: tuple[float, float] | None = None  # (stamp_s, yaw_rate_radps)
        self.counts = {status.value: 0 for status in YawRateStatus}
        self.samples = 0  # taken since construction

    def reset(self) -> None:
        """Forget every sample (the clock restarted)."""
        self._integral = YawRateIntegral()
        self._guard.reset()
        self._latest = None

    def add(self, stamp_s: float, yaw_rate_radps: float, *, clock_reset_s: float) -> bool:
        what = f"{self._owner}: yaw-rate sample from {self.source}"
        try:
            stamp, rate = float(stamp_s), float(yaw_rate_radps)
        except (TypeError, ValueError):
            stamp = rate = math.nan
        if isinstance(yaw_rate_radps, bool) or not math.isfinite(rate):
            self._problems.report(
                _Problem.YAW_RATE, f"{what}: {yaw_rate_radps!r} rad/s is not finite: ignored"
            )
            return False
        verdict = self._guard.check(stamp, clock_reset_s=clock_reset_s)
        if verdict in (_Stamp.INVALID, _Stamp.STALE):
            _stamp_problem(self._problems, what, verdict, stamp, self._guard.last_s)
            return False
        if verdict is _Stamp.RESTART:
            self.reset()
        self._guard.accept(stamp)
        self._integral.add(stamp, rate)
        self._latest = (stamp, rate)
        self.samples += 1
        return True

    def frame(self, stamp_s: float, *, max_age_s: float) -> tuple[float | None, YawRateStatus]:
        mean = self._integral.frame(stamp_s)
        latest = self._latest
        if latest is None:
            status = YawRateStatus.MISSING
            text = f"no yaw-rate sample has arrived on {self.source}"
        elif stamp_s - latest[0] > max_age_s:
            status = YawRateStatus.STALE
            text = (
                f"the latest yaw-rate sample on {self.source} is {stamp_s - latest[0]:.3f} s "
                f"older than the frame (> node.yaw_rate_max_age_s = {max_age_s:g} s)"
            )
        elif mean is not None:
            status, text = YawRateStatus.MEASURED, ""
        else:
            status, text, mean = YawRateStatus.HELD, "", latest[1]
        self.counts[status.value] += 1
        if text:
            self._problems.report(
                _Problem.YAW_RATE,
                f"{self._owner}: perception.derotation=imu but {text}: the frame is used "
                "without derotation",
            )
            return None, status
        return mean, status


class _YawRateInput:
    """The yaw-rate input of a tau-computing core (TauCore, CombinedCore; module docstring).

    The core keeps a :class:`_YawRates` in ``_yaw`` and its configuration in ``_run`` (the
    clock-reset bound ``safety.clock_reset_s``).
    """

    _yaw: _YawRates
    _run: RunConfig

    @property
    def yaw_rate_source(self) -> str:
        """What the warnings call the yaw-rate source (the adapter sets its topic)."""
        return self._yaw.source

    @yaw_rate_source.setter
    def yaw_rate_source(self, text: str) -> None:
        self._yaw.source = str(text)

    @property
    def yaw_rate_stats(self) -> dict[str, int]:
        """Frames by :class:`YawRateStatus` value since construction (a copy)."""
        return dict(self._yaw.counts)

    @property
    def yaw_rate_samples(self) -> int:
        """Yaw-rate samples taken since construction (ignored ones not counted)."""
        return self._yaw.samples

    def on_yaw_rate(self, stamp_s: float, yaw_rate_radps: float) -> bool:
        """Take one yaw-rate sample (IMU or odometry), the mean rate since the one before.

        Args:
            stamp_s: The sample's stamp, seconds (the clock of the frames).
            yaw_rate_radps: Yaw rate, rad/s, counter-clockwise from above positive.

        Returns:
            False for a sample that was ignored (not finite, stamp out of order; logged).
        """
        return self._yaw.add(stamp_s, yaw_rate_radps, clock_reset_s=self._run.safety.clock_reset_s)


class _CameraInput(abc.ABC):
    """The camera-intrinsics inputs of a tau-computing core (TauCore, CombinedCore).

    The core keeps an :class:`_Intrinsics` (what was received, logged once) in
    ``_intrinsics`` and its problems in ``_problems``, and gives its TauStage through
    :meth:`_tau_stage`; the stage holds the intrinsics tau is measured with.
    """

    _intrinsics: _Intrinsics
    _problems: _Problems

    @abc.abstractmethod
    def _tau_stage(self) -> TauStage:
        """The TauStage this core feeds (its intrinsics are the ones tau is measured with)."""

    @property
    def intrinsics(self) -> CameraIntrinsics | None:
        """The camera intrinsics, once known."""
        return self._intrinsics.camera

    def set_intrinsics(self, intrinsics: CameraIntrinsics) -> None:
        """Measure tau from the calibrated principal point (scaled if the images differ in size).

        Raises:
            InputError: If ``intrinsics`` is not a CameraIntrinsics.
        """
        self._intrinsics.set(intrinsics)
        self._tau_stage().set_intrinsics(self._intrinsics.camera)

    def on_camera_info(
        self, *, height: int, width: int, k: Sequence[float], d: Sequence[float]
    ) -> bool:
        """Take the intrinsics of a sensor_msgs/CameraInfo; logs and returns False if unusable."""
        intrinsics = _camera_info_intrinsics(
            self._problems, self._intrinsics.owner, height=height, width=width, k=k, d=d
        )
        if intrinsics is None:
            return False
        self.set_intrinsics(intrinsics)
        return True

    def principal_point_px(self, *, width: int, height: int) -> tuple[float, float]:
        """The (cx, cy) tau is measured from for images of this size (TauStage's rule)."""
        self._intrinsics.principal_point(width, height)  # logs a size mismatch once
        return self._tau_stage().principal_point_px(width=width, height=height)


def _taus_message(out: TauStageOutput, *, height: int, width: int, frame_id: str) -> TauValuesData:
    """The TauValues of one frame: per-frame region taus and the per-feature samples."""
    return taus_to_wire(
        out.frame_taus.to_roi_taus(),
        height=height,
        width=width,
        frame_id=frame_id,
        samples=out.samples,
    )


class _Watchdog:
    """Zero speed while there is no valid perception (module docstring, Safety)."""

    def __init__(self, log: LogFn, what: str) -> None:
        self._log = log
        self._what = what
        self.perceiving = False  # a valid perception arrived and has not timed out
        self._restart = False  # the next valid perception restarts the cycle
        self._seen_since_tick = False
        self._last_valid_tick_s: float | None = None

    def valid(self) -> bool:
        """Note a valid perception; True when the cycle must restart (after a timeout)."""
        restart = self._restart
        if restart:
            self._log(f"{self._what}: valid perception again: driving")
        self.perceiving = True
        self._restart = False
        self._seen_since_tick = True
        return restart

    def tick(self, now_s: float, *, timeout_s: float) -> bool:
        """Advance the timer clock; True when the command must be zero now."""
        last = self._last_valid_tick_s
        if self._seen_since_tick or last is None or now_s < last:
            self._last_valid_tick_s = last = now_s
            self._seen_since_tick = False
        if self.perceiving and now_s - last >= timeout_s:
            self._log(
                f"{self._what}: no valid perception for {now_s - last:.2f} s "
                f"(safety.lost_timeout_s = {timeout_s:g} s): stopping"
            )
            self.perceiving = False
            self._restart = True
        return not self.perceiving


class _Ticked(Protocol):
    """What :func:`_tick` reads and sets on a core (the controller's and the combined node's)."""

    _problems: _Problems
    _watchdog: _Watchdog
    _twist: TwistData

    @property
    def node_name(self) -> str:
        """The node's name, for messages."""
        ...

    @property
    def run_config(self) -> RunConfig:
        """The configuration in use."""
        ...


def _tick(core: _Ticked, now_s: float) -> TwistData | None:
    try:
        now = float(now_s)
    except (TypeError, ValueError):
        now = math.nan
    if not math.isfinite(now):
        core._problems.report(
            _Problem.CLOCK, f"{core.node_name}: tick at {now_s!r} is not a finite time"
        )
        return TwistData.stop() if not core._watchdog.perceiving else None
    if core._watchdog.tick(now, timeout_s=core.run_config.safety.lost_timeout_s):
        core._twist = TwistData.stop()
        return core._twist
    return None
