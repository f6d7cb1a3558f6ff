"""Soak (issue #14 item 5): resident memory and command gaps over a long run, simulated or live.

Two modes, each printing one JSON object:

- ``sim`` (default): one closed-loop episode of ``taunav.experiments.run_episode`` (renderer,
  tracker, SPA controller, physics: the default ``RunConfig``, ``--width``/``--height``/
  ``--rate-hz`` and ``--set``) round the bundled ``loop`` world, a closed corridor ring, for
  ``--duration-s`` simulated seconds (default 3600). If the robot collides or the way is
  declared blocked before that, the next episode (seed + 1) runs the remaining time in the same
  process, and each end is counted. Every ``--sample-s`` simulated seconds (default 10) the
  process's resident memory is read (psutil if installed, else ``/proc/self/status``) with the
  number of objects Python's collector tracks; every frame's command is kept. Commands: in the
  simulator each frame gets one, so the interval between consecutive commands (simulated time)
  must be one frame period; NaN or inf in a command is counted. ``run_episode`` keeps a sample
  of every frame in Python lists for its metrics, about 0.45 kB a frame (``--own-record``
  measured 97 MB/h at 60 Hz): that is its output, not a leak, so by default the soak gives it
  a record of the fields its metrics read, preallocated for the whole run and written through
  (resident from the start); what can still grow is everything else. At 188x120, 120 simulated
  seconds took 12 s on the shared 2-core development VM (an hour: about 6 minutes); the
  default 752x480 is several times slower (closed_loop.py's real-time factors).

- ``ros2``: the live combined node (``taunav-ros2-combined``, its console entry point) and the
  simulator node (``taunav-ros2-sim``: real time, the loop world, ``on_done:=reset``), each in
  its own process, on Fast DDS over loopback in a domain of their own, in closed loop at
  ``--rate-hz`` (default 60) for ``--duration-s`` wall-clock seconds (default 1800) from the
  first cmd_vel. This process listens to cmd_vel (the gap is the interval between consecutive
  Twists as they arrive: the node answers every image, so the plan is one frame period), to
  the simulator's odometry (its arrival intervals show the frames' pacing; laps, distance)
  and episode summaries (collisions), and reads both nodes' resident memory every
  ``--sample-s`` wall-clock seconds. ``--set`` goes to the combined node as ROS parameters;
  the resolution and rate go to the simulator. A 60 s run takes 75 s. Needs ROS 2
  (``bash scripts/setup_ros2.sh``, ``source scripts/ros2_env.sh``); without it the object says
  ``skipped``.

Memory growth is counted from the first sample after ``--warmup-s`` (default 60 s, at most half
the run): the first seconds allocate buffers and fill caches. Limits under ``targets`` and
``pass``: growth < 10 %, no command interval longer than the plan plus two frame periods, no
NaN or inf.

    .venv/bin/python benchmarks/soak.py                                  # sim, one hour
    .venv/bin/python benchmarks/soak.py sim --duration-s 120 --width 188 --height 120
    source scripts/ros2_env.sh && .venv/bin/python benchmarks/soak.py ros2   # 30 minutes
    .venv/bin/python benchmarks/soak.py ros2 --duration-s 60 --width 188 --height 120
"""

# ruff: noqa: E402 (the thread pools are pinned before numpy is imported)
from __future__ import annotations

from lib.machine import pin_threads_env

pin_threads_env()

import argparse
import gc
import itertools
import json
import math
import os
import random
import signal
import subprocess
import sys
import threading
import time
from enum import Enum
from typing import TYPE_CHECKING, Any

import numpy as np

from lib import machine
from lib.soak import (
    GAP_LIMIT_PERIODS,
    MEMORY_GROWTH_LIMIT_PCT,
    LapCounter,
    gap_summary,
    memory_summary,
    nonfinite_count,
    rss_mb,
)
from taunav.config import run_config
from taunav.config.overrides import parse_set_options
from taunav.experiments import episode
from taunav.sim.world import load_world

if TYPE_CHECKING:
    from taunav.viewer.observer import ObservedFrame

WORLD = "loop"
RING_CENTRE_XY_M = (0.0, 0.0)  # loop.yaml: both walls are centred on the origin
MAX_EPISODES = 200  # a world that collides at once must not loop for ever


class Mode(Enum):
    SIM = "sim"
    ROS2 = "ros2"


# -- sim -----------------------------------------------------------------------------------------


class _Record:
    """run_episode's EpisodeRecord with the fields its metrics read, preallocated (docstring)."""

    def __init__(self, capacity: int) -> None:
        # np.full writes every element, so the pages are resident before the first sample.
        self._t = np.full(capacity, np.nan)
        self._xy = np.full((capacity, 2), np.nan)
        self._clearance = np.full(capacity, np.nan)
        self._modes = np.zeros(capacity, dtype=np.uint8)
        self._names: list[str] = []  # mode values in the order first seen (a handful)
        self._n = 0

    def add(self, stamp_s: float, info: Any, step: Any) -> None:
        n = self._n
        if n == self._t.size:
            msg = f"soak: more frames than the {n} preallocated"
            raise RuntimeError(msg)
        pose = info["pose"]
        self._t[n] = stamp_s
        self._xy[n] = (pose.x_m, pose.y_m)
        self._clearance[n] = float(info["min_clearance_m"])
        name = step.mode.value
        if name not in self._names:
            self._names.append(name)
        self._modes[n] = self._names.index(name)
        self._n = n + 1

    @property
    def t_s(self) -> np.ndarray:
        return self._t[: self._n]

    @property
    def xy_m(self) -> np.ndarray:
        return self._xy[: self._n]

    @property
    def clearance_m(self) -> np.ndarray:
        return self._clearance[: self._n]

    @property
    def modes(self) -> list[str]:  # built once, for the metrics after the last sample
        return [self._names[i] for i in self._modes[: self._n]]


class _SoakObserver:
    """Sees every frame of run_episode: commands, laps, and memory every sample_s."""

    def __init__(self, capacity: int, *, sample_s: float) -> None:
        self.stamps = np.full(capacity, np.nan)
        self.commands = np.full((capacity, 2), np.nan)
        self.frame_wall_s = np.full(capacity, np.nan)
        self.n = 0
        self.episode_starts: list[int] = []
        self.laps = LapCounter(RING_CENTRE_XY_M)
        self.samples: list[tuple[float, float, float, int]] = []  # t, wall, MB, objects
        self._sample_s = sample_s
        self._next_sample_s = 0.0
        self._offset_s = 0.0
        self._last_wall = time.perf_counter()
        self._started_wall = self._last_wall

    def new_episode(self, offset_s: float) -> None:
        self._offset_s = offset_s
        self.episode_starts.append(self.n)
        self.laps = _continue_laps(self.laps)

    def start(self, *, layout: Any, world: Any) -> None:
        del layout, world

    def frame(self, frame: ObservedFrame) -> None:
        n = self.n
        now = time.perf_counter()
        t = self._offset_s + frame.stamp_s
        self.stamps[n] = t
        self.commands[n] = (frame.command.speed_mps, frame.command.yaw_rate_radps)
        self.frame_wall_s[n] = now - self._last_wall
        self.n = n + 1
        if frame.pose is not None:
            self.laps.add(frame.pose.x_m, frame.pose.y_m)
        if t >= self._next_sample_s:
            self.samples.append((t, now - self._started_wall, rss_mb(), len(gc.get_objects())))
            self._next_sample_s = t + self._sample_s
        self._last_wall = time.perf_counter()


def _continue_laps(previous: LapCounter) -> LapCounter:
    # A new episode starts back at the start: keep the turns and distance, not the position.
    counter = LapCounter(RING_CENTRE_XY_M)
    counter.turned_rad, counter.distance_m = previous.turned_rad, previous.distance_m
    return counter


def sim_soak(args: argparse.Namespace) -> dict[str, Any]:
    machine.one_core()
    overrides = {"camera.width_px": args.width, "camera.height_px": args.height,
                 "camera.rate_hz": args.rate_hz, **parse_set_options(args.set)}  # fmt: skip
    cfg = run_config(overrides)
    world = load_world(args.world)
    rate_hz = cfg.camera.rate_hz
    period_s = 1.0 / rate_hz
    capacity = math.ceil(args.duration_s * rate_hz) + 2 * MAX_EPISODES + 2
    observer = _SoakObserver(capacity, sample_s=args.sample_s)
    episodes: list[dict[str, Any]] = []
    real_record = episode.EpisodeRecord
    started = time.perf_counter()
    cpu = time.process_time()
    done_s = 0.0
    seed = args.seed
    try:
        while args.duration_s - done_s > period_s / 2 and len(episodes) < MAX_EPISODES:
            remaining_s = args.duration_s - done_s
            episode_cfg = run_config({**overrides, "sim.time_limit_s": remaining_s})
            frames_left = math.ceil(remaining_s * rate_hz) + 2
            if not args.own_record:
                episode.EpisodeRecord = lambda n=frames_left: _Record(n)  # type: ignore[misc,assignment]
            observer.new_episode(done_s)
            metrics = episode.run_episode(world, seed=seed, config=episode_cfg,
                                          observer=observer)  # fmt: skip
            episodes.append({
                "seed": seed, "outcome": metrics.outcome, "time_s": metrics.time_s,
                "frames": metrics.frames, "min_clearance_m": metrics.min_clearance_m,
                "centreline_rms_m": metrics.centreline_rms_m,
            })  # fmt: skip
            done_s += metrics.time_s
            seed += 1
    finally:
        episode.EpisodeRecord = real_record  # type: ignore[misc]
    wall_s, cpu_s = time.perf_counter() - started, time.process_time() - cpu
    n = observer.n
    bounds = [*observer.episode_starts, n]
    gaps = [gap_summary(observer.stamps[a:b], period_s=period_s)
            for a, b in itertools.pairwise(bounds)]  # fmt: skip
    samples = np.asarray(observer.samples)
    memory = memory_summary(samples[:, 0], samples[:, 2], warmup_s=args.warmup_s)
    first = int(np.searchsorted(samples[:, 0], memory["start_t_s"]))
    frame_ms = 1e3 * observer.frame_wall_s[1:n]
    return {
        "world": args.world,
        "own_record": args.own_record,
        "size_px": [cfg.camera.width_px, cfg.camera.height_px],
        "rate_hz": rate_hz,
        "duration_s": args.duration_s,
        "simulated_s": done_s,
        "wall_s": wall_s,
        "cpu_s": cpu_s,
        "realtime_factor": done_s / wall_s,
        "realtime_factor_cpu": done_s / cpu_s,
        "episodes": episodes,
        "collisions": sum(e["outcome"] == "collision" for e in episodes),
        "blocked": sum(e["outcome"] == "blocked" for e in episodes),
        "laps": observer.laps.laps,
        "distance_m": observer.laps.distance_m,
        "memory": {
            **memory,
            "gc_objects_start": int(samples[first, 3]),
            "gc_objects_end": int(samples[-1, 3]),
            "series_t_s_mb": samples[:, [0, 2]].tolist(),
        },
        "commands": {
            "frames": n,
            "nonfinite": nonfinite_count(observer.commands[:n]),
            "gaps_simulated": _worst(gaps, period_s),
        },
        "frame_wall_ms": {
            "median": float(np.median(frame_ms)),
            "p99": float(np.percentile(frame_ms, 99)),
            "max": float(frame_ms.max()),
        },
    }


def _worst(gaps: list[dict[str, Any]], period_s: float) -> dict[str, Any]:
    """The per-episode gap summaries as one: the longest interval, the counts summed."""
    valid = [g for g in gaps if g["longest_s"] is not None]
    if not valid:
        return gap_summary([], period_s=period_s)
    worst = max(valid, key=lambda g: g["longest_s"])
    over = sum(g["over_limit"] for g in gaps)
    return {**worst, "count": sum(g["count"] for g in gaps), "over_limit": over,
            "within_limit": over == 0}  # fmt: skip


# -- ros2 ----------------------------------------------------------------------------------------


def _ros_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _node_process(
    entry: str, params: dict[str, Any], env: dict[str, str]
) -> subprocess.Popen[bytes]:
    module, function = entry.split(":")
    code = f"import sys; from {module} import {function} as m; sys.exit(m())"
    command = [sys.executable, "-c", code, "--ros-args", "--log-level", "warn"]
    for key, value in params.items():
        command += ["-p", f"{key}:={_ros_value(value)}"]
    return subprocess.Popen(command, env=env)


def _stop(process: subprocess.Popen[bytes]) -> None:
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()


def ros2_soak(args: argparse.Namespace) -> dict[str, Any]:
    from taunav.ros.core import TOPICS  # noqa: PLC0415
    from taunav.ros.ros2.runtime import MiddlewareUnavailableError, load_ros2  # noqa: PLC0415
    from taunav.ros.sim_core import SIM_TOPICS  # noqa: PLC0415

    domain = random.randrange(1, 101)  # a benchmark's own domain (Linux: 0-101 are safe)
    env_vars = {
        "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp",
        "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
        "ROS_DOMAIN_ID": str(domain),
    }
    os.environ.update(env_vars)
    try:
        ros = load_ros2()
    except MiddlewareUnavailableError as exc:
        return {"skipped": str(exc)}
    from std_msgs.msg import String  # type: ignore[import-untyped]  # noqa: PLC0415  # once rclpy loads

    rate_hz = args.rate_hz
    period_s = 1.0 / rate_hz
    sim_params = {
        "world": args.world, "seed": args.seed, "lockstep": False, "on_done": "reset",
        "camera.width_px": args.width, "camera.height_px": args.height,
        "camera.rate_hz": float(rate_hz),
        # No time-limit reset inside the run: discovery and the warm-up come first.
        "sim.time_limit_s": float(args.duration_s + 600.0),
    }  # fmt: skip
    env = {**os.environ, **env_vars}
    combined = _node_process("taunav.ros.ros2.nodes:combined_main",
                             parse_set_options(args.set), env)  # fmt: skip
    sim = _node_process("taunav.ros.ros2.sim_node:sim_main", sim_params, env)
    context = ros.rclpy.context.Context()
    ros.rclpy.init(context=context, domain_id=domain)
    node = ros.rclpy.create_node("soak_probe", context=context)
    lock = threading.Lock()
    cmd_times: list[float] = []
    cmd_values: list[tuple[float, float]] = []
    odom_times: list[float] = []
    laps = LapCounter(RING_CENTRE_XY_M)
    summaries: list[dict[str, Any]] = []

    def on_twist(msg: Any) -> None:
        now = time.monotonic()
        with lock:
            cmd_times.append(now)
            cmd_values.append((msg.linear.x, msg.angular.z))

    def on_odom(msg: Any) -> None:
        now = time.monotonic()
        position = msg.pose.pose.position
        with lock:
            odom_times.append(now)
            laps.add(position.x, position.y)

    def on_episode(msg: Any) -> None:
        with lock:
            summaries.append(json.loads(msg.data))

    node.create_subscription(ros.Twist, TOPICS["cmd_vel"], on_twist, 10)
    node.create_subscription(ros.Odometry, SIM_TOPICS["odom"], on_odom, 10)
    node.create_subscription(String, SIM_TOPICS["episode"], on_episode, 10)
    executor = ros.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    pids = {"combined": combined.pid, "sim": sim.pid}
    samples: dict[str, list[tuple[float, float]]] = {name: [] for name in pids}
    started = time.perf_counter()
    try:
        deadline = time.monotonic() + 60.0
        while not cmd_times and time.monotonic() < deadline:
            if combined.poll() is not None or sim.poll() is not None:
                raise SystemExit("soak: a node exited before the loop closed")
            time.sleep(0.05)
        if not cmd_times:
            raise SystemExit("soak: no cmd_vel within 60 s (discovery?)")
        t0 = time.monotonic()
        end = t0 + args.duration_s
        next_sample = t0
        while (now := time.monotonic()) < end:
            if combined.poll() is not None or sim.poll() is not None:
                raise SystemExit("soak: a node exited during the run")
            if now >= next_sample:
                for name, pid in pids.items():
                    samples[name].append((now - t0, rss_mb(pid)))
                next_sample += args.sample_s
            time.sleep(min(0.2, max(0.0, min(next_sample, end) - time.monotonic())))
        for name, pid in pids.items():
            samples[name].append((time.monotonic() - t0, rss_mb(pid)))
    finally:
        executor.shutdown()
        node.destroy_node()
        context.try_shutdown()
        _stop(combined)
        _stop(sim)
    with lock:
        window = [i for i, t in enumerate(cmd_times) if t0 <= t <= end]
        times = [cmd_times[i] - t0 for i in window]
        values = [cmd_values[i] for i in window]
        odom = [t - t0 for t in odom_times if t0 <= t <= end]
        episodes = list(summaries)
    memory = {
        name: {**memory_summary([t for t, _ in s], [m for _, m in s], warmup_s=args.warmup_s),
               "series_t_s_mb": [list(p) for p in s]}
        for name, s in samples.items()
    }  # fmt: skip
    return {
        "world": args.world,
        "size_px": [args.width, args.height],
        "rate_hz": rate_hz,
        "duration_s": args.duration_s,
        "wall_s": time.perf_counter() - started,
        "rmw": env_vars["RMW_IMPLEMENTATION"],
        "node_parameters": parse_set_options(args.set),
        "frames_published": len(odom),
        "episodes_ended": [
            {k: e.get(k) for k in ("seed", "outcome", "time_s", "collided")} for e in episodes
        ],
        "collisions": sum(bool(e.get("collided")) for e in episodes),
        "laps": laps.laps,
        "distance_m": laps.distance_m,
        "memory": memory,
        "commands": {
            "received": len(times),
            "per_frame": len(times) / max(1, len(odom)),
            "nonfinite": nonfinite_count(np.asarray(values, dtype=np.float64).ravel()),
            "gaps_arrival": gap_summary(times, period_s=period_s),
        },
        "frames_arrival": gap_summary(odom, period_s=period_s),
    }


# -- main ----------------------------------------------------------------------------------------


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("mode", nargs="?", default=Mode.SIM.value,
                        choices=[m.value for m in Mode])  # fmt: skip
    parser.add_argument(
        "--duration-s",
        type=float,
        default=None,
        help="sim: simulated seconds (3600); ros2: wall seconds (1800)",
    )
    parser.add_argument("--warmup-s", type=float, default=60.0)
    parser.add_argument("--sample-s", type=float, default=10.0)
    parser.add_argument("--width", type=int, default=752)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--rate-hz", type=float, default=60.0, help="camera.rate_hz")
    parser.add_argument(
        "--own-record",
        action="store_true",
        help="sim: keep run_episode's own per-frame record (it grows)",
    )
    parser.add_argument("--world", default=WORLD)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="sim: run configuration; ros2: combined-node parameters",
    )
    args = parser.parse_args(argv)
    mode = Mode(args.mode)
    if args.duration_s is None:
        args.duration_s = 3600.0 if mode is Mode.SIM else 1800.0
    if not (min(args.duration_s, args.sample_s, args.rate_hz) > 0.0 and args.warmup_s >= 0.0):
        parser.error("--duration-s, --sample-s and --rate-hz must be > 0, --warmup-s >= 0")
    # A short run keeps half its samples after the warm-up, so that it still has a slope.
    args.warmup_s = min(args.warmup_s, args.duration_s / 2.0)
    started = time.perf_counter()
    info = machine.machine()
    result = sim_soak(args) if mode is Mode.SIM else ros2_soak(args)
    if "skipped" not in result:
        gaps = result["commands"]["gaps_simulated" if mode is Mode.SIM else "gaps_arrival"]
        memories = [result["memory"]] if mode is Mode.SIM else list(result["memory"].values())
        result["targets"] = {"memory_growth_pct_below": MEMORY_GROWTH_LIMIT_PCT,
                             "gap_beyond_plan_periods_at_most": GAP_LIMIT_PERIODS,
                             "nonfinite_commands": 0}  # fmt: skip
        result["pass"] = {
            "memory": all(m["within_limit"] for m in memories),
            "gaps": gaps["within_limit"],
            "nonfinite": result["commands"]["nonfinite"] == 0,
        }
    print(json.dumps(machine.rounded({
        "benchmark": "soak", "mode": mode.value, "warmup_s": args.warmup_s, **result,
        "machine": info,
        "load_average_after": [round(v, 2) for v in os.getloadavg()],
        "runtime_s": time.perf_counter() - started,
    }, 4)))  # fmt: skip


if __name__ == "__main__":
    main()
