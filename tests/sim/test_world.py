"""World files: loading, validation messages, geometry helpers (taunav.sim.world)."""

from __future__ import annotations

import math
import re
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.errors import InputError, WorldError
from taunav.sim.world import (
    START_CLEARANCE_M,
    Box,
    Pillar,
    Pose2D,
    Texture,
    TextureKind,
    Wall,
    World,
    box_corners,
    bundled_world_ids,
    load_world,
    random_start,
    world_circles,
    world_clearance_m,
    world_from_dict,
    world_segments,
    world_to_dict,
)

# The reference implementation's Gazebo worlds, shipped with the tests (see tests/data/README.md).
GAZEBO = Path(__file__).resolve().parent.parent / "data" / "gazebo-worlds"

# The example of DESIGN.md section 4, verbatim (its start at (0, 0) is 1 m from both walls).
DESIGN_EXAMPLE = """
name: l-turn
description: 90 degree left turn, Bernoulli walls p=0.05 (thesis fig. 8.8)
walls:                      # vertical walls along floor-plan polylines, metres
  - points: [[1.0, -1.0], [1.0, 12.0], [-10.0, 12.0]]
    height_m: 2.5           # default 2.5
    texture: {kind: bernoulli, p: 0.05, cell_m: 0.08, seed: 1}
  - points: [[-1.0, -1.0], [-1.0, 10.0], [-10.0, 10.0]]
    texture: {kind: bernoulli, p: 0.05, seed: 2}
pillars:                    # vertical cylinders: trees, columns, posts
  - {center: [3.0, 4.0], radius_m: 0.2, height_m: 4.0, texture: {kind: noise, seed: 3}}
boxes:                      # obstacles, rectangles in plan
  - {center: [0.0, 6.0], size_m: [0.5, 0.5], yaw_deg: 0, height_m: 1.0,
     texture: {kind: bernoulli, p: 0.1, seed: 4}}
floor: {texture: {kind: uniform, gray: 90}}     # optional
ceiling: null                                     # optional; null = open sky
start: {x: 0.0, y: 0.0, theta_deg: 90}
start_noise: {xy_m: 0.2, theta_deg: 10}          # per-seed perturbation of start
goal: {x: -8.0, y: 11.0, radius_m: 1.0}
centreline: [[0.0, 0.0], [0.0, 11.0], [-10.0, 11.0]]   # optional, for centring metrics
time_limit_s: 120
"""


def _minimal(**changes: object) -> dict[str, object]:
    data: dict[str, object] = {
        "name": "t",
        "walls": [
            {"points": [[-1.0, -1.0], [-1.0, 5.0]], "texture": {"kind": "uniform", "gray": 50}},
            {"points": [[1.0, -1.0], [1.0, 5.0]], "texture": {"kind": "bernoulli", "p": 0.05}},
        ],
        "start": {"x": 0.0, "y": 0.0, "theta_deg": 90.0},
    }
    data.update(changes)
    return data


def _error(data: object, source: str = "w.yaml") -> str:
    with pytest.raises(WorldError) as info:
        world_from_dict(data, source=source)  # type: ignore[arg-type]
    return str(info.value)


# -- bundled worlds -----------------------------------------------------------------------------


def test_bundled_ids_are_sorted_and_include_corridor() -> None:
    ids = bundled_world_ids()
    assert list(ids) == sorted(ids)
    assert "corridor" in ids


def test_corridor_matches_the_reference_gazebo_world() -> None:
    world = load_world("corridor")
    assert world.source == "corridor.yaml"
    # tests/data/gazebo-worlds/corridor.world: 0.15 m thick walls centred at x = +-1.925,
    # six 3 m segments every 2.85 m centred from y = -7.125 to 7.125, so inner faces at
    # x = +-(1.925 - 0.075) = +-1.85 and ends at y = +-(7.125 + 1.5) = +-8.625.
    segments = world_segments(world)
    assert segments.shape == (2, 4)
    assert sorted(abs(segments[:, 0])) == [1.85, 1.85]
    assert np.allclose(np.sort(np.abs(segments[:, [1, 3]]).ravel()), 8.625)
    for wall in world.walls:
        assert wall.height_m == 2.5
        assert wall.texture.kind is TextureKind.BERNOULLI
        assert wall.texture.p == 0.05
    assert world.walls[0].texture.seed != world.walls[1].texture.seed
    assert world.start.theta_rad == pytest.approx(math.pi / 2)
    assert world.goal is not None
    assert world.goal.y_m > world.start.y_m + 10.0
    assert world.start_noise.xy_m > 0.0
    assert world.centreline is not None
    assert world.time_limit_s > 0.0


def test_corridor_reference_file_has_the_wall_layout_we_copied() -> None:
    text = (GAZEBO / "corridor.world").read_text(encoding="utf-8")
    assert text.count("<size>3 0.15 2.5</size>") == 24  # 12 walls, visual + collision each
    for y in ("7.125", "4.275", "1.425"):
        assert f"1.925 {y} 0 0 -0 1.5708" in text
        assert f"-1.925 -{y} 0 0 0 -1.5708" in text


def test_unknown_bundled_id_suggests_the_nearest() -> None:
    with pytest.raises(WorldError, match="did you mean 'corridor'"):
        load_world("corridr")


def test_missing_file_is_named(tmp_path: Path) -> None:
    path = tmp_path / "nope.yaml"
    with pytest.raises(WorldError, match=re.escape("nope.yaml: no such world file")):
        load_world(path)
    with pytest.raises(WorldError, match="did you mean the bundled world 'corridor'"):
        load_world(tmp_path / "corridor.yaml")


# -- the DESIGN.md example ----------------------------------------------------------------------


def test_design_example_loads_with_degrees_converted(tmp_path: Path) -> None:
    path = tmp_path / "l-turn.yaml"
    path.write_text(DESIGN_EXAMPLE, encoding="utf-8")
    world = load_world(path)
    assert world.name == "l-turn"
    assert world.source == str(path)
    assert len(world.walls) == 2
    assert world.walls[1].height_m == 2.5  # the default
    assert world.walls[1].texture.cell_m == 0.08  # the default
    assert world.walls[0].texture == Texture(TextureKind.BERNOULLI, p=0.05, cell_m=0.08, seed=1)
    assert world.pillars == (Pillar((3.0, 4.0), 0.2, Texture(TextureKind.NOISE, seed=3), 4.0),)
    assert world.boxes[0].yaw_rad == 0.0
    assert world.boxes[0].size_m == (0.5, 0.5)
    assert world.floor is not None
    assert world.floor.texture == Texture(TextureKind.UNIFORM, gray=90)
    assert world.ceiling is None
    assert world.start == Pose2D(0.0, 0.0, math.pi / 2)
    assert world.start_noise.theta_rad == pytest.approx(math.radians(10.0))
    assert world.goal is not None
    assert (world.goal.x_m, world.goal.y_m, world.goal.radius_m) == (-8.0, 11.0, 1.0)
    assert world.centreline == ((0.0, 0.0), (0.0, 11.0), (-10.0, 11.0))
    assert world.time_limit_s == 120.0


def test_design_example_round_trips_through_world_to_dict() -> None:
    world = world_from_dict(yaml.safe_load(DESIGN_EXAMPLE), source="l-turn.yaml")
    data = world_to_dict(world)
    again = world_from_dict(yaml.safe_load(yaml.safe_dump(data)), source="l-turn.yaml")
    assert again == world


@settings(max_examples=30, deadline=None)
@given(
    p=st.floats(0.0, 1.0),
    cell_m=st.floats(0.01, 1.0),
    seed=st.integers(0, 2**31),
    half_width_m=st.floats(0.7, 5.0),
    theta_deg=st.floats(-180.0, 180.0),
    yaw_deg=st.floats(-90.0, 90.0),
)
def test_random_worlds_round_trip(
    p: float, cell_m: float, seed: int, half_width_m: float, theta_deg: float, yaw_deg: float
) -> None:
    texture = {"kind": "bernoulli", "p": p, "cell_m": cell_m, "seed": seed}
    data = _minimal(
        walls=[
            {"points": [[-half_width_m, -5.0], [-half_width_m, 5.0]], "texture": texture},
            {"points": [[half_width_m, -5.0], [half_width_m, 5.0]], "texture": texture},
        ],
        boxes=[{"center": [0.0, 4.0], "size_m": [0.4, 0.3], "yaw_deg": yaw_deg}],
        start={"x": 0.0, "y": 0.0, "theta_deg": theta_deg},
    )
    world = world_from_dict(data)
    again = world_from_dict(world_to_dict(world))
    assert again.walls == world.walls
    assert again.start.theta_rad == pytest.approx(world.start.theta_rad, abs=1e-12)
    assert again.boxes[0].yaw_rad == pytest.approx(world.boxes[0].yaw_rad, abs=1e-12)


def test_image_texture_path_is_resolved_against_the_world_file(tmp_path: Path) -> None:
    import cv2  # noqa: PLC0415

    (tmp_path / "img").mkdir()
    cv2.imwrite(str(tmp_path / "img" / "poster.png"), np.full((8, 8), 77, np.uint8))
    text = DESIGN_EXAMPLE.replace(
        "{kind: bernoulli, p: 0.05, seed: 2}", "{kind: image, path: img/poster.png, width_m: 2.0}"
    )
    path = tmp_path / "w.yaml"
    path.write_text(text, encoding="utf-8")
    texture = load_world(path).walls[1].texture
    assert texture.kind is TextureKind.IMAGE
    assert texture.path == str(tmp_path / "img" / "poster.png")
    assert texture.width_m == 2.0


# -- validation messages name the file and the field ----------------------------------------------


def test_bad_probability_names_file_and_field() -> None:
    data = _minimal()
    data["walls"][1]["texture"]["p"] = 1.5  # type: ignore[index]
    message = _error(data, source="corridor.yaml")
    assert message == "corridor.yaml: walls[1].texture.p: expected a number in [0, 1], got 1.5"


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"wals": []}, "w.yaml: wals: unknown key; did you mean 'walls'?"),
        (
            {"start": {"x": 0.0, "y": 0.0, "theta": 90}},
            "start.theta: unknown key; did you mean 'theta_deg'?",
        ),
        ({"goal": {"x": 0.0}}, "w.yaml: goal.y: missing required field"),
        ({"time_limit_s": -1.0}, "w.yaml: time_limit_s: expected a number > 0, got -1.0"),
        ({"time_limit_s": float("nan")}, "w.yaml: time_limit_s: expected a number > 0, got nan"),
        ({"start": {"x": float("inf"), "y": 0.0}}, "w.yaml: start.x: expected a number, got inf"),
        ({"start": {"x": True, "y": 0.0}}, "w.yaml: start.x: expected a number, got True"),
        ({"start": {"x": "0", "y": 0.0}}, "w.yaml: start.x: expected a number, got '0'"),
        ({"start_noise": {"xy_m": -0.1}}, "w.yaml: start_noise.xy_m: expected a number >= 0"),
        (
            {"pillars": [{"center": [0.0, 3.0], "radius_m": 0.0}]},
            "w.yaml: pillars[0].radius_m: expected a number > 0, got 0.0",
        ),
        (
            {"boxes": [{"center": [0.0, 3.0], "size_m": [0.5, -1.0]}]},
            "w.yaml: boxes[0].size_m: expected two sizes > 0",
        ),
        (
            {"ceiling": {"height_m": 0.0}},
            "w.yaml: ceiling.height_m: expected a number > 0, got 0.0",
        ),
        ({"floor": {"height_m": 1.0}}, "w.yaml: floor.height_m: unknown key"),
        ({"description": 5}, "w.yaml: description: expected a string, got 5"),
        ({"centreline": [[0.0, 0.0]]}, "w.yaml: centreline: expected a list of at least 2 points"),
    ],
)
def test_bad_top_level_values(change: dict[str, object], expected: str) -> None:
    assert expected in _error(_minimal(**change))


@pytest.mark.parametrize(
    ("texture", "expected"),
    [
        (
            {"kind": "bernouli"},
            (
                "walls[0].texture.kind: expected one of bernoulli, uniform, checker, noise, "
                "image, got 'bernouli'; did you mean 'bernoulli'?"
            ),
        ),
        (
            {"kind": "bernoulli", "cel_m": 0.1},
            "walls[0].texture.cel_m: unknown key; did you mean 'cell_m'?",
        ),
        (
            {"kind": "uniform", "p": 0.1},
            "walls[0].texture.p: not used by kind 'uniform' (used by bernoulli)",
        ),
        (
            {"kind": "uniform", "gray": 300},
            "walls[0].texture.gray: expected an integer in [0, 255], got 300",
        ),
        (
            {"kind": "uniform", "gray": 1.5},
            "walls[0].texture.gray: expected an integer in [0, 255], got 1.5",
        ),
        (
            {"kind": "bernoulli", "p": -0.1},
            "walls[0].texture.p: expected a number in [0, 1], got -0.1",
        ),
        (
            {"kind": "bernoulli", "cell_m": 0},
            "walls[0].texture.cell_m: expected a number > 0, got 0",
        ),
        ({"kind": "noise", "seed": -1}, "walls[0].texture.seed: expected an integer >= 0, got -1"),
        ({"p": 0.1}, "walls[0].texture.kind: missing required field"),
        ({"kind": "image", "path": "missing.png"}, "walls[0].texture.path: no such image file"),
    ],
)
def test_bad_textures(texture: dict[str, object], expected: str) -> None:
    data = _minimal()
    data["walls"][0]["texture"] = texture  # type: ignore[index]
    message = _error(data)
    assert message.startswith("w.yaml: ")
    assert expected in message


@pytest.mark.parametrize(
    ("points", "expected"),
    [
        (
            [[2.0, 0.0], [2.0, 0.0], [3.0, 1.0]],
            "walls[0].points: segment 0 from [2.0, 0.0] to [2.0, 0.0] has zero length",
        ),
        (
            [[2.0, 0.0], [4.0, 2.0], [4.0, 0.0], [2.0, 2.0]],
            "walls[0].points: segments 0 and 2 intersect",
        ),
        (
            [[2.0, 0.0], [4.0, 0.0], [3.0, 0.0]],
            "walls[0].points: segments 0 and 1 fold back onto each other",
        ),
        ([[2.0, 0.0]], "walls[0].points: expected a list of at least 2 points"),
        ([[2.0, 0.0], [2.0, float("nan")]], "walls[0].points: expected finite numbers"),
        (
            [[2.0, 0.0, 1.0], [3.0, 0.0, 1.0]],
            "walls[0].points: expected a list of at least 2 points [x, y]",
        ),
    ],
)
def test_bad_wall_geometry(points: list[list[float]], expected: str) -> None:
    data = _minimal()
    data["walls"][0]["points"] = points  # type: ignore[index]
    assert expected in _error(data)


def test_closed_polyline_is_not_self_intersecting() -> None:
    square = [[2.0, 2.0], [4.0, 2.0], [4.0, 4.0], [2.0, 4.0], [2.0, 2.0]]
    world = world_from_dict(_minimal(walls=[{"points": square}]))
    assert world.walls[0].closed
    assert world.walls[0].length_m == 8.0


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        ({"name": ""}, "w.yaml: name: expected a non-empty string"),
        ({"walls": [], "pillars": [], "boxes": []}, "w.yaml: walls: expected at least one surface"),
    ],
)
def test_missing_essentials(change: dict[str, object], expected: str) -> None:
    assert expected in _error(_minimal(**change))


@pytest.mark.parametrize("key", ["name", "start"])
def test_required_top_level_keys(key: str) -> None:
    data = _minimal()
    del data[key]
    assert _error(data) == f"w.yaml: {key}: missing required field"


@pytest.mark.parametrize(
    ("change", "expected"),
    [
        # Start on the left wall's line x = -1.
        (
            {"start": {"x": -1.0, "y": 2.0}},
            "w.yaml: start: (x, y) = (-1, 2) is 0.00 m from walls[0]",
        ),
        ({"start": {"x": -0.8, "y": 2.0}}, "is 0.20 m from walls[0]; expected at least 0.3 m"),
        (
            {"boxes": [{"center": [0.0, 0.0], "size_m": [1.2, 1.2]}]},
            "w.yaml: start: (x, y) = (0, 0) is inside boxes[0]",
        ),
        (
            {"pillars": [{"center": [0.1, 0.1], "radius_m": 0.5}]},
            "w.yaml: start: (x, y) = (0, 0) is inside pillars[0]",
        ),
    ],
)
def test_start_needs_clearance(change: dict[str, object], expected: str) -> None:
    assert expected in _error(_minimal(**change))


def test_start_clearance_boundary() -> None:
    # Walls at x = +-1: a start 0.3 m from the right wall (x = 0.7) is just allowed.
    assert world_from_dict(_minimal(start={"x": 1.0 - START_CLEARANCE_M, "y": 0.0}))
    assert "0.29 m" in _error(_minimal(start={"x": 0.71, "y": 0.0}))


def test_yaml_problems(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("name: t\nname: u\n", encoding="utf-8")
    with pytest.raises(
        WorldError, match=r"bad\.yaml:2:1: key 'name' appears twice \(lines 1 and 2\)"
    ):
        load_world(path)
    path.write_text("name: t\nstart:\n  x: 0\n  y: 0\n  x: 1\n", encoding="utf-8")
    with pytest.raises(WorldError, match=r"bad\.yaml:5:3: key 'x' appears twice \(lines 3 and 5\)"):
        load_world(path)
    path.write_text("name: [unclosed\n", encoding="utf-8")
    with pytest.raises(WorldError, match=r"bad\.yaml:\d+:\d+: not valid YAML"):
        load_world(path)
    path.write_text("- a\n- b\n", encoding="utf-8")
    with pytest.raises(WorldError, match=r"bad.yaml: expected a mapping"):
        load_world(path)
    path.write_text("", encoding="utf-8")
    with pytest.raises(WorldError, match=r"bad.yaml: the file is empty"):
        load_world(path)
    path.write_text("!!python/object/apply:os.system ['true']\n", encoding="utf-8")
    with pytest.raises(WorldError, match="not valid YAML"):  # the safe loader refuses objects
        load_world(path)


def test_dataclasses_validate_direct_construction() -> None:
    with pytest.raises(WorldError, match=r"Texture.p: expected a number in \[0, 1\], got 2"):
        Texture(TextureKind.BERNOULLI, p=2)
    with pytest.raises(WorldError, match=r"Wall.points: segment 0 .* zero length"):
        Wall(((0.0, 0.0), (0.0, 0.0)), Texture(TextureKind.UNIFORM))
    with pytest.raises(WorldError, match=r"World.walls: expected at least one surface"):
        World("empty", "", Pose2D(0.0, 0.0, 0.0))
    with pytest.raises(InputError, match=r"Pose2D.theta_rad: expected a finite number"):
        Pose2D(0.0, 0.0, math.nan)  # a base type (taunav.types): an input error


# -- geometry helpers ---------------------------------------------------------------------------


def _square_box_world() -> World:
    return world_from_dict(
        _minimal(
            boxes=[{"center": [0.0, 3.0], "size_m": [1.0, 0.5], "yaw_deg": 90.0}],
            pillars=[{"center": [0.0, -0.6], "radius_m": 0.1}],
        )
    )


def test_segments_and_circles() -> None:
    world = _square_box_world()
    segments = world_segments(world)
    assert segments.shape == (2 + 4, 4)
    assert segments[0].tolist() == [-1.0, -1.0, -1.0, 5.0]
    # A 1.0 x 0.5 box turned by 90 deg spans 0.5 in x and 1.0 in y around (0, 3).
    corners = box_corners(world.boxes[0])
    assert np.allclose(corners.min(axis=0), [-0.25, 2.5])
    assert np.allclose(corners.max(axis=0), [0.25, 3.5])
    assert np.allclose(segments[2:, :2], corners)
    assert np.allclose(segments[2:, 2:], np.roll(corners, -1, axis=0))
    assert world_circles(world).tolist() == [[0.0, -0.6, 0.1]]


def test_clearance_pins() -> None:
    world = _square_box_world()
    # (0, 0): walls at 1 m, box side y = 2.5 at 2.5 m, pillar surface at 0.6 - 0.1 = 0.5 m.
    assert float(world_clearance_m(world, [0.0, 0.0])) == pytest.approx(0.5)
    # Inside the box, 0.1 m from its side x = 0.25: negative.
    assert float(world_clearance_m(world, [0.15, 3.0])) == pytest.approx(-0.1)
    values = world_clearance_m(world, [[0.5, 1.0], [0.0, -0.6]])
    assert values.tolist() == pytest.approx([0.5, -0.1])
    with pytest.raises(WorldError, match="points_xy"):
        world_clearance_m(world, [[math.nan, 0.0]])


def test_random_start_is_seeded_and_bounded() -> None:
    world = load_world("corridor")
    first = random_start(world, np.random.default_rng(7))
    assert first == random_start(world, np.random.default_rng(7))
    poses = [random_start(world, np.random.default_rng(seed)) for seed in range(50)]
    noise = world.start_noise
    for pose in poses:
        assert abs(pose.x_m - world.start.x_m) <= noise.xy_m
        assert abs(pose.y_m - world.start.y_m) <= noise.xy_m
        assert abs(pose.theta_rad - world.start.theta_rad) <= noise.theta_rad
    assert len({pose.x_m for pose in poses}) == 50


def test_box_direct_construction_and_yaw() -> None:
    box = Box((1.0, 2.0), (2.0, 1.0), Texture(TextureKind.UNIFORM), yaw_rad=math.pi / 2)
    corners = box_corners(box)
    # Rotating the (-1, -0.5) corner by 90 deg gives (0.5, -1), plus the centre.
    assert corners[0] == pytest.approx([1.5, 1.0])


def test_load_accepts_pathlike_and_string_paths(tmp_path: Path) -> None:
    path = tmp_path / "mini.yaml"
    path.write_text(
        textwrap.dedent(
            """
            name: mini
            pillars: [{center: [2.0, 0.0], radius_m: 0.3}]
            start: {x: 0.0, y: 0.0}
            """
        ),
        encoding="utf-8",
    )
    assert load_world(path).name == "mini"
    assert load_world(str(path)).source == str(path)
