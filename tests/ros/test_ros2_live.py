"""Live tests of the ROS 2 nodes over real rclpy / Fast DDS (loopback, the session's domain).

The nodes under test run in this process in one SingleThreadedExecutor (one test starts the
combined node as its own process, through the ament package's executable); a probe node
publishes frames rendered by taunav.sim and records what comes back. Nothing is faked: every
message crosses the middleware.

Frames are published in lock-step (the next one after the answer to the last one), so no frame
is lost to the best-effort image QoS and each run is reproducible; that is what lets the pins
compare the nodes' outputs with the middleware-neutral cores fed the same messages.
"""

from __future__ import annotations

import array
import itertools
import json
import math
import os
import signal
import subprocess
import sys
import time
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np
import pytest

from taunav.config import run_config
from taunav.ros.core import (
    TOPICS,
    ControllerCore,
    OpticalFlowCore,
    TauCore,
    TauValuesData,
    apply_parameters,
    array_to_image,
)
from taunav.ros.ros2.messages import (
    flow_from_msg,
    image_from_msg,
    image_to_msg,
    stamp_of,
    taus_from_msg,
    taus_to_msg,
)
from taunav.ros.ros2.nodes import (
    CombinedNode,
    ControllerNode,
    FlowNode,
    TauNode,
    combined_main,
)
from taunav.ros.ros2.runtime import find_msgs_prefix
from taunav.ros.ros2.sim_node import ODOM_TOPIC, SimNode
from taunav.ros.sim_core import SIM_TOPICS
from taunav.sim.env import make_from_config
from taunav.types import RoiTaus
from tests.ros.ros2_support import HEIGHT, LOW_RES, WIDTH, Probe, Spinner, image_msgs, wait_until
from tests.ros.same_commands import (
    RECORDINGS,
    after_first_flow,
    bag_frames,
    pipeline_commands,
    replay_commands,
)
from tests.ros.wire_support import tau_values

if TYPE_CHECKING:
    from collections.abc import Iterator
    from pathlib import Path

pytestmark = pytest.mark.ros2

SPEED_MPS = 0.5  # robot.speed_mps default
YAW_RATE_MAX_RADPS = 1.0  # laws.yaw_rate_max_radps default


class Graph:
    """Nodes under test and a probe, spun together; closed at the end of the test."""

    def __init__(self, ros: Any, context: Any) -> None:
        self.ros = ros
        self.context = context
        self.shells: list[Any] = []
        self.probe = Probe(ros, context)
        self.rosout = self.probe.listen("/rosout", _log_type())
        self.spinner = Spinner(ros, context, [self.probe.node])

    def start(self, cls: type, **kwargs: Any) -> Any:
        shell = cls(self.ros, context=self.context, **kwargs)
        self.shells.append(shell)
        self.spinner.add(shell.node)
        return shell

    def logs(self, node: str) -> list[str]:
        return [m.msg for m in self.rosout.snapshot() if m.name == node]

    def close(self) -> None:
        self.spinner.stop()
        for shell in self.shells:
            shell.destroy()
        self.probe.node.destroy_node()


def _string_type() -> Any:
    from std_msgs.msg import String  # noqa: PLC0415  # only once rclpy is known to load

    return String


def _log_type() -> Any:
    from rcl_interfaces.msg import Log  # noqa: PLC0415  # only once rclpy is known to load

    return Log


@pytest.fixture
def graph(ros2: Any, ros2_context: Any) -> Iterator[Graph]:
    g = Graph(ros2, ros2_context)
    yield g
    g.close()


def publish_lockstep(graph: Graph, images: list[Any], answers: Any, *, per_frame: int = 1,
                     first: int = 0) -> None:  # fmt: skip
    """Publish each frame once the nodes answered the previous one (``answers`` grows)."""
    publisher = graph.probe.publisher(TOPICS["image"], graph.ros.Image)
    for k, msg in enumerate(images):
        publisher.publish(msg)
        expected = first + per_frame * k
        wait_until(lambda n=expected: len(answers) >= n, timeout_s=10.0,
                   what=f"the answer to frame {k}")  # fmt: skip


def test_pipeline_flow_tau_controller_over_the_middleware(graph: Graph) -> None:
    ros = graph.ros
    for cls in (FlowNode, TauNode, ControllerNode):
        graph.start(cls)
    probe = graph.probe
    flows = probe.listen(TOPICS["flow"], ros.OpticalFlow)
    taus = probe.listen(TOPICS["taus"], ros.TauValues)
    cmds = probe.listen(TOPICS["cmd_vel"], ros.Twist)
    probe.publisher(TOPICS["image"], ros.Image)
    probe.wait_connected()
    images = image_msgs(ros, 31)
    # Frame 0 has no flow; every later frame gives one flow and one TauValues.
    publish_lockstep(graph, images, taus)
    wait_until(lambda: len(taus) == 30 and len(flows) == 30, timeout_s=5.0, what="30 taus")

    received_flows, received_taus = flows.snapshot(), taus.snapshot()
    for k, (flow, tau) in enumerate(zip(received_flows, received_taus, strict=True), start=1):
        assert isinstance(flow, ros.OpticalFlow)
        assert isinstance(tau, ros.TauValues)
        assert stamp_of(flow) == stamp_of(tau) == stamp_of(images[k])  # header stamps carried
        assert flow.header.frame_id == tau.header.frame_id == "front_camera"
        assert (flow.width, flow.height) == (tau.width, tau.height) == (WIDTH, HEIGHT)
        assert flow.dt == pytest.approx(1.0 / 30.0, rel=1e-5)
        x, y = np.frombuffer(flow.x, np.float32), np.frombuffer(flow.y, np.float32)
        vx, vy = np.frombuffer(flow.vx, np.float32), np.frombuffer(flow.vy, np.float32)
        assert x.size == y.size == vx.size == vy.size > 20
        assert np.isfinite(np.stack([x, y, vx, vy])).all()
        assert ((x >= 0) & (x < WIDTH) & (y >= 0) & (y < HEIGHT)).all()
        for name in ("tau_fl", "tau_fr", "tau_l", "tau_r", "tau_c"):
            value = getattr(tau, name)
            assert value == -1.0 or 0.0 < value < 1000.0, (k, name, value)
    # The walls of the corridor are seen: the outer regions hold taus once the robot moves.
    assert any(t.tau_fl > 0 and t.tau_fr > 0 for t in received_taus[-10:])

    # Pins: the nodes add nothing to their cores. The same messages through the cores give
    # the same flow (float32 on the wire), taus and commands.
    flow_core, tau_core, controller_core = OpticalFlowCore(), TauCore(), ControllerCore()
    expected_flows = [flow_core.on_image(image_from_msg(m)) for m in images][1:]
    for got, want in zip(received_flows, expected_flows, strict=True):
        assert want is not None
        np.testing.assert_array_equal(np.frombuffer(got.x, np.float32), want.x)
        np.testing.assert_array_equal(np.frombuffer(got.vy, np.float32), want.vy)
    for got, flow in zip(received_taus, received_flows, strict=True):
        want = tau_core.on_flow(flow_from_msg(flow))
        assert want is not None
        assert _taus32(taus_from_msg(got)) == _taus32(want)  # float32 on the wire

    # Each TauValues is answered by one Twist; the 10 Hz safety timer adds stops only while
    # nothing has arrived yet (before the first TauValues), so drop leading stops.
    wait_until(lambda: len(cmds) >= 30, timeout_s=5.0, what="30 commands")
    got_cmds = [(c.linear.x, c.angular.z) for c in cmds.snapshot()]
    while got_cmds and got_cmds[0] == (0.0, 0.0):
        got_cmds.pop(0)
    want_cmds = [controller_core.on_taus(taus_from_msg(t)) for t in received_taus]
    assert got_cmds[:30] == [(w.linear_x, w.angular_z) for w in want_cmds]
    for speed, yaw_rate in got_cmds:
        assert 0.0 <= speed <= SPEED_MPS
        assert abs(yaw_rate) <= YAW_RATE_MAX_RADPS
    assert (SPEED_MPS, 0.0) in got_cmds  # the sense phase drives straight at cruise speed


def test_camera_info_sets_the_principal_point_and_bad_ones_are_logged(graph: Graph) -> None:
    ros = graph.ros
    tau = graph.start(TauNode)
    ignoring = graph.start(TauNode, name="tau_ignoring", parameter_overrides={
        "ros.use_camera_info": False})  # fmt: skip
    controller = graph.start(ControllerNode)
    combined = graph.start(CombinedNode)
    blind = graph.start(ControllerNode, name="controller_ignoring", parameter_overrides={
        "ros.use_camera_info": False})  # fmt: skip
    probe = graph.probe
    publisher = probe.publisher(TOPICS["camera_info"], ros.CameraInfo)
    probe.wait_connected()
    uncalibrated = ros.CameraInfo()
    uncalibrated.width, uncalibrated.height = WIDTH, HEIGHT  # K all zero
    publisher.publish(uncalibrated)
    wait_until(lambda: any("not calibrated" in s for s in graph.logs("tau_computation")),
               timeout_s=5.0, what="the log line about an uncalibrated CameraInfo")  # fmt: skip
    assert tau.core.intrinsics is None

    info = ros.CameraInfo()
    info.width, info.height = WIDTH, HEIGHT
    info.k = [100.0, 0.0, 90.5, 0.0, 100.0, 62.0, 0.0, 0.0, 1.0]
    publisher.publish(info)
    # Tau is measured from K's (cx, cy), not the image centre ((W - 1) / 2, (H - 1) / 2). Waited
    # for, not read once: the core takes the intrinsics before its Tau stage does, on the
    # executor's thread, and this test reads on another.
    wait_until(lambda: tau.core.principal_point_px(width=WIDTH, height=HEIGHT) == (90.5, 62.0),
               timeout_s=5.0, what="the intrinsics' principal point")  # fmt: skip
    assert ignoring.core.intrinsics is None  # ros.use_camera_info = false
    # The controller and combined nodes scale their gains for the camera's field of view,
    # 2 atan(W / (2 fx)) (laws.reference_hfov_deg, at_camera): TauValues has no focal length.
    hfov_deg = math.degrees(2.0 * math.atan(WIDTH / 200.0))
    wait_until(lambda: controller.core.effective_config.camera_hfov_deg == pytest.approx(hfov_deg),
               timeout_s=5.0, what="the controller's field of view")  # fmt: skip
    assert controller.core.camera_hfov_deg == pytest.approx(hfov_deg)
    wait_until(lambda: combined.core.effective_config.camera_hfov_deg == pytest.approx(hfov_deg),
               timeout_s=5.0, what="the combined node's field of view")  # fmt: skip
    wait_until(lambda: any("field of view" in s for s in graph.logs("controller")),
               timeout_s=5.0, what="the controller's log line")  # fmt: skip
    assert blind.core.camera_hfov_deg is None  # ros.use_camera_info = false


def test_compressed_images_and_the_real_time_sim(graph: Graph) -> None:
    ros = graph.ros
    graph.start(FlowNode, parameter_overrides={"ros.image_transport": "compressed"})
    probe = graph.probe
    flows = probe.listen(TOPICS["flow"], ros.OpticalFlow)
    publisher = probe.publisher(f"{TOPICS['image']}/compressed", ros.CompressedImage)
    probe.wait_connected()
    for k, image in enumerate(image_msgs(ros, 4)):
        frame = np.frombuffer(image.data, np.uint8).reshape(HEIGHT, WIDTH)
        msg = ros.CompressedImage()
        msg.header = image.header
        msg.format = "png"
        msg.data = array.array("B", cv2.imencode(".png", frame)[1].tobytes())
        publisher.publish(msg)
        wait_until(lambda n=k: len(flows) >= n, timeout_s=5.0, what=f"flow {k}")
    assert len(flows) == 3
    assert flows.snapshot()[0].width == WIDTH

    # Real time (the default): frames keep coming with no controller answering (lock-step
    # would wait lockstep_timeout_s for each one and count it as a timeout).
    sim = graph.start(SimNode, parameter_overrides={**LOW_RES, "lockstep": False})
    images = probe.listen(TOPICS["image"], ros.Image, sensor=True)
    wait_until(lambda: sim.status().frames >= 10, timeout_s=10.0, what="real-time frames")
    status = sim.status()
    assert status.timeouts == 0
    assert status.commands == 0
    wait_until(lambda: len(images) >= 3, timeout_s=5.0, what="sim frames on the image topic")
    stamps = [stamp_of(m) for m in images.snapshot()]
    assert all(b > a for a, b in itertools.pairwise(stamps))  # simulation time


def _taus32(data: TauValuesData) -> tuple[float, ...]:
    return tuple(float(np.float32(getattr(data, n))) for n in ("tau_fl", "tau_fr", "tau_l",
                                                               "tau_r", "tau_c"))  # fmt: skip


def test_closed_loop_with_the_sim_node_drives_down_the_corridor(graph: Graph) -> None:
    ros = graph.ros
    odom = graph.probe.listen(ODOM_TOPIC, ros.Odometry)
    episodes = graph.probe.listen(SIM_TOPICS["episode"], _string_type())
    # Ten simulated seconds at 30 Hz, lock-step: the sim renders the next frame when the
    # controller answered the last one.
    sim = graph.start(
        SimNode, parameter_overrides={**LOW_RES, "sim.time_limit_s": 10.0, "lockstep": True}
    )
    for cls in (FlowNode, TauNode, ControllerNode):
        graph.start(cls)
    # Generous: on a loaded 2-core machine each lock-step frame can take a while.
    wait_until(lambda: sim.status().done, timeout_s=180.0, what="the end of the episode")
    status = sim.status()
    assert status.frames == 301  # reset frame + 10 s x 30 Hz
    assert status.stamp_s == pytest.approx(10.0)
    assert not status.collided
    # At 0.5 m/s for 10 s the robot could cover 5 m; the Sense-Perceive-Act cycle and the
    # start from rest cost a little. Up the corridor (+y), near its centre line (x = 0).
    assert status.travelled_m > 4.0
    assert status.y_m - (-7.6) > 3.5
    assert abs(status.x_m) < 0.6
    assert status.min_clearance_m > 0.8  # corridor half-width 1.85 m, robot half-width 0.215
    assert status.timeouts <= 3  # answers came: the loop was closed over the middleware
    # The sim's CameraInfo reached the tau node: the simulated camera's principal point.
    tau = next(s for s in graph.shells if isinstance(s, TauNode))
    assert tau.core.principal_point_px(width=188, height=120) == (93.5, 59.5)
    wait_until(lambda: len(odom) >= 290, timeout_s=5.0, what="odometry")
    last = odom.snapshot()[-1]
    assert last.pose.pose.position.y == pytest.approx(status.y_m, abs=0.05)
    # The same JSON summary the ROS 1 node publishes.
    wait_until(lambda: len(episodes) == 1, timeout_s=5.0, what="the episode summary")
    summary = json.loads(episodes.snapshot()[0].data)
    assert (summary["frames"], summary["truncated"], summary["collided"]) == (301, True, False)
    assert summary["y_m"] == pytest.approx(status.y_m)


def test_the_sim_node_with_an_indoor_sensor_and_a_lens(graph: Graph) -> None:
    # sensor.profile=indoor and a barrel lens, as `taunav run --set` takes them: the frames are
    # the run's (make_from_config), the CameraInfo carries the lens, the combined node
    # undistorts with it and drives.
    ros = graph.ros
    k1, k2 = -0.2, 0.05  # 9 k1^2 - 20 k2 < 0: the model never folds over (config/camera.py)
    keys = {**LOW_RES, "sensor.profile": "indoor", "camera.k1": k1, "camera.k2": k2}
    infos = graph.probe.listen(TOPICS["camera_info"], ros.CameraInfo)
    images = graph.probe.listen(TOPICS["image"], ros.Image)
    cmds = graph.probe.listen(TOPICS["cmd_vel"], ros.Twist)
    sim = graph.start(
        SimNode, parameter_overrides={**keys, "sim.time_limit_s": 3.0, "lockstep": True}
    )
    combined = graph.start(CombinedNode, parameter_overrides={"node.undistort": True})
    wait_until(lambda: sim.status().done, timeout_s=120.0, what="the end of the episode")
    status = sim.status()
    assert status.frames == 91  # reset frame + 3 s x 30 Hz
    assert not status.collided
    wait_until(lambda: len(images) >= 1 and len(infos) >= 1, timeout_s=5.0, what="frames")
    info = infos.snapshot()[0]
    assert (info.distortion_model, list(info.d)) == ("plumb_bob", [k1, k2, 0.0, 0.0, 0.0])
    # fx = fy = (W / 2) / tan(122 deg / 2); the principal point ((W-1)/2, (H-1)/2).
    f = 0.5 * WIDTH / math.tan(math.radians(122.0) / 2.0)
    expected = [f, 0.0, (WIDTH - 1) / 2, 0.0, f, (HEIGHT - 1) / 2, 0.0, 0.0, 1.0]
    assert list(info.k) == pytest.approx(expected, rel=1e-12)
    assert combined.core.intrinsics.distortion[:2] == (k1, k2)  # it took the lens
    # The first frame is taunav run's reset frame for the seed: sensor effects and lens.
    first = next(
        m for m in images.snapshot() if m.header.stamp.sec == 0 and m.header.stamp.nanosec == 0
    )
    obs, _ = make_from_config("corridor", run_config(keys)).reset(seed=0)
    np.testing.assert_array_equal(np.asarray(first.data, np.uint8).reshape(HEIGHT, WIDTH), obs)
    commands = [(c.linear.x, c.angular.z) for c in cmds.snapshot()]
    assert commands
    assert all(math.isfinite(v) and math.isfinite(w) for v, w in commands)
    assert max(v for v, _ in commands) > 0.0  # it drove under indoor noise


def test_run_time_parameter_change_takes_effect_and_a_bad_one_is_refused(graph: Graph) -> None:
    ros = graph.ros
    controller = graph.start(ControllerNode)
    probe = graph.probe
    cmds = probe.listen(TOPICS["cmd_vel"], ros.Twist)
    publisher = probe.publisher(TOPICS["taus"], ros.TauValues)
    probe.wait_connected()

    [ok] = probe.set_parameters("controller", {"spa.alpha_s": 0.3})
    assert ok.successful
    [bad] = probe.set_parameters("controller", {"spa.alpha_s": -1.0})
    assert not bad.successful
    assert "alpha_s" in bad.reason  # the configuration's own message, e.g. "expected > 0"
    assert probe.get_parameters("controller", ["spa.alpha_s"]) == [0.3]  # old value kept
    assert controller.core.run_config.spa.alpha_s == 0.3
    assert any("refused" in line for line in graph.logs("controller"))

    # Takes effect: the node now answers a stream exactly as a core with alpha = 0.3 does, and
    # not as one with the default 0.4 (the perceive step, where the turn starts, comes at
    # 0.3 s instead of 0.4 s). Left walls nearer than right: turn right in the act phase.
    # The taus are exact in float32, as they cross the wire.
    taus = RoiTaus(far_left=1.0, left=1.25, centre=6.0, right=2.5, far_right=3.0)
    stream = [tau_values(taus, stamp_s=50.0 + 0.05 * k, dt_s=0.05, height=120, width=188)
              for k in range(20)]  # fmt: skip
    for k, data in enumerate(stream):
        publisher.publish(taus_to_msg(ros, data))
        wait_until(lambda n=k: _moving(cmds) >= n + 1, timeout_s=5.0, what=f"answer {k}")
    got = [(c.linear.x, c.angular.z) for c in cmds.snapshot()]
    got = [pair for pair in got if pair != (0.0, 0.0)]  # the safety timer's stops

    def replay(alpha_s: float) -> list[tuple[float, float]]:
        core = apply_parameters(ControllerCore(), {"spa.alpha_s": alpha_s})
        return [(t.linear_x, t.angular_z) for t in map(core.on_taus, stream)]

    assert got == replay(0.3)
    assert got != replay(0.4)
    assert min(yaw for _, yaw in got) < 0.0  # it did turn right


def test_stamped_commands_for_jazzy_robots_and_start_only_options(graph: Graph) -> None:
    ros = graph.ros
    graph.start(ControllerNode, parameter_overrides={"ros.cmd_vel_stamped": True})
    probe = graph.probe
    cmds = probe.listen(TOPICS["cmd_vel"], ros.TwistStamped)
    publisher = probe.publisher(TOPICS["taus"], ros.TauValues)
    probe.wait_connected()
    data = tau_values(RoiTaus(far_left=2.0, left=2.0, centre=8.0, right=2.0, far_right=2.0),
                      stamp_s=5.0, height=120, width=188)  # fmt: skip
    before_s = time.time()
    publisher.publish(taus_to_msg(ros, data))
    wait_until(lambda: any(c.twist.linear.x > 0 for c in cmds.snapshot()), timeout_s=5.0,
               what="a stamped command")  # fmt: skip
    command = next(c for c in cmds.snapshot() if c.twist.linear.x > 0)
    assert command.twist.linear.x == SPEED_MPS  # sense phase: straight at cruise speed
    assert command.header.frame_id == "base_link"
    # Stamped on the node's clock (wall time here), not the 5 s of the TauValues.
    assert abs(stamp_of(command) - before_s) < 5.0

    [refused] = probe.set_parameters("controller", {"ros.cmd_vel_stamped": False})
    assert not refused.successful
    assert "restart" in refused.reason
    [ok] = probe.set_parameters("controller", {"ros.tick_hz": 20.0})
    assert ok.successful


def _moving(cmds: Any) -> int:
    return sum(1 for c in cmds.snapshot() if (c.linear.x, c.angular.z) != (0.0, 0.0))


def test_bad_images_are_logged_and_the_robot_stops_without_perception(graph: Graph) -> None:
    ros = graph.ros
    graph.start(CombinedNode, parameter_overrides={"safety.lost_timeout_s": 0.5})
    probe = graph.probe
    cmds = probe.listen(TOPICS["cmd_vel"], ros.Twist)
    publisher = probe.publisher(TOPICS["image"], ros.Image)
    probe.wait_connected()
    images = image_msgs(ros, 12)

    bad_encoding = image_msgs(ros, 1, stamp_offset_s=90.0)[0]
    bad_encoding.encoding = "yuv422_yuy2"
    bad_step = image_msgs(ros, 1, stamp_offset_s=91.0)[0]
    bad_step.step = WIDTH + 3  # the data holds WIDTH bytes per row
    for msg in (bad_encoding, bad_step):
        publisher.publish(msg)
        wait_until(lambda: len(cmds) >= 1, timeout_s=5.0, what="an answer to a bad image")
    # No valid perception: every command so far is zero speed.
    assert all((c.linear.x, c.angular.z) == (0.0, 0.0) for c in cmds.snapshot())
    wait_until(lambda: any("not supported" in s for s in graph.logs("combined")),
               timeout_s=5.0, what="the log line about the encoding")  # fmt: skip

    # Good frames, one of them repeated (same stamp): ignored with a log line, no crash.
    start = len(cmds)
    publish_lockstep(graph, images[:6], cmds, first=start + 1)
    publisher.publish(images[5])
    wait_until(lambda: any("not after the previous" in s for s in graph.logs("combined")),
               timeout_s=5.0, what="the log line about the repeated stamp")  # fmt: skip
    publish_lockstep(graph, images[6:], cmds, first=len(cmds) + 1)
    assert any(c.linear.x > 0.0 for c in cmds.since(0.0))  # it drove on good frames

    # The frames stop: within safety.lost_timeout_s (0.5 s) plus a 10 Hz tick, zero speed.
    stopped_at = time.monotonic()
    wait_until(lambda: any((c.linear.x, c.angular.z) == (0.0, 0.0) for c in cmds.since(stopped_at)),
               timeout_s=3.0, what="a stop after the frames ended")  # fmt: skip


def _launcher(kind: str) -> tuple[list[str], dict[str, str]]:
    """How to start the combined node: the console entry point's code, or the ament package."""
    if kind == "entry-point":
        # What `taunav-ros2-combined` runs; it finds the taunav_msgs build by itself.
        code = "import sys; from taunav.ros.ros2.nodes import combined_main as m; sys.exit(m())"
        return [sys.executable, "-c", code], {}
    prefix = find_msgs_prefix()
    exe = None if prefix is None else prefix / "lib" / "taunav_ros" / "combined"
    if prefix is None or exe is None or not exe.exists():
        pytest.skip("the taunav_ros package is not built; run scripts/setup_ros2.sh")
    # As `source scripts/ros2_env.sh` (or install/setup.bash) sets it for `ros2 run`.
    version = f"python{sys.version_info.major}.{sys.version_info.minor}"
    site = prefix / "lib" / version / "site-packages"
    env = {
        "PYTHONPATH": os.pathsep.join(filter(None, [str(site), os.environ.get("PYTHONPATH")])),
        "LD_LIBRARY_PATH": os.pathsep.join(
            filter(None, [str(prefix / "lib"), os.environ.get("LD_LIBRARY_PATH")])
        ),
        "AMENT_PREFIX_PATH": os.pathsep.join([str(prefix), sys.prefix]),
    }
    return [str(exe)], env


def _popen_with_sigint(args: list[str], **options: Any) -> subprocess.Popen[bytes]:
    """Popen with SIGINT not ignored in the child, whatever this process was started with.

    The node stops on SIGINT (Ctrl-C, ros2 launch). A shell that starts a job in the
    background (``cmd &`` in a script, as a CI runner may) starts it with SIGINT ignored, which
    the node would inherit and never stop. A handled signal is default again after exec.
    """
    previous = signal.getsignal(signal.SIGINT)
    if previous is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        return subprocess.Popen(args, **options)
    finally:
        signal.signal(signal.SIGINT, previous)


@pytest.mark.parametrize("kind", ["entry-point", "ament"])
def test_combined_node_process_with_remaps_and_debug_image(
    graph: Graph, ros2_env: Any, tmp_path: Path, kind: str
) -> None:
    ros = graph.ros
    command, extra_env = _launcher(kind)
    log_path = tmp_path / "combined.log"
    args = [
        *command, "--ros-args", "-r", "/jackal_velocity_controller/cmd_vel:=/cmd_vel",
        "-p", "ros.publish_debug_image:=true", "-p", "ros.publish_taus:=true",
        "-p", "spa.alpha_s:=0.3",
    ]  # fmt: skip
    with log_path.open("wb") as log:
        process = _popen_with_sigint(
            args, env={**os.environ, **ros2_env, **extra_env}, stdout=log,
            stderr=subprocess.STDOUT,
        )  # fmt: skip
    try:
        probe = graph.probe
        cmds = probe.listen("/cmd_vel", ros.Twist)
        debug = probe.listen(TOPICS["debug_image"], ros.Image, sensor=True)
        taus = probe.listen(TOPICS["taus"], ros.TauValues)
        probe.publisher(TOPICS["image"], ros.Image)
        probe.wait_connected(timeout_s=20.0)
        assert probe.get_parameters("combined", ["spa.alpha_s"]) == [0.3]
        publish_lockstep(graph, image_msgs(ros, 8), taus, first=0)
        wait_until(lambda: len(debug) >= 5, timeout_s=5.0, what="debug images")
        image = debug.snapshot()[-1]
        assert (image.encoding, image.width, image.height) == ("bgr8", WIDTH, HEIGHT)
        assert image.step == 3 * WIDTH
        assert image.header.frame_id == "front_camera"
        assert len(cmds) >= 8  # one per frame on the remapped topic
        for c in cmds.snapshot():
            assert math.isfinite(c.linear.x)
            assert math.isfinite(c.angular.z)
    finally:
        process.send_signal(signal.SIGINT)
        try:
            code = process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            process.kill()
            code = process.wait()
    assert code == 0, log_path.read_text(errors="replace")


def test_entry_points_exit_2_with_one_line_for_bad_arguments(
    ros2: Any, ros2_env: Any, capsys: pytest.CaptureFixture[str]
) -> None:
    assert combined_main(["taunav-ros2-combined", "--alpha", "0.3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "--alpha" in err
    assert "--ros-args" in err

    code = combined_main(["taunav-ros2-combined", "--ros-args", "-p", "spa.alpha_s:=-1.0"])
    assert code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "alpha_s" in err


def _drop_leading_stops(commands: list[tuple[float, float]]) -> list[tuple[float, float]]:
    # Before the first frame with flow every consumer commands a stop (and the safety timer
    # repeats it): the answers to compare start with the first command that moves.
    while commands and commands[0] == (0.0, 0.0):
        commands = commands[1:]
    return commands


@pytest.mark.parametrize("recording", list(RECORDINGS))
@pytest.mark.parametrize("graph_kind", ["combined", "three-node chain"])
def test_same_recorded_frames_give_run_and_replay_s_commands(
    graph: Graph, tmp_path: Path, graph_kind: str, recording: str
) -> None:
    # One recorded bag: taunav run's pipeline and taunav replay answer it offline; the combined
    # node and the chain of three nodes answer it over Fast DDS. Every command is the same,
    # standing still too (a still view is seen, not blind: TauValues.unmeasured).
    bag = RECORDINGS[recording](tmp_path)
    frames = bag_frames(bag)
    expected = after_first_flow(pipeline_commands(frames))
    assert after_first_flow(replay_commands(bag, tmp_path / "replay")) == expected
    ros = graph.ros
    quiet = {"ros.tick_hz": 1.0}  # the safety timer only repeats stops before the first flow
    if graph_kind == "combined":
        graph.start(CombinedNode, parameter_overrides={**quiet, "ros.publish_taus": True})
    else:
        graph.start(FlowNode)
        graph.start(TauNode)
        graph.start(ControllerNode, parameter_overrides=quiet)
    probe = graph.probe
    taus = probe.listen(TOPICS["taus"], ros.TauValues)
    cmds = probe.listen(TOPICS["cmd_vel"], ros.Twist)
    probe.publisher(TOPICS["image"], ros.Image)
    probe.wait_connected()
    images = [
        image_to_msg(ros, array_to_image(frame, stamp_s=stamp_s, frame_id="front_camera"))
        for stamp_s, frame in frames
    ]
    publish_lockstep(graph, images[:1], taus, first=0)
    time.sleep(0.2)  # frame 0 has no answer on /tau_values: give it time to be tracked
    publish_lockstep(graph, images[1:], taus, first=1)
    wait_until(lambda: len(_drop_leading_stops(_twists(cmds))) >= len(expected),
               timeout_s=10.0, what="a command per frame")  # fmt: skip
    assert _drop_leading_stops(_twists(cmds)) == expected


def _twists(inbox: Any) -> list[tuple[float, float]]:
    return [(float(c.linear.x), float(c.angular.z)) for c in inbox.snapshot()]
