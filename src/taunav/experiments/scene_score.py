"""Scoring the scene classifier against the geometric truth: confusion, delays, threshold sweeps.

Pure computation (no I/O) over the perceive steps of runs (:class:`SceneStep`); the runs and
the files are :mod:`taunav.experiments.scenes`. Three measurements:

- :func:`confusion`: counts of (truth label, decided scene) over the steps, for the classifier's
  raw decision on the perceived taus or for the mode the controller acted on.
- :func:`scene_events`: each maximal run of consecutive steps whose truth is a turn or an
  obstacle is an *event* starting at the run's first step (the geometric event: the wall of a
  turn within the turn horizon with the way open to one side, an object within 3 s); its delay
  is the time from that step to the first step, from ``early_s`` before it to the run's end,
  where the decision is the same scene (negative = decided before the geometry says so; None =
  missed while the event lasted).
- :func:`sweep_thresholds`: each scene threshold varied alone over a grid (the others at the
  given values), the recorded taus re-classified with :func:`classify_scene`, and the macro
  recall over the truth classes the classifier has a scene for. This is open loop: the runs
  were driven with the given thresholds, so it says which values classify these taus best, not
  how a run with them would go.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final

from taunav.config.control import ControllerConfig, SceneConfig, at_speed
from taunav.control.scene import Scene, classify_scene
from taunav.errors import ConfigError
from taunav.sim.scene_truth import TruthScene
from taunav.types import RoiTaus

if TYPE_CHECKING:
    from collections.abc import Mapping, Sequence

__all__ = [
    "EVENT_SCENES",
    "SCORED",
    "SWEEP_GRIDS",
    "EventDelay",
    "SceneStep",
    "SweepResult",
    "confusion",
    "effective_scene_config",
    "macro_recall",
    "scene_events",
    "sweep_thresholds",
]

#: Truth labels that have a classifier scene of the same name, and so are scored.
SCORED: Final = tuple(t for t in TruthScene if t not in (TruthScene.DEAD_END, TruthScene.OPEN))
#: Truth labels whose onset is an event with a delay.
EVENT_SCENES: Final = (TruthScene.TURN_LEFT, TruthScene.TURN_RIGHT, TruthScene.OBSTACLE)
#: Values each threshold takes in :func:`sweep_thresholds` (the defaults lie on the grids).
SWEEP_GRIDS: Final[dict[str, tuple[float, ...]]] = {
    "turn_centre_tau_s": (1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 8.0),
    "turn_imbalance_s": (0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0),
    "obstacle_centre_tau_s": (1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0),
    "obstacle_balance_s": (0.0, 0.25, 0.5, 0.75, 1.0),
    "obstacle_inner_ratio": (0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 1.0, 1.2, 1000.0),
}


@dataclass(frozen=True)
class SceneStep:
    """One perceive step of a run.

    Attributes:
        t_s: Stamp of the step, seconds.
        truth: The geometric label at the pose of the step's frame.
        classified: :func:`classify_scene` of the step's taus (the classifier's raw decision).
        mode: The scene the controller acted on (after hysteresis and the obstacle manoeuvre).
        taus: The region taus the step perceived.
        ahead_s: Geometric time to the nearest surface straight ahead (the wall ahead, or an
            object in the path if nearer) at the cruising speed, seconds; inf for none.
    """

    t_s: float
    truth: TruthScene
    classified: Scene
    mode: Scene
    taus: RoiTaus
    ahead_s: float = math.inf


@dataclass(frozen=True)
class EventDelay:
    """One geometric event and when the classifier (and the mode) caught up with it.

    Attributes:
        scene: The event's truth label.
        start_s: Stamp of its first step.
        end_s: Stamp of its last step.
        classified_delay_s: First matching raw decision minus ``start_s``; None = missed.
        mode_delay_s: The same for the controller's mode.
    """

    scene: TruthScene
    start_s: float
    end_s: float
    classified_delay_s: float | None
    mode_delay_s: float | None


@dataclass(frozen=True)
class SweepResult:
    """One threshold's sweep.

    Attributes:
        key: The ``scene.*`` key.
        values: The values tried.
        scores: Macro recall at each value.
        default: The value given (the base configuration's).
        default_score: Macro recall at it.
        best: The value of the highest score (the one nearest the default on a tie).
        best_score: That score.
    """

    key: str
    values: tuple[float, ...]
    scores: tuple[float, ...]
    default: float
    default_score: float
    best: float
    best_score: float


def effective_scene_config(scene: SceneConfig, *, speed_mps: float) -> SceneConfig:
    """The scene thresholds in effect at ``speed_mps`` (``config.control.at_speed``)."""
    return at_speed(ControllerConfig(scene=scene), speed_mps).scene


def confusion(
    steps: Sequence[SceneStep], *, decided: str = "classified"
) -> dict[str, dict[str, int]]:
    """Counts per truth label (rows, every :class:`TruthScene`) and decision (every Scene).

    Args:
        steps: Perceive steps.
        decided: ``"classified"`` (raw decision) or ``"mode"`` (what the controller acted on).
    """
    if decided not in ("classified", "mode"):
        msg = f"confusion decided: expected 'classified' or 'mode', got {decided!r}"
        raise ValueError(msg)
    table = {t.value: {s.value: 0 for s in Scene} for t in TruthScene}
    for step in steps:
        scene: Scene = getattr(step, decided)
        table[step.truth.value][scene.value] += 1
    return table


def macro_recall(table: Mapping[str, Mapping[str, int]]) -> float:
    """Mean over the :data:`SCORED` truth labels present of the share decided as themselves.

    0.0 when no scored label is present.
    """
    recalls = []
    for truth in SCORED:
        row = table[truth.value]
        total = sum(row.values())
        if total:
            recalls.append(row[truth.value] / total)
    return sum(recalls) / len(recalls) if recalls else 0.0


def scene_events(steps: Sequence[SceneStep], *, early_s: float = 1.0) -> list[EventDelay]:
    """The events of one run's steps (in time order) and their delays (module docstring)."""
    events = []
    i = 0
    while i < len(steps):
        truth = steps[i].truth
        j = i
        while j + 1 < len(steps) and steps[j + 1].truth is truth:
            j += 1
        if truth in EVENT_SCENES:
            start_s, end_s = steps[i].t_s, steps[j].t_s
            window = [s for s in steps if start_s - early_s <= s.t_s <= end_s]
            events.append(
                EventDelay(
                    truth,
                    start_s,
                    end_s,
                    _first(window, "classified", truth.value, start_s),
                    _first(window, "mode", truth.value, start_s),
                )
            )
        i = j + 1
    return events


def _first(window: Sequence[SceneStep], decided: str, value: str, start_s: float) -> float | None:
    for step in window:
        if getattr(step, decided).value == value:
            return step.t_s - start_s
    return None


def _reclassified(steps: Sequence[SceneStep], config: SceneConfig) -> dict[str, dict[str, int]]:
    table = {t.value: {s.value: 0 for s in Scene} for t in TruthScene}
    for step in steps:
        table[step.truth.value][classify_scene(step.taus, config=config).value] += 1
    return table


def sweep_thresholds(
    steps: Sequence[SceneStep],
    *,
    scene: SceneConfig,
    speed_mps: float,
    grids: Mapping[str, Sequence[float]] | None = None,
) -> list[SweepResult]:
    """Each threshold of ``grids`` varied alone; macro recall of the re-classified steps.

    Args:
        steps: Perceive steps (any number of runs pooled).
        scene: The thresholds the others stay at (as configured, before ``at_speed``).
        speed_mps: Cruising speed of the runs (the imbalance thresholds scale with it).
        grids: Key -> values; default :data:`SWEEP_GRIDS`. A value that breaks the config's
            order checks (``obstacle_balance_s <= turn_imbalance_s``) is skipped.
    """
    results = []
    for key, grid in (SWEEP_GRIDS if grids is None else grids).items():
        default = float(getattr(scene, key))
        values, scores = [], []
        for value in sorted({*grid, default}):
            try:
                changes: dict[str, Any] = {key: value}
                varied = dataclasses.replace(scene, **changes)
            except ConfigError:  # an order check (obstacle_balance_s <= turn_imbalance_s)
                continue
            table = _reclassified(steps, effective_scene_config(varied, speed_mps=speed_mps))
            values.append(float(value))
            scores.append(macro_recall(table))
        default_score = scores[values.index(default)]
        top = max(scores)
        near = [v for v, s in zip(values, scores, strict=True) if s >= top - 1e-12]
        best = min(near, key=lambda v: (abs(math.log(max(v, 1e-3) / max(default, 1e-3))), v))
        results.append(
            SweepResult(key, tuple(values), tuple(scores), default, default_score, best, top)
        )
    return results
