"""Log a run or a replay to Rerun: camera, flow, regions, taus, mode, command, floor plan.

:class:`RerunLogger` is a :class:`~taunav.viewer.observer.FrameObserver` that writes structured
data (not a drawn picture, unlike :func:`taunav.perception.draw.annotate_frame`) to an explicit
``rerun.RecordingStream``; :func:`open_rerun` makes that stream, spawns a viewer and/or records
to an ``.rrd`` file, sends the default layout (:func:`default_blueprint`) and closes it all.
This module imports rerun-sdk: import it only after :func:`taunav.viewer.require_rerun`, as the
commands do when a viewer flag is given, so that taunav runs without rerun-sdk.

Entities (:data:`ENTITY_PATHS`), on the timelines ``frame`` (sequence: the frame index) and
``sim_time`` (the frame's stamp as a duration; a replayed bag whose stamps are wall-clock
times, >= 1e9 s, gets them as timestamps instead):

- ``camera/image``: the camera frame (the pixels as they are, or a JPEG with ``jpeg_quality``),
  logged when the simulator rendered it;
- ``camera/flow``: the flow vectors, arrows from each feature's position in the previous frame
  to its position in this one (``v * dt``, pixels); none on a frame without flow;
- ``camera/regions``: the region rectangles, labelled with the latest perceived tau (s),
  logged when a label changes;
- ``taus/<region>``: each region's pooled tau at each perceive step, seconds (a region
  without a valid tau has no point there);
- ``command/speed_mps`` and ``command/yaw_rate_radps``: the command, m/s and rad/s, every
  frame;
- ``controller/mode`` and ``controller/phase``: the scene acted on and the Sense-Perceive-Act
  phase, as state changes; ``controller/events``: a text line per mode change;
- ``floor_plan/...`` (runs only): the world's walls, boxes, pillars, goal and centreline
  (static), the trajectory (one segment per frame) and the robot's pose and heading, in
  floor-plan metres; a static transform at ``floor_plan`` mirrors y so that it points up.

Image coordinates follow Rerun: pixel column ``i`` spans ``[i, i + 1)``, so features (OpenCV
pixel centres) are drawn at ``x_px + 0.5``, and a region ``[x0, x1)`` of the layout spans
``[x0 * W, x1 * W)``: the continuous frame of :mod:`taunav.perception.roi`.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import socket
import sys
import uuid
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Final, Literal

import cv2
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from taunav.types import REGION_NAMES
from taunav.viewer.observer import ViewerError

if TYPE_CHECKING:
    from collections.abc import Callable, Iterator

    import numpy.typing as npt

    from taunav.perception.roi import RoiLayout
    from taunav.sim.world import World
    from taunav.types import FlowField, RoiTaus
    from taunav.viewer.observer import ObservedFrame

__all__ = [
    "ENTITY_PATHS",
    "FRAME_TIMELINE",
    "TIME_TIMELINE",
    "VIEWER_PORT",
    "RerunLogger",
    "check_viewer_options",
    "default_blueprint",
    "open_rerun",
]

#: The entities :class:`RerunLogger` writes, by what they show (see the module docstring).
ENTITY_PATHS: Final = MappingProxyType(
    {
        "image": "camera/image",
        "flow": "camera/flow",
        "regions": "camera/regions",
        "speed": "command/speed_mps",
        "yaw_rate": "command/yaw_rate_radps",
        "mode": "controller/mode",
        "phase": "controller/phase",
        "events": "controller/events",
        "walls": "floor_plan/walls",
        "boxes": "floor_plan/boxes",
        "pillars": "floor_plan/pillars",
        "goal": "floor_plan/goal",
        "centreline": "floor_plan/centreline",
        "trajectory": "floor_plan/trajectory",
        "robot": "floor_plan/robot",
        **{f"tau_{name}": f"taus/{name}" for name in REGION_NAMES},
    }
)

#: The frame index timeline (a sequence).
FRAME_TIMELINE: Final = "frame"
#: The stamp timeline (a duration; timestamps for wall-clock stamps).
TIME_TIMELINE: Final = "sim_time"

#: Port of the viewer that ``--viewer`` starts or finds (Rerun's default).
VIEWER_PORT: Final = 9876

#: Stamps from this many seconds on are wall-clock times (after 2001-09-09), logged as such.
_EPOCH_STAMP_S: Final = 1e9

# RGB colours: the regions as in annotate_frame (outer blue, inner green, centre red), the two
# sides told apart by shade so that the tau plot can be read.
_REGION_RGB: Final = MappingProxyType(
    {
        "far_left": (40, 90, 255),
        "left": (0, 190, 0),
        "centre": (255, 40, 40),
        "right": (150, 230, 60),
        "far_right": (80, 200, 255),
    }
)
_PALETTE: Final = ((40, 90, 255), (0, 190, 0), (255, 40, 40), (255, 200, 0), (255, 0, 255))
_FLOW_RGB: Final = (255, 230, 0)
_WALL_RGB: Final = (225, 225, 225)
_TRAJECTORY_RGB: Final = (255, 140, 0)
_ROBOT_RGB: Final = (255, 60, 60)
_GOAL_RGB: Final = (60, 220, 60)
_CENTRELINE_RGB: Final = (120, 120, 120)
_SPEED_RGB: Final = (0, 170, 255)
_YAW_RATE_RGB: Final = (255, 120, 0)
_HEADING_M: Final = 0.6  # length of the robot's heading arrow
_CIRCLE_POINTS: Final = 48
_TAU_AXIS_S: Final = 10.0  # initial top of the tau plot (larger taus: zoom out or double-click)


def _ui(points: float) -> float:
    """A line radius in UI points (Rerun's negative radii): the same width at any zoom."""
    return -points


def _region_rgb(name: str, index: int) -> tuple[int, int, int]:
    return _REGION_RGB.get(name, _PALETTE[index % len(_PALETTE)])


def _tau_text(value: float) -> str:
    return "--" if math.isnan(value) else f"{value:.1f} s"


def _circle(x_m: float, y_m: float, radius_m: float) -> npt.NDArray[np.float64]:
    angles = np.linspace(0.0, 2.0 * math.pi, _CIRCLE_POINTS + 1)
    return np.stack([x_m + radius_m * np.cos(angles), y_m + radius_m * np.sin(angles)], axis=1)


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


class RerunLogger:
    """Log each frame of a run or a replay to a Rerun recording (module docstring).

    Args:
        recording: Where to log; the caller owns it (sinks, flushing, closing).
        jpeg_quality: None (default) logs the camera frames as they are (Rerun compresses them
            losslessly; the simulator's compress well); 1-100 logs them as JPEGs of that
            quality: smaller recordings of noisy real camera streams, at about 1-5 ms a frame.

    Raises:
        ViewerError: For a ``jpeg_quality`` out of its domain.
    """

    def __init__(self, recording: rr.RecordingStream, *, jpeg_quality: int | None = None) -> None:
        if jpeg_quality is not None and (
            isinstance(jpeg_quality, bool) or not 1 <= jpeg_quality <= 100
        ):
            msg = f"jpeg_quality: expected an integer in [1, 100] or None, got {jpeg_quality!r}"
            raise ViewerError(msg)
        self._rec = recording
        self._jpeg_quality = jpeg_quality
        self._layout: RoiLayout | None = None
        self._taus: RoiTaus | None = None
        self._mode: str | None = None
        self._phase: str | None = None
        self._last_xy: tuple[float, float] | None = None
        self._absolute_time: bool | None = None
        self._regions_logged: tuple[int, int, tuple[str, ...]] | None = None
        self._frames = 0

    @property
    def frames(self) -> int:
        """Frames logged so far."""
        return self._frames

    # -- FrameObserver ------------------------------------------------------------------------

    def start(self, *, layout: RoiLayout, world: World | None) -> None:
        """Log what does not change: series styles and, for a run, the world's floor plan."""
        log = self._rec.log
        self._layout = layout
        for index, name in enumerate(REGION_NAMES):
            colour = [_region_rgb(name, index)]
            log(ENTITY_PATHS[f"tau_{name}"],
                rr.SeriesLines(names=name, colors=colour, widths=2.0),
                rr.SeriesPoints(names=name, colors=colour, marker_sizes=3.0),
                static=True)  # fmt: skip
        log(ENTITY_PATHS["speed"],
            rr.SeriesLines(names="speed (m/s)", colors=[_SPEED_RGB], widths=2.0),
            static=True)  # fmt: skip
        log(ENTITY_PATHS["yaw_rate"],
            rr.SeriesLines(names="yaw rate (rad/s)", colors=[_YAW_RATE_RGB], widths=2.0),
            static=True)  # fmt: skip
        # What never changes is logged once; the frames then carry only what does (cheaper).
        log(ENTITY_PATHS["flow"], rr.Arrows2D.from_fields(colors=[_FLOW_RGB], radii=_ui(1.0)),
            static=True)  # fmt: skip
        if world is not None:
            self._log_world(world)
            log(ENTITY_PATHS["trajectory"],
                rr.LineStrips2D.from_fields(colors=[_TRAJECTORY_RGB], radii=_ui(1.5),
                                            draw_order=20.0), static=True)  # fmt: skip
            log(ENTITY_PATHS["robot"],
                rr.Arrows2D.from_fields(colors=[_ROBOT_RGB], radii=_ui(3.0), draw_order=30.0),
                static=True)  # fmt: skip

    def frame(self, frame: ObservedFrame) -> None:
        """Log one frame (what the module docstring lists)."""
        rec = self._rec
        self._set_time(frame.index, frame.stamp_s)
        step = frame.step
        if step.roi_taus is not None:
            self._taus = step.roi_taus
            for name, value in zip(REGION_NAMES, step.roi_taus.as_array(), strict=True):
                if math.isfinite(value):
                    rec.log(ENTITY_PATHS[f"tau_{name}"], rr.Scalars(float(value)))
        if frame.image is not None:
            self._log_camera(frame.image, frame.flow)
        rec.log(ENTITY_PATHS["speed"], rr.Scalars(frame.command.speed_mps))
        rec.log(ENTITY_PATHS["yaw_rate"], rr.Scalars(frame.command.yaw_rate_radps))
        mode, phase = step.mode.value, step.phase.value
        if mode != self._mode:
            rec.log(ENTITY_PATHS["mode"], rr.StateChange(state=mode))
            text = f"{frame.stamp_s:.2f} s: {self._mode or 'start'} -> {mode}"
            rec.log(ENTITY_PATHS["events"], rr.TextLog(text, level="INFO"))
            self._mode = mode
        if phase != self._phase:
            rec.log(ENTITY_PATHS["phase"], rr.StateChange(state=phase))
            self._phase = phase
        if frame.pose is not None:
            self._log_pose(frame.pose.x_m, frame.pose.y_m, frame.pose.theta_rad)
        self._frames += 1

    # -- internals ----------------------------------------------------------------------------

    def _set_time(self, index: int, stamp_s: float) -> None:
        if self._absolute_time is None:
            self._absolute_time = stamp_s >= _EPOCH_STAMP_S
        self._rec.set_time(FRAME_TIMELINE, sequence=index)
        if self._absolute_time:
            self._rec.set_time(TIME_TIMELINE, timestamp=stamp_s)
        else:
            self._rec.set_time(TIME_TIMELINE, duration=stamp_s)

    def _image(self, image: npt.NDArray[np.uint8]) -> rr.Image | rr.EncodedImage:
        model: Literal["BGR", "L"] = "BGR" if image.ndim == 3 else "L"
        if self._jpeg_quality is None:
            return rr.Image(image, color_model=model)
        ok, encoded = cv2.imencode(
            ".jpg", np.ascontiguousarray(image), [cv2.IMWRITE_JPEG_QUALITY, self._jpeg_quality]
        )
        if not ok:  # pragma: no cover - OpenCV encodes any uint8 image
            return rr.Image(image, color_model=model)
        return rr.EncodedImage(contents=encoded.tobytes(), media_type="image/jpeg")

    def _log_camera(self, image: npt.NDArray[np.uint8], flow: FlowField | None) -> None:
        log = self._rec.log
        height, width = image.shape[:2]
        log(ENTITY_PATHS["image"], self._image(image))
        # Every image gets its arrows (none without flow), so old arrows never lie on it.
        tails = vectors = np.zeros((0, 2))
        if flow is not None and flow.size and (flow.width_px, flow.height_px) == (width, height):
            tips = np.stack([flow.x_px, flow.y_px], axis=1) + 0.5
            vectors = np.stack([flow.vx_pxps, flow.vy_pxps], axis=1) * flow.dt_s
            keep = np.all(np.isfinite(tips), axis=1) & np.all(np.isfinite(vectors), axis=1)
            vectors = vectors[keep]
            tails = tips[keep] - vectors
        log(ENTITY_PATHS["flow"], rr.Arrows2D.from_fields(origins=tails, vectors=vectors))
        self._log_regions(width, height)

    def _log_regions(self, width: int, height: int) -> None:
        """The region boxes, when their labels or the image size changed since last logged."""
        if self._layout is None:
            return
        taus = self._taus
        values = {} if taus is None else dict(zip(REGION_NAMES, taus.as_array(), strict=True))
        regions = self._layout.regions
        labels = [f"{r.name} {_tau_text(float(values.get(r.name, math.nan)))}" for r in regions]
        key = (width, height, tuple(labels))
        if key == self._regions_logged:
            return  # the viewer shows the latest boxes logged: these
        self._regions_logged = key
        self._rec.log(ENTITY_PATHS["regions"], rr.Boxes2D(
            mins=[(r.x0 * width, r.y0 * height) for r in regions],
            sizes=[((r.x1 - r.x0) * width, (r.y1 - r.y0) * height) for r in regions],
            labels=labels, colors=[_region_rgb(r.name, i) for i, r in enumerate(regions)],
            show_labels=True, radii=_ui(1.5),
        ))  # fmt: skip

    def _log_world(self, world: World) -> None:
        from taunav.sim.world import box_corners  # noqa: PLC0415  # the simulator, for runs only

        # Floor-plan coordinates have y up; Rerun's 2D views draw y down: mirror the space.
        self._rec.log("floor_plan", rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
        walls = [np.asarray(wall.points, dtype=np.float64) for wall in world.walls]
        self._outline(ENTITY_PATHS["walls"], walls, _WALL_RGB, _ui(1.5))
        boxes = [np.vstack([c, c[:1]]) for c in (box_corners(box) for box in world.boxes)]
        self._outline(ENTITY_PATHS["boxes"], boxes, _WALL_RGB, _ui(1.5))
        pillars = [_circle(p.center[0], p.center[1], p.radius_m) for p in world.pillars]
        self._outline(ENTITY_PATHS["pillars"], pillars, _WALL_RGB, _ui(1.5))
        if world.goal is not None:
            goal = world.goal
            circle = _circle(goal.x_m, goal.y_m, goal.radius_m)
            self._outline(ENTITY_PATHS["goal"], [circle], _GOAL_RGB, _ui(1.0), label="goal")
        if world.centreline is not None:
            centreline = np.asarray(world.centreline, dtype=np.float64)
            self._outline(ENTITY_PATHS["centreline"], [centreline], _CENTRELINE_RGB, _ui(0.75))

    def _outline(
        self,
        path: str,
        strips: list[npt.NDArray[np.float64]],
        colour: tuple[int, int, int],
        radius: float,
        *,
        label: str | None = None,
    ) -> None:
        if strips:
            labels = None if label is None else [label]
            strip = rr.LineStrips2D(strips, colors=[colour], radii=radius, labels=labels)
            self._rec.log(path, strip, static=True)

    def _log_pose(self, x_m: float, y_m: float, theta_rad: float) -> None:
        log = self._rec.log
        here = (x_m, y_m)
        # One segment per frame: the default layout shows this entity from the start of time to
        # the cursor, so the viewer draws the path so far at any point of the timeline.
        if self._last_xy is not None:
            segment = np.array([[self._last_xy, here]])
            log(ENTITY_PATHS["trajectory"], rr.LineStrips2D.from_fields(strips=segment))
        self._last_xy = here
        heading = (_HEADING_M * math.cos(theta_rad), _HEADING_M * math.sin(theta_rad))
        robot = rr.Arrows2D.from_fields(origins=np.array([here]), vectors=np.array([heading]))
        log(ENTITY_PATHS["robot"], robot)


def default_blueprint(*, floor_plan: bool) -> rrb.Blueprint:
    """The layout the viewer opens with: camera (and floor plan) left, plots right.

    Args:
        floor_plan: Include the floor-plan view (runs; a replay has no world).
    """
    history = [
        rrb.VisibleTimeRange(timeline, start=rrb.TimeRangeBoundary.infinite(),
                             end=rrb.TimeRangeBoundary.cursor_relative())
        for timeline in (TIME_TIMELINE, FRAME_TIMELINE)
    ]  # fmt: skip
    left: list[rrb.View] = [rrb.Spatial2DView(origin="camera", name="camera: flow and regions")]
    if floor_plan:
        left.append(
            rrb.Spatial2DView(
                origin="/",
                contents="floor_plan/**",
                name="floor plan (m)",
                overrides={ENTITY_PATHS["trajectory"]: history},
            )
        )
    plots = rrb.Vertical(
        rrb.TimeSeriesView(origin="taus", name="region taus (s)",
                           axis_y=rrb.ScalarAxis(range=(0.0, _TAU_AXIS_S))),
        rrb.TimeSeriesView(origin=ENTITY_PATHS["speed"], name="speed (m/s)"),
        rrb.TimeSeriesView(origin=ENTITY_PATHS["yaw_rate"], name="yaw rate (rad/s)"),
        rrb.StateTimelineView(origin="controller", name="mode and phase",
                              contents=[ENTITY_PATHS["mode"], ENTITY_PATHS["phase"]]),
        row_shares=[3.0, 2.0, 2.0, 1.5],
    )  # fmt: skip
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(*left, row_shares=[3.0, 2.0][: len(left)]), plots, column_shares=[3.0, 2.0]
        ),
        rrb.TimePanel(timeline=TIME_TIMELINE, state="collapsed"),
        collapse_panels=True,
    )


def _viewer_executable() -> str | None:
    """None (``rerun`` on PATH), else the ``rerun`` installed beside this Python."""
    if shutil.which("rerun") is not None:
        return None
    beside = Path(sys.executable).with_name("rerun")
    return str(beside) if beside.is_file() else None


def _viewer_listening(port: int = VIEWER_PORT) -> bool:
    """Whether a viewer (or an SSH tunnel to one) already listens on this machine's port."""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=0.2):
            return True
    except OSError:
        return False


def _check_display() -> None:
    """A new viewer needs a display; an open one (e.g. tunnelled from a laptop) does not."""
    if (
        sys.platform.startswith("linux")
        and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
        and not _viewer_listening()
    ):
        msg = (
            "--viewer: no display (DISPLAY and WAYLAND_DISPLAY are unset); record with "
            "--viewer-out FILE.rrd and open it with `rerun FILE.rrd` where there is one"
        )
        raise ViewerError(msg)


def _check_rrd_path(path: Path) -> None:
    if path.suffix != ".rrd":
        msg = f"--viewer-out {path}: expected a file name ending in .rrd"
        raise ViewerError(msg)
    if path.is_dir():
        msg = f"--viewer-out {path}: is a folder, expected a .rrd file"
        raise ViewerError(msg)


def check_viewer_options(*, spawn: bool, save_path: str | os.PathLike[str] | None) -> None:
    """Check the viewer options before the (long) run: a display to spawn on, a .rrd path.

    Raises:
        ViewerError: With the one line to print.
    """
    if save_path is not None:
        _check_rrd_path(Path(save_path))
    if spawn:
        _check_display()


@contextlib.contextmanager
def open_rerun(
    *,
    spawn: bool,
    save_path: str | os.PathLike[str] | None,
    recording_name: str,
    floor_plan: bool,
    jpeg_quality: int | None = None,
    log: Callable[[str], None] | None = None,
) -> Iterator[RerunLogger]:
    """A :class:`RerunLogger` on a new recording that goes to a viewer and/or a file.

    The ``.rrd`` is written to a temporary file beside ``save_path`` and renamed to it when the
    block ends without an exception, so a failed run leaves no half-written recording.

    Args:
        spawn: Start a Rerun viewer on this machine, listening on 127.0.0.1 only, or use the one
            already listening on port 9876 (possibly a tunnel to another machine), and stream
            to it.
        save_path: Also (or only) record to this ``.rrd`` file; its folder is created.
        recording_name: Name shown in the viewer (e.g. ``run lab-corridor, seed 0``).
        floor_plan: Lay out a floor-plan view (runs).
        jpeg_quality: See :class:`RerunLogger`.
        log: Where a warning goes (a viewer that went away before all was sent); None =
            stderr.

    Raises:
        ViewerError: Neither ``spawn`` nor ``save_path``, no display for ``spawn``, the viewer
            cannot be started, or ``save_path`` is not a ``.rrd`` file name.
    """
    if not spawn and save_path is None:
        msg = "open_rerun: nothing to do: spawn=False and no save_path"
        raise ViewerError(msg)
    check_viewer_options(spawn=spawn, save_path=save_path)
    target = None if save_path is None else Path(save_path)
    recording = rr.RecordingStream("taunav", recording_id=uuid.uuid4())
    recording.set_log_time_enabled(False)  # only the two timelines of the module docstring
    sinks: list[rr.GrpcSink | rr.FileSink] = []
    if spawn:
        try:
            # Like rr.spawn, but the viewer listens on this machine only (Rerun's default is
            # every interface); remote viewers are reached with rerun's connect_grpc instead.
            rr.Viewer.spawn(port=VIEWER_PORT, executable_path=_viewer_executable(),
                            detach_process=True, extra_args=["--bind", "127.0.0.1"])  # fmt: skip
        except (RuntimeError, OSError) as exc:  # not found, or it died (ConnectionError)
            msg = f"--viewer: cannot start the Rerun viewer: {_first_line(exc)}"
            raise ViewerError(msg) from None
        sinks.append(rr.GrpcSink(f"rerun+http://127.0.0.1:{VIEWER_PORT}/proxy"))
    staging: Path | None = None
    if target is not None:
        target.parent.mkdir(parents=True, exist_ok=True)
        # Rerun creates the file (with the usual permissions) under a name no one else uses.
        staging = target.with_name(f".{target.name}.{uuid.uuid4().hex[:12]}.part")
        sinks.append(rr.FileSink(staging))
    kept = False
    try:
        recording.set_sinks(*sinks, default_blueprint=default_blueprint(floor_plan=floor_plan))
        recording.send_recording_name(recording_name)
        yield RerunLogger(recording, jpeg_quality=jpeg_quality)
        kept = True
    finally:
        _close(recording, log=log)
        if staging is not None:
            if kept and target is not None:
                staging.replace(target)
            else:
                staging.unlink(missing_ok=True)


def _close(recording: rr.RecordingStream, *, log: Callable[[str], None] | None) -> None:
    """Flush and close every sink; a viewer that went away is reported, not raised."""
    try:
        recording.flush(timeout_sec=10.0)
    except RuntimeError as exc:
        text = f"viewer: not everything was sent: {_first_line(exc)}"
        if log is None:
            sys.stderr.write(f"taunav: warning: {text}\n")
        else:
            log(text)
    recording.disconnect()
