"""Offline replay: perception and the controller on a recorded camera stream (``taunav replay``).

The frames of one image topic of a ROS 1 ``.bag`` or ROS 2 bag (rosbag2 folder, ``.mcap``,
``.db3``; sensor_msgs Image or CompressedImage, read with :func:`taunav.io.bags.iter_bag_images`)
go through :class:`taunav.ros.core.CombinedCore` on their recorded stamps, exactly as the live
combined node would see them, with its safety timer ticking at ``tick_hz`` on the bag's clock.
What the node would publish is written to an MCAP bag (viewable in Foxglove):

- ``/optical_flow`` (taunav_msgs/msg/OpticalFlow) for every frame with flow;
- ``/tau_values`` (taunav_msgs/msg/TauValues) for every frame with flow: the frame's region taus;
- ``/jackal_velocity_controller/cmd_vel`` (geometry_msgs/msg/Twist) for every accepted frame,
  and the safety timer's stop when it halts a moving robot (a gap in the stream);
- ``/taunav/debug_image`` (sensor_msgs/msg/Image, bgr8): the annotated frame.

Every message carries the frame's stamp, in its header and as the bag time. Beside it:
``taus.csv`` (one row per replayed frame: the frame's region taus and counts, the mode, phase
and command) and ``timeline.png`` (the controller's region taus at each perceive step, mode and
command over time). All files appear whole or not at all.
"""

from __future__ import annotations

import csv
import io
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.errors import InputError
from taunav.io.atomic import write_text_atomic
from taunav.io.bags import BagFormat, MessageBagWriter, iter_bag_images
from taunav.ros.convert import ImageData, TwistData, flow_from_wire, split_stamp
from taunav.ros.msgdefs import msg_type, rosbags_types
from taunav.ros.nodes import TOPICS, CombinedCore
from taunav.types import REGION_NAMES, Command
from taunav.viewer.observer import ObservedFrame

if TYPE_CHECKING:
    import os
    from collections.abc import Callable, Iterator

    import numpy.typing as npt

    from taunav.experiments.episode import RunConfig
    from taunav.perception.intrinsics import CameraIntrinsics
    from taunav.ros.convert import OpticalFlowData, TauValuesData
    from taunav.types import RoiTaus
    from taunav.viewer.observer import FrameObserver

__all__ = ["CSV_COLUMNS", "OUTPUT_TOPICS", "ReplaySummary", "replay_bag"]

#: Topic -> message type of the MCAP that :func:`replay_bag` writes.
OUTPUT_TOPICS: Final = {
    TOPICS["flow"]: msg_type("OpticalFlow"),
    TOPICS["taus"]: msg_type("TauValues"),
    TOPICS["cmd_vel"]: "geometry_msgs/msg/Twist",
    TOPICS["debug_image"]: "sensor_msgs/msg/Image",
}

#: Columns of the replay's taus.csv (the first twelve are those of ``taunav flow``).
CSV_COLUMNS: Final = (
    "frame", "stamp_s",
    *(f"tau_{name}_s" for name in REGION_NAMES),
    *(f"n_{name}" for name in REGION_NAMES),
    "mode", "phase", "speed_mps", "yaw_rate_radps",
)  # fmt: skip

#: header.frame_id of the outputs: the bag readers do not report the camera's frame.
_FRAME_ID: Final = "front_camera"


@dataclass(frozen=True)
class ReplaySummary:
    """What a replay read and wrote.

    Attributes:
        bag: The bag replayed.
        image_topic: The topic its frames came from.
        frames: Frames read from the bag.
        ignored: Frames the node ignored (stamp repeated or out of order).
        flows: Frames with flow (= /optical_flow and /tau_values messages).
        commands: /cmd_vel messages (one per accepted frame, plus the timer's stops).
        start_s: Stamp of the first frame.
        end_s: Stamp of the last accepted frame.
        mode_fractions: Share of accepted frames per controller mode.
        out_dir: Where the files are.
        warnings: What the node logged, in order.
    """

    bag: Path
    image_topic: str
    frames: int
    ignored: int
    flows: int
    commands: int
    start_s: float
    end_s: float
    mode_fractions: dict[str, float]
    out_dir: Path
    warnings: tuple[str, ...]

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "bag": str(self.bag),
            "image_topic": self.image_topic,
            "frames": self.frames,
            "ignored": self.ignored,
            "flows": self.flows,
            "commands": self.commands,
            "start_s": self.start_s,
            "end_s": self.end_s,
            "mode_fractions": self.mode_fractions,
            "out_dir": str(self.out_dir),
            "warnings": len(self.warnings),
        }


class _McapOut:
    """The output MCAP (written by :class:`taunav.io.bags.MessageBagWriter`)."""

    def __init__(self, path: Path) -> None:
        self.path = path
        # Built beside the output folder, which appears only once the bag is complete.
        self._bag = MessageBagWriter(
            path,
            bag_format=BagFormat.ROS2_MCAP,
            overwrite=True,
            types=rosbags_types(),
            staging_dir=path.parent.parent,
        )
        self._types = self._bag.types
        for topic, msgtype in OUTPUT_TOPICS.items():
            self._bag.connect(topic, msgtype)
        self.counts: Counter[str] = Counter()

    def _header(self, stamp_s: float) -> Any:  # a rosbags message class
        sec, nanosec = split_stamp(stamp_s)
        stamp = self._types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)
        return self._types["std_msgs/msg/Header"](stamp=stamp, frame_id=_FRAME_ID)

    def _put(self, topic: str, stamp_s: float, message: object) -> None:
        sec, nanosec = split_stamp(stamp_s)
        self._bag.write(topic, OUTPUT_TOPICS[topic], sec * 1_000_000_000 + nanosec, message)
        self.counts[topic] += 1

    def flow(self, msg: OpticalFlowData) -> None:
        self._put(TOPICS["flow"], msg.stamp_s, self._types[msg_type("OpticalFlow")](
            header=self._header(msg.stamp_s), height=msg.height, width=msg.width, dt=msg.dt,
            x=np.asarray(msg.x, dtype=np.float32), y=np.asarray(msg.y, dtype=np.float32),
            vx=np.asarray(msg.vx, dtype=np.float32), vy=np.asarray(msg.vy, dtype=np.float32),
        ))  # fmt: skip

    def taus(self, msg: TauValuesData) -> None:
        self._put(TOPICS["taus"], msg.stamp_s, self._types[msg_type("TauValues")](
            header=self._header(msg.stamp_s), height=msg.height, width=msg.width,
            tau_fl=msg.tau_fl, tau_fr=msg.tau_fr, tau_l=msg.tau_l, tau_r=msg.tau_r,
            tau_c=msg.tau_c, dt=msg.dt, regions=list(msg.regions),
            counts=np.asarray(msg.counts, dtype=np.uint32), samples=msg.samples,
            unmeasured=msg.unmeasured,
            approaching=np.asarray(msg.approaching, dtype=np.uint32),
        ))  # fmt: skip

    def twist(self, stamp_s: float, twist: TwistData) -> None:
        vector3 = self._types["geometry_msgs/msg/Vector3"]
        message = self._types["geometry_msgs/msg/Twist"](
            linear=vector3(x=twist.linear_x, y=0.0, z=0.0),
            angular=vector3(x=0.0, y=0.0, z=twist.angular_z),
        )
        self._put(TOPICS["cmd_vel"], stamp_s, message)

    def image(self, msg: ImageData) -> None:
        self._put(TOPICS["debug_image"], msg.stamp_s, self._types["sensor_msgs/msg/Image"](
            header=self._header(msg.stamp_s), height=msg.height, width=msg.width,
            encoding=msg.encoding, is_bigendian=0, step=msg.step,
            data=np.frombuffer(msg.data, dtype=np.uint8),
        ))  # fmt: skip

    def close(self, *, keep: bool) -> None:
        self._bag.close(keep=keep)


def _fmt(value: float) -> str:
    return "" if not math.isfinite(value) else f"{value:.6g}"


@dataclass
class _Timeline:
    """Per-frame samples for taus.csv and timeline.png."""

    rows: list[list[object]]
    t_s: list[float]
    pooled_taus_s: list[tuple[float, ...]]
    modes: list[str]
    speed_mps: list[float]
    yaw_rate_radps: list[float]

    def add(self, index: int, stamp_s: float, core: CombinedCore, twist: TwistData) -> None:
        taus: RoiTaus | None = core.last_taus
        values = taus.as_array() if taus is not None else np.full(len(REGION_NAMES), math.nan)
        counts = taus.counts if taus is not None else (0,) * len(REGION_NAMES)
        output = core.last_output
        pooled = output.roi_taus if output is not None else None
        mode, phase = core.mode.value, core.phase.value
        self.rows.append([
            index, f"{stamp_s:.9f}", *(_fmt(float(v)) for v in values), *counts,
            mode, phase, f"{twist.linear_x:.6g}", f"{twist.angular_z:.6g}",
        ])  # fmt: skip
        self.t_s.append(stamp_s)
        nan5 = (math.nan,) * len(REGION_NAMES)
        self.pooled_taus_s.append(
            nan5 if pooled is None else tuple(float(v) for v in pooled.as_array())
        )
        self.modes.append(mode)
        self.speed_mps.append(twist.linear_x)
        self.yaw_rate_radps.append(twist.angular_z)

    def csv_text(self) -> str:
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(CSV_COLUMNS)
        writer.writerows(self.rows)
        return buffer.getvalue()


def replay_bag(
    bag: str | os.PathLike[str],
    *,
    out_dir: str | os.PathLike[str],
    image_topic: str | None = None,
    config: RunConfig | None = None,
    intrinsics: CameraIntrinsics | None = None,
    undistort: bool = False,
    debug_hz: float | None = None,
    tick_hz: float = 10.0,
    plots: bool = True,
    log: Callable[[str], None] | None = None,
    observer: FrameObserver | None = None,
) -> ReplaySummary:
    """Run the combined node on a recorded bag and write what it would publish (module doc).

    Args:
        bag: ROS 1 ``.bag``, rosbag2 folder, ``.mcap`` or ``.db3``.
        out_dir: Folder for ``replay.mcap``, ``taus.csv`` and ``timeline.png`` (created).
        image_topic: Camera topic; None = ``/front/image_raw`` if present, else the only one.
        config: Perception and controller configuration; None = defaults.
        intrinsics: Camera intrinsics (principal point, distortion, and the field of view the
            controller's gains are scaled for, as the live node takes them from CameraInfo);
            None = the image centre and ``camera.hfov_deg`` of ``config``.
        undistort: Undistort feature positions with ``intrinsics``' distortion.
        debug_hz: Most annotated images per second of bag time; None = every frame, 0 = none.
        tick_hz: Rate of the node's safety timer on the bag's clock, > 0.
        plots: Write timeline.png.
        log: Called with every line the node logs; None = only collected in the summary.
        observer: Told of the regions before the first frame, then of every accepted frame
            (image, flow, stamp, the controller's answer, the command sent): e.g. the Rerun
            viewer (:mod:`taunav.viewer`). It only looks: the outputs are the same without it.

    Returns:
        What was read and written.

    Raises:
        InputError: If the bag is missing, truncated or unreadable, has no such image topic
            (the message lists the image topics it has) or no frame on it, or an option is out
            of its domain. Nothing is written then.
    """
    if not (math.isfinite(tick_hz) and tick_hz > 0.0):
        msg = f"tick_hz: expected a rate > 0 Hz, got {tick_hz!r}"
        raise InputError(msg)
    if debug_hz is not None and not (math.isfinite(debug_hz) and debug_hz >= 0.0):
        msg = f"debug_hz: expected a rate >= 0 Hz (0 = no debug images), got {debug_hz!r}"
        raise InputError(msg)
    source = Path(bag)
    frames = iter_bag_images(source, topic=image_topic)
    topic = image_topic if image_topic is not None else _topic_of(source)
    warnings: list[str] = []

    def record(text: str) -> None:
        warnings.append(text)
        if log is not None:
            log(text)

    core = CombinedCore(run_config=config, undistort=undistort, log=record)
    if intrinsics is not None:
        core.set_intrinsics(intrinsics)
    out = Path(out_dir)
    mcap = _McapOut(out / "replay.mcap")
    timeline = _Timeline([], [], [], [], [], [])
    keep = False
    try:
        if observer is not None:
            observer.start(layout=core.layout, world=None)
        read, ignored = _replay(
            frames, core, mcap, timeline, tick_period_s=1.0 / tick_hz, debug_hz=debug_hz,
            observer=observer,
        )  # fmt: skip
        if not timeline.t_s:
            msg = f"{source}: no usable frame on {topic} ({read} read)"
            raise InputError(msg)
        keep = True
    finally:
        mcap.close(keep=keep)
    write_text_atomic(out / "taus.csv", timeline.csv_text())
    if plots:
        _plot(out / "timeline.png", timeline, title=f"replay of {source.name} ({topic})")
    modes = Counter(timeline.modes)
    return ReplaySummary(
        bag=source,
        image_topic=topic,
        frames=read,
        ignored=ignored,
        flows=mcap.counts[TOPICS["flow"]],
        commands=mcap.counts[TOPICS["cmd_vel"]],
        start_s=timeline.t_s[0],
        end_s=timeline.t_s[-1],
        mode_fractions={m: n / len(timeline.modes) for m, n in sorted(modes.items())},
        out_dir=out,
        warnings=tuple(warnings),
    )


def _replay(
    frames: Iterator[tuple[float, npt.NDArray[np.uint8]]],
    core: CombinedCore,
    mcap: _McapOut,
    timeline: _Timeline,
    *,
    tick_period_s: float,
    debug_hz: float | None,
    observer: FrameObserver | None = None,
) -> tuple[int, int]:
    """Feed the frames to the node and record what it publishes; (frames read, ignored)."""
    read = ignored = 0
    next_tick_s: float | None = None
    next_debug_s = -math.inf
    last_twist = TwistData.stop()
    for stamp_s, frame in frames:
        read += 1
        next_tick_s = stamp_s if next_tick_s is None else next_tick_s
        while next_tick_s <= stamp_s:
            stop = core.on_tick(next_tick_s)
            # The live timer repeats its stop; in the bag, the one that halts the robot shows.
            if stop is not None and not last_twist.is_stop:
                mcap.twist(next_tick_s, stop)
                last_twist = stop
            next_tick_s += tick_period_s
        height, width = frame.shape
        message = ImageData(stamp_s, height, width, "mono8", width, frame.tobytes(), _FRAME_ID)
        result = core.on_image(message)
        if not result.accepted:
            ignored += 1
            continue
        if result.flow is not None:
            mcap.flow(result.flow)
        if result.taus is not None:
            mcap.taus(result.taus)
        mcap.twist(stamp_s, result.twist)
        last_twist = result.twist
        if debug_hz is None or (debug_hz > 0.0 and stamp_s >= next_debug_s):
            mcap.image(core.debug_image())
            next_debug_s = stamp_s + (1.0 / debug_hz if debug_hz else 0.0)
        timeline.add(read - 1, stamp_s, core, result.twist)
        output = core.last_output
        if observer is not None and output is not None:
            observer.frame(ObservedFrame(
                index=read - 1, stamp_s=stamp_s, image=frame,
                flow=None if result.flow is None else flow_from_wire(result.flow), step=output,
                command=Command(result.twist.linear_x, result.twist.angular_z),
            ))  # fmt: skip
    return read, ignored


def _topic_of(source: Path) -> str:
    from taunav.io.bags import bag_image_topics  # noqa: PLC0415  # same module, read once more

    topics = bag_image_topics(source)
    return TOPICS["image"] if TOPICS["image"] in topics else topics[0]


def _plot(path: Path, timeline: _Timeline, *, title: str) -> None:
    from taunav.experiments.plots import plot_timeline  # noqa: PLC0415  # imports matplotlib

    plot_timeline(
        path,
        t_s=np.asarray(timeline.t_s),
        taus_s=np.asarray(timeline.pooled_taus_s),
        modes=timeline.modes,
        speed_mps=np.asarray(timeline.speed_mps),
        yaw_rate_radps=np.asarray(timeline.yaw_rate_radps),
        title=title,
    )
