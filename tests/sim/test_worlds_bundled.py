"""The bundled worlds (taunav/sim/worlds/*.yaml): ids, starts, goals, centrelines, views.

The geometric checks are exact floor-plan computations; the last tests render the start view of
every world at a small resolution and count corner features, so a world whose walls the robot
cannot see features on fails here rather than in a navigation run.
"""

from __future__ import annotations

import itertools
import math
import re

import cv2
import numpy as np
import pytest
from scipy import ndimage

import taunav.sim
from taunav.sim import CameraConfig
from taunav.sim.geometry import footprint_clearance_m, obstacles_from_world
from taunav.sim.world import (
    Pose2D,
    TextureKind,
    World,
    bundled_world_ids,
    load_world,
    world_clearance_m,
)

#: DESIGN.md section 4, "Bundled world ids (contract)", and the soak runs' ring (issue #14).
DESIGN_IDS = {
    "corridor", "avenue", "small-turns", "l-turn", "bridge", "single-wall", "complex",
    "complex-realistic", "lab-corridor", "lab-turn", "lab-single-wall", "lab-u-turn",
    "central-obstacle", "ttt-single-feature", "loop",
}  # fmt: skip
MINE = sorted(DESIGN_IDS - {"corridor"})  # corridor.yaml has its own tests
NAVIGATION = sorted(DESIGN_IDS - {"ttt-single-feature", "loop"})
GOALS = sorted(DESIGN_IDS - {"loop"})  # the ring has none: its episodes end at the time limit
LENGTH_M, WIDTH_M = 0.51, 0.43  # Jackal footprint (DESIGN.md section 5)
HALF_WIDTH_M = WIDTH_M / 2.0


@pytest.fixture(scope="module")
def worlds() -> dict[str, World]:
    return {world_id: load_world(world_id) for world_id in sorted(DESIGN_IDS)}


def test_ids_are_exactly_the_design_list() -> None:
    assert set(bundled_world_ids()) == DESIGN_IDS


@pytest.mark.parametrize("world_id", sorted(DESIGN_IDS))
def test_loads_with_name_and_figure(worlds, world_id: str) -> None:
    world = worlds[world_id]
    assert world.name == world_id
    if world_id == "loop":  # not from the thesis: it says what it is for
        assert "soak" in world.description
        return
    # Each names the thesis figure it reproduces.
    assert re.search(r"\bfigs?\. \d", world.description), world.description


@pytest.mark.parametrize("world_id", sorted(DESIGN_IDS))
def test_start_clear_for_every_start_noise(worlds, world_id: str) -> None:
    # The start perturbation is uniform in a box: the footprint is convex and the extreme
    # offsets are the box's corners, so checking the 27 corner/centre combinations bounds it.
    world = worlds[world_id]
    obstacles = obstacles_from_world(world)
    noise = world.start_noise
    for dx, dy, dtheta in itertools.product((-1, 0, 1), repeat=3):
        pose = Pose2D(
            world.start.x_m + dx * noise.xy_m,
            world.start.y_m + dy * noise.xy_m,
            world.start.theta_rad + dtheta * noise.theta_rad,
        )
        clearance = footprint_clearance_m(obstacles, pose, length_m=LENGTH_M, width_m=WIDTH_M)
        assert clearance >= 0.2, (world_id, pose, clearance)


def _distance_to_polyline(point: np.ndarray, line: np.ndarray) -> float:
    a, b = line[:-1], line[1:]
    t = np.clip(np.sum((point - a) * (b - a), axis=1) / np.sum((b - a) ** 2, axis=1), 0.0, 1.0)
    return float(np.min(np.hypot(*(a + t[:, None] * (b - a) - point).T)))


@pytest.mark.parametrize("world_id", GOALS)
def test_goal_centreline_and_time_limit(worlds, world_id: str) -> None:
    world = worlds[world_id]
    assert world.goal is not None
    assert 0.8 <= world.goal.radius_m <= 1.0
    # The robot fits at the goal centre: its half-diagonal (0.335 m) is clear of everything.
    goal_clearance = float(world_clearance_m(world, (world.goal.x_m, world.goal.y_m)))
    assert goal_clearance > math.hypot(LENGTH_M, WIDTH_M) / 2.0
    line = np.asarray(world.centreline)
    assert line.shape[0] >= 2
    start = np.array([world.start.x_m, world.start.y_m])
    goal = np.array([world.goal.x_m, world.goal.y_m])
    # The path runs through the start and the goal, and begins and ends near them (it may
    # extend a little beyond, as the corridor's spans the whole corridor).
    assert _distance_to_polyline(start, line) <= 0.5
    assert _distance_to_polyline(goal, line) <= world.goal.radius_m
    assert np.hypot(*(line[0] - start)) <= 2.0
    assert np.hypot(*(line[-1] - goal)) <= 2.0
    length_m = float(np.sum(np.hypot(*np.diff(line, axis=0).T)))
    # Generous for 0.5 m/s: at least twice the driving time.
    assert world.time_limit_s >= 2.0 * length_m / 0.5


@pytest.mark.parametrize("world_id", [*NAVIGATION, "loop"])
def test_centreline_is_drivable(worlds, world_id: str) -> None:
    world = worlds[world_id]
    line = np.asarray(world.centreline)
    points = np.vstack(
        [
            np.linspace(a, b, max(2, int(np.hypot(*(b - a)) / 0.05)))
            for a, b in itertools.pairwise(line)
        ]
    )
    clearance = world_clearance_m(world, points)
    if world_id == "central-obstacle":
        # Its centreline is the corridor's and runs through the box by design: the box is the
        # only thing it meets, and the corridor leaves 1.2 m on each side of it.
        box = world.boxes[0]
        blocked = clearance < HALF_WIDTH_M + 0.25
        assert np.all(np.abs(points[blocked, 1] - box.center[1]) <= box.size_m[1] / 2 + 0.5)
        return
    assert float(clearance.min()) >= HALF_WIDTH_M + 0.25, world_id


@pytest.mark.parametrize("world_id", NAVIGATION)
def test_goal_reachable_from_start(worlds, world_id: str) -> None:
    # Free space for the robot's centre = points farther than its half-diagonal from every
    # surface, on a 0.1 m grid; the start and the goal must lie in one connected free region.
    world = worlds[world_id]
    reach = math.hypot(LENGTH_M, WIDTH_M) / 2.0 + 0.05
    start = np.array([world.start.x_m, world.start.y_m])
    goal = np.array([world.goal.x_m, world.goal.y_m])
    line = np.asarray(world.centreline)
    low = np.minimum(line.min(axis=0), np.minimum(start, goal)) - 4.0
    high = np.maximum(line.max(axis=0), np.maximum(start, goal)) + 4.0
    xs = np.arange(low[0], high[0], 0.1)
    ys = np.arange(low[1], high[1], 0.1)
    grid = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    free = (world_clearance_m(world, grid) > reach).reshape(len(xs), len(ys))
    labels, _ = ndimage.label(free)

    def cell(point: np.ndarray) -> int:
        i = int(np.argmin(np.abs(xs - point[0])))
        j = int(np.argmin(np.abs(ys - point[1])))
        return int(labels[i, j])

    assert cell(start) != 0
    assert cell(start) == cell(goal)


@pytest.mark.parametrize("world_id", MINE)
def test_walls_textured_floor_plain(worlds, world_id: str) -> None:
    world = worlds[world_id]
    assert world.floor is not None
    assert world.floor.texture.kind is TextureKind.UNIFORM  # no flow features on the ground
    kinds = {w.texture.kind for w in world.walls} | {p.texture.kind for p in world.pillars}
    if world_id == "ttt-single-feature":
        assert kinds == {TextureKind.UNIFORM}
        assert len(world.boxes) == 1  # the single feature
    else:
        assert TextureKind.UNIFORM not in kinds
    seeds = [
        s.texture.seed
        for s in (*world.walls, *world.pillars, *world.boxes)
        if s.texture.kind in {TextureKind.BERNOULLI, TextureKind.NOISE}
    ]
    assert len(seeds) == len(set(seeds))  # no two surfaces share a pattern


@pytest.mark.parametrize(
    ("world_id", "p"),
    [("small-turns", 0.03), ("l-turn", 0.05), ("single-wall", 0.05), ("complex", 0.05)],
)
def test_artificial_densities(worlds, world_id: str, p: float) -> None:
    # Thesis ch. 8: Bernoulli densities p = 0.03 (fig. 8.7) and 0.05 (figs. 8.8, 8.12, 8.13).
    assert {w.texture.p for w in worlds[world_id].walls} == {p}
    assert {w.texture.kind for w in worlds[world_id].walls} == {TextureKind.BERNOULLI}


def test_l_turn_matches_corridor_l_world(worlds) -> None:
    # corridor_L.world: wall centres at 5.731 and 8.581 (0.15 m thick): inner faces 2.70 m apart.
    walls = worlds["l-turn"].walls
    xs = sorted({round(p[0], 3) for w in walls[:2] for p in w.points[:2]})
    assert xs == [5.806, 8.506]


def test_single_wall_has_one_wall(worlds) -> None:
    assert len(worlds["single-wall"].walls) == 1
    assert len(worlds["lab-single-wall"].walls) == 1


def test_loop_is_a_closed_ring_2_8_m_wide_without_a_goal(worlds: dict[str, World]) -> None:
    world = worlds["loop"]
    assert world.goal is None
    assert world.time_limit_s == 3600.0  # benchmarks/soak.py's default hour
    line = np.asarray(world.centreline)
    assert line[0].tolist() == line[-1].tolist() == [world.start.x_m, world.start.y_m]
    # The outer wall (16 m x 12 m) and the inner block (10.4 m x 6.4 m) are the centreline's
    # rectangle (13.2 m x 9.2 m, all three centred on the origin) offset by 1.4 m out and in:
    # on the straights both walls are 1.4 m away, at the corners the outer ones (the inner
    # corner is 1.4 * sqrt(2) m off), so every centreline point is exactly 1.4 m from the
    # nearest surface.
    points = np.vstack([np.linspace(a, b, 50) for a, b in itertools.pairwise(line)])
    np.testing.assert_allclose(world_clearance_m(world, points), 1.4, atol=1e-9)
    # The ring goes round the origin, where benchmarks/soak.py counts laps: the centreline
    # turns through one full turn about it.
    angles = np.unwrap(np.arctan2(points[:, 1], points[:, 0]))
    assert angles[-1] - angles[0] == pytest.approx(2.0 * math.pi)


def test_lab_u_turn_turns_twice(worlds) -> None:
    line = np.asarray(worlds["lab-u-turn"].centreline)
    headings = np.degrees(np.arctan2(*np.diff(line, axis=0).T[::-1]))
    assert headings.tolist() == pytest.approx([90.0, 180.0, -90.0])  # two 90 deg left turns


# -- what the camera sees at the start ----------------------------------------------------------

SMALL = CameraConfig(width_px=188, height_px=120)


def _start_view(world_id: str) -> np.ndarray:
    env = taunav.sim.make(world_id, camera=SMALL)
    frame, _ = env.reset(seed=0)
    return frame


@pytest.fixture(scope="module")
def start_views() -> dict[str, np.ndarray]:
    return {world_id: _start_view(world_id) for world_id in MINE}


def _corners(frame: np.ndarray) -> int:
    corners = cv2.goodFeaturesToTrack(frame, maxCorners=400, qualityLevel=0.05, minDistance=3)
    return 0 if corners is None else len(corners)


@pytest.mark.parametrize("world_id", sorted(set(MINE) - {"ttt-single-feature"}))
def test_start_view_has_features(start_views, world_id: str) -> None:
    frame = start_views[world_id]
    assert frame.shape == (120, 188)
    assert float(np.std(frame)) > 10.0
    # A blank wall gives none (see the single-feature world); the sparse lab walls about 10-15
    # at this resolution, the artificial and realistic worlds many more.
    assert _corners(frame) >= 10, world_id


def test_single_feature_view_is_nearly_blank(start_views) -> None:
    # Walls, floor and ceiling share one gray: the only corners are the small dark box's.
    frame = start_views["ttt-single-feature"]
    count = _corners(frame)
    assert 1 <= count <= 12
