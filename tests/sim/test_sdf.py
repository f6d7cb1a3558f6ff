"""Gazebo SDF import (taunav.sim.sdf): pose composition, shape mapping, materials, real worlds."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from taunav import WorldError
from taunav.sim.sdf import SdfImportWarning, load_sdf_world, world_dict_from_sdf
from taunav.sim.world import Pose2D, World, world_from_dict

GAZEBO = Path(__file__).resolve().parent.parent / "data" / "gazebo-worlds"

MATERIAL = """<material><script><uri>file://media/materials/scripts/gazebo.material</uri>
<name>{name}</name></script></material>"""


def box_link(name: str, pose: str, size: str, material: str = "BernoulliMix/Five") -> str:
    return f"""
      <link name='{name}'>
        <pose>{pose}</pose>
        <visual name='{name}_visual'>
          <pose>0 0 1.25 0 0 0</pose>
          <geometry><box><size>{size}</size></box></geometry>
          {MATERIAL.format(name=material)}
        </visual>
        <collision name='{name}_collision'>
          <pose>0 0 1.25 0 0 0</pose>
          <geometry><box><size>{size}</size></box></geometry>
        </collision>
      </link>"""


def sdf(body: str, *, state: str = "") -> str:
    return f"""<?xml version='1.0'?>
<sdf version='1.6'>
  <world name='default'>
    <include><uri>model://sun</uri></include>
    <include><uri>model://ground_plane</uri></include>
    {state}
    {body}
  </world>
</sdf>
"""


def write(tmp_path: Path, text: str, name: str = "test.world") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def quiet_import(path: Path) -> dict:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SdfImportWarning)
        return world_dict_from_sdf(path)


# The hand-written world: every kind of element the importer handles, with exact expectations.
HAND_WRITTEN = sdf(
    f"""
    <model name='walls'>
      <pose>1 2 0 0 0 1.5707963267948966</pose>
      {box_link("Wall_0", "0 0 0 0 0 0", "4 0.1 2.5")}
      {box_link("Wall_1", "0 -3 0 0 0 0", "3 0.15 2.5", "Gazebo/Grey")}
    </model>
    <model name='obstacle'>
      <pose>-2 3 0 0 0 0.5</pose>
      {box_link("box", "0 0 -0.75 0 0 0", "1 0.6 1", "My/Unknown")}
      {box_link("box2", "0 0 -0.75 0 0 0", "0.5 0.5 1", "My/Unknown")}
    </model>
    <model name='post'>
      <pose>3 -1 0 0 0 0</pose>
      <link name='link'>
        <visual name='v'><pose>0 0 1 0 0 0</pose>
          <geometry><cylinder><radius>0.2</radius><length>2</length></cylinder></geometry>
        </visual>
      </link>
    </model>
    <model name='statue'>
      <pose>8 8 0 0 0 0</pose>
      <link name='link'><visual name='v'>
        <geometry><mesh><uri>model://statue/meshes/statue.dae</uri></mesh></geometry>
      </visual></link>
    </model>
    <model name='jackal'>
      <pose>0.5 -0.5 0 0 0 0.3</pose>
      {box_link("base", "0 0 0 0 0 0", "0.5 0.4 0.2")}
    </model>
    <include>
      <uri>model://pine_tree</uri>
      <name>tree_a</name>
      <pose>5 5 0 0 0 0</pose>
    </include>
    """
)


@pytest.fixture
def hand_written(tmp_path: Path) -> tuple[dict, list[warnings.WarningMessage]]:
    path = write(tmp_path, HAND_WRITTEN)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        data = world_dict_from_sdf(path)
    return data, list(caught)


def test_thin_box_becomes_wall_along_its_long_axis(hand_written) -> None:
    data, _ = hand_written
    walls = {w["texture"]["kind"]: w for w in data["walls"]}
    # Model at (1, 2) turned +90 deg: the box's 4 m x axis points along world +y, so the wall
    # runs from (1, 2 - 2) to (1, 2 + 2); its visual is lifted 1.25 m, so its top is 2.5 m.
    wall = walls["bernoulli"]
    ends = sorted(tuple(p) for p in wall["points"])
    assert ends == [pytest.approx((1.0, 0.0), abs=1e-4), pytest.approx((1.0, 4.0), abs=1e-4)]
    assert wall["height_m"] == pytest.approx(2.5)
    assert wall["texture"]["p"] == pytest.approx(0.05)


def test_link_pose_composes_with_model_pose(hand_written) -> None:
    data, _ = hand_written
    wall = next(w for w in data["walls"] if w["texture"]["kind"] == "uniform")
    # Link at model (0, -3): rotated +90 deg that is world (+3, 0) from the model origin (1, 2),
    # so the 3 m wall is centred at (4, 2) and runs along y from 0.5 to 3.5.
    ends = sorted(tuple(p) for p in wall["points"])
    assert ends == [pytest.approx((4.0, 0.5), abs=1e-4), pytest.approx((4.0, 3.5), abs=1e-4)]
    assert wall["texture"] == {"kind": "uniform", "gray": 179}  # Gazebo/Grey


def test_box_cylinder_mesh_rule_and_robot_start(hand_written) -> None:
    data, _ = hand_written
    # Two boxes at (-2, 3), yaw 0.5 rad; link lowered 0.75 m and visual raised 1.25 m: the 1 m
    # boxes span z 0..1, so they are 1 m high obstacles.
    assert len(data["boxes"]) == 2
    big = max(data["boxes"], key=lambda b: b["size_m"][0])
    assert big["center"] == pytest.approx([-2.0, 3.0])
    assert big["size_m"] == pytest.approx([1.0, 0.6])
    assert big["yaw_deg"] == pytest.approx(math.degrees(0.5), abs=1e-3)
    assert big["height_m"] == pytest.approx(1.0)
    pillars = sorted(data["pillars"], key=lambda p: p["center"][0])
    # Cylinder r 0.2, length 2, centred 1 m up at (3, -1): a pillar 2 m high.
    assert pillars[0] == {
        "center": [3.0, -1.0],
        "radius_m": 0.2,
        "height_m": 2.0,
        "texture": {"kind": "uniform", "gray": 179},
    }
    # The included pine tree becomes a noise-textured pillar of radius 0.3 m at its pose.
    assert pillars[1]["center"] == [5.0, 5.0]
    assert pillars[1]["radius_m"] == pytest.approx(0.3)
    assert pillars[1]["texture"]["kind"] == "noise"
    # The jackal model gives the start and is not an obstacle (its 0.5 m box is not imported).
    assert data["start"] == {
        "x": 0.5,
        "y": -0.5,
        "theta_deg": pytest.approx(math.degrees(0.3), abs=1e-3),
    }
    assert "jackal" in data["description"]


def test_warnings_one_per_mesh_model_and_per_unknown_material(hand_written) -> None:
    _, caught = hand_written
    messages = [str(w.message) for w in caught if issubclass(w.category, SdfImportWarning)]
    assert len(messages) == len(caught) == 3
    assert sum("'statue'" in m and "skipped" in m for m in messages) == 1
    assert sum("'tree_a'" in m and "approximated" in m for m in messages) == 1
    # My/Unknown is used by two links but warned about once.
    assert sum("My/Unknown" in m for m in messages) == 1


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


def test_state_poses_override_model_poses(tmp_path: Path) -> None:
    # Gazebo saves where things are in <state>; the model pose (0, 0) is stale there.
    body = (
        f"<model name='w'><pose>0 0 0 0 0 0</pose>{box_link('L', '0 0 0 0 0 0', '2 0.1 2')}</model>"
    )
    state = """<state world_name='default'><model name='w'><pose>10 0 0 0 0 0</pose>
      <link name='L'><pose>10 5 0 0 0 0</pose></link></model></state>"""
    data = quiet_import(write(tmp_path, sdf(body, state=state)))
    ends = sorted(tuple(p) for p in data["walls"][0]["points"])
    # The state's world-frame link pose (10, 5) wins: a 2 m wall from x 9 to 11 at y = 5.
    assert ends == [pytest.approx((9.0, 5.0)), pytest.approx((11.0, 5.0))]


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


@pytest.mark.parametrize(
    ("material", "p"),
    [
        ("BernoulliMix/Five", 0.05),
        ("BernoulliMix/Three", 0.03),
        ("BernoulliMix/Ten", 0.10),
        ("Bernoulli_0.2", 0.2),
        ("Bernoulli/7", 0.07),
    ],
)
def test_bernoulli_material_names(tmp_path: Path, material: str, p: float) -> None:
    body = f"<model name='m'>{box_link('L', '0 0 0 0 0 0', '2 0.1 2.5', material)}</model>"
    data = quiet_import(write(tmp_path, sdf(body)))
    assert data["walls"][0]["texture"]["kind"] == "bernoulli"
    assert data["walls"][0]["texture"]["p"] == pytest.approx(p)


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


# -- errors -------------------------------------------------------------------------------------


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match=r"nope\.world: no such SDF world file"):
        world_dict_from_sdf(tmp_path / "nope.world")


def test_not_xml(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match=r"bad\.world: not a readable SDF \(XML\) file"):
        world_dict_from_sdf(write(tmp_path, "<sdf><world>", "bad.world"))


def test_not_sdf(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match=r"expected an <sdf> root element, got <html>"):
        world_dict_from_sdf(write(tmp_path, "<html/>"))


def test_no_world(tmp_path: Path) -> None:
    with pytest.raises(WorldError, match=r"expected a <world> element"):
        world_dict_from_sdf(write(tmp_path, "<sdf version='1.6'><model name='m'/></sdf>"))


def test_bad_pose_names_model_and_link(tmp_path: Path) -> None:
    body = "<model name='m'>" + box_link("L", "1 2 three 0 0 0", "2 0.1 2") + "</model>"
    with pytest.raises(WorldError, match=r"model 'm' link 'L' <pose>: expected 6 finite numbers"):
        world_dict_from_sdf(write(tmp_path, sdf(body)))


def test_bad_size(tmp_path: Path) -> None:
    body = "<model name='m'>" + box_link("L", "0 0 0 0 0 0", "2 -0.1 2") + "</model>"
    with pytest.raises(WorldError, match=r"expected positive sizes"):
        world_dict_from_sdf(write(tmp_path, sdf(body)))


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
