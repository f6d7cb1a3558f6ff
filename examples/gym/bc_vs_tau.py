"""Behaviour cloning of taunav's tau controller from region taus, compared in closed loop.

(a) Runs `taunav.gym.TauPolicy` in `taunav/<world>-v0` over the training seeds and collects,
    at every perceive step of the Sense-Perceive-Act cycle, the region taus it perceived and the
    command it chose.
(b) Fits a small scikit-learn MLP (seeded) from those features to the command.
(c) Runs the cloned policy in closed loop on held-out seeds: the same perception and SPA
    schedule (a TauPolicy underneath), but at each perceive step the MLP's command replaces the
    controller's and is held until the next sense phase begins, as the SPA cycle holds its
    action through the act phase. Sense phases drive as the controller does (straight at the
    cruise speed, or its safety stop).
(d) Prints a table (world, policy, success rate, collisions, mean episode time, mean path
    length, mean centreline RMS, mean SPL) for both policies on the held-out seeds and writes it
    to --out as JSON and Markdown. Means are over all episodes (a failed one counts until it
    ended); the centreline RMS (after the first 3 m of travel) and SPL (success weighted by path
    length against the centreline from the start to the goal) are `EpisodeMetrics`'.

Features, per perceive step (10 numbers): the five region taus (REGION_NAMES order, seconds,
clipped to [-TAU_CLIP_S, TAU_CLIP_S], a missing region filled with TAU_FILL_S), then the five
validity flags (1 = the region had a tau, 0 = missing).

Seeds: training seeds are 0 .. N-1, held-out test seeds TEST_SEED_OFFSET .. + M-1.

Run from the repository root (needs ``pip install -e '.[examples]'``)::

    python examples/gym/bc_vs_tau.py --out bc_vs_tau_results
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import gymnasium
import numpy as np
import numpy.typing as npt
from sklearn.exceptions import ConvergenceWarning
from sklearn.neural_network import MLPRegressor
from sklearn.pipeline import Pipeline, make_pipeline
from sklearn.preprocessing import StandardScaler

import taunav.gym
from taunav.control.spa import Phase
from taunav.experiments.metrics import EpisodeMetrics
from taunav.gym import TaunavEnv, TauPolicy
from taunav.types import REGION_NAMES

if TYPE_CHECKING:
    from collections.abc import Sequence

    from taunav.types import RoiTaus

#: Worlds of the default run.
DEFAULT_WORLDS: Final = ("corridor", "l-turn", "lab-turn")
#: Region taus are clipped to +- this, seconds (the controller's taus stay well inside it).
TAU_CLIP_S: Final = 40.0
#: Feature value of a missing region tau, seconds ("far away": the clip limit).
TAU_FILL_S: Final = 40.0
#: First held-out seed; training seeds start at 0.
TEST_SEED_OFFSET: Final = 1000
#: Policies in the table.
TAU: Final = "tau"
CLONED: Final = "bc-mlp"


def tau_features(taus: RoiTaus) -> npt.NDArray[np.float64]:
    """The 10 features of one perceive step: filled, clipped taus then validity flags."""
    values = taus.as_array()
    valid = ~np.isnan(values)
    filled = np.where(valid, np.clip(values, -TAU_CLIP_S, TAU_CLIP_S), TAU_FILL_S)
    return np.concatenate([filled, valid.astype(np.float64)])


class ClonedPolicy:
    """A regressor's command from the region taus, held through the SPA act phase.

    Args:
        model: Fitted regressor from `tau_features` to [speed_mps, yaw_rate_radps].
        config: The environment's RunConfig (perception and SPA schedule).
    """

    def __init__(self, model: Pipeline, *, config: Any) -> None:
        self._model = model
        self._tau = TauPolicy(config=config)
        self._held: npt.NDArray[np.float32] | None = None
        robot = self._tau.config.robot
        self._high = np.array([robot.max_speed_mps, robot.max_yaw_rate_radps])

    @property
    def perception(self) -> TauPolicy:
        """The tau pipeline underneath (its last_output tells the phase and mode)."""
        return self._tau

    def reset(self) -> None:
        """Start a new episode."""
        self._tau.reset()
        self._held = None

    def __call__(self, observation: Any, info: dict[str, Any]) -> npt.NDArray[np.float32]:
        """The action for this frame."""
        action = self._tau(observation, info)
        output = self._tau.last_output
        if output is None:
            return action
        if output.roi_taus is not None:
            features = tau_features(output.roi_taus)[np.newaxis, :]
            predicted = np.asarray(self._model.predict(features), dtype=np.float64)[0]
            self._held = np.clip(predicted, -self._high, self._high).astype(np.float32)
        if output.phase is Phase.SENSE or self._held is None:
            return action
        return self._held.copy()


@dataclass
class Rollout:
    """One episode: its metrics and the (features, command) pairs of its perceive steps."""

    metrics: EpisodeMetrics
    features: list[npt.NDArray[np.float64]] = field(default_factory=list)
    commands: list[tuple[float, float]] = field(default_factory=list)


def rollout(env: TaunavEnv, policy: TauPolicy | ClonedPolicy, *, seed: int) -> Rollout:
    """Run one episode of ``policy`` in ``env`` from ``seed``."""
    tau = policy if isinstance(policy, TauPolicy) else policy.perception
    policy.reset()
    wall_start = time.perf_counter()
    obs, info = env.reset(seed=seed)
    xy_m, t_s, clearance_m, modes = [], [], [], []
    features, commands = [], []
    terminated = truncated = False
    while True:
        action = policy(obs, info)
        output = tau.last_output
        xy_m.append((info["x_m"], info["y_m"]))
        t_s.append(info["stamp_s"])
        clearance_m.append(info["min_clearance_m"])
        modes.append(output.mode.value if output is not None else "")
        if output is not None and output.roi_taus is not None:
            features.append(tau_features(output.roi_taus))
            commands.append((output.command.speed_mps, output.command.yaw_rate_radps))
        if terminated or truncated:
            break
        obs, _, terminated, truncated, info = env.step(action)
    centreline, goal = env.world.centreline, env.world.goal
    metrics = EpisodeMetrics.from_trajectory(
        world=env.world.name,
        seed=seed,
        xy_m=np.asarray(xy_m),
        t_s=np.asarray(t_s),
        clearance_m=np.asarray(clearance_m),
        modes=modes,
        centreline_m=None if centreline is None else np.asarray(centreline),
        collided=bool(info["collided"]),
        goal_reached=bool(info["goal_reached"]),
        truncated=bool(truncated),
        frames=len(t_s),
        wall_time_s=time.perf_counter() - wall_start,
        goal_xy_m=None if goal is None else (goal.x_m, goal.y_m),
        goal_radius_m=0.0 if goal is None else goal.radius_m,
    )
    return Rollout(metrics, features, commands)


def summarise(world: str, policy: str, rollouts: Sequence[Rollout]) -> dict[str, Any]:
    """One table row: rates and means over the rollouts (all finite)."""
    metrics = [r.metrics for r in rollouts]
    # centreline_rms_m is None only before 3 m of travel, spl only without a centreline or
    # goal: such an episode counts as 0 here.
    count = len(metrics)
    return {
        "world": world,
        "policy": policy,
        "episodes": count,
        "success_rate": sum(m.success for m in metrics) / count,
        "collisions": sum(m.collided for m in metrics),
        "mean_time_s": float(np.mean([m.time_s for m in metrics])),
        "mean_path_length_m": float(np.mean([m.path_length_m for m in metrics])),
        "mean_centreline_rms_m": float(np.mean([m.centreline_rms_m or 0.0 for m in metrics])),
        "mean_spl": float(np.mean([m.spl or 0.0 for m in metrics])),
    }


def fit_cloned(
    features: Sequence[npt.NDArray[np.float64]],
    commands: Sequence[tuple[float, float]],
    *,
    seed: int,
) -> tuple[Pipeline, bool]:
    """Fit the behaviour-cloning regressor (standardised features, 2-layer MLP, seeded).

    Returns:
        The fitted model and whether the optimiser converged before ``max_iter``.
    """
    model = make_pipeline(
        StandardScaler(),
        MLPRegressor(
            hidden_layer_sizes=(64, 64),
            alpha=1e-3,
            learning_rate_init=1e-3,
            max_iter=2000,
            tol=1e-6,
            n_iter_no_change=50,
            random_state=seed,
        ),
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ConvergenceWarning)
        model.fit(np.asarray(features), np.asarray(commands))
    converged = not any(issubclass(w.category, ConvergenceWarning) for w in caught)
    return model, converged


def log(message: str) -> None:
    """Progress on stderr (the table goes to stdout)."""
    sys.stderr.write(message + "\n")
    sys.stderr.flush()


def markdown_table(rows: Sequence[dict[str, Any]]) -> str:
    """The table as GitHub Markdown."""
    header = (
        "| world | policy | episodes | success rate | collisions | mean time (s) "
        "| mean path length (m) | mean centreline RMS (m) | mean SPL |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|\n"
    )
    lines = [
        f"| {r['world']} | {r['policy']} | {r['episodes']} | {r['success_rate']:.2f} "
        f"| {r['collisions']} | {r['mean_time_s']:.1f} | {r['mean_path_length_m']:.2f} "
        f"| {r['mean_centreline_rms_m']:.3f} | {r['mean_spl']:.3f} |"
        for r in rows
    ]
    return header + "\n".join(lines) + "\n"


def make_env(world: str, config: dict[str, Any]) -> TaunavEnv:
    """The registered environment of a bundled world, unwrapped (the policies drive it)."""
    env = gymnasium.make(taunav.gym.env_id(world), config=config).unwrapped
    if not isinstance(env, TaunavEnv):
        msg = f"{taunav.gym.env_id(world)}: expected a TaunavEnv, got {type(env).__name__}"
        raise TypeError(msg)
    return env


def run(args: argparse.Namespace) -> dict[str, Any]:
    """The whole study; returns what is written to results.json."""
    start = time.perf_counter()
    config = {"camera.width_px": args.width, "camera.height_px": args.height}
    train_seeds = list(range(args.train_seeds))
    test_seeds = [TEST_SEED_OFFSET + i for i in range(args.test_seeds)]
    envs = {world: make_env(world, config) for world in args.worlds}
    features: list[npt.NDArray[np.float64]] = []
    commands: list[tuple[float, float]] = []
    train_rows, rows = [], []
    tau_test: dict[str, list[Rollout]] = {}
    for world, env in envs.items():
        tau = TauPolicy(config=env.config)
        train = [rollout(env, tau, seed=s) for s in train_seeds]
        for item in train:
            features.extend(item.features)
            commands.extend(item.commands)
        train_rows.append(summarise(world, TAU, train))
        tau_test[world] = [rollout(env, tau, seed=s) for s in test_seeds]
        log(f"{world}: tau policy, {len(train)} training and {len(test_seeds)} test episodes")
    model, converged = fit_cloned(features, commands, seed=args.model_seed)
    state = "converged" if converged else "stopped at max_iter"
    log(f"fitted the cloned policy on {len(features)} perceive steps ({state})")
    for world, env in envs.items():
        cloned = ClonedPolicy(model, config=env.config)
        bc_test = [rollout(env, cloned, seed=s) for s in test_seeds]
        rows += [summarise(world, TAU, tau_test[world]), summarise(world, CLONED, bc_test)]
        log(f"{world}: cloned policy, {len(bc_test)} test episodes")
    for env in envs.values():
        env.close()
    return {
        "worlds": list(args.worlds),
        "train_seeds": train_seeds,
        "test_seeds": test_seeds,
        "resolution_px": [args.width, args.height],
        "features": [f"tau_{n}_s" for n in REGION_NAMES] + [f"valid_{n}" for n in REGION_NAMES],
        "tau_fill_s": TAU_FILL_S,
        "tau_clip_s": TAU_CLIP_S,
        "training_pairs": len(features),
        "model_converged": converged,
        "train_rows": train_rows,
        "rows": rows,
        "wall_time_s": time.perf_counter() - start,
    }


def parse_args(argv: Sequence[str] | None) -> argparse.Namespace:
    """The command line."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", nargs="+", default=list(DEFAULT_WORLDS), metavar="ID")
    parser.add_argument("--train-seeds", type=int, default=8, help="training seeds 0..N-1")
    parser.add_argument(
        "--test-seeds", type=int, default=4, help=f"held-out seeds {TEST_SEED_OFFSET}..+M-1"
    )
    parser.add_argument("--out", type=Path, default=Path("bc_vs_tau_results"))
    parser.add_argument("--width", type=int, default=188, help="camera width, pixels")
    parser.add_argument("--height", type=int, default=120, help="camera height, pixels")
    parser.add_argument("--model-seed", type=int, default=0, help="seed of the MLP")
    args = parser.parse_args(argv)
    if args.train_seeds < 1 or args.test_seeds < 1:
        parser.error("--train-seeds and --test-seeds: expected at least 1")
    return args


def main(argv: Sequence[str] | None = None) -> int:
    """Run the study, print the table, write results.json and results.md to --out."""
    args = parse_args(argv)
    results = run(args)
    table = markdown_table(results["rows"])
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "results.json").write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    (args.out / "results.md").write_text(table, encoding="utf-8")
    sys.stdout.write(table)
    sys.stdout.write(f"wall time {results['wall_time_s']:.0f} s; written to {args.out}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
