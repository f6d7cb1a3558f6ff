"""The same recorded frames through every consumer of the pipeline (no ROS needed here).

A short episode of the simulated corridor is recorded into a ROS 2 bag (stamps become header
stamps, nanoseconds, as from a robot): the robot driving (:func:`record_bag`), or standing
still in front of the corridor's texture with a noisy camera (:func:`record_still_bag`).
:func:`pipeline_commands` runs ``taunav run``'s pipeline on the bag's frames,
:func:`replay_commands` runs ``taunav replay``; the live tests of ROS 1 and ROS 2 publish the
same frames to the combined node and to the three-node chain, and all of them must give the
same commands, frame by frame.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

import taunav.sim
from taunav.config.sensor import SensorConfig
from taunav.experiments.episode import RunConfig, run_config
from taunav.experiments.replay import replay_bag
from taunav.io.bags import BagSample, iter_bag_images, write_ros2_bag
from taunav.pipeline import Pipeline
from taunav.sim import CameraConfig

if TYPE_CHECKING:
    from collections.abc import Callable
    from pathlib import Path

    import numpy.typing as npt

WIDTH, HEIGHT, RATE_HZ = 188, 120, 30.0
LOW_RES = {"camera.width_px": WIDTH, "camera.height_px": HEIGHT, "camera.rate_hz": RATE_HZ}
FRAMES = 75  # 2.5 s at 30 Hz: sense, perceive and act more than three times
CMD_TOPIC = "/jackal_velocity_controller/cmd_vel"
#: Pixel noise of the still recording, gray levels: enough that no two frames are equal (a
#: noiseless camera at rest repeats its frame, which is no measurement: FlowStage).
STILL_NOISE_STD_GRAY = 3.0

Frames = list[tuple[float, "npt.NDArray[np.uint8]"]]
Commands = list[tuple[float, float]]


def config() -> RunConfig:
    """The configuration every consumer runs with (low resolution, 30 Hz)."""
    return run_config(LOW_RES)


def record_bag(folder: Path) -> Path:
    """A bag of FRAMES corridor frames, the robot drifting towards the right wall.

    The robot drives at 0.5 m/s with a slight right turn (-0.15 rad/s), so the controller
    sees an imbalance and answers with turns, not only with straight lines.
    """
    camera = CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=RATE_HZ)
    env = taunav.sim.make("corridor", camera=camera)
    obs, info = env.reset(seed=1)
    samples = []
    for _ in range(FRAMES):
        samples.append(BagSample(stamp_s=100.0 + float(info["stamp_s"]), image=obs))
        obs, _, _, info = env.step((0.5, -0.15))
    path = folder / "recorded.mcap"
    write_ros2_bag(path, samples)
    return path


def record_still_bag(folder: Path) -> Path:
    """A bag of FRAMES corridor frames of the robot standing still, the camera noisy.

    A real camera's frames differ by their noise even at rest: the tracker follows every
    feature and reports it with zero flow (its motion is within the noise), so every frame is
    seen, with no tau. The controller, driving into that lost scene, stops after
    ``safety.lost_timeout_s`` and, the camera seeing, recovers: it creeps after
    ``recovery.wait_s``. A controller that took the still view for a blind camera (no feature
    at all) would hold still instead: the three-node chain did, before TauValues carried the
    features without a tau (``unmeasured``).
    """
    camera = CameraConfig(width_px=WIDTH, height_px=HEIGHT, rate_hz=RATE_HZ)
    sensor = SensorConfig(noise_std_gray=STILL_NOISE_STD_GRAY)
    env = taunav.sim.make("corridor", camera=camera, sensor=sensor)
    obs, info = env.reset(seed=1)
    samples = []
    for _ in range(FRAMES):
        samples.append(BagSample(stamp_s=100.0 + float(info["stamp_s"]), image=obs))
        obs, _, _, info = env.step((0.0, 0.0))
    path = folder / "still.mcap"
    write_ros2_bag(path, samples)
    return path


#: The recordings every consumer answers alike, by name (test ids).
RECORDINGS: dict[str, Callable[[Path], Path]] = {
    "driving": record_bag,
    "standing still": record_still_bag,
}


def bag_frames(bag: Path) -> Frames:
    """The bag's frames with their recorded stamps."""
    return [(stamp_s, np.asarray(frame)) for stamp_s, frame in iter_bag_images(bag)]


def pipeline_commands(frames: Frames) -> Commands:
    """What ``taunav run``'s pipeline answers to each frame."""
    pipeline = Pipeline(config().pipeline())
    commands = []
    for stamp_s, frame in frames:
        command = pipeline.step(frame, stamp_s).output.command
        commands.append((command.speed_mps, command.yaw_rate_radps))
    return commands


def replay_commands(bag: Path, out: Path) -> Commands:
    """What ``taunav replay`` publishes on cmd_vel, one per frame (no safety-timer ticks)."""
    from rosbags.highlevel import AnyReader  # noqa: PLC0415

    from taunav.io.bags import typestore_for  # noqa: PLC0415

    # A tick every 1000 s of bag time: none falls inside the 2.5 s recording.
    replay_bag(bag, out_dir=out, config=config(), tick_hz=1e-3, plots=False, debug_hz=0.0)
    commands = []
    with AnyReader([out / "replay.mcap"], default_typestore=typestore_for(ros1=False)) as reader:
        connections = [c for c in reader.connections if c.topic == CMD_TOPIC]
        for connection, _, raw in reader.messages(connections=connections):
            twist = reader.deserialize(raw, connection.msgtype)
            commands.append((float(twist.linear.x), float(twist.angular.z)))
    return commands


def after_first_flow(commands: Commands) -> Commands:
    """The answers from the second frame on (the first has no flow: every consumer stops)."""
    return commands[1:]
