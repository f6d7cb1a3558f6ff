"""Reading SDF (taunav.sim.sdf.parse): pose composition, saved state, unreadable files."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from taunav import WorldError
from taunav.sim.sdf import world_dict_from_sdf

from .support import box_link, quiet_import, sdf, write

if TYPE_CHECKING:
    from pathlib import Path


def test_link_pose_composes_with_model_pose(hand_written) -> None:
    data, _ = hand_written
    wall = next(w for w in data["walls"] if w["texture"]["kind"] == "uniform")
    # Link at model (0, -3): rotated +90 deg that is world (+3, 0) from the model origin (1, 2),
    # so the 3 m wall is centred at (4, 2) and runs along y from 0.5 to 3.5.
    ends = sorted(tuple(p) for p in wall["points"])
    assert ends == [pytest.approx((4.0, 0.5), abs=1e-4), pytest.approx((4.0, 3.5), abs=1e-4)]
    assert wall["texture"] == {"kind": "uniform", "gray": 179}  # Gazebo/Grey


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
