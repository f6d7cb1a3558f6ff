"""Live fault tests of the ROS 2 nodes (issue 14 item 2): a camera that floods, jumps back in
time, sends garbage, dies and comes back, and a controller restarted mid-run.

Over real rclpy / Fast DDS on loopback, the session's own domain (conftest.py), for the combined
node (on compressed images: the CompressedImage decoding path) and the three-node chain (on raw
images). A camera node of its own publishes with the sensor-data QoS, as a driver does, and is
destroyed and created again to die and come back.

What is asserted is behaviour, never a rate: the nodes stay up (no callback raised: nothing
logged as "unexpected"), every command is finite, the robot is commanded to stop once the
camera goes silent or blind (within ``safety.lost_timeout_s``, bounded generously for a loaded
machine) and nothing but stops follows until good frames return, when it drives again.
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np
import pytest

from taunav.ros.core import TOPICS, array_to_image
from taunav.ros.ros2.messages import image_to_msg
from taunav.ros.ros2.nodes import CombinedNode, ControllerNode, FlowNode, TauNode
from taunav.sim import CameraConfig, make
from tests.ros.ros2_support import HEIGHT, WIDTH, wait_until
from tests.ros.test_ros2_live import Graph

if TYPE_CHECKING:
    from collections.abc import Iterator

pytestmark = pytest.mark.ros2

LOST_TIMEOUT_S = 0.5  # safety.lost_timeout_s of the commanding node: keeps the test short
# The watchdog trips on its 10 Hz tick once LOST_TIMEOUT_S has passed since the tick after the
# last valid perception (two tick periods); the rest is room for a loaded 2-core machine.
STOP_WITHIN_S = LOST_TIMEOUT_S + 0.2 + 2.0
RATE_HZ = 30.0


@pytest.fixture
def graph(ros2: Any, ros2_context: Any) -> Iterator[Graph]:
    g = Graph(ros2, ros2_context)
    yield g
    g.close()


def _render(count: int, rate_hz: float) -> list[np.ndarray]:
    """Frames of a straight drive at 0.5 m/s up the corridor, 188x120, at ``rate_hz``."""
    camera = CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=rate_hz)
    env = make("corridor", camera=camera)
    obs, _ = env.reset(seed=0)
    frames = [obs]
    for _ in range(count - 1):
        obs, _, _, _ = env.step((0.5, 0.0))
        frames.append(obs)
    return frames


@pytest.fixture(scope="module")
def frames() -> list[np.ndarray]:
    return _render(60, RATE_HZ)


@pytest.fixture(scope="module")
def fast_frames() -> list[np.ndarray]:
    # Ten times the camera rate: 150 frames are 0.5 s of driving.
    return _render(150, 10 * RATE_HZ)


class Camera:
    """A camera driver node: publishes frames (raw, or PNG on ``<image>/compressed``)."""

    def __init__(self, graph: Graph, *, compressed: bool) -> None:
        ros = graph.ros
        self.ros = ros
        self.compressed = compressed
        self.node = ros.rclpy.create_node("camera", context=graph.context)
        kind, name = (
            (ros.CompressedImage, f"{TOPICS['image']}/compressed")
            if compressed
            else (ros.Image, TOPICS["image"])
        )
        qos = ros.qos.qos_profile_sensor_data
        self.publisher = self.node.create_publisher(kind, name, qos)
        wait_until(lambda: self.publisher.get_subscription_count() > 0, timeout_s=20.0,
                   what="a subscriber to the camera")  # fmt: skip

    def frame(self, frame: np.ndarray, stamp_s: float) -> None:
        msg = image_to_msg(
            self.ros, array_to_image(frame, stamp_s=stamp_s, frame_id="front_camera")
        )
        if self.compressed:
            self.compressed_bytes(cv2.imencode(".png", frame)[1].tobytes(), msg.header)
        else:
            self.publisher.publish(msg)

    def compressed_bytes(self, data: bytes, header: Any, fmt: str = "png") -> None:
        msg = self.ros.CompressedImage()
        msg.header = header
        msg.format = fmt
        msg.data = data
        self.publisher.publish(msg)

    def corrupt(self, k: int, stamp_s: float) -> None:
        """The ``k``-th message of a burst that gives no usable pair of frames.

        Undecodable messages, and decodable ones of a size other than the previous decodable
        one (three sizes in turn), so no two consecutive usable frames can be tracked.
        """
        sizes = ((60, 94), (80, 120), (120, 188))
        noise = np.random.default_rng(k).integers(0, 256, sizes[(k // 2) % 3], dtype=np.uint8)
        header = image_to_msg(self.ros, array_to_image(noise, stamp_s=stamp_s)).header
        if k % 2 == 0:  # decodable, mis-sized
            self.frame(noise, stamp_s)
        elif self.compressed:
            garbage = np.random.default_rng(k).integers(0, 256, 64, dtype=np.uint8).tobytes()
            png = cv2.imencode(".png", noise)[1].tobytes()
            choices = (garbage, b"", png[:40])  # random bytes, nothing, a cut PNG header
            self.compressed_bytes(choices[(k // 2) % 3], header, fmt="jpeg")
        else:
            msg = image_to_msg(self.ros, array_to_image(noise, stamp_s=stamp_s))
            [self._bad_encoding, self._bad_step, self._truncated][(k // 2) % 3](msg)
            self.publisher.publish(msg)

    @staticmethod
    def _bad_encoding(msg: Any) -> None:
        msg.encoding = "yuv422_yuy2"

    @staticmethod
    def _bad_step(msg: Any) -> None:
        msg.step = msg.width + 5

    @staticmethod
    def _truncated(msg: Any) -> None:
        msg.data = msg.data[: len(msg.data) // 2]

    def destroy(self) -> None:
        self.node.destroy_node()


def _twists(inbox: Any, since_s: float = 0.0) -> list[tuple[float, float]]:
    return [(float(c.linear.x), float(c.angular.z)) for c in inbox.since(since_s)]


def _moving(pairs: list[tuple[float, float]]) -> bool:
    return any(pair != (0.0, 0.0) for pair in pairs)


class Run:
    """The graph under test: its nodes, the camera, the command inbox, the stamp clock."""

    def __init__(self, graph: Graph, kind: str) -> None:
        self.graph = graph
        self.kind = kind
        ros = graph.ros
        safety = {"safety.lost_timeout_s": LOST_TIMEOUT_S}
        if kind == "combined":
            graph.start(CombinedNode, parameter_overrides={
                **safety, "ros.image_transport": "compressed"})  # fmt: skip
            self.names = ["combined"]
        else:
            graph.start(FlowNode)
            graph.start(TauNode)
            self.controller = graph.start(ControllerNode, parameter_overrides=safety)
            self.names = ["optical_flow", "tau_computation", "controller"]
        self.cmds = graph.probe.listen(TOPICS["cmd_vel"], ros.Twist)
        self.taus = graph.probe.listen(TOPICS["taus"], ros.TauValues)
        graph.probe.wait_connected()
        self.camera = Camera(graph, compressed=kind == "combined")
        self.stamp_s = 100.0

    def play(self, frames: list[np.ndarray], *, rate_hz: float = RATE_HZ,
             paced: bool = True) -> None:  # fmt: skip
        """Publish good frames with increasing stamps; paced at about the camera rate."""
        for frame in frames:
            self.stamp_s += 1.0 / rate_hz
            self.camera.frame(frame, self.stamp_s)
            if paced:
                time.sleep(1.0 / RATE_HZ)

    def drives_again(self, frames: list[np.ndarray], since_s: float, what: str) -> None:
        """Good frames until a moving command arrives after ``since_s``."""
        deadline = time.monotonic() + 20.0
        while not _moving(_twists(self.cmds, since_s)):
            assert time.monotonic() < deadline, f"no moving command {what}"
            self.play(frames[:10])

    def stops_and_holds(self, blind_from_s: float, during: Any) -> None:
        """Run ``during`` (the blind stretch); a stop comes in time and only stops follow."""
        during()
        wait_until(lambda: (0.0, 0.0) in _twists(self.cmds, blind_from_s),
                   timeout_s=STOP_WITHIN_S, what="a stop while blind")  # fmt: skip
        with self.cmds.lock:
            arrivals = list(zip(self.cmds.times_s, self.cmds.messages, strict=True))
        after = [(t, (m.linear.x, m.angular.z)) for t, m in arrivals if t >= blind_from_s]
        first_stop = next(t for t, pair in after if pair == (0.0, 0.0))
        assert first_stop - blind_from_s <= STOP_WITHIN_S
        assert not _moving([pair for t, pair in after if t >= first_stop]), after

    def check_healthy(self) -> None:
        for name in self.names:
            bad = [line for line in self.graph.logs(name) if "unexpected" in line]
            assert not bad, (name, bad)
        assert self.graph.spinner._thread.is_alive()  # the executor still spins
        for v, w in _twists(self.cmds):
            assert math.isfinite(v)
            assert math.isfinite(w)


@pytest.mark.parametrize("kind", ["combined", "three-node chain"])
def test_camera_faults_keep_the_nodes_up_and_stop_the_robot_while_blind(
    graph: Graph, kind: str, frames: list[np.ndarray], fast_frames: list[np.ndarray]
) -> None:
    run = Run(graph, kind)
    run.drives_again(frames, 0.0, "at the start")

    # Ten times the camera rate, as fast as it can be sent: frames are dropped (best effort),
    # nothing breaks, and the robot drives on what it sees.
    flood_s = time.monotonic()
    run.play(fast_frames, rate_hz=10 * RATE_HZ, paced=False)
    wait_until(lambda: bool(_twists(run.cmds, flood_s)), timeout_s=5.0,
               what="a command during the flood")  # fmt: skip
    run.check_healthy()

    # Silent: the camera stops; the robot is stopped.
    run.stops_and_holds(time.monotonic(), lambda: time.sleep(LOST_TIMEOUT_S))

    # The driver dies and comes back with its clock restarted (stamps from 10 s, not 100 s):
    # the nodes start over and drive again.
    run.camera.destroy()
    run.camera = Camera(graph, compressed=kind == "combined")
    run.stamp_s = 10.0
    back_s = time.monotonic()
    run.drives_again(frames, back_s, "after the camera came back")
    first = run.names[0]
    wait_until(lambda: any("jumped back" in s for s in graph.logs(first)), timeout_s=5.0,
               what="the log line about the clock restart")  # fmt: skip

    # Stamps going backwards: every third frame 0.1 s before the previous one is ignored
    # (logged) and the robot drives on; then only earlier stamps (each a frame period before
    # the last, 0.9 s back in all: under safety.clock_reset_s = 1 s, so never a restart) are
    # no perception: it stops, and drives again when the stamps go forwards.
    for k, frame in enumerate(frames[:30]):
        run.stamp_s += 1.0 / RATE_HZ
        run.camera.frame(frame, run.stamp_s - (0.1 if k % 3 == 2 else 0.0))
        time.sleep(1.0 / RATE_HZ)
    wait_until(lambda: any("not after the previous" in s for s in graph.logs(first)),
               timeout_s=5.0, what="the log line about an old stamp")  # fmt: skip
    late_s = time.monotonic()

    def backwards() -> None:
        for k, frame in enumerate(frames[:27], start=1):
            run.camera.frame(frame, run.stamp_s - k / RATE_HZ)
            time.sleep(1.0 / RATE_HZ)

    run.stops_and_holds(late_s, backwards)
    run.drives_again(frames, time.monotonic(), "after the stamps went forwards again")

    # A burst of corrupt and mis-sized messages, 1.5 s at the camera rate: blind.
    burst_s = time.monotonic()

    def burst() -> None:
        for k in range(45):
            run.stamp_s += 1.0 / RATE_HZ
            run.camera.corrupt(k, run.stamp_s)
            time.sleep(1.0 / RATE_HZ)

    run.stops_and_holds(burst_s, burst)
    burst_end_s = time.monotonic()
    run.drives_again(frames, burst_end_s, "after the corrupt burst")
    run.check_healthy()
    # Throttled: one line per kind per 5 s (and its count), not one per bad message.
    dropped = [s for s in graph.logs(first) if "image dropped" in s or "size changed" in s]
    assert 1 <= len(dropped) <= 4 * (2 + (burst_end_s - burst_s) / 5.0), dropped


def test_the_controller_restarted_mid_run_drives_again(
    graph: Graph, frames: list[np.ndarray]
) -> None:
    run = Run(graph, "three-node chain")
    run.drives_again(frames, 0.0, "at the start")
    graph.spinner.executor.remove_node(run.controller.node)
    run.controller.destroy()  # as if its process died
    graph.shells.remove(run.controller)
    # Flow and tau go on without it.
    before = len(run.taus)
    run.play(frames[:15])
    wait_until(lambda: len(run.taus) > before, timeout_s=5.0, what="taus without a controller")
    restarted_s = time.monotonic()
    run.controller = graph.start(
        ControllerNode, parameter_overrides={"safety.lost_timeout_s": LOST_TIMEOUT_S}
    )
    wait_until(lambda: run.cmds.subscription.get_publisher_count() > 0, timeout_s=20.0,
               what="the restarted controller")  # fmt: skip
    run.drives_again(frames, restarted_s, "from the restarted controller")
    assert run.controller.core.last_output is not None  # it drove on the tau node's stream
    run.check_healthy()
    run.stops_and_holds(time.monotonic(), lambda: time.sleep(LOST_TIMEOUT_S))
