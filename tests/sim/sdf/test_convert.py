"""The world dictionary (taunav.sim.sdf.convert): seeds, wall merging, start, real worlds."""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav.sim.sdf import SdfImportWarning, load_sdf_world, world_dict_from_sdf
from taunav.sim.world import Pose2D, World, world_from_dict

from .support import GAZEBO, HAND_WRITTEN, box_link, quiet_import, sdf, write

if TYPE_CHECKING:
    from pathlib import Path


def test_seeds_are_distinct_and_result_loads(hand_written) -> None:
    data, _ = hand_written
    seeds = [
        item["texture"]["seed"]
        for key in ("walls", "pillars", "boxes")
        for item in data[key]
        if "seed" in item["texture"]
    ]
    assert len(seeds) == len(set(seeds)) >= 2
    world = world_from_dict(data)
    assert isinstance(world, World)
    assert (len(world.walls), len(world.pillars), len(world.boxes)) == (2, 2, 2)


def test_collinear_pieces_merge_into_one_wall(tmp_path: Path) -> None:
    # Gazebo's wall pieces: 3 m long, centres 2.85 m apart, so neighbours overlap by 0.15 m.
    links = "".join(box_link(f"W{k}", f"{2.85 * k} 0 0 0 0 0", "3 0.15 2.5") for k in range(4))
    data = quiet_import(write(tmp_path, sdf(f"<model name='row'>{links}</model>")))
    assert len(data["walls"]) == 1
    ends = sorted(tuple(p) for p in data["walls"][0]["points"])
    # From -1.5 to 3 x 2.85 + 1.5 = 10.05.
    assert ends == [pytest.approx((-1.5, 0.0)), pytest.approx((10.05, 0.0))]


def test_separated_pieces_stay_separate(tmp_path: Path) -> None:
    links = box_link("A", "0 0 0 0 0 0", "2 0.1 2.5") + box_link("B", "3 0 0 0 0 0", "2 0.1 2.5")
    data = quiet_import(write(tmp_path, sdf(f"<model name='row'>{links}</model>")))
    assert len(data["walls"]) == 2  # a 1 m gap is a door, not a seam


def test_origin_start_moves_off_a_wall(tmp_path: Path) -> None:
    # A wall through the origin: the default start (origin) would be inside it.
    body = "<model name='m'>" + box_link("L", "0 0 0 0 0 0", "4 0.1 2.5") + "</model>"
    data = quiet_import(write(tmp_path, sdf(body)))
    start = data["start"]
    assert math.hypot(start["x"], start["y"]) >= 0.5  # beyond the loader's 0.3 m minimum
    world_from_dict(data)  # valid


def test_caller_start_wins(tmp_path: Path) -> None:
    path = write(tmp_path, HAND_WRITTEN)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SdfImportWarning)
        world = load_sdf_world(path, start=Pose2D(-1.0, -1.0, math.pi / 2), name="mine")
    assert (world.start.x_m, world.start.y_m) == (-1.0, -1.0)
    assert world.start.theta_rad == pytest.approx(math.pi / 2)
    assert world.name == "mine"
    assert world.source == str(path)


@settings(max_examples=40, deadline=None)
@given(
    x=st.floats(-20, 20),
    y=st.floats(-20, 20),
    yaw=st.floats(-math.pi, math.pi),
    length=st.floats(0.5, 10.0),
)
def test_wall_endpoints_property(tmp_path_factory, x, y, yaw, length) -> None:
    # A thin wall box of length L at (x, y, yaw) becomes the segment centre -+ L/2 (cos, sin).
    body = f"<model name='m'><pose>{x} {y} 0 0 0 {yaw}</pose>"
    body += box_link("L", "0 0 0 0 0 0", f"{length} 0.1 2.5") + "</model>"
    path = write(tmp_path_factory.mktemp("p"), sdf(body))
    data = world_dict_from_sdf(path, start=Pose2D(100.0, 100.0, 0.0))
    got = np.array(data["walls"][0]["points"])
    half = np.array([math.cos(yaw), math.sin(yaw)]) * length / 2
    expected = np.array([[x, y]]) + np.array([-half, half])
    if np.linalg.norm(got[0] - expected[0]) > np.linalg.norm(got[0] - expected[1]):
        expected = expected[::-1]
    np.testing.assert_allclose(got, expected, atol=2e-4)


# -- the reference implementation's worlds ------------------------------------------------------


def _real(name: str) -> tuple[dict, list[str]]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        data = world_dict_from_sdf(GAZEBO / name)
    world_from_dict(data)  # every real file imports into a valid world
    return data, [str(w.message) for w in caught]


def test_real_corridor_two_parallel_walls() -> None:
    data, messages = _real("corridor.world")
    assert messages == []
    walls = np.array([w["points"] for w in data["walls"]])  # (2, 2, 2)
    assert walls.shape == (2, 2, 2)
    xs = sorted(float(np.mean(w[:, 0])) for w in walls)
    # Wall centres at x = -0.0948 -+ 1.925 (model pose + link poses): 3.85 m apart, along y.
    assert xs == [pytest.approx(-2.0198, abs=1e-3), pytest.approx(1.8302, abs=1e-3)]
    for wall in walls:
        assert abs(wall[0, 0] - wall[1, 0]) < 1e-3
        # Six 3 m pieces 2.85 m apart: 5 x 2.85 + 3 = 17.25 m long.
        assert abs(wall[0, 1] - wall[1, 1]) == pytest.approx(17.25, abs=1e-3)
    assert data["walls"][0]["texture"]["p"] == pytest.approx(0.05)


def test_real_one_wall() -> None:
    data, messages = _real("one_wall.world")
    assert messages == []
    assert len(data["walls"]) == 1
    assert np.mean(np.array(data["walls"][0]["points"])[:, 0]) == pytest.approx(-0.995, abs=1e-3)


def test_real_l_turn() -> None:
    data, messages = _real("corridor_L.world")
    assert messages == []
    kinds = sorted(w["texture"]["kind"] for w in data["walls"])
    # Four Bernoulli walls (outer and inner, vertical and horizontal) and two grey backings.
    assert kinds == ["bernoulli"] * 4 + ["uniform"] * 2
    lengths = sorted(
        round(float(np.linalg.norm(np.subtract(*w["points"]))), 2)
        for w in data["walls"]
        if w["texture"]["kind"] == "bernoulli"
    )
    # Inner walls: 5 pieces + overlap = 14.4 m; outer walls: 6 pieces = 17.25 m.
    assert lengths == [14.4, 14.4, 17.25, 17.25]


def test_real_bridge_tree() -> None:
    data, messages = _real("bridge_tree.world")
    # Ten pine trees and two people become pillars, the truss bridge two railings.
    assert len(data["walls"]) == 2
    assert len(data["pillars"]) == 12
    assert len(messages) == 13  # one per mesh model
    assert all("approximated" in m for m in messages)


def test_real_house_garden() -> None:
    data, messages = _real("house_garden_2.world")
    # The hedged block's six wall pieces merge into its four sides.
    assert len(data["walls"]) == 4
    assert len(data["pillars"]) >= 35  # trees, fountain, person
    assert len(data["boxes"]) == 2  # house and car
    assert data["floor"]["texture"] == {"kind": "uniform", "gray": 90}  # the grass plane
    assert sum("skipped" in m for m in messages) == 4  # the four checkerboard planes
    assert len(messages) == 46
