"""Live tests of the ROS 1 nodes over a real rosmaster on 127.0.0.1 (never a fake of it).

Each node runs as its own process (``python -m taunav.ros.ros1.nodes NODE``), as roslaunch
would start it; this process is a rospy node too, publishing rendered frames from taunav.sim
and listening to what the nodes publish. Everything is loopback: ROS_IP=127.0.0.1 and a master
on a free port, with ROS_HOME (logs) and the generated-message cache in the test's tmp dir.

Needs rospy (Debian's python3-rospy): run in ``.venv-ros1`` (``scripts/setup_ros1.sh``).
"""

from __future__ import annotations

import contextlib
import itertools
import json
import math
import os
import signal
import socket
import subprocess
import sys
import threading
import time
import xmlrpc.client
from pathlib import Path
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np
import pytest
import yaml

rospy = pytest.importorskip(
    "rospy",
    reason="ROS 1 (rospy) is not importable in this Python; run scripts/setup_ros1.sh and "
    "use .venv-ros1/bin/pytest",
)

from geometry_msgs.msg import Twist  # noqa: E402  # only after the rospy check
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import CompressedImage, Image  # noqa: E402
from std_msgs.msg import String  # noqa: E402

from taunav.config import run_config  # noqa: E402
from taunav.ros.core import NODE_PARAMETERS, array_to_image, split_stamp  # noqa: E402
from taunav.ros.ros1.msgs import load_messages  # noqa: E402
from taunav.sim import CameraConfig, make  # noqa: E402
from taunav.sim.env import make_from_config  # noqa: E402
from tests.ros.same_commands import (  # noqa: E402
    RECORDINGS,
    after_first_flow,
    bag_frames,
    pipeline_commands,
    replay_commands,
)

if TYPE_CHECKING:
    from collections.abc import Callable, Iterator

pytestmark = [
    pytest.mark.ros1,
    # rospy 1.15 still calls Condition.notifyAll().
    pytest.mark.filterwarnings("ignore:notifyAll:DeprecationWarning"),
]

ROS1_PACKAGES = Path(__file__).resolve().parents[2] / "ros1"
DEFAULTS_YAML = ROS1_PACKAGES / "taunav_ros1" / "config" / "defaults.yaml"
WIDTH, HEIGHT, RATE_HZ = 188, 120, 30.0
SPEED_MPS = 0.5  # robot.speed_mps default: the cruising speed the controller commands


# -- infrastructure: master, node processes, waiting ----------------------------------------


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def wait_until(
    graph: Ros1Graph | None, predicate: Callable[[], bool], *, timeout_s: float, what: str
) -> None:
    """Poll ``predicate``; fail after ``timeout_s``, or at once when a node of ``graph`` died."""
    deadline = time.monotonic() + timeout_s
    while not predicate():
        if graph is not None and (dead := graph.dead()):
            pytest.fail(f"{dead} exited while waiting for {what}\n{graph.logs()}")
        if time.monotonic() > deadline:
            pytest.fail(f"timed out after {timeout_s} s waiting for {what}")
        time.sleep(0.02)


class RosProcess:
    """A ROS process in its own process group, logging to a file; stopped like Ctrl-C."""

    def __init__(
        self, args: list[str], *, env: dict[str, str], log_path: Path, must_live: bool = True
    ) -> None:
        self.args = args
        self.must_live = must_live
        self.stopped = False
        self.log_path = log_path
        self._log = log_path.open("wb")
        self.popen = subprocess.Popen(
            args, env=env, stdout=self._log, stderr=subprocess.STDOUT, start_new_session=True
        )

    def log(self) -> str:
        return self.log_path.read_text(encoding="utf-8", errors="replace")

    def alive(self) -> bool:
        return self.popen.poll() is None

    def stop(self) -> None:
        self.stopped = True
        if self.alive():
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.popen.pid, signal.SIGINT)
            try:
                self.popen.wait(timeout=5)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(self.popen.pid, signal.SIGKILL)
                self.popen.wait(timeout=5)
        self._log.close()


class Ros1Graph:
    """The master, the environment of its nodes, and the node processes of the tests."""

    def __init__(self, root: Path) -> None:
        self.root = root
        port = _free_port()
        self.uri = f"http://127.0.0.1:{port}"
        (root / "home").mkdir()
        bin_dir = str(Path(sys.executable).parent)
        self.env = {
            **os.environ,
            "ROS_MASTER_URI": self.uri,
            "ROS_IP": "127.0.0.1",
            "ROS_HOME": str(root / "home"),
            "TAUNAV_ROS1_MSG_CACHE": str(root / "msg-cache"),
            "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}",
            "PYTHONUNBUFFERED": "1",
            "ROS_PACKAGE_PATH": str(ROS1_PACKAGES),
        }
        self.env.pop("ROS_HOSTNAME", None)
        self.processes: list[RosProcess] = []
        self.master = self._start(["rosmaster", "--core", "-p", str(port)], "rosmaster")
        master = xmlrpc.client.ServerProxy(self.uri)

        def master_up() -> bool:
            try:
                master.getPid("/taunav_test")
            except OSError:
                return False
            return True

        wait_until(None, master_up, timeout_s=20, what=f"rosmaster at {self.uri}")

    def _start(self, args: list[str], label: str, *, must_live: bool = True) -> RosProcess:
        log = self.root / f"{label}-{len(self.processes)}.log"
        process = RosProcess(args, env=self.env, log_path=log, must_live=must_live)
        self.processes.append(process)
        return process

    def node(self, node: str, *ros_args: str, must_live: bool = True) -> RosProcess:
        """Start ``python -m taunav.ros.ros1.nodes NODE ROS_ARGS...``."""
        args = [sys.executable, "-m", "taunav.ros.ros1.nodes", node, *ros_args]
        return self._start(args, node, must_live=must_live)

    def dead(self) -> str | None:
        """The log name of a process that should run but has exited, if any."""
        for process in self.processes:
            if process.must_live and not process.stopped and not process.alive():
                return process.log_path.name
        return None

    def launch(self, *args: str) -> RosProcess:
        """Start ``roslaunch ARGS...`` (the ros1/ packages are on ROS_PACKAGE_PATH)."""
        return self._start(["roslaunch", *args], "roslaunch")

    def stop(self) -> None:
        for process in reversed(self.processes):
            process.stop()

    def logs(self) -> str:
        return "\n".join(f"--- {p.log_path.name}\n{p.log()[-3000:]}" for p in self.processes)


@pytest.fixture(scope="module")
def graph(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Ros1Graph]:
    """A rosmaster on a free loopback port, and this process as the rospy node /taunav_test."""
    ros = Ros1Graph(tmp_path_factory.mktemp("ros1"))
    try:
        for key in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "TAUNAV_ROS1_MSG_CACHE"):
            os.environ[key] = ros.env[key]
        rospy.init_node("taunav_test", anonymous=True, disable_signals=True)
        yield ros
    finally:
        rospy.signal_shutdown("tests done")
        ros.stop()


@pytest.fixture(scope="module")
def msgs(graph: Ros1Graph) -> Any:
    return load_messages()  # into the graph's cache directory (TAUNAV_ROS1_MSG_CACHE)


class Listener:
    """Collects the messages of one topic (rospy calls back on its own thread)."""

    def __init__(self, topic: str, msg_class: Any) -> None:
        self.messages: list[Any] = []
        self.wall_s: list[float] = []
        self._lock = threading.Lock()
        self.subscriber = rospy.Subscriber(topic, msg_class, self._on, queue_size=1000)

    def _on(self, msg: Any) -> None:
        with self._lock:
            self.messages.append(msg)
            self.wall_s.append(time.monotonic())

    def snapshot(self) -> list[Any]:
        with self._lock:
            return list(self.messages)

    def since(self, wall_s: float) -> list[Any]:
        with self._lock:
            return [m for m, t in zip(self.messages, self.wall_s, strict=True) if t >= wall_s]

    def close(self) -> None:
        self.subscriber.unregister()


def _stamp_s(msg: Any) -> float:
    return float(msg.header.stamp.secs) + float(msg.header.stamp.nsecs) * 1e-9


def _one_of(stamp_s: float, stamps_s: list[float]) -> bool:
    """Whether a received stamp is one of the sent ones (they cross the wire in nanoseconds)."""
    return bool(np.min(np.abs(np.asarray(stamps_s) - stamp_s)) < 2e-6)


def _ros_image(frame: np.ndarray, stamp_s: float, **kwargs: Any) -> Any:
    data = array_to_image(frame, stamp_s=stamp_s, frame_id="front_camera", **kwargs)
    msg = Image()
    secs, nsecs = split_stamp(stamp_s)
    msg.header.stamp = rospy.Time(secs, nsecs)
    msg.header.frame_id = data.frame_id
    msg.height, msg.width, msg.step, msg.encoding = (
        data.height,
        data.width,
        data.step,
        data.encoding,
    )
    msg.data = data.data
    return msg


@pytest.fixture(scope="module")
def frames() -> list[np.ndarray]:
    """Three seconds of the camera driving straight up the corridor's centreline."""
    camera = CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=RATE_HZ)
    env = make("corridor", camera=camera)
    obs, _ = env.reset(seed=0)
    out = [obs]
    for _ in range(int(3 * RATE_HZ)):
        obs, _, _, _ = env.step((SPEED_MPS, 0.0))
        out.append(obs)
    return out


class Camera:
    """Publishes frames on an image topic at the camera rate, stamped on the wall clock."""

    def __init__(self, topic: str) -> None:
        self.publisher = rospy.Publisher(topic, Image, queue_size=100)
        self.stamps_s: list[float] = []

    def wait_for_subscribers(self, graph: Ros1Graph, count: int = 1) -> None:
        wait_until(
            graph,
            lambda: self.publisher.get_num_connections() >= count,
            timeout_s=30,
            what=f"{count} subscriber(s) to {self.publisher.resolved_name}",
        )

    def play(self, frames: list[np.ndarray], **kwargs: Any) -> list[float]:
        start_s = max(rospy.get_time(), self.stamps_s[-1] + 1.0 if self.stamps_s else 0.0)
        stamps = [start_s + k / RATE_HZ for k in range(len(frames))]
        wall0 = time.monotonic()
        for k, (frame, stamp) in enumerate(zip(frames, stamps, strict=True)):
            time.sleep(max(0.0, wall0 + k / RATE_HZ - time.monotonic()))
            self.publisher.publish(_ros_image(frame, stamp, **kwargs))
        self.stamps_s.extend(stamps)
        return stamps

    def publish(self, msg: Any) -> None:
        self.publisher.publish(msg)


@pytest.fixture(scope="module")
def pipeline(graph: Ros1Graph, msgs: Any) -> Iterator[dict[str, Any]]:
    """flow, tau and controller in the root namespace; listeners on their three topics."""
    flow = graph.node("flow")
    tau = graph.node("tau")
    # A short lost-perception timeout keeps the stop test quick (also: a private parameter).
    controller = graph.node("controller", "_safety/lost_timeout_s:=0.5")
    listeners = {
        "flow": Listener("/optical_flow", msgs.optical_flow),
        "taus": Listener("/tau_values", msgs.tau_values),
        "cmd": Listener("/jackal_velocity_controller/cmd_vel", Twist),
    }
    camera = Camera("/front/image_raw")
    try:
        camera.wait_for_subscribers(graph)
        for name, listener in listeners.items():
            wait_until(
                graph,
                lambda lst=listener: lst.subscriber.get_num_connections() > 0,
                timeout_s=30,
                what=f"a publisher on the {name} topic",
            )
        processes = {"flow_node": flow, "tau_node": tau, "controller_node": controller}
        yield {"camera": camera, **processes, **listeners}
    finally:
        for listener in listeners.values():
            listener.close()


def _published_types() -> dict[str, str]:
    return dict(rospy.get_published_topics())


# -- tests ----------------------------------------------------------------------------------


def test_pipeline_publishes_flow_taus_and_commands(
    graph: Ros1Graph, pipeline: dict[str, Any], frames: list[np.ndarray]
) -> None:
    camera: Camera = pipeline["camera"]
    first_flow = len(pipeline["flow"].snapshot())
    stamps = camera.play(frames[:45])
    wait_until(
        graph,
        lambda: len(pipeline["taus"].snapshot()) >= first_flow + 30,
        timeout_s=10,
        what="TauValues for most of the 44 frame pairs\n" + graph.logs(),
    )
    types = _published_types()
    assert types["/optical_flow"] == "taunav_msgs/OpticalFlow"
    assert types["/tau_values"] == "taunav_msgs/TauValues"
    assert types["/jackal_velocity_controller/cmd_vel"] == "geometry_msgs/Twist"

    flows = [f for f in pipeline["flow"].snapshot() if _stamp_s(f) >= stamps[0]]
    # A flow message is stamped with its current frame: never the first one of the stream
    # (nothing to track from), always one of the published stamps, and dt = 1 / 30 s exactly
    # (float32) since no frame was skipped between two consecutive ones.
    assert all(_one_of(_stamp_s(f), stamps) for f in flows)
    assert not any(_one_of(_stamp_s(f), stamps[:1]) for f in flows)
    consecutive = [f for f in flows if abs(f.dt - 1 / RATE_HZ) < 1e-3]
    assert len(consecutive) >= 0.8 * len(flows)
    for f in flows:
        assert (f.width, f.height) == (WIDTH, HEIGHT)
        assert f.header.frame_id == "front_camera"
        n = len(f.x)
        assert n > 0
        assert len(f.y) == len(f.vx) == len(f.vy) == n
        assert np.isfinite(np.concatenate([f.x, f.y, f.vx, f.vy])).all()
        assert (np.asarray(f.x) >= 0).all()
        assert (np.asarray(f.x) < WIDTH).all()

    taus = [t for t in pipeline["taus"].snapshot() if _stamp_s(t) > stamps[0]]
    values = np.array([[t.tau_fl, t.tau_l, t.tau_c, t.tau_r, t.tau_fr] for t in taus])
    assert np.isfinite(values).all()
    assert ((values == -1.0) | (values > 0.0)).all()  # -1 = missing, else seconds
    # Driving up a 3.7 m corridor at 0.5 m/s, the walls beside the robot are seen by the outer
    # regions: they have taus in almost every frame, and of the order of seconds.
    outer = values[:, [0, 4]]
    assert (outer > 0).mean() > 0.8
    assert 0.1 < float(np.median(outer[outer > 0])) < 30.0

    commands = pipeline["cmd"].snapshot()
    assert commands
    speeds = np.array([c.linear.x for c in commands])
    yaw_rates = np.array([c.angular.z for c in commands])
    assert ((speeds >= 0.0) & (speeds <= SPEED_MPS + 1e-9)).all()
    assert np.isfinite(yaw_rates).all()
    assert (np.abs(yaw_rates) <= 2.0).all()
    assert (speeds > 0).any(), "valid perception of a corridor must make the controller drive"


def test_controller_stops_when_perception_is_lost(
    graph: Ros1Graph, pipeline: dict[str, Any], frames: list[np.ndarray]
) -> None:
    camera: Camera = pipeline["camera"]
    camera.play(frames[:30])
    wait_until(
        graph,
        lambda: any(c.linear.x > 0 for c in pipeline["cmd"].snapshot()[-10:]),
        timeout_s=5,
        what="a driving command\n" + graph.logs(),
    )
    stopped_at = time.monotonic()
    # No more frames: after safety.lost_timeout_s (0.5 s here) the 10 Hz tick commands zero.
    wait_until(
        graph,
        lambda: any(
            c.linear.x == 0 and c.angular.z == 0 for c in pipeline["cmd"].since(stopped_at)
        ),
        timeout_s=5,
        what="a stop command after the frames ended\n" + graph.logs(),
    )
    assert "no valid perception" in pipeline["controller_node"].log()


def test_bad_images_are_logged_and_dropped_and_the_node_keeps_running(
    graph: Ros1Graph, pipeline: dict[str, Any], frames: list[np.ndarray]
) -> None:
    camera: Camera = pipeline["camera"]
    now = rospy.get_time() + 1.0
    bad_encoding = _ros_image(frames[0], now)
    bad_encoding.encoding = "yuv422"
    camera.publish(bad_encoding)
    camera.stamps_s.append(now)
    time.sleep(0.3)
    camera.play(frames[:10])  # recovery ends the burst, so the next problem is logged again
    bad_step = _ros_image(frames[10], camera.stamps_s[-1] + 0.1)
    bad_step.step = WIDTH + 4  # data holds WIDTH bytes a row: step and size disagree
    camera.publish(bad_step)
    time.sleep(0.3)
    stamps = camera.play(frames[10:20])
    time.sleep(0.3)  # the node keeps only the newest frame: let it take the last one first
    repeated = _ros_image(frames[20], stamps[-1])  # the same stamp again
    camera.publish(repeated)
    time.sleep(0.3)
    after = camera.play(frames[20:30])

    wait_until(
        graph,
        lambda: any(_stamp_s(f) >= after[-3] for f in pipeline["flow"].snapshot()),
        timeout_s=5,
        what="flow for the good frames after the bad ones\n" + graph.logs(),
    )
    assert all(pipeline[n].alive() for n in ("flow_node", "tau_node", "controller_node"))
    log = pipeline["flow_node"].log()
    assert "'yuv422' is not supported" in log
    assert "data: expected step x height" in log  # step and data size disagree
    assert "out of order or repeated" in log


def test_combined_node_in_a_namespace_with_padded_bgr_frames(
    graph: Ros1Graph, msgs: Any, frames: list[np.ndarray]
) -> None:
    ns = "/robot2"
    # The flow is not asked for (ros.publish_flow false): it is not published, as in ROS 2.
    combined = graph.node(
        "combined", f"__ns:={ns}", "_ros/publish_debug_image:=true", "_ros/publish_taus:=true"
    )
    flows = Listener(f"{ns}/optical_flow", msgs.optical_flow)
    cmd = Listener(f"{ns}/jackal_velocity_controller/cmd_vel", Twist)
    debug = Listener(f"{ns}/taunav/debug_image", Image)
    taus = Listener(f"{ns}/tau_values", msgs.tau_values)
    camera = Camera(f"{ns}/front/image_raw")
    try:
        camera.wait_for_subscribers(graph)
        wait_until(
            graph,
            lambda: (
                debug.subscriber.get_num_connections() > 0
                and taus.subscriber.get_num_connections() > 0
            ),
            timeout_s=30,
            what="the combined node's publishers",
        )
        bgr = [np.repeat(f[:, :, None], 3, axis=2) for f in frames[:40]]
        stamps = camera.play(bgr, encoding="bgr8", step=3 * WIDTH + 8)  # rows padded by 8 bytes
        wait_until(
            graph,
            lambda: len(cmd.snapshot()) >= 30 and len(debug.snapshot()) >= 10,
            timeout_s=10,
            what="commands and debug images\n" + graph.logs(),
        )
        image = debug.snapshot()[-1]
        assert (image.width, image.height, image.encoding) == (WIDTH, HEIGHT, "bgr8")
        assert image.step == 3 * WIDTH
        assert len(image.data) == 3 * WIDTH * HEIGHT
        assert _one_of(_stamp_s(image), stamps)
        speeds = [c.linear.x for c in cmd.snapshot()]
        assert all(0.0 <= v <= SPEED_MPS + 1e-9 for v in speeds)
        assert any(v > 0 for v in speeds)
        values = np.array([[t.tau_fl, t.tau_fr] for t in taus.snapshot()])
        assert (values > 0).mean() > 0.8
        assert flows.snapshot() == []
        assert combined.alive()
    finally:
        for listener in (cmd, debug, taus, flows):
            listener.close()


def test_flow_node_reads_compressed_images(
    graph: Ros1Graph, msgs: Any, frames: list[np.ndarray]
) -> None:
    # The old spelling (before ~ros/image_transport) still works for a release, with a warning.
    node = graph.node(
        "flow", "__name:=flow_jpeg", "_image_transport:=compressed",
        "/front/image_raw:=/jpeg_cam/image", "/optical_flow:=/jpeg_cam/flow",
    )  # fmt: skip
    flows = Listener("/jpeg_cam/flow", msgs.optical_flow)
    # image_transport's convention: the compressed stream is <image topic>/compressed.
    publisher = rospy.Publisher("/jpeg_cam/image/compressed", CompressedImage, queue_size=100)
    try:
        wait_until(
            graph,
            lambda: (
                publisher.get_num_connections() > 0 and flows.subscriber.get_num_connections() > 0
            ),
            timeout_s=30,
            what="the compressed-image flow node\n" + graph.logs(),
        )
        start_s = rospy.get_time()
        for k, frame in enumerate(frames[:20]):
            msg = CompressedImage(format="jpeg", data=cv2.imencode(".jpg", frame)[1].tobytes())
            msg.header.stamp = rospy.Time.from_sec(start_s + k / RATE_HZ)
            publisher.publish(msg)
            time.sleep(1 / RATE_HZ)
        wait_until(
            graph, lambda: len(flows.snapshot()) >= 15, timeout_s=10, what="flow from JPEG frames"
        )
        assert all(
            (f.width, f.height) == (WIDTH, HEIGHT) and len(f.x) > 0 for f in flows.snapshot()
        )
        assert "~image_transport is deprecated" in node.log()
        assert "use ~ros/image_transport" in node.log()
        assert rospy.get_param("/flow_jpeg/ros/image_transport") == "compressed"
    finally:
        flows.close()
        publisher.unregister()
        node.stop()


def test_private_parameters_defaults_remaps_and_a_refused_value(
    graph: Ros1Graph, msgs: Any
) -> None:
    node = graph.node(
        "controller",
        "__name:=ctl_params",
        "_spa/alpha_s:=0.8",
        "/tau_values:=/params_test/taus",
        "/jackal_velocity_controller/cmd_vel:=/params_test/cmd",
    )
    cmd = Listener("/params_test/cmd", Twist)
    publisher = rospy.Publisher("/params_test/taus", msgs.tau_values, queue_size=10)
    try:
        wait_until(
            graph,
            lambda: (
                publisher.get_num_connections() > 0 and cmd.subscriber.get_num_connections() > 0
            ),
            timeout_s=30,
            what="the remapped controller\n" + graph.logs(),
        )
        assert rospy.get_param("/ctl_params/spa/alpha_s") == 0.8
        # Every parameter the controller core has is on the server with its default.
        defaults = {
            s.name: s.default for s in NODE_PARAMETERS["controller"] if s.default is not None
        }
        assert rospy.get_param("/ctl_params/spa/beta_s") == defaults["spa.beta_s"]
        assert rospy.get_param("/ctl_params/robot/speed_mps") == defaults["robot.speed_mps"]
        for name in defaults:
            assert rospy.has_param("/ctl_params/" + name.replace(".", "/")), name
        # One TauValues (every region missing) starts a sense phase: the answer goes straight.
        msg = msgs.tau_values()
        msg.header.stamp = rospy.Time.from_sec(rospy.get_time())
        msg.height, msg.width = HEIGHT, WIDTH
        msg.tau_fl = msg.tau_fr = msg.tau_l = msg.tau_r = msg.tau_c = -1.0
        publisher.publish(msg)
        wait_until(
            graph, lambda: bool(cmd.snapshot()), timeout_s=5, what="a command on /params_test/cmd"
        )
        first = cmd.snapshot()[0]
        assert first.angular.z == 0.0
        assert 0.0 <= first.linear.x <= SPEED_MPS
    finally:
        cmd.close()
        publisher.unregister()
        node.stop()

    # A value outside its domain, and a misspelt name: the node refuses to start (exit 2) with
    # one line naming the parameter, rather than drive with a configuration nobody asked for.
    bad_value = graph.node(
        "controller", "__name:=ctl_bad_value", "_spa/alpha_s:=-1.0", must_live=False
    )
    typo = graph.node("controller", "__name:=ctl_typo", "_spa/alpa_s:=0.3", must_live=False)
    assert bad_value.popen.wait(timeout=30) == 2
    assert typo.popen.wait(timeout=30) == 2
    assert "parameter ~spa/alpha_s = -1.0 refused" in bad_value.log()
    assert "unknown parameter ~spa/alpa_s; did you mean '~spa/alpha_s'?" in typo.log()
    assert "Traceback" not in bad_value.log() + typo.log()


def test_sim_paces_itself_and_resets_with_a_clock_that_never_goes_back(graph: Ros1Graph) -> None:
    """Real-time mode at 4x, 1 s episodes, on_done: reset (no controller: the robot stands)."""
    from nav_msgs.msg import Odometry  # noqa: PLC0415  # python3-nav-msgs, for the sim node

    ns = "/pace"
    episodes: list[dict[str, Any]] = []
    clocks: list[float] = []
    images = Listener(f"{ns}/front/image_raw", Image)
    odom = Listener(f"{ns}/odom", Odometry)
    episode = rospy.Subscriber(
        f"{ns}/taunav/sim/episode", String, lambda m: episodes.append(json.loads(m.data))
    )
    clock = rospy.Subscriber(
        "/clock", Clock, lambda m: clocks.append(m.clock.to_sec()), queue_size=1000
    )
    launched_s = time.monotonic()
    sim = graph.node(
        "sim", f"__ns:={ns}", "_real_time_factor:=4.0", "_on_done:=reset", "_sim/time_limit_s:=1.0",
        f"_camera/width_px:={WIDTH}", f"_camera/height_px:={HEIGHT}", f"_camera/rate_hz:={RATE_HZ}",
    )  # fmt: skip
    try:
        wait_until(graph, lambda: len(episodes) >= 2, timeout_s=30, what="two 1 s episodes")
    finally:
        images.close()
        odom.close()
        episode.unregister()
        clock.unregister()
        sim.stop()
    # The ground truth on odom (nav_msgs/Odometry, as the ROS 2 node), at the frames' stamps.
    poses = odom.snapshot()
    assert poses
    assert (poses[0].header.frame_id, poses[0].child_frame_id) == ("odom", "base_link")
    assert {_stamp_s(m) for m in poses[:20]} <= {_stamp_s(m) for m in images.snapshot()}
    assert poses[-1].twist.twist.linear.x == 0.0  # nobody commands: cmd_timeout_s stops it
    # A 1 s time limit at 30 Hz is 30 frames after the reset frame: 31 frames, 1.0 s.
    assert [e["seed"] for e in episodes[:2]] == [0, 1]
    assert all(e["frames"] == 31 and e["truncated"] for e in episodes[:2]), episodes
    assert all(not e["collided"] for e in episodes[:2])
    # Episode k + 1 starts 1 s after episode k ended: the clock only moves forwards.
    assert all(b >= a for a, b in itertools.pairwise(clocks))
    assert max(clocks) > 2.0
    # Real time, not lock-step: nobody answers a frame, yet they come in order, each on the
    # episode's grid of frame periods (episode k + 1 starts RESET_GAP_S = 1 s, 30 periods,
    # after k ended).
    # No rate is asserted (a loaded machine is slow; the pacing itself is pinned on an explicit
    # clock in test_sim_core.py); a publisher queue may drop a frame, so gaps of whole periods
    # are allowed.
    frames = images.snapshot()
    stamps = [_stamp_s(m) for m in frames]
    steps = [round((b - a) * RATE_HZ, 6) for a, b in itertools.pairwise(stamps)]
    assert all(s >= 1.0 and s == int(s) for s in steps), steps  # the reset gap is 30 periods
    assert steps.count(30.0) >= 1  # and there was one
    # One-sided pacing, which load can only make easier: at 4x real time frame n is due no
    # sooner than n / (4 * 30) s after the node was launched (give or take the one frame of
    # catching up SimCore allows), so no more frames can have arrived than that by then.
    with images._lock:
        wall_s = list(images.wall_s)
    assert all(
        n <= (arrived_s - launched_s) * 4.0 * RATE_HZ + 2 for n, arrived_s in enumerate(wall_s)
    )


def test_the_sim_node_with_an_indoor_sensor_and_a_lens(graph: Ros1Graph) -> None:
    """sensor.profile=indoor and a barrel lens: taunav run's frames, the lens on camera_info."""
    from sensor_msgs.msg import CameraInfo  # noqa: PLC0415  # only after the rospy check

    ns = "/indoor"
    k1, k2 = -0.2, 0.05  # 9 k1^2 - 20 k2 < 0: the model never folds over (config/camera.py)
    episodes: list[dict[str, Any]] = []
    images = Listener(f"{ns}/front/image_raw", Image)
    infos = Listener(f"{ns}/front/camera_info", CameraInfo)
    cmds = Listener(f"{ns}/jackal_velocity_controller/cmd_vel", Twist)
    episode = rospy.Subscriber(
        f"{ns}/taunav/sim/episode", String, lambda m: episodes.append(json.loads(m.data))
    )
    combined = graph.node("combined", f"__ns:={ns}", "_node/undistort:=true")
    sim = graph.node(
        "sim", f"__ns:={ns}", "_lockstep:=true", "_publish_clock:=false",
        "_sim/time_limit_s:=3.0", "_sensor/profile:=indoor", f"_camera/k1:={k1}",
        f"_camera/k2:={k2}", f"_camera/width_px:={WIDTH}", f"_camera/height_px:={HEIGHT}",
        f"_camera/rate_hz:={RATE_HZ}",
    )  # fmt: skip
    try:
        wait_until(graph, lambda: bool(episodes), timeout_s=120, what="the indoor episode")
    finally:
        for listener in (images, infos, cmds):
            listener.close()
        episode.unregister()
        sim.stop()
        combined.stop()
    result = episodes[0]
    assert result["frames"] == 91  # reset frame + 3 s x 30 Hz
    assert not result["collided"], result
    info = infos.snapshot()[0]
    assert (info.distortion_model, list(info.D)) == ("plumb_bob", [k1, k2, 0.0, 0.0, 0.0])
    # fx = fy = (W / 2) / tan(122 deg / 2); the principal point ((W-1)/2, (H-1)/2).
    f = 0.5 * WIDTH / math.tan(math.radians(122.0) / 2.0)
    expected = [f, 0.0, (WIDTH - 1) / 2, 0.0, f, (HEIGHT - 1) / 2, 0.0, 0.0, 1.0]
    assert list(info.K) == pytest.approx(expected, rel=1e-12)
    # The reset frame is taunav run's for the seed (sensor effects and lens included).
    keys = {"camera.width_px": WIDTH, "camera.height_px": HEIGHT, "camera.rate_hz": RATE_HZ,
            "sensor.profile": "indoor", "camera.k1": k1, "camera.k2": k2}  # fmt: skip
    obs, _ = make_from_config("corridor", run_config(keys)).reset(seed=0)
    first = next(m for m in images.snapshot() if _stamp_s(m) == 0.0)
    np.testing.assert_array_equal(np.frombuffer(first.data, np.uint8).reshape(HEIGHT, WIDTH), obs)
    commands = [(c.linear.x, c.angular.z) for c in cmds.snapshot()]
    assert commands
    assert all(math.isfinite(v) and math.isfinite(w) for v, w in commands)
    assert max(v for v, _ in commands) > 0.0  # it drove under indoor noise
    assert rospy.get_param(f"{ns}/taunav_sim/sensor/profile") == "indoor"


def test_closed_loop_sim_drives_down_the_corridor(graph: Ros1Graph, tmp_path: Path) -> None:
    """roslaunch taunav.launch sim:=true: taunav.sim as the robot, the three nodes in between."""
    ns = "/loop"
    config = yaml.safe_load(DEFAULTS_YAML.read_text(encoding="utf-8"))
    camera = config["taunav_sim"]["camera"]
    camera.update(width_px=WIDTH, height_px=HEIGHT, rate_hz=RATE_HZ)
    config_file = tmp_path / "loop.yaml"
    config_file.write_text(yaml.safe_dump(config), encoding="utf-8")
    done = threading.Event()
    results: list[dict[str, Any]] = []

    def on_episode(msg: Any) -> None:
        results.append(json.loads(msg.data))
        done.set()

    episode = rospy.Subscriber(f"{ns}/taunav/sim/episode", String, on_episode)
    launch = graph.launch(
        "taunav_ros1", "taunav.launch", "sim:=true", "lockstep:=true", "seed:=1",
        f"ns:={ns}", f"config:={config_file}",
    )  # fmt: skip
    try:
        deadline = time.monotonic() + 150
        while not done.wait(timeout=0.5):
            # roslaunch outlives its nodes: a crash shows in its log, not in its exit status.
            if "has died" in launch.log() or not launch.alive():
                pytest.fail("a launched node died\n" + graph.logs())
            if time.monotonic() > deadline:
                pytest.fail("no episode summary after 150 s\n" + graph.logs())
    finally:
        episode.unregister()
        launch.stop()
        with contextlib.suppress(KeyError):
            rospy.delete_param("/use_sim_time")  # set by the launch file; later nodes use wall time
    result = results[0]
    assert result["world"] == "corridor"
    assert not result["collided"], result
    assert result["goal_reached"], result
    # 14.7 m to the goal at 0.5 m/s is 29.4 s of pure driving: the loop drove, close to speed.
    assert 25.0 < result["time_s"] < 60.0, result
    assert result["min_clearance_m"] > 0.5
    assert math.isfinite(result["x_m"])
    assert abs(result["x_m"]) < 1.0
    assert rospy.get_param(f"{ns}/taunav_sim/camera/width_px") == WIDTH
    assert "sim: episode ended" in launch.log()


def _drop_leading_stops(commands: list[tuple[float, float]]) -> list[tuple[float, float]]:
    # Before the first frame with flow every consumer commands a stop (the safety timer
    # repeats it): the answers to compare start with the first command that moves.
    while commands and commands[0] == (0.0, 0.0):
        commands = commands[1:]
    return commands


@pytest.mark.parametrize("recording", list(RECORDINGS))
@pytest.mark.parametrize("kind", ["combined", "chain"])
def test_same_recorded_frames_give_run_and_replay_s_commands(
    graph: Ros1Graph, msgs: Any, tmp_path: Path, kind: str, recording: str
) -> None:
    # One recorded bag: taunav run's pipeline and taunav replay answer it offline; the combined
    # node and the chain of three node processes answer it through a rosmaster. Every command
    # is the same, standing still too (a still view is seen, not blind: TauValues.unmeasured).
    bag = RECORDINGS[recording](tmp_path)
    recorded = bag_frames(bag)
    expected = after_first_flow(pipeline_commands(recorded))
    assert after_first_flow(replay_commands(bag, tmp_path / "replay")) == expected
    ns = f"/same_{kind}_{recording.replace(' ', '_')}"  # nodes live on from test to test
    quiet = "_ros/tick_hz:=1.0"  # the safety timer only repeats stops before the first flow
    if kind == "combined":
        graph.node("combined", f"__ns:={ns}", quiet, "_ros/publish_taus:=true")
    else:
        graph.node("flow", f"__ns:={ns}")
        graph.node("tau", f"__ns:={ns}")
        graph.node("controller", f"__ns:={ns}", quiet)
    cmd = Listener(f"{ns}/jackal_velocity_controller/cmd_vel", Twist)
    taus = Listener(f"{ns}/tau_values", msgs.tau_values)
    camera = Camera(f"{ns}/front/image_raw")
    try:
        camera.wait_for_subscribers(graph)
        wait_until(graph, lambda: taus.subscriber.get_num_connections() > 0, timeout_s=30,
                   what="a publisher of tau values")  # fmt: skip
        for k, (stamp_s, frame) in enumerate(recorded):
            camera.publish(_ros_image(frame, stamp_s))
            if k == 0:
                time.sleep(0.3)  # frame 0 has no answer on tau_values: give it time
            else:
                wait_until(graph, lambda n=k: len(taus.snapshot()) >= n, timeout_s=10,
                           what=f"the answer to frame {k}")  # fmt: skip

        def answers() -> list[tuple[float, float]]:
            return _drop_leading_stops(
                [(float(c.linear.x), float(c.angular.z)) for c in cmd.snapshot()]
            )

        wait_until(graph, lambda: len(answers()) >= len(expected), timeout_s=10,
                   what="a command per frame")  # fmt: skip
        assert answers() == expected
    finally:
        cmd.close()
        taus.close()


# -- faults (issue 14 item 2), as tests/ros/test_ros2_faults.py ------------------------------
# A camera that floods at ten times its rate, goes silent, dies and comes back with its clock
# restarted, sends stamps backwards and a burst of corrupt and mis-sized images; the controller
# process killed and started again mid-run. Asserted: every node process stays up with no
# traceback in its log, every command is finite, a stop comes within safety.lost_timeout_s
# (bounded generously) of the camera going silent or blind and only stops follow, and the robot
# drives again on good frames. No rate is asserted. (Here, not in a module of their own: rospy
# initialises one node per process, and each module's graph fixture would shut it down.)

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


def test_the_maps_node_publishes_both_images_and_they_follow_the_flow(
    graph: Ros1Graph, msgs: Any
) -> None:
    # The thesis's extra nodes (4.2): OpticalFlow in, keypoint map and flow histogram (rgb8) out.
    node = graph.node("maps", "__name:=maps_live", "_maps/period_s:=0.2", "_maps/width_px:=320",
                      "/optical_flow:=/maps_test/flow")  # fmt: skip
    keypoints = Listener("/taunav/keypoint_map", Image)
    histogram = Listener("/taunav/flow_histogram", Image)
    publisher = rospy.Publisher("/maps_test/flow", msgs.optical_flow, queue_size=10)

    def flow(stamp_s: float, *, x_px: float, speed_pxps: float) -> Any:
        msg = msgs.optical_flow()
        msg.header.stamp = rospy.Time.from_sec(stamp_s)
        msg.header.frame_id = "front_camera"
        msg.height, msg.width, msg.dt = HEIGHT, WIDTH, 1 / RATE_HZ
        y = np.linspace(10.0, HEIGHT - 10.0, 40, dtype=np.float32)
        msg.x, msg.y = np.full_like(y, x_px), y
        msg.vx, msg.vy = np.full_like(y, speed_pxps), np.zeros_like(y)
        return msg

    def received(stamp_s: float) -> list[Any]:
        def of(box: Listener) -> list[Any]:
            return [m for m in box.snapshot() if abs(_stamp_s(m) - stamp_s) < 1e-6]

        wait_until(graph, lambda: bool(of(keypoints) and of(histogram)), timeout_s=20,
                   what=f"the maps of the flow stamped {stamp_s}")  # fmt: skip
        return [of(keypoints)[0], of(histogram)[0]]

    try:
        wait_until(
            graph,
            lambda: (
                publisher.get_num_connections() > 0
                and keypoints.subscriber.get_num_connections() > 0
                and histogram.subscriber.get_num_connections() > 0
            ),
            timeout_s=30,
            what="the maps node\n" + graph.logs(),
        )
        assert rospy.get_param("/maps_live/maps/period_s") == 0.2
        assert rospy.get_param("/maps_live/layout") == "reference"
        publisher.publish(flow(10.0, x_px=30.0, speed_pxps=2.0))
        first = received(10.0)
        # Ten seconds later (past the 5 s window): features on the right, 100x faster.
        publisher.publish(flow(20.0, x_px=160.0, speed_pxps=200.0))
        second = received(20.0)
        for msg in (*first, *second):
            assert (msg.encoding, msg.width, msg.step) == ("rgb8", 320, 960)
            assert len(msg.data) == msg.height * msg.step
        for before, after in zip(first, second, strict=True):
            assert bytes(before.data) != bytes(after.data)
    finally:
        keypoints.close()
        histogram.close()
        publisher.unregister()
        node.stop()
    bad = graph.node("maps", "__name:=maps_bad", "_maps/period_s:=0.01", must_live=False)
    assert bad.popen.wait(timeout=30) == 2
    assert "parameter ~maps/period_s = 0.01 refused" in bad.log()


# -- perception.derotation = imu ------------------------------------------------------------


def _turning(count: int) -> tuple[list[np.ndarray], list[float]]:
    """Frames of a left turn at 0.6 rad/s up the corridor, and each frame's true mean yaw rate."""
    env = make("corridor", camera=CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=RATE_HZ))
    obs, info = env.reset(seed=0)
    images, rates = [], []
    for _ in range(count):
        images.append(obs)
        rates.append(float(info["true_yaw_rate_radps"]))
        obs, _, _, info = env.step((0.3, 0.6))
    return images, rates


def test_the_controller_scales_its_gains_for_the_camera_info(graph: Ros1Graph) -> None:
    # TauValues has no focal length: the controller node takes the camera's field of view,
    # 2 atan(W / (2 fx)), from CameraInfo (ros.use_camera_info) and logs the scaling; an
    # uncalibrated CameraInfo (K all zero) is refused with a line that says so.
    from sensor_msgs.msg import CameraInfo  # noqa: PLC0415  # only after the rospy check

    ns = "/fov"
    node = graph.node("controller", f"__ns:={ns}")
    info_pub = rospy.Publisher(f"{ns}/front/camera_info", CameraInfo, queue_size=1, latch=True)
    wait_until(graph, lambda: info_pub.get_num_connections() > 0, timeout_s=30,
               what="the controller's CameraInfo subscription")  # fmt: skip
    info_pub.publish(CameraInfo(width=WIDTH, height=HEIGHT))  # uncalibrated
    wait_until(graph, lambda: "not calibrated" in node.log(), timeout_s=10,
               what="the line about an uncalibrated CameraInfo")  # fmt: skip
    fx = WIDTH / 2.0  # a 90 degree camera
    info_pub.publish(CameraInfo(width=WIDTH, height=HEIGHT,
                                K=[fx, 0.0, (WIDTH - 1) / 2, 0.0, fx, (HEIGHT - 1) / 2, 0.0, 0.0,
                                   1.0]))  # fmt: skip
    wait_until(graph, lambda: "camera field of view 90.0 deg" in node.log(), timeout_s=10,
               what="the line about the scaled gains")  # fmt: skip


@pytest.mark.filterwarnings("ignore:TauStage:UserWarning")  # the stage's own, once
def test_the_combined_node_derotates_with_the_imu_and_says_when_it_is_missing(
    graph: Ros1Graph, msgs: Any
) -> None:
    from nav_msgs.msg import Odometry  # noqa: PLC0415  # with rospy
    from sensor_msgs.msg import CameraInfo, Imu  # noqa: PLC0415

    from taunav.config import RunConfig, apply_overrides  # noqa: PLC0415
    from taunav.ros.core import CombinedCore  # noqa: PLC0415
    from taunav.ros.ros1.messages import image_from_ros  # noqa: PLC0415
    from taunav.sim.camera import camera_intrinsics  # noqa: PLC0415

    ns = "/derot"
    node = graph.node("combined", f"__ns:={ns}", "_perception/derotation:=imu",
                      "_ros/publish_taus:=true")  # fmt: skip
    taus = Listener(f"{ns}/tau_values", msgs.tau_values)
    imu_pub = rospy.Publisher(f"{ns}/imu/data", Imu, queue_size=100)
    odom_subscribed = rospy.Publisher(f"{ns}/odom", Odometry, queue_size=1)  # counts peers
    info_pub = rospy.Publisher(f"{ns}/front/camera_info", CameraInfo, queue_size=1, latch=True)
    camera = Camera(f"{ns}/front/image_raw")
    k = camera_intrinsics(CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=RATE_HZ))
    info = CameraInfo(width=k.width, height=k.height, distortion_model="plumb_bob",
                      K=[k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0], D=[0.0] * 5)  # fmt: skip
    try:
        camera.wait_for_subscribers(graph)
        # derotation=imu: the node subscribed to the IMU (the default source), not to odometry.
        wait_until(graph, lambda: imu_pub.get_num_connections() > 0, timeout_s=30,
                   what="the combined node's IMU subscription")  # fmt: skip
        wait_until(graph, lambda: taus.subscriber.get_num_connections() > 0, timeout_s=30,
                   what="the combined node's taus")  # fmt: skip
        assert odom_subscribed.get_num_connections() == 0
        info_pub.publish(info)
        time.sleep(0.5)  # the latched CameraInfo reaches the node
        images, rates = _turning(16)
        stamps = [100.0 + j / RATE_HZ for j in range(16)]
        # Frames 0-9 with their Imu (published first; the node's callbacks run on threads of
        # their own, so each frame waits for the last one's answer), frames 10-15 without,
        # 1 s later: the last sample is stale by then.
        stamps[10:] = [s + 1.0 for s in stamps[10:]]
        for j, (image, stamp) in enumerate(zip(images, stamps, strict=True)):
            if j < 10:
                imu = Imu()
                imu.header.stamp = rospy.Time(*split_stamp(stamp))
                imu.header.frame_id = "base_link"
                imu.angular_velocity.z = rates[j]
                imu_pub.publish(imu)
                time.sleep(0.05)
            camera.publish(_ros_image(image, stamp))
            wait_until(graph, lambda n=j: len(taus.snapshot()) >= n, timeout_s=20,
                       what=f"the taus of frame {j}\n{graph.logs()}")  # fmt: skip
        wait_until(graph, lambda: len(taus.snapshot()) >= 15, timeout_s=20, what="15 taus")
        wait_until(graph, lambda: "older than the frame" in node.log(), timeout_s=10,
                   what="the warning about the stale yaw rate")  # fmt: skip
        assert "yaw rate from sensor_msgs/Imu on /derot/imu/data" in node.log()
        got = [(t.tau_fl, t.tau_l, t.tau_c, t.tau_r, t.tau_fr) for t in taus.snapshot()]
        # The same frames and samples through the cores: with derotation, the node's taus;
        # without, other ones while the samples came (the turn stays in the flow) and the same
        # once they stopped (a stale rate is not used).
        run = apply_overrides(RunConfig(), {"perception.derotation": "imu"})
        same, plain = CombinedCore(run_config=run), CombinedCore()
        want, without = [], []
        for core in (same, plain):
            core.on_camera_info(height=info.height, width=info.width, k=list(info.K), d=info.D)
        for j, (image, stamp) in enumerate(zip(images, stamps, strict=True)):
            if j < 10:
                same.on_yaw_rate(stamp, rates[j])
            msg = image_from_ros(_ros_image(image, stamp))
            for core, out in ((same, want), (plain, without)):
                taus_j = core.on_image(msg).taus
                if taus_j is not None:
                    out.append(np.float32([taus_j.tau_fl, taus_j.tau_l, taus_j.tau_c,
                                           taus_j.tau_r, taus_j.tau_fr]))  # fmt: skip
        np.testing.assert_allclose(np.float32(got), np.array(want), rtol=1e-5)
        assert not np.allclose(np.float32(got[:9]), np.array(without[:9]), rtol=1e-3)
        np.testing.assert_allclose(np.float32(got[9:]), np.array(without[9:]), rtol=1e-5)
        assert node.alive()
    finally:
        taus.close()
        for publisher in (imu_pub, odom_subscribed, info_pub, camera.publisher):
            publisher.unregister()


def test_the_sim_node_publishes_its_gyro_and_the_loop_closes_with_derotation(
    graph: Ros1Graph,
) -> None:
    """taunav.sim as the robot (lock-step, 2 s) and the combined node with derotation=imu."""
    from sensor_msgs.msg import Imu  # noqa: PLC0415  # with rospy

    ns = "/derotloop"
    imus = Listener(f"{ns}/imu/data", Imu)
    images = Listener(f"{ns}/front/image_raw", Image)
    episodes: list[dict[str, Any]] = []
    episode = rospy.Subscriber(
        f"{ns}/taunav/sim/episode", String, lambda m: episodes.append(json.loads(m.data))
    )
    combined = graph.node("combined", f"__ns:={ns}", "_perception/derotation:=imu")
    sim = graph.node(
        "sim", f"__ns:={ns}", "_lockstep:=true", "_sim/time_limit_s:=2.0", "_seed:=2",
        f"_camera/width_px:={WIDTH}", f"_camera/height_px:={HEIGHT}", f"_camera/rate_hz:={RATE_HZ}",
    )  # fmt: skip
    try:
        wait_until(graph, lambda: bool(episodes), timeout_s=90, what="the 2 s episode")
    finally:
        for listener in (imus, images):
            listener.close()
        episode.unregister()
        sim.stop()
        combined.stop()
    assert episodes[0]["frames"] == 61
    assert not episodes[0]["collided"]
    got = imus.snapshot()
    assert len(got) >= 55
    assert got[0].header.frame_id == "base_link"
    assert got[0].orientation_covariance[0] == -1.0
    noise = run_config({}).sensor.gyro_noise_radps  # the default: a Jackal's MEMS gyro
    assert got[0].angular_velocity_covariance[8] == pytest.approx(noise**2)
    # One Imu per frame, at the frame's stamp.
    assert {_stamp_s(m) for m in got[:40]} <= {_stamp_s(m) for m in images.snapshot()}
    log = combined.log()
    assert "yaw rate from sensor_msgs/Imu on /derotloop/imu/data" in log
    # The sim starts once the images are subscribed; the IMU's connection may come a frame or
    # two later ("no yaw-rate sample has arrived" then), but once the samples flow every frame
    # has a recent one.
    assert "older than the frame" not in log
