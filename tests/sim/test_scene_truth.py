"""The geometric scene labels (taunav.sim.scene_truth) on hand-built floor plans.

Speed 0.5 m/s throughout: the object horizon (3 s) is 1.5 m, the turn horizon (6 s) 3 m; the
side range is 4 m. The robot is 0.43 m wide, so the path is 0.43 / 2 + 0.1 = 0.315 m each side.
"""

from __future__ import annotations

import math

import pytest

from taunav.errors import ConfigError
from taunav.sim.scene_truth import SceneProbe, TruthConfig, TruthScene, label_scene
from taunav.sim.world import Box, Pillar, Pose2D, Texture, TextureKind, Wall, World

TEX = Texture(TextureKind.UNIFORM)
NORTH = math.pi / 2
V = 0.5


def wall(*points: tuple[float, float]) -> Wall:
    return Wall(points, TEX)


def world(*walls: Wall, boxes: tuple[Box, ...] = (), pillars: tuple[Pillar, ...] = ()) -> World:
    return World("t", "test", Pose2D(0.0, 0.0, NORTH), walls=walls, boxes=boxes, pillars=pillars)


# A corridor 2 m wide (x in [-1, 1]) running north from y = -5 to y = 20.
CORRIDOR = (wall((-1.0, -5.0), (-1.0, 20.0)), wall((1.0, -5.0), (1.0, 20.0)))


def label(w: World, x: float, y: float, theta: float = NORTH) -> TruthScene:
    return label_scene(w, Pose2D(x, y, theta), speed_mps=V, robot_width_m=0.43).scene


def test_corridor_single_walls_and_open() -> None:
    assert label(world(*CORRIDOR), 0.0, 0.0) is TruthScene.CORRIDOR
    # Off-centre the far wall is 1.8 m away: still within the 4 m side range.
    assert label(world(*CORRIDOR), 0.8, 0.0) is TruthScene.CORRIDOR
    assert label(world(CORRIDOR[0]), 0.0, 0.0) is TruthScene.SINGLE_WALL_LEFT
    assert label(world(CORRIDOR[1]), 0.0, 0.0) is TruthScene.SINGLE_WALL_RIGHT
    # A wall 4.5 m to the left is beyond the side range: nothing beside the path.
    assert label(world(wall((-4.5, -5.0), (-4.5, 20.0))), 0.0, 0.0) is TruthScene.OPEN


def test_side_probes_reach_ahead_but_not_past_3_m() -> None:
    # The left wall starts 2.9 m ahead: the probe at 2.5 m misses it, the one at 3 m finds it.
    walls = (wall((-1.0, 2.9), (-1.0, 20.0)), CORRIDOR[1])
    assert label(world(*walls), 0.0, 0.0) is TruthScene.CORRIDOR
    walls = (wall((-1.0, 3.1), (-1.0, 20.0)), CORRIDOR[1])
    assert label(world(*walls), 0.0, 0.0) is TruthScene.SINGLE_WALL_RIGHT


def test_turn_dead_end_by_the_wall_ahead() -> None:
    # An L turn to the left: end wall at y = 10, the left wall stops at y = 8 (opening 2 m).
    l_turn = (wall((-1.0, -5.0), (-1.0, 8.0), (-20.0, 8.0)),
              wall((1.0, -5.0), (1.0, 10.0), (-20.0, 10.0)))  # fmt: skip
    # 3.5 m before the end wall (> 3 m): still a corridor; 2.5 m: the turn.
    assert label(world(*l_turn), 0.0, 6.5) is TruthScene.CORRIDOR
    assert label(world(*l_turn), 0.0, 7.5) is TruthScene.TURN_LEFT
    mirrored = tuple(Wall(tuple((-x, y) for x, y in w.points), TEX) for w in l_turn)
    assert label(world(*mirrored), 0.0, 7.5) is TruthScene.TURN_RIGHT
    closed = (*CORRIDOR, wall((-1.0, 10.0), (1.0, 10.0)))
    assert label(world(*closed), 0.0, 7.5) is TruthScene.DEAD_END
    # A T junction closed 30 m to the left and 5 m to the right: both beyond the 4 m side
    # range, so both open; the side probe that reaches farther wins (left).
    t_junction = (wall((-1.0, -5.0), (-1.0, 8.0), (-30.0, 8.0), (-30.0, 10.0)),
                  wall((1.0, -5.0), (1.0, 8.0), (5.0, 8.0), (5.0, 10.0)),
                  wall((-30.0, 10.0), (5.0, 10.0)))  # fmt: skip
    assert label(world(*t_junction), 0.0, 7.5) is TruthScene.TURN_LEFT
    t_mirrored = tuple(Wall(tuple((-x, y) for x, y in w.points), TEX) for w in t_junction)
    assert label(world(*t_mirrored), 0.0, 7.5) is TruthScene.TURN_RIGHT


def test_object_in_the_path_within_3_s() -> None:
    def box_at(y: float, x: float = 0.0) -> tuple[Box, ...]:
        return (Box((x, y), (0.4, 0.4), TEX),)

    # Box face at y - 0.2: 1.4 m ahead (<= 1.5 m) is an obstacle, 1.6 m is not.
    assert label(world(*CORRIDOR, boxes=box_at(1.6)), 0.0, 0.0) is TruthScene.OBSTACLE
    assert label(world(*CORRIDOR, boxes=box_at(1.8)), 0.0, 0.0) is TruthScene.CORRIDOR
    # Beside the path: the box's near edge at x = 0.5 - 0.2 = 0.3 < 0.315 m is in it, 0.35 not.
    assert label(world(*CORRIDOR, boxes=box_at(1.0, 0.5)), 0.0, 0.0) is TruthScene.OBSTACLE
    assert label(world(*CORRIDOR, boxes=box_at(1.0, 0.55)), 0.0, 0.0) is TruthScene.CORRIDOR
    pillar = (Pillar((0.0, 1.2), 0.1, TEX),)
    assert label(world(*CORRIDOR, pillars=pillar), 0.0, 0.0) is TruthScene.OBSTACLE
    # Behind a wall across the path the box is not seen (the wall at 1 m makes a dead end).
    closed = (*CORRIDOR, wall((-1.0, 1.0), (1.0, 1.0)))
    assert label(world(*closed, boxes=box_at(1.4)), 0.0, 0.0) is TruthScene.DEAD_END


def test_distances_reported_and_horizons_configurable() -> None:
    w = world(*CORRIDOR, wall((-1.0, 10.0), (1.0, 10.0)))
    probe = SceneProbe(w, robot_width_m=0.43)
    result = probe.label(Pose2D(0.0, 0.0, NORTH), speed_mps=V)
    assert result.front_wall_m == pytest.approx(10.0)
    assert result.left_m == pytest.approx(1.0)
    assert result.object_m == math.inf
    # At 2 m/s the 6 s turn horizon is 12 m: the end wall 10 m ahead is a dead end.
    assert probe.label(Pose2D(0.0, 0.0, NORTH), speed_mps=2.0).scene is TruthScene.DEAD_END
    far = SceneProbe(w, robot_width_m=0.43, config=TruthConfig(turn_horizon_s=21.0))
    assert far.label(Pose2D(0.0, 0.0, NORTH), speed_mps=V).scene is TruthScene.DEAD_END
    with pytest.raises(ConfigError, match="speed_mps"):
        probe.label(Pose2D(0.0, 0.0, NORTH), speed_mps=0.0)
    with pytest.raises(ConfigError, match="side_range_m"):
        TruthConfig(side_range_m=-1.0)
    with pytest.raises(ConfigError, match="path_rays"):
        TruthConfig(path_rays=1)
