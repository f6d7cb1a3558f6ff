"""taunav's simulator as a ROS robot, without the middleware: the core of both sim nodes.

:class:`SimCore` owns the :class:`~taunav.sim.env.NavEnv`, built from the run configuration's
``camera``, ``robot``, ``sim`` and ``sensor`` sections by
:func:`taunav.sim.env.make_from_config`, the builder ``taunav run`` uses (so ``sensor.profile``,
its overrides and the lens ``camera.k1``/``camera.k2`` act here exactly as they do there), and
makes every decision of the ROS 1 and ROS 2 simulator nodes, on an explicit wall clock
(``now_s``, any monotonic seconds):

- pacing: in lock-step (``SimOptions.lockstep``) the next frame is rendered as soon as a
  cmd_vel answered the last one, or ``lockstep_timeout_s`` after it (counted as a timeout); in
  real time frame k is due ``k / camera.rate_hz / real_time_factor`` after the start, and a
  machine that falls behind by more than a frame slips instead of bursting;
- the command timeout: a step uses the last cmd_vel unless it is older than ``cmd_timeout_s``
  of simulated time (or none came yet); then the robot stops;
- the episode end (goal, collision, time limit): the frame that ends it carries an
  :class:`EpisodeSummary`; then ``on_done`` stops the node or starts the next episode with
  seed + 1, its clock one second after the last frame (simulated time never goes back, and
  the perception cores see the jump as a restart);
- what to publish per frame (:class:`SimFrame`): /clock, the image
  (:class:`~taunav.ros.convert.ImageData`, mono8), its camera info (the simulated camera's
  calibration: K, and plumb_bob ``d`` = (k1, k2, 0, 0, 0) from ``camera.k1``, ``camera.k2``, so
  robot-side nodes undistort as they would a real camera's), the robot's gyro
  (:class:`ImuData`: the simulator's reading of the mean yaw rate over the frame period, with
  ``sensor.gyro_bias_radps`` and ``sensor.gyro_noise_radps``, the same numbers per seed as
  ``taunav run``'s) and the ground-truth odometry, all at the frame's simulated stamp.

:class:`SimLoop` runs a core on the real clock with a condition variable (the adapters give it
their publish function and their "peers connected" and "still running" checks), so the ROS 1
node, which runs it in its main thread, and the ROS 2 node, which runs it beside its executor,
pace frames the same way.

Topics (:data:`SIM_TOPICS`, besides the image, camera_info and cmd_vel topics of
:data:`taunav.ros.core.TOPICS`): ``/clock``, ``/odom`` (nav_msgs/Odometry) and
``/imu/data`` (sensor_msgs/Imu, the gyro's yaw rate only) and ``/taunav/sim/episode``
(std_msgs/String, JSON of each finished episode, latched). ROS 1 uses them relative to the
node's namespace (``odom``, ``imu/data``), except ``/clock``.
"""

from __future__ import annotations

import json
import logging
import math
import threading
import time
from dataclasses import asdict, dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, ClassVar, Final

from taunav.config import RunConfig
from taunav.perception.intrinsics import CameraIntrinsics
from taunav.ros.convert import ImageData, TwistData, array_to_image
from taunav.ros.core import TOPICS
from taunav.ros.options import SimOnDone, SimOptions
from taunav.sim.camera import camera_intrinsics
from taunav.sim.env import make_from_config
from taunav.types import Command, Pose2D

if TYPE_CHECKING:
    from collections.abc import Callable

    from taunav.sim.camera import CameraConfig
    from taunav.sim.env import NavEnv

__all__ = [
    "SIM_TOPICS",
    "CameraInfoData",
    "EpisodeSummary",
    "ImuData",
    "OdometryData",
    "SimCore",
    "SimFrame",
    "SimLoop",
    "SimStatus",
]

#: Topics of the simulator node: the camera's and cmd_vel of TOPICS, and its own.
SIM_TOPICS: Final = MappingProxyType(
    {
        "image": TOPICS["image"],
        "camera_info": TOPICS["camera_info"],
        "cmd_vel": TOPICS["cmd_vel"],
        "clock": "/clock",
        "odom": TOPICS["odom"],
        "imu": TOPICS["imu"],
        "episode": "/taunav/sim/episode",
    }
)

#: Simulated seconds between the last frame of an episode and the first of the next.
RESET_GAP_S: Final = 1.0


def _default_log(text: str) -> None:
    logging.getLogger("taunav.ros.sim").info("%s", text)


@dataclass(frozen=True)
class CameraInfoData:
    """A sensor_msgs/CameraInfo of the simulated camera (plumb_bob model).

    Attributes:
        stamp_s: Header stamp, simulated seconds.
        frame_id: Header frame.
        intrinsics: Size, focal lengths, principal point (pixels) and the lens's distortion
            (k1, k2, 0, 0) of the run configuration's camera.
    """

    #: The distortion model of :attr:`d` (OpenCV's radial-tangential, as ROS names it).
    distortion_model: ClassVar[str] = "plumb_bob"

    stamp_s: float
    frame_id: str
    intrinsics: CameraIntrinsics

    @property
    def k(self) -> tuple[float, ...]:
        """The 3x3 intrinsic matrix, row-major."""
        return tuple(float(v) for v in self.intrinsics.camera_matrix().ravel())

    @property
    def d(self) -> tuple[float, ...]:
        """The plumb_bob coefficients (k1, k2, p1, p2, k3): the camera's k1, k2, then zeros."""
        given = tuple(float(v) for v in self.intrinsics.distortion)
        return (*given, 0.0, 0.0, 0.0, 0.0, 0.0)[:5]

    @property
    def p(self) -> tuple[float, ...]:
        """The 3x4 projection matrix, row-major (monocular: no translation)."""
        k = self.k
        return (*k[0:3], 0.0, *k[3:6], 0.0, *k[6:9], 0.0)


@dataclass(frozen=True)
class OdometryData:
    """A nav_msgs/Odometry of the ground truth: floor-plan pose (z = 0) and body velocity.

    Attributes:
        stamp_s: Header stamp, simulated seconds.
        pose: Robot pose on the floor plan (x, y metres, heading radians counter-clockwise).
        speed_mps: Forward speed (twist linear.x).
        yaw_rate_radps: Turning rate (twist angular.z), positive to the left.
        frame_id: Header frame (the world fixed frame).
        child_frame_id: The robot's frame.
    """

    stamp_s: float
    pose: Pose2D
    speed_mps: float
    yaw_rate_radps: float
    frame_id: str = "odom"
    child_frame_id: str = "base_link"


@dataclass(frozen=True)
class ImuData:
    """A sensor_msgs/Imu of the robot's gyro: the yaw rate only (no orientation, no accelerations).

    Attributes:
        stamp_s: Header stamp, simulated seconds (the frame's: the reading is the mean yaw rate
            over the frame period that ends there).
        yaw_rate_radps: The gyro's reading (angular_velocity.z), rad/s, positive to the left:
            the true mean rate plus ``sensor.gyro_bias_radps`` and Gaussian noise of
            ``sensor.gyro_noise_radps``.
        noise_radps: ``sensor.gyro_noise_radps`` (its square is the z variance of
            angular_velocity_covariance).
        frame_id: Header frame (the robot's, z up).
    """

    stamp_s: float
    yaw_rate_radps: float
    noise_radps: float
    frame_id: str = "base_link"


@dataclass(frozen=True)
class EpisodeSummary:
    """How an episode ended (published as JSON on ``/taunav/sim/episode``).

    Attributes:
        world: World name.
        seed: The episode's seed.
        collided: The robot touched a surface.
        goal_reached: The robot's centre entered the goal disc.
        truncated: Neither: the time limit ended it.
        time_s: Simulated time of the episode's last frame, from the episode's start.
        frames: Frames of the episode (its reset frame included).
        x_m: Final x, metres.
        y_m: Final y, metres.
        theta_rad: Final heading.
        min_clearance_m: Smallest footprint clearance over the episode.
    """

    world: str
    seed: int
    collided: bool
    goal_reached: bool
    truncated: bool
    time_s: float
    frames: int
    x_m: float
    y_m: float
    theta_rad: float
    min_clearance_m: float

    def to_json(self) -> str:
        """The summary as one line of JSON (the std_msgs/String the nodes publish)."""
        return json.dumps(asdict(self))


@dataclass(frozen=True)
class SimFrame:
    """What the node publishes for one frame, in this order, all at ``stamp_s``.

    Attributes:
        stamp_s: Simulated time of the frame (continues across episodes).
        clock_s: The /clock value to publish first, or None (``publish_clock`` false).
        camera_info: The camera's CameraInfo.
        image: The frame (mono8).
        odometry: The ground-truth odometry.
        imu: The gyro's reading over the frame period (published before the image, so that
            a derotating node has it when the frame comes).
        episode: Set on the frame that ended an episode.
    """

    stamp_s: float
    clock_s: float | None
    camera_info: CameraInfoData
    image: ImageData
    odometry: OdometryData
    imu: ImuData
    episode: EpisodeSummary | None = None


@dataclass(frozen=True)
class SimStatus:
    """Where the simulation is.

    Attributes:
        frames: Frames published so far, over all episodes (reset frames included).
        episodes: Episodes ended so far.
        seed: Seed of the current episode.
        stamp_s: Simulated time of the last frame published (0 before the first).
        x_m: Robot x, floor plan, metres.
        y_m: Robot y.
        theta_rad: Heading, counter-clockwise from +x.
        travelled_m: Straight-line distance from the episode's start pose.
        min_clearance_m: Smallest footprint clearance of the episode so far.
        collided: The robot touched a surface.
        goal_reached: The robot's centre entered the goal disc.
        done: The current episode has ended.
        finished: Nothing more will be published (``on_done: stop`` after the end).
        timeouts: Lock-step frames rendered without an answer.
        commands: cmd_vel messages received.
        stopped_by_timeout: Steps made at zero speed because the last cmd_vel was older than
            ``cmd_timeout_s`` (or none had come).
    """

    frames: int
    episodes: int
    seed: int
    stamp_s: float
    x_m: float
    y_m: float
    theta_rad: float
    travelled_m: float
    min_clearance_m: float
    collided: bool
    goal_reached: bool
    done: bool
    finished: bool
    timeouts: int
    commands: int
    stopped_by_timeout: int


class SimCore:
    """The simulator node's decisions, middleware-neutral (module docstring).

    Not thread-safe: call it from one thread at a time (:class:`SimLoop` holds a lock).

    Args:
        options: The node's options; default :class:`~taunav.ros.options.SimOptions()`.
        run_config: Its ``camera``, ``robot``, ``sim`` and ``sensor`` sections build the
            environment (:func:`~taunav.sim.env.make_from_config`); default :class:`RunConfig()`.

    Raises:
        ConfigError: If an option is out of range.
        WorldError: If the world cannot be loaded or its start pose collides (the first
            episode is reset here, so a bad world fails at start).
    """

    def __init__(
        self, *, options: SimOptions | None = None, run_config: RunConfig | None = None
    ) -> None:
        self._options = SimOptions() if options is None else options
        self._run = RunConfig() if run_config is None else run_config
        # The one builder of `taunav run`: sensor effects, shading and lens as a run has them.
        self._env: NavEnv = make_from_config(self._options.world, self._run)
        self._frame_period_s = 1.0 / self._run.camera.rate_hz
        self._intrinsics: CameraIntrinsics = camera_intrinsics(self._env.camera)
        self._seed = self._options.seed
        self._obs, self._info = self._env.reset(seed=self._seed)
        self._start = self._info["pose"]
        self._offset_s = 0.0  # simulated time of the current episode's reset frame
        self._pending = True  # the reset frame waits to be published
        self._episode_frames = 0
        self._frames = 0
        self._episodes = 0
        self._finished = False
        self._stamp_s: float | None = None  # of the last frame published
        self._sent_s = -math.inf  # wall time it went out
        self._next_due_s: float | None = None  # real time: wall time the next frame is due
        self._command = Command.stop()
        self._command_stamp_s = -math.inf  # simulated time its cmd_vel came
        self._commands = 0
        self._answered = 0  # commands when the last frame went out
        self._timeouts = 0
        self._stopped = 0

    @property
    def options(self) -> SimOptions:
        """The node's options."""
        return self._options

    @property
    def run_config(self) -> RunConfig:
        """The run configuration the environment was built from."""
        return self._run

    @property
    def env(self) -> NavEnv:
        """The simulated environment."""
        return self._env

    @property
    def camera(self) -> CameraConfig:
        """The simulated camera."""
        return self._env.camera

    @property
    def finished(self) -> bool:
        """Nothing more will be published (the episode ended and ``on_done`` is stop)."""
        return self._finished

    def ready(self, *, image_subscribers: int, cmd_vel_publishers: int) -> bool:
        """Whether to start: someone sees the frames and, in lock-step, someone can answer."""
        if image_subscribers <= 0:
            return False
        return not self._options.lockstep or cmd_vel_publishers > 0

    def on_cmd_vel(self, twist: TwistData) -> None:
        """A velocity command: it drives the next steps (and, in lock-step, releases a frame).

        Raises:
            InputError: If a field is not finite (the command is ignored).
        """
        self._command = Command(twist.linear_x, twist.angular_z)
        self._command_stamp_s = self._offset_s if self._stamp_s is None else self._stamp_s
        self._commands += 1

    def next_poll_s(self) -> float | None:
        """Wall time from which :meth:`poll` has a frame without a new cmd_vel; None: never.

        In lock-step, a cmd_vel that answers the last frame makes the next one due at once.
        """
        if self._finished:
            return None
        if self._pending or self._env.done:
            return -math.inf
        if self._options.lockstep:
            return self._sent_s + self._options.lockstep_timeout_s
        return self._next_due_s

    def poll(self, now_s: float) -> SimFrame | None:
        """The next frame if it is due at wall time ``now_s`` (and the step it takes), or None.

        Args:
            now_s: Wall-clock seconds (monotonic; the same clock on every call).
        """
        if self._finished:
            return None
        if self._pending:
            self._pending = False
        elif self._env.done:
            if self._options.on_done is SimOnDone.STOP:
                self._finished = True
                return None
            self._next_episode()
        elif self._due(now_s):
            self._obs, _, _, self._info = self._env.step(self._command_in_force())
        else:
            return None
        return self._emit(now_s)

    def status(self) -> SimStatus:
        """The simulation so far."""
        info, start = self._info, self._start
        return SimStatus(
            frames=self._frames,
            episodes=self._episodes,
            seed=self._seed,
            stamp_s=0.0 if self._stamp_s is None else self._stamp_s,
            x_m=float(info["x_m"]),
            y_m=float(info["y_m"]),
            theta_rad=float(info["theta_rad"]),
            travelled_m=math.hypot(info["x_m"] - start.x_m, info["y_m"] - start.y_m),
            min_clearance_m=float(info["episode_min_clearance_m"]),
            collided=bool(info["collided"]),
            goal_reached=bool(info["goal_reached"]),
            done=self._env.done,
            finished=self._finished,
            timeouts=self._timeouts,
            commands=self._commands,
            stopped_by_timeout=self._stopped,
        )

    def _due(self, now_s: float) -> bool:
        """Whether the next step is due (lock-step: answered, or timed out; else on time)."""
        if not self._options.lockstep:
            return self._next_due_s is None or now_s >= self._next_due_s
        if self._commands > self._answered:
            return True
        if now_s - self._sent_s < self._options.lockstep_timeout_s:
            return False
        self._timeouts += 1
        return True

    def _command_in_force(self) -> Command:
        stamp_s = self._offset_s if self._stamp_s is None else self._stamp_s
        if stamp_s - self._command_stamp_s > self._options.cmd_timeout_s:
            self._stopped += 1
            return Command.stop()
        return self._command

    def _next_episode(self) -> None:
        last_s = self._offset_s + float(self._info["stamp_s"])
        self._seed += 1
        self._obs, self._info = self._env.reset(seed=self._seed)
        self._start = self._info["pose"]
        self._offset_s = last_s + RESET_GAP_S
        self._episode_frames = 0

    def _emit(self, now_s: float) -> SimFrame:
        info = self._info
        stamp_s = self._offset_s + float(info["stamp_s"])
        options = self._options
        frame_id = options.frame_id
        self._episode_frames += 1
        self._frames += 1
        self._stamp_s = stamp_s
        self._sent_s = now_s
        self._answered = self._commands
        # Real time: catch up at most one frame of lateness, slip beyond that.
        step_s = self._frame_period_s / options.real_time_factor
        due_s = now_s if self._next_due_s is None else self._next_due_s
        self._next_due_s = max(due_s, now_s - step_s) + step_s
        episode = None
        if self._env.done:
            self._episodes += 1
            episode = self._summary()
        camera_info = CameraInfoData(
            stamp_s=stamp_s, frame_id=frame_id, intrinsics=self._intrinsics
        )
        odometry = OdometryData(
            stamp_s=stamp_s, pose=info["pose"], speed_mps=float(info["speed_mps"]),
            yaw_rate_radps=float(info["yaw_rate_radps"]),
        )  # fmt: skip
        imu = ImuData(
            stamp_s=stamp_s, yaw_rate_radps=float(info["gyro_yaw_rate_radps"]),
            noise_radps=float(self._run.sensor.gyro_noise_radps),
        )  # fmt: skip
        return SimFrame(
            stamp_s=stamp_s,
            clock_s=stamp_s if options.publish_clock else None,
            camera_info=camera_info,
            image=array_to_image(self._obs, stamp_s=stamp_s, frame_id=frame_id),
            odometry=odometry,
            imu=imu,
            episode=episode,
        )

    def _summary(self) -> EpisodeSummary:
        info = self._info
        collided, goal = bool(info["collided"]), bool(info["goal_reached"])
        return EpisodeSummary(
            world=self._env.world.name, seed=self._seed, collided=collided, goal_reached=goal,
            truncated=not (collided or goal), time_s=float(info["stamp_s"]),
            frames=self._episode_frames, x_m=float(info["x_m"]), y_m=float(info["y_m"]),
            theta_rad=float(info["theta_rad"]),
            min_clearance_m=float(info["episode_min_clearance_m"]),
        )  # fmt: skip


#: Longest sleep of the loop between checks of ``ok`` and ``ready``, wall seconds.
_IDLE_S: Final = 0.05


class SimLoop:
    """Runs a :class:`SimCore` on the wall clock, publishing each frame when it is due.

    The adapter calls :meth:`on_cmd_vel` from its subscription (any thread) and :meth:`run`
    from the thread that publishes (ROS 1: the main thread; ROS 2: a thread beside the
    executor). Frames are published outside the lock, so commands keep coming meanwhile.

    Args:
        core: The core to run.
        publish: Publishes one frame (clock, camera info, IMU, image, odometry, then the
            episode summary if it has one).
        ready: Whether the peers are there (:meth:`SimCore.ready` on the adapter's counts).
        ok: False once the node shuts down.
        log: Where the loop says what it does (the node's info logger).
        clock: Wall-clock seconds, monotonic.
    """

    def __init__(
        self,
        core: SimCore,
        *,
        publish: Callable[[SimFrame], None],
        ready: Callable[[], bool],
        ok: Callable[[], bool],
        log: Callable[[str], None] = _default_log,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self._core = core
        self._publish = publish
        self._ready = ready
        self._ok = ok
        self._log = log
        self._clock = clock
        self._condition = threading.Condition()
        self._stopping = False

    @property
    def core(self) -> SimCore:
        """The core (read it under :meth:`status`; it is not thread-safe)."""
        return self._core

    def on_cmd_vel(self, twist: TwistData) -> None:
        """A velocity command from any thread.

        Raises:
            InputError: If a field is not finite (the command is ignored).
        """
        with self._condition:
            self._core.on_cmd_vel(twist)
            self._condition.notify_all()

    def status(self) -> SimStatus:
        """The core's status, read under the lock."""
        with self._condition:
            return self._core.status()

    def stop(self) -> None:
        """Make :meth:`run` return soon (from any thread)."""
        with self._condition:
            self._stopping = True
            self._condition.notify_all()

    def _running(self) -> bool:
        return not self._stopping and self._ok()

    def _wait_for_peers(self) -> bool:
        options = self._core.options
        if not self._ready():
            answer = " and a cmd_vel publisher (lockstep)" if options.lockstep else ""
            self._log(f"sim: waiting for a subscriber to the images{answer}")
        while self._running() and not self._ready():
            with self._condition:
                self._condition.wait(timeout=_IDLE_S)
        return self._running()

    def run(self) -> None:
        """Publish frames until the core is finished, :meth:`stop`, or ``ok()`` is False."""
        if not self._wait_for_peers():
            return
        options = self._core.options
        self._log(f"sim: episode in {self._core.env.world.name!r}, seed {options.seed}")
        while self._running():
            with self._condition:
                if self._core.finished:
                    return
                now_s = self._clock()
                frame = self._core.poll(now_s)
                if frame is None:
                    due_s = self._core.next_poll_s()
                    wait_s = _IDLE_S if due_s is None else min(_IDLE_S, due_s - now_s)
                    if wait_s > 0.0:
                        self._condition.wait(timeout=wait_s)
                    continue
            self._publish(frame)
            if frame.episode is not None:
                self._log(f"sim: episode ended: {frame.episode.to_json()}")
                if options.on_done is SimOnDone.RESET:
                    seed = frame.episode.seed + 1
                    self._log(f"sim: episode in {frame.episode.world!r}, seed {seed}")
