"""The scene classifier measured against the geometry (``taunav scenes``; issue 16 item 3).

Runs the closed loop of ``taunav run`` (:func:`taunav.experiments.episode.run_episode`, the
default controller) with an observer that keeps every **perceive step**: the pose of its frame,
the region taus it perceived, the controller's mode. Each step gets

- its geometric truth, :class:`taunav.sim.scene_truth.SceneProbe` at that pose and the cruising
  speed (the rule is in that module's docstring);
- the classifier's raw decision, :func:`taunav.control.scene.classify_scene` of the step's taus
  with the scene thresholds in effect at the cruising speed. This is the controller's
  ``SceneState.raw`` except where the controller hid an unconfirmed centre tau from it (its
  phantom-centre check, ``recovery.*``): the study scores the thresholds, so it classifies the
  taus as perceived;
- the mode the controller acted on (``ControlOutput.mode``: after the hysteresis and the
  obstacle manoeuvre).

:func:`study_scenes` does this per world and sensor profile and scores the steps
(:mod:`taunav.experiments.scene_score`: confusion, event delays, threshold sweeps);
:func:`write_study` writes ``scenes.json`` (no NaN) and the PNGs of
:mod:`taunav.experiments.scenes_plots`.
"""

from __future__ import annotations

import json
import math
import statistics
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

from taunav.config.run import run_config
from taunav.control.scene import classify_scene
from taunav.experiments.scene_score import (
    EVENT_SCENES,
    SceneStep,
    confusion,
    effective_scene_config,
    macro_recall,
    scene_events,
    sweep_thresholds,
)
from taunav.io.atomic import write_text_atomic
from taunav.sim.scene_truth import SceneProbe, TruthConfig
from taunav.sim.world import World, load_world
from taunav.types import REGION_NAMES

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence
    from pathlib import Path

    from taunav.config.control import SceneConfig
    from taunav.config.run import RunConfig
    from taunav.perception.roi import RoiLayout
    from taunav.viewer.observer import ObservedFrame

__all__ = ["WorldScenes", "collect_steps", "study_scenes", "summarise", "write_study"]


@dataclass(frozen=True)
class WorldScenes:
    """The perceive steps of one run.

    Attributes:
        world: World name.
        profile: ``sensor.profile`` of the run.
        steps: Perceive steps in time order.
        notes: The run's outcome, time and frames (JSON-ready).
    """

    world: str
    profile: str
    steps: tuple[SceneStep, ...]
    notes: dict[str, Any] = field(default_factory=dict)


class _StepObserver:
    """Labels every perceive step of a run as it happens."""

    def __init__(self, probe: SceneProbe, scene: SceneConfig, speed_mps: float) -> None:
        self._probe = probe
        self._scene = scene
        self._speed_mps = speed_mps
        self.steps: list[SceneStep] = []

    def start(self, *, layout: RoiLayout, world: World | None) -> None:
        del layout, world

    def frame(self, frame: ObservedFrame) -> None:
        step = frame.step
        if not step.perceived or step.roi_taus is None or frame.pose is None:
            return
        label = self._probe.label(frame.pose, speed_mps=self._speed_mps)
        classified = classify_scene(step.roi_taus, config=self._scene)
        ahead_s = min(label.front_wall_m, label.object_m) / self._speed_mps
        self.steps.append(SceneStep(frame.stamp_s, label.scene, classified, step.mode,
                                    step.roi_taus, ahead_s))  # fmt: skip


def collect_steps(
    world: str | os.PathLike[str] | World,
    *,
    config: RunConfig,
    seed: int = 0,
    truth: TruthConfig | None = None,
) -> WorldScenes:
    """One closed-loop episode and its labelled perceive steps.

    Raises:
        ConfigError: For a cruising speed of 0 (nothing to label in time).
    """
    from taunav.experiments.episode import run_episode  # noqa: PLC0415  (episode imports plots)

    world_obj = world if isinstance(world, World) else load_world(world)
    probe = SceneProbe(world_obj, robot_width_m=config.robot.width_m, config=truth)
    speed = config.robot.speed_mps
    scene = effective_scene_config(config.scene, speed_mps=speed)
    observer = _StepObserver(probe, scene, speed)
    probe.label(world_obj.start, speed_mps=speed)  # a bad speed fails before the run
    metrics = run_episode(world_obj, seed=seed, config=config, observer=observer, plots=False)
    notes = {"seed": seed, "outcome": metrics.outcome, "time_s": metrics.time_s,
             "frames": metrics.frames}  # fmt: skip
    return WorldScenes(world_obj.name, config.sensor.profile.value, tuple(observer.steps), notes)


def study_scenes(
    worlds: Sequence[str | os.PathLike[str] | World],
    *,
    overrides: Mapping[str, Any] | None = None,
    profiles: Sequence[str] = ("ideal", "indoor"),
    seed: int = 0,
    truth: TruthConfig | None = None,
) -> list[WorldScenes]:
    """:func:`collect_steps` for every world under every profile, one run after the other.

    Args:
        worlds: World ids, files or World values.
        overrides: Dotted ``--set`` keys for every run (``sensor.profile`` is set per profile).
        profiles: ``sensor.profile`` values.
        seed: Episode seed.
        truth: The labelling rule's horizons; default :class:`TruthConfig`.
    """
    runs = []
    for profile in profiles:
        config = run_config({**(overrides or {}), "sensor.profile": profile})
        runs += [collect_steps(w, config=config, seed=seed, truth=truth) for w in worlds]
    return runs


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _step_json(step: SceneStep) -> dict[str, Any]:
    taus = {n: _finite(float(v)) for n, v in zip(REGION_NAMES, step.taus.as_array(), strict=True)}
    return {"t_s": round(step.t_s, 4), "truth": step.truth.value,
            "classified": step.classified.value, "mode": step.mode.value,
            "ahead_s": _finite(step.ahead_s), "taus_s": taus}  # fmt: skip


def _delays(events: Sequence[Any], scene: Any, attr: str) -> dict[str, Any]:
    chosen = [e for e in events if e.scene is scene]
    found = [getattr(e, attr) for e in chosen if getattr(e, attr) is not None]
    return {
        "events": len(chosen),
        "caught": len(found),
        "median_delay_s": statistics.median(found) if found else None,
        "max_delay_s": max(found) if found else None,
    }


def _centre_bias(steps: Sequence[SceneStep]) -> dict[str, Any]:
    """Perceived centre tau over the geometric time ahead, at the truth's turns and obstacles."""
    out: dict[str, Any] = {}
    for scene in EVENT_SCENES:
        ratios = [
            s.taus.centre / s.ahead_s
            for s in steps
            if s.truth is scene
            and math.isfinite(s.ahead_s)
            and s.ahead_s > 0.0
            and not math.isnan(s.taus.centre)
        ]
        total = sum(1 for s in steps if s.truth is scene)
        out[scene.value] = {
            "steps": total,
            "with_centre": len(ratios),
            "median_ratio": statistics.median(ratios) if ratios else None,
        }
    return out


def summarise(
    runs: Sequence[WorldScenes], *, config: RunConfig, truth: TruthConfig | None = None
) -> dict[str, Any]:
    """The JSON document of a study: per profile, per world and pooled; the sweeps.

    Args:
        runs: The study's runs (any profiles, in any order).
        config: The run configuration of the thresholds (``scene.*``, ``robot.speed_mps``).
        truth: The labelling rule used.
    """
    speed = config.robot.speed_mps
    rule = TruthConfig() if truth is None else truth
    document: dict[str, Any] = {
        "truth_rule": asdict(rule),
        "speed_mps": speed,
        "scene": asdict(config.scene),
        "scene_at_speed": asdict(effective_scene_config(config.scene, speed_mps=speed)),
        "profiles": {},
    }
    for profile in dict.fromkeys(r.profile for r in runs):
        mine = [r for r in runs if r.profile == profile]
        worlds = {}
        pooled: list[SceneStep] = []
        all_events = []
        for run in mine:
            events = scene_events(run.steps)
            all_events += events
            pooled += run.steps
            table = confusion(run.steps)
            worlds[run.world] = {
                **run.notes,
                "steps": len(run.steps),
                "macro_recall_classified": macro_recall(table),
                "macro_recall_mode": macro_recall(confusion(run.steps, decided="mode")),
                "confusion_classified": table,
                "confusion_mode": confusion(run.steps, decided="mode"),
                "events": [
                    {
                        "scene": e.scene.value,
                        "start_s": round(e.start_s, 4),
                        "end_s": round(e.end_s, 4),
                        "classified_delay_s": e.classified_delay_s,
                        "mode_delay_s": e.mode_delay_s,
                    }
                    for e in events
                ],
                "perceive_steps": [_step_json(s) for s in run.steps],
            }
        sweeps = sweep_thresholds(pooled, scene=config.scene, speed_mps=speed)
        document["profiles"][profile] = {
            "worlds": worlds,
            "pooled": {
                "steps": len(pooled),
                "confusion_classified": confusion(pooled),
                "confusion_mode": confusion(pooled, decided="mode"),
                "macro_recall_classified": macro_recall(confusion(pooled)),
                "macro_recall_mode": macro_recall(confusion(pooled, decided="mode")),
                "delays": {
                    s.value: {
                        "classified": _delays(all_events, s, "classified_delay_s"),
                        "mode": _delays(all_events, s, "mode_delay_s"),
                    }
                    for s in EVENT_SCENES
                },
            },
            "centre_vs_geometry": _centre_bias(pooled),
            "sweep": [asdict(s) for s in sweeps],
        }
    return document


def write_study(out_dir: Path, document: Mapping[str, Any], *, plots: bool = True) -> list[Path]:
    """Write ``scenes.json`` and per profile ``confusion_<profile>.png``, ``sweep_<profile>.png``.

    Returns:
        The files written.
    """
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "scenes.json"
    # allow_nan=False: a NaN that slipped through is a bug, not a file to write.
    write_text_atomic(path, json.dumps(document, indent=1, allow_nan=False) + "\n")
    written = [path]
    if plots:
        from taunav.experiments.scenes_plots import write_scene_figures  # noqa: PLC0415

        written += write_scene_figures(out_dir, document)
    return written
