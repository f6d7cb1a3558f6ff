"""Closed-loop acceptance: the bundled worlds, and worlds nobody tuned for.

Each case is a whole episode through the renderer, the tracker, the Sense-Perceive-Act
controller and the robot, at 376x240 and 30 Hz. A few fast cases run in CI and guard what the
controller was tuned against (the obstacle S-curve, the speed scaling, the bend's end wall
that must not be taken for an obstacle); the full matrix is ``slow`` (``pytest -m slow
tests/experiments/test_acceptance.py``, about 10 minutes on two cores with ``-n 2``). The issue's
measured acceptance runs at full resolution (``taunav suite --seeds 10``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import pytest

from taunav.experiments.episode import run_config, run_episode
from taunav.experiments.families import BendFamily, CorridorFamily
from taunav.experiments.suite import navigation_world_ids
from taunav.sim.world import load_world, world_from_dict, world_to_dict

if TYPE_CHECKING:
    from taunav.sim.world import World

HALF_RES = {"camera.width_px": 376, "camera.height_px": 240, "camera.rate_hz": 30.0}
NAVIGATION = sorted(navigation_world_ids())


def _box_world(*, x_m: float, size_m: float) -> World:
    """central-obstacle with its box moved sideways and resized (walls and textures kept)."""
    data: dict[str, Any] = world_to_dict(load_world("central-obstacle"))
    box = data["boxes"][0]
    data["boxes"] = [{**box, "center": [x_m, box["center"][1]], "size_m": [size_m, size_m]}]
    data["name"] = f"central-obstacle-x{x_m:g}-s{size_m:g}"
    return world_from_dict(data)


def _drive(world: str | World, *, seed: int, **overrides: Any) -> Any:
    metrics = run_episode(world, seed=seed, config=run_config({**HALF_RES, **overrides}))
    assert not metrics.collided, f"collision at {metrics.time_s:.1f} s"
    assert metrics.success, f"goal not reached in {metrics.time_s:.1f} s"
    return metrics


# -- in CI -------------------------------------------------------------------------------------


def test_central_obstacle_is_passed_with_room_to_spare() -> None:
    metrics = _drive("central-obstacle", seed=2)
    assert metrics.min_clearance_m > 0.1  # the S-curve ends 0.75 m beside the 0.6 m box


def test_bend_end_wall_at_1_mps_is_a_turn_not_an_obstacle() -> None:
    # At 1 m/s the end wall of a 2.2 m bend is seen 3.4 s ahead, before the opening: taken for
    # an obstacle, the S-curve turned the robot back into it.
    _drive(BendFamily(width_m=2.2, bend_deg=90.0).world(), seed=0, **{"robot.speed_mps": 1.0})


def test_narrow_corridor_at_1_mps_has_no_phantom_obstacle() -> None:
    # The centre of a 2 m corridor at 1 m/s reads 2.4 s now and then with balanced sides;
    # taking it for an obstacle sent the robot into the wall.
    _drive(CorridorFamily(width_m=2.0).world(), seed=0, **{"robot.speed_mps": 1.0})


def test_slow_robot_through_a_narrow_bend() -> None:
    # At 0.3 m/s with a 90-degree camera the unscaled gains alternated +-1 rad/s between
    # cycles (a saturated limit cycle) and the robot hit the bend's inner corner.
    _drive(BendFamily(width_m=2.2, bend_deg=90.0).world(), seed=0,
           **{"robot.speed_mps": 0.3, "camera.hfov_deg": 90.0})  # fmt: skip


# -- slow: the matrix --------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("world_id", NAVIGATION)
def test_bundled_world(world_id: str, seed: int) -> None:
    _drive(world_id, seed=seed)


@pytest.mark.slow
@pytest.mark.parametrize("speed_mps", [0.3, 0.5, 0.75, 1.0])
@pytest.mark.parametrize(("width_m", "bend_deg"), [(2.2, 45.0), (2.2, 90.0), (3.2, 90.0),
                                                    (3.2, 110.0)])  # fmt: skip
def test_generated_bend(width_m: float, bend_deg: float, speed_mps: float) -> None:
    _drive(BendFamily(width_m=width_m, bend_deg=bend_deg).world(), seed=0,
           **{"robot.speed_mps": speed_mps})  # fmt: skip


# Strict: the episodes are seeded and deterministic, so a miss that starts passing is news.
_MISS = pytest.mark.xfail(reason="known miss, see SceneConfig.obstacle_inner_ratio", strict=True)
_OBSTACLES = [
    (0.0, 0.4, 0.5), (0.0, 0.4, 1.0), (-0.3, 0.6, 0.5), (-0.3, 0.6, 1.0), (0.35, 0.6, 0.5),
    # A box 0.35 m right of the centre line at 1 m/s is seen 3 m ahead, where the inner pair
    # barely tells the sides apart; a 0.9 m box fills the inner regions: not found.
    pytest.param(0.35, 0.6, 1.0, marks=_MISS),
    pytest.param(0.0, 0.9, 0.5, marks=_MISS),
    pytest.param(0.0, 0.9, 1.0, marks=_MISS),
]  # fmt: skip


@pytest.mark.slow
@pytest.mark.parametrize(("x_m", "size_m", "speed_mps"), _OBSTACLES)
def test_other_obstacles(x_m: float, size_m: float, speed_mps: float) -> None:
    _drive(_box_world(x_m=x_m, size_m=size_m), seed=1, **{"robot.speed_mps": speed_mps})
