"""The simulator node's core, without a middleware: pacing, command timeout, episode ends."""

from __future__ import annotations

import itertools
import math
import threading
from typing import Any

import numpy as np
import pytest

from taunav.config import RunConfig, run_config
from taunav.errors import ConfigError
from taunav.ros.convert import TwistData, image_to_array
from taunav.ros.options import SIM_OPTIONS, SimOnDone, SimOptions, apply_options
from taunav.ros.sim_core import RESET_GAP_S, SIM_TOPICS, SimCore, SimFrame, SimLoop
from taunav.sim.env import make_from_config

WIDTH, HEIGHT, RATE_HZ = 188, 120, 30.0
PERIOD_S = 1.0 / RATE_HZ
GO = TwistData(linear_x=0.5, angular_z=0.0)


def config(keys: dict[str, Any] | None = None) -> RunConfig:
    """The tests' run configuration (a small 30 Hz camera), with dotted ``keys`` set."""
    return run_config({
        "camera.width_px": WIDTH, "camera.height_px": HEIGHT, "camera.rate_hz": RATE_HZ,
        "sim.time_limit_s": 0.0, **(keys or {}),
    })  # fmt: skip


def core(
    *, time_limit_s: float = 0.0, run: dict[str, Any] | None = None, **options: Any
) -> SimCore:
    cfg = config({"sim.time_limit_s": time_limit_s, **(run or {})})
    return SimCore(options=SimOptions(**options), run_config=cfg)


def frame_at(sim: SimCore, now_s: float) -> SimFrame:
    frame = sim.poll(now_s)
    assert frame is not None, f"no frame at {now_s}"
    return frame


def drive(sim: SimCore, *, frames: int, command: TwistData | None = None) -> list[SimFrame]:
    """Poll a real-time core at its due times (a command before each step, if given)."""
    out = []
    now_s = 0.0
    for _ in range(frames):
        if command is not None:
            sim.on_cmd_vel(command)
        due_s = sim.next_poll_s()
        assert due_s is not None
        now_s = max(now_s, due_s)
        out.append(frame_at(sim, now_s))
    return out


def test_the_option_table_is_one_for_both_adapters() -> None:
    # docs/ros.md lists these: names, defaults (ROS form), in this order.
    assert {name: spec.default for name, spec in SIM_OPTIONS.items()} == {
        "world": "corridor", "seed": 0, "lockstep": False, "lockstep_timeout_s": 0.5,
        "real_time_factor": 1.0, "cmd_timeout_s": 0.5, "on_done": "stop",
        "publish_clock": True, "frame_id": "front_camera", "cmd_vel_stamped": False,
    }  # fmt: skip
    assert SIM_OPTIONS["on_done"].choices == ("stop", "reset")
    assert all(spec.description for spec in SIM_OPTIONS.values())
    assert set(SIM_TOPICS) == {"image", "camera_info", "cmd_vel", "clock", "odom", "imu", "episode"}


def test_options_refuse_bad_values_naming_the_parameter() -> None:
    with pytest.raises(ConfigError, match="lockstep_timeout_s"):
        SimOptions(lockstep_timeout_s=0.0)
    with pytest.raises(ConfigError, match="seed"):
        SimOptions(seed=-1)
    with pytest.raises(ConfigError, match="cmd_timeout_s"):
        SimOptions(cmd_timeout_s=math.nan)
    assert SimOptions(cmd_timeout_s=math.inf).cmd_timeout_s == math.inf
    changed = apply_options(SimOptions(), {"on_done": "reset", "lockstep": "true"})
    assert changed.on_done is SimOnDone.RESET
    assert changed.lockstep is True
    with pytest.raises(ConfigError, match=r"parameter ~real_time_factor = -2 refused"):
        apply_options(SimOptions(), {"real_time_factor": -2}, spell=lambda n: f"~{n}")
    with pytest.raises(ConfigError, match="unknown"):
        apply_options(SimOptions(), {"lock_step": True})


def test_it_starts_when_the_peers_are_there() -> None:
    real_time, lockstep = core(), core(lockstep=True)
    assert not real_time.ready(image_subscribers=0, cmd_vel_publishers=1)
    assert real_time.ready(image_subscribers=1, cmd_vel_publishers=0)
    assert not lockstep.ready(image_subscribers=1, cmd_vel_publishers=0)  # nobody to answer
    assert lockstep.ready(image_subscribers=1, cmd_vel_publishers=1)


def test_a_frame_carries_the_image_its_camera_info_the_clock_and_the_odometry() -> None:
    sim = core(frame_id="cam")
    first = frame_at(sim, 0.0)
    assert first.stamp_s == first.clock_s == 0.0
    assert first.episode is None
    image = image_to_array(first.image)
    assert image.shape == (HEIGHT, WIDTH)
    assert (first.image.encoding, first.image.frame_id) == ("mono8", "cam")
    np.testing.assert_array_equal(image, sim.env.render())
    info, pinhole = first.camera_info, first.camera_info.intrinsics
    assert (pinhole.width, pinhole.height, info.frame_id) == (WIDTH, HEIGHT, "cam")
    assert (pinhole.cx, pinhole.cy) == ((WIDTH - 1) / 2, (HEIGHT - 1) / 2)  # the pinhole
    assert info.k == (pinhole.fx, 0.0, pinhole.cx, 0.0, pinhole.fy, pinhole.cy, 0.0, 0.0, 1.0)
    assert info.p == (*info.k[:3], 0.0, *info.k[3:6], 0.0, 0.0, 0.0, 1.0, 0.0)
    assert not pinhole.has_distortion
    status = sim.status()
    assert (status.frames, status.stamp_s) == (1, 0.0)
    assert first.odometry.pose.x_m == status.x_m
    assert first.odometry.pose.y_m == status.y_m
    assert (first.odometry.frame_id, first.odometry.child_frame_id) == ("odom", "base_link")
    quiet = core(publish_clock=False)
    assert frame_at(quiet, 0.0).clock_s is None


def test_lockstep_renders_the_next_frame_on_the_answer_or_after_the_timeout() -> None:
    sim = core(lockstep=True, lockstep_timeout_s=0.5)
    frame_at(sim, 0.0)
    assert sim.poll(0.1) is None  # no answer yet
    assert sim.next_poll_s() == 0.5
    sim.on_cmd_vel(GO)
    answered = frame_at(sim, 0.1)  # at once: the answer came
    assert answered.stamp_s == pytest.approx(PERIOD_S)
    assert sim.poll(0.2) is None
    late = frame_at(sim, 0.6)  # nobody answered for 0.5 s of wall time
    assert late.stamp_s == pytest.approx(2 * PERIOD_S)
    status = sim.status()
    assert (status.frames, status.timeouts, status.commands) == (3, 1, 1)


def test_real_time_paces_frames_and_slips_rather_than_bursting() -> None:
    sim = core(real_time_factor=2.0)
    step_s = PERIOD_S / 2.0
    frame_at(sim, 0.0)
    assert sim.poll(0.5 * step_s) is None
    assert sim.next_poll_s() == pytest.approx(step_s)
    frame_at(sim, step_s)
    frame_at(sim, 2.2 * step_s)  # a little late: the schedule keeps its phase
    assert sim.next_poll_s() == pytest.approx(3 * step_s)
    # A machine that stalled for a second catches up one frame, then slips: no burst.
    frame_at(sim, 1.0)
    frame_at(sim, 1.0)
    assert sim.poll(1.0) is None
    assert sim.next_poll_s() == pytest.approx(1.0 + step_s)
    assert sim.status().timeouts == 0


def test_the_robot_stops_when_cmd_vel_goes_quiet() -> None:
    sim = core(cmd_timeout_s=0.5)
    frames = drive(sim, frames=3)  # nothing commanded yet: the robot stands
    assert all(f.odometry.speed_mps == 0.0 for f in frames)
    assert sim.status().stopped_by_timeout == 2
    frames = drive(sim, frames=5, command=GO)
    assert frames[-1].odometry.speed_mps == pytest.approx(0.5)
    # No more commands: after 0.5 s of simulated time (15 frames) it stops, and stays stopped.
    quiet = drive(sim, frames=30)
    speeds = [f.odometry.speed_mps for f in quiet]
    assert speeds[13] == pytest.approx(0.5)
    assert speeds[-1] == 0.0
    assert sim.status().stopped_by_timeout > 2
    held = core(cmd_timeout_s=math.inf)
    drive(held, frames=2, command=GO)
    assert drive(held, frames=40)[-1].odometry.speed_mps == pytest.approx(0.5)


def test_on_done_stop_publishes_nothing_more() -> None:
    sim = core(time_limit_s=0.2)  # 6 steps at 30 Hz
    frames = drive(sim, frames=7)
    summary = frames[-1].episode
    assert summary is not None
    assert [f.episode for f in frames[:-1]] == [None] * 6
    assert (summary.frames, summary.seed, summary.truncated) == (7, 0, True)
    assert summary.time_s == pytest.approx(0.2)
    assert '"truncated": true' in summary.to_json()
    assert sim.status().done
    assert sim.poll(100.0) is None
    assert sim.finished
    assert sim.next_poll_s() is None
    assert sim.status().frames == 7


def test_on_done_reset_starts_seed_plus_one_with_the_clock_running_on() -> None:
    sim = core(time_limit_s=0.2, on_done=SimOnDone.RESET, seed=4)
    first = drive(sim, frames=7)
    ended = first[-1]
    assert ended.episode is not None
    assert ended.episode.seed == 4
    restart = drive(sim, frames=1)[0]
    assert restart.stamp_s == pytest.approx(ended.stamp_s + RESET_GAP_S)
    status = sim.status()
    assert (status.seed, status.episodes, status.done, status.finished) == (5, 1, False, False)
    assert status.travelled_m == 0.0
    # The new episode is the one a fresh core with seed 5 starts.
    fresh = frame_at(core(time_limit_s=0.2, seed=5), 0.0)
    assert restart.odometry.pose == fresh.odometry.pose
    np.testing.assert_array_equal(image_to_array(restart.image), image_to_array(fresh.image))
    second = drive(sim, frames=6)
    assert second[-1].episode is not None
    assert second[-1].episode.seed == 5
    stamps = [f.stamp_s for f in (*first, restart, *second)]
    assert all(b > a for a, b in itertools.pairwise(stamps))


def test_the_same_seed_and_commands_give_the_same_frames() -> None:
    def run(seed: int) -> list[SimFrame]:
        sim = core(seed=seed)
        return drive(sim, frames=8, command=TwistData(linear_x=0.4, angular_z=0.3))

    a, b, other = run(3), run(3), run(4)
    for x, y in zip(a, b, strict=True):
        assert x.odometry == y.odometry
        assert x.image == y.image
    assert a[0].odometry.pose != other[0].odometry.pose  # start noise


def test_the_sensor_section_acts_as_in_taunav_run() -> None:
    # sensor.profile=indoor: noise, gain jitter, blur, shading, vignetting, drops (docs/sensor.md).
    def images(seed: int, profile: str) -> list[np.ndarray]:
        sim = core(seed=seed, run={"sensor.profile": profile})
        frames = drive(sim, frames=4, command=TwistData(linear_x=0.4, angular_z=0.0))
        return [image_to_array(f.image) for f in frames]

    ideal, indoor, again = images(3, "ideal"), images(3, "indoor"), images(3, "indoor")
    for clean, real, repeat in zip(ideal, indoor, again, strict=True):
        assert not np.array_equal(clean, real)  # every frame: the noise alone sees to that
        np.testing.assert_array_equal(real, repeat)  # same seed, same frames, bit for bit
    # The builder is taunav run's: its reset frame for the same seed is the node's first frame.
    env = make_from_config("corridor", config({"sensor.profile": "indoor"}))
    obs, _ = env.reset(seed=3)
    np.testing.assert_array_equal(indoor[0], obs)
    # An override of one number reaches the sensor too (noise off: a different frame).
    quiet = core(seed=3, run={"sensor.profile": "indoor", "sensor.noise_std_gray": 0.0})
    assert not np.array_equal(image_to_array(frame_at(quiet, 0.0).image), indoor[0])


def test_camera_info_carries_the_lens_of_the_camera_model() -> None:
    # k2 = 0.05 keeps 9 k1^2 - 20 k2 < 0: the model never folds over (config/camera.py).
    k1, k2 = -0.2, 0.05
    sim = core(run={"camera.k1": k1, "camera.k2": k2})
    first = frame_at(sim, 0.0)
    info = first.camera_info
    assert info.distortion_model == "plumb_bob"
    assert info.d == (k1, k2, 0.0, 0.0, 0.0)  # plumb_bob: k1, k2, p1, p2, k3
    # fx = fy = (W / 2) / tan(hfov / 2), hfov 122 deg; principal point ((W-1)/2, (H-1)/2).
    f = 0.5 * WIDTH / math.tan(math.radians(122.0) / 2.0)
    expected = (f, 0.0, (WIDTH - 1) / 2, 0.0, f, (HEIGHT - 1) / 2, 0.0, 0.0, 1.0)
    assert info.k == pytest.approx(expected, rel=1e-12)
    assert frame_at(core(), 0.0).camera_info.d == (0.0,) * 5  # an ideal lens
    # The frames go through the lens: not the pinhole render of the same pose.
    straight = image_to_array(frame_at(core(), 0.0).image)
    assert not np.array_equal(image_to_array(first.image), straight)


def test_the_loop_publishes_in_lockstep_until_the_episode_ends() -> None:
    sim = core(lockstep=True, time_limit_s=0.5)
    published: list[SimFrame] = []
    logs: list[str] = []
    loop: SimLoop

    def publish(frame: SimFrame) -> None:
        published.append(frame)
        # Answer from another thread, as a subscription would.
        threading.Thread(target=loop.on_cmd_vel, args=(GO,)).start()

    loop = SimLoop(sim, publish=publish, ready=lambda: True, ok=lambda: True, log=logs.append)
    runner = threading.Thread(target=loop.run)
    runner.start()
    runner.join(timeout=30.0)
    assert not runner.is_alive()
    assert len(published) == 16  # the reset frame + 0.5 s at 30 Hz
    status = loop.status()
    assert (status.timeouts, status.finished) == (0, True)
    assert published[-1].episode is not None
    assert any(line.startswith("sim: episode ended: {") for line in logs)


def test_the_loop_waits_for_its_peers_and_stops_when_asked() -> None:
    sim = core()
    logs: list[str] = []
    peers = threading.Event()
    loop = SimLoop(sim, publish=lambda _: peers.clear(), ready=peers.is_set, ok=lambda: True,
                   log=logs.append)  # fmt: skip
    runner = threading.Thread(target=loop.run)
    runner.start()
    runner.join(timeout=0.2)
    assert runner.is_alive()
    assert loop.status().frames == 0
    assert logs == ["sim: waiting for a subscriber to the images"]
    loop.stop()
    runner.join(timeout=5.0)
    assert not runner.is_alive()
    assert loop.status().frames == 0


def test_the_imu_is_the_gyro_of_taunav_run_per_seed() -> None:
    # A turn at 0.6 rad/s: each frame's Imu is the simulator's gyro reading of that frame (the
    # mean yaw rate over the period, plus sensor.gyro_bias_radps and noise), the numbers
    # make_from_config's environment gives for the same seed and commands.
    turn = TwistData(linear_x=0.2, angular_z=0.6)
    keys = {"sensor.gyro_noise_radps": 0.01, "sensor.gyro_bias_radps": 0.02}
    frames = drive(core(seed=3, run=keys), frames=12, command=turn)
    env = make_from_config("corridor", config(keys))
    _, info = env.reset(seed=3)
    expected = [info["gyro_yaw_rate_radps"]]
    for _ in range(11):
        _, _, _, info = env.step((0.2, 0.6))
        expected.append(info["gyro_yaw_rate_radps"])
    assert [f.imu.yaw_rate_radps for f in frames] == expected
    assert [f.imu.stamp_s for f in frames] == [f.stamp_s for f in frames]
    assert {f.imu.noise_radps for f in frames} == {0.01}
    assert frames[0].imu.frame_id == "base_link"
    # Turning: the readings are near 0.6 rad/s once the robot has reached the rate.
    assert abs(np.mean(expected[6:]) - 0.62) < 0.05
    again = drive(core(seed=3, run=keys), frames=12, command=turn)
    assert [f.imu for f in again] == [f.imu for f in frames]  # same seed, same readings
    other = drive(core(seed=4, run=keys), frames=12, command=turn)
    assert [f.imu.yaw_rate_radps for f in other] != expected  # the noise is the seed's
    assert SIM_TOPICS["imu"] == "/imu/data"
