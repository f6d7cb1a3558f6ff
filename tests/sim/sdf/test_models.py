"""SDF models (taunav.sim.sdf.models, .meshes): shape mapping, mesh rules, robot start, warnings."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import pytest

from taunav import WorldError
from taunav.sim.sdf import SdfImportWarning, world_dict_from_sdf

from .support import box_link, sdf, write

if TYPE_CHECKING:
    from pathlib import Path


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


def test_bad_size(tmp_path: Path) -> None:
    body = "<model name='m'>" + box_link("L", "0 0 0 0 0 0", "2 -0.1 2") + "</model>"
    with pytest.raises(WorldError, match=r"expected positive sizes"):
        world_dict_from_sdf(write(tmp_path, sdf(body)))
