"""Live fault tests of the ROS 1 nodes (issue 14 item 2), as tests/ros/test_ros2_faults.py.

A real rosmaster on loopback and each node its own process (tests/ros/test_ros1_live.py's
harness): a camera that floods at ten times its rate, goes silent, dies and comes back with its
clock restarted, sends stamps backwards and a burst of corrupt and mis-sized images; the
controller process killed and started again mid-run. Asserted: every node process stays up with
no traceback in its log, every command is finite, a stop comes within ``safety.lost_timeout_s``
(bounded generously) of the camera going silent or blind and only stops follow, and the robot
drives again on good frames. No rate is asserted.

Needs rospy: run in ``.venv-ros1`` (``scripts/setup_ros1.sh``).
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest

from taunav.sim import CameraConfig, make
from tests.ros.test_ros1_live import (
    Camera,
    Listener,
    Ros1Graph,
    Twist,
    _ros_image,
    graph,
    msgs,
    wait_until,
)

if TYPE_CHECKING:
    from collections.abc import Callable

    from tests.ros.test_ros1_live import RosProcess

pytestmark = [
    pytest.mark.ros1,
    pytest.mark.filterwarnings("ignore:notifyAll:DeprecationWarning"),
]

__all__ = ["graph", "msgs"]  # the harness's fixtures, used here by name

WIDTH, HEIGHT, RATE_HZ = 188, 120, 30.0
LOST_TIMEOUT_S = 0.5
# Two 10 Hz tick periods after the timeout, and room for a loaded machine (module docstring).
STOP_WITHIN_S = LOST_TIMEOUT_S + 0.2 + 2.5


def _render(count: int, rate_hz: float) -> list[np.ndarray]:
    env = make("corridor", camera=CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=rate_hz))
    obs, _ = env.reset(seed=0)
    out = [obs]
    for _ in range(count - 1):
        obs, _, _, _ = env.step((0.5, 0.0))
        out.append(obs)
    return out


@pytest.fixture(scope="module")
def frames() -> list[np.ndarray]:
    return _render(60, RATE_HZ)


@pytest.fixture(scope="module")
def fast_frames() -> list[np.ndarray]:
    return _render(150, 10 * RATE_HZ)  # ten times the camera rate: 0.5 s of driving


def _pairs(listener: Listener, since_s: float = 0.0) -> list[tuple[float, float]]:
    return [(float(c.linear.x), float(c.angular.z)) for c in listener.since(since_s)]


def _moving(pairs: list[tuple[float, float]]) -> bool:
    return any(pair != (0.0, 0.0) for pair in pairs)


class Run:
    """Node processes in a namespace of their own, a camera, the commands they send."""

    def __init__(self, graph: Ros1Graph, kind: str) -> None:
        self.graph = graph
        self.ns = f"/faults_{kind}"
        self.safety = f"_safety/lost_timeout_s:={LOST_TIMEOUT_S}"
        self.processes: dict[str, RosProcess] = {}
        if kind == "combined":
            self.processes["combined"] = graph.node("combined", f"__ns:={self.ns}", self.safety)
        else:
            self.processes["flow"] = graph.node("flow", f"__ns:={self.ns}")
            self.processes["tau"] = graph.node("tau", f"__ns:={self.ns}")
            self.start_controller()
        self.cmds = Listener(f"{self.ns}/jackal_velocity_controller/cmd_vel", Twist)
        self.camera = self.new_camera()
        self.stamp_s = 100.0

    def start_controller(self) -> None:
        self.processes["controller"] = self.graph.node(
            "controller", f"__ns:={self.ns}", self.safety
        )

    def new_camera(self) -> Camera:
        camera = Camera(f"{self.ns}/front/image_raw")
        camera.wait_for_subscribers(self.graph)
        wait_until(self.graph, lambda: self.cmds.subscriber.get_num_connections() > 0,
                   timeout_s=30, what="the commanding node")  # fmt: skip
        return camera

    def send(self, msg: Any) -> None:
        self.camera.publish(msg)
        time.sleep(1.0 / RATE_HZ)

    def play(self, frames: list[np.ndarray], *, rate_hz: float = RATE_HZ,
             paced: bool = True) -> None:  # fmt: skip
        for frame in frames:
            self.stamp_s += 1.0 / rate_hz
            msg = _ros_image(frame, self.stamp_s)
            if paced:
                self.send(msg)
            else:
                self.camera.publish(msg)

    def drives_again(self, frames: list[np.ndarray], since_s: float, what: str) -> None:
        deadline = time.monotonic() + 30.0
        while not _moving(_pairs(self.cmds, since_s)):
            if time.monotonic() > deadline:
                pytest.fail(f"no moving command {what}\n{self.graph.logs()}")
            self.play(frames[:10])

    def stops_and_holds(self, blind_from_s: float, during: Callable[[], None]) -> None:
        during()
        wait_until(self.graph, lambda: (0.0, 0.0) in _pairs(self.cmds, blind_from_s),
                   timeout_s=STOP_WITHIN_S, what="a stop while blind")  # fmt: skip
        with self.cmds._lock:  # arrival times with their messages
            arrivals = list(zip(self.cmds.wall_s, self.cmds.messages, strict=True))
        after = [(t, (m.linear.x, m.angular.z)) for t, m in arrivals if t >= blind_from_s]
        first_stop = next(t for t, pair in after if pair == (0.0, 0.0))
        assert first_stop - blind_from_s <= STOP_WITHIN_S
        assert not _moving([pair for t, pair in after if t >= first_stop]), after

    def check_healthy(self) -> None:
        for name, process in self.processes.items():
            assert process.alive(), f"{name} died\n{process.log()}"
            assert "Traceback" not in process.log(), process.log()
        assert all(math.isfinite(v) and math.isfinite(w) for v, w in _pairs(self.cmds))

    def close(self) -> None:
        self.cmds.close()
        self.camera.publisher.unregister()
        for process in self.processes.values():
            process.stop()


def _corrupt(k: int, stamp_s: float) -> Any:
    """The ``k``-th message of a burst with no usable pair of frames (as in ROS 2's test)."""
    sizes = ((60, 94), (80, 120), (120, 188))
    noise = np.random.default_rng(k).integers(0, 256, sizes[(k // 2) % 3], dtype=np.uint8)
    msg = _ros_image(noise, stamp_s)
    if k % 2 == 1:
        which = (k // 2) % 3
        if which == 0:
            msg.encoding = "yuv422"
        elif which == 1:
            msg.step = msg.width + 5
        else:
            msg.data = msg.data[: len(msg.data) // 2]
    return msg


@pytest.mark.parametrize("kind", ["combined", "chain"])
def test_camera_faults_keep_the_nodes_up_and_stop_the_robot_while_blind(
    graph: Ros1Graph, kind: str, frames: list[np.ndarray], fast_frames: list[np.ndarray]
) -> None:
    run = Run(graph, kind)
    try:
        run.drives_again(frames, 0.0, "at the start")
        flood_s = time.monotonic()
        run.play(fast_frames, rate_hz=10 * RATE_HZ, paced=False)
        wait_until(graph, lambda: bool(_pairs(run.cmds, flood_s)), timeout_s=10,
                   what="a command during the flood")  # fmt: skip
        run.check_healthy()

        run.stops_and_holds(time.monotonic(), lambda: time.sleep(LOST_TIMEOUT_S))

        # The driver dies and comes back with its clock restarted.
        run.camera.publisher.unregister()
        run.camera = run.new_camera()
        run.stamp_s = 10.0
        run.drives_again(frames, time.monotonic(), "after the camera came back")

        # Only earlier stamps (0.9 s back in all, under safety.clock_reset_s = 1 s): blind.
        def backwards() -> None:
            for k, frame in enumerate(frames[:27], start=1):
                run.send(_ros_image(frame, run.stamp_s - k / RATE_HZ))

        run.stops_and_holds(time.monotonic(), backwards)
        run.drives_again(frames, time.monotonic(), "after the stamps went forwards again")

        def burst() -> None:
            for k in range(45):
                run.stamp_s += 1.0 / RATE_HZ
                run.send(_corrupt(k, run.stamp_s))

        run.stops_and_holds(time.monotonic(), burst)
        run.drives_again(frames, time.monotonic(), "after the corrupt burst")
        run.check_healthy()
        first = run.processes["combined" if kind == "combined" else "flow"].log()
        assert "jumped back" in first
        assert "image dropped" in first

        if kind == "chain":
            # The controller process is killed and started again mid-run.
            run.processes["controller"].stop()
            run.play(frames[:10])
            restarted_s = time.monotonic()
            run.start_controller()
            wait_until(graph, lambda: run.cmds.subscriber.get_num_connections() > 0,
                       timeout_s=30, what="the restarted controller")  # fmt: skip
            run.drives_again(frames, restarted_s, "from the restarted controller")
            run.check_healthy()
    finally:
        run.close()
