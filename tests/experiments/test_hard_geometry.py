"""CI-sized closed loop of a bend sharper than the camera's view (issue 15 item 2).

A 120 degree bend in a 2.2 m corridor through a 90 degree camera: at the corner the whole view
is the wall beyond it, and only the opening seen earlier (``scene.opening_memory_s``) says
which way to turn. The full study is ``examples/sweeps/hard-geometry.yaml``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from taunav.config import run_config
from taunav.control.scene import Scene
from taunav.experiments.episode import run_episode
from taunav.experiments.families import BendFamily

if TYPE_CHECKING:
    from taunav.viewer.observer import ObservedFrame

CAMERA = {"camera.width_px": 376, "camera.height_px": 240, "camera.rate_hz": 30,
          "camera.hfov_deg": 90}  # fmt: skip


class InPlace:
    """Frames whose command turned the robot in place."""

    def __init__(self) -> None:
        self.turns: list[tuple[float, float]] = []

    def start(self, **_: Any) -> None:
        """Nothing to set up."""

    def frame(self, frame: ObservedFrame) -> None:
        """Keep the in-place turns and their direction."""
        command = frame.command
        in_place = command.speed_mps == 0.0 and command.yaw_rate_radps != 0.0
        if in_place and frame.step.mode in (Scene.TURN_LEFT, Scene.TURN_RIGHT):
            self.turns.append((frame.stamp_s, command.yaw_rate_radps))


def test_a_120_degree_bend_needs_the_remembered_opening() -> None:
    world = BendFamily(width_m=2.2, bend_deg=120).world()
    turns = InPlace()
    metrics = run_episode(world, seed=0, config=run_config(CAMERA), observer=turns, plots=False)
    assert metrics.outcome == "goal"
    # The corner was turned in place, to the left (the bend's side), and never to the right.
    assert turns.turns
    assert all(rate > 0.0 for _, rate in turns.turns)
    # Without the memory the corridor law drives into the wall beyond the corner (0 of 3 in
    # the study at this camera and speed).
    off = run_config({**CAMERA, "scene.opening_memory_s": 0.0})
    assert run_episode(world, seed=0, config=off, plots=False).outcome == "collision"
