"""Fuzzing the world loader: world mappings (world_from_dict) and world files (load_world).

Mappings are drawn near the format (mostly the right keys, values of any type) so validation
is reached deep inside; files are real world files, mutated as text (lines dropped, duplicated,
truncated, characters replaced). Either a valid World comes out, with finite geometry and a
start clear of every surface, or a WorldError naming the file.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import strategies as st

from taunav.errors import TaunavError, WorldError
from taunav.sim.world import (
    START_CLEARANCE_M,
    World,
    load_world,
    world_clearance_m,
    world_from_dict,
    world_segments,
    world_to_dict,
)
from tests.fuzz.support import fuzz, no_nan, scalars, yaml_values

_KINDS = ["bernoulli", "uniform", "checker", "noise", "image"]
BUNDLED = ["corridor", "central-obstacle", "avenue", "complex", "lab-u-turn"]

coordinates = st.one_of(
    st.floats(-20, 20),
    st.integers(-20, 20),
    scalars,
    st.sampled_from([1e200, -1e300, 10**400, 2e6]),  # beyond any world, beyond float range
)
lengths = st.floats(0.05, 12.0)
_TEXTURE_VALUES: dict[str, dict[str, st.SearchStrategy[Any]]] = {
    "bernoulli": {"p": st.floats(0, 1), "cell_m": lengths, "seed": st.integers(0, 99)},
    "uniform": {"gray": st.integers(0, 255)},
    "checker": {"cell_m": lengths},
    "noise": {"scale_m": lengths, "seed": st.integers(0, 99)},
}


@st.composite
def textures(draw: st.DrawFn) -> dict[str, Any]:
    kind = draw(st.sampled_from(sorted(_TEXTURE_VALUES)))
    empty: dict[str, st.SearchStrategy[Any]] = {}
    return {"kind": kind, **draw(st.fixed_dictionaries(empty, optional=_TEXTURE_VALUES[kind]))}


@st.composite
def valid_worlds(draw: st.DrawFn) -> dict[str, Any]:
    """A room (two walls or a closed rectangle) with pillars and boxes inside: mostly valid."""
    width, length = draw(st.floats(1.0, 8.0)), draw(st.floats(2.0, 30.0))
    corners = [[0.0, -width / 2], [length, -width / 2], [length, width / 2], [0.0, width / 2]]
    walls: list[dict[str, Any]]
    if draw(st.booleans()):
        walls = [{"points": [*corners, corners[0]], "texture": draw(textures())}]
    else:
        walls = [
            {"points": corners[:2], "texture": draw(textures())},
            {"points": corners[2:], "height_m": draw(lengths)},
        ]
    inside_x, inside_y = st.floats(0.0, length), st.floats(-width / 2, width / 2)
    pillars = draw(
        st.lists(
            st.fixed_dictionaries(
                {
                    "center": st.tuples(inside_x, inside_y).map(list),
                    "radius_m": st.floats(0.02, 1.0),
                },
                optional={"texture": textures()},
            ),
            max_size=3,
        )
    )
    boxes = draw(
        st.lists(
            st.fixed_dictionaries(
                {
                    "center": st.tuples(inside_x, inside_y).map(list),
                    "size_m": st.tuples(lengths, lengths).map(list),
                },
                optional={"yaw_deg": st.floats(-360, 360), "texture": textures()},
            ),
            max_size=2,
        )
    )
    return {
        "name": "fuzz",
        "walls": walls,
        "pillars": pillars,
        "boxes": boxes,
        "start": {
            "x": draw(inside_x),
            "y": draw(inside_y),
            "theta_deg": draw(st.floats(-720, 720)),
        },
        **draw(
            st.fixed_dictionaries(
                {},
                optional={
                    "goal": st.fixed_dictionaries(
                        {"x": inside_x, "y": inside_y}, optional={"radius_m": st.floats(0.1, 3.0)}
                    ),
                    "start_noise": st.fixed_dictionaries(
                        {}, optional={"xy_m": st.floats(0, 1), "theta_deg": st.floats(0, 30)}
                    ),
                    "floor": st.fixed_dictionaries({}, optional={"texture": textures()}),
                    "ceiling": st.fixed_dictionaries(
                        {}, optional={"texture": textures(), "height_m": lengths}
                    ),
                    "centreline": st.just([[0.0, 0.0], [length, 0.0]]),
                    "time_limit_s": st.floats(1.0, 300.0),
                    "description": st.text(max_size=10),
                },
            )
        ),
    }


def _paths(data: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key or index path into nested dicts and lists."""
    found = []
    items = (
        data.items()
        if isinstance(data, dict)
        else enumerate(data)
        if isinstance(data, list)
        else ()
    )
    for key, value in items:
        found.append((*prefix, key))
        found += _paths(value, (*prefix, key))
    return found


@st.composite
def world_dicts(draw: st.DrawFn) -> dict[str, Any]:
    """A valid world with up to three mutations: a value replaced, a key dropped or misspelt."""
    data = draw(valid_worlds())
    for _ in range(draw(st.integers(0, 3))):
        path = draw(st.sampled_from(_paths(data)))
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["value", "number", "drop", "typo"]))
        if action == "value":
            parent[path[-1]] = draw(yaml_values)
        elif action == "number":
            parent[path[-1]] = draw(coordinates)
        elif action == "drop":
            del parent[path[-1]]
        elif isinstance(parent, dict):
            parent[f"{path[-1]}x"] = parent.pop(path[-1])
    return data


def _check_valid(world: World) -> None:
    no_nan(world_to_dict(world))
    assert np.isfinite(world_segments(world)).all()
    clearance = float(world_clearance_m(world, (world.start.x_m, world.start.y_m)))
    assert clearance >= START_CLEARANCE_M
    assert math.isfinite(world.time_limit_s)


def _check_error(error: TaunavError, source: str) -> None:
    """A world's error is a WorldError of one line that starts with the file's name."""
    assert isinstance(error, WorldError), repr(error)
    text = str(error)
    assert text.startswith(source), text
    assert "\n" not in text.strip(), text


def _from_dict(data: dict[str, Any]) -> None:
    try:
        world = world_from_dict(data, source="fuzz.yaml")
    except TaunavError as exc:
        _check_error(exc, "fuzz.yaml")
        return
    _check_valid(world)
    # What world_to_dict writes reads back as the same world (angles up to the rounding of
    # the degree conversion).
    again = world_to_dict(world_from_dict(world_to_dict(world), source="fuzz.yaml"))
    _assert_close(again, world_to_dict(world))


def _assert_close(got: Any, want: Any, where: str = "world") -> None:
    if isinstance(want, float):
        assert math.isclose(got, want, rel_tol=1e-12, abs_tol=1e-9), f"{where}: {got} != {want}"
    elif isinstance(want, dict):
        assert got.keys() == want.keys(), where
        for key in want:
            _assert_close(got[key], want[key], f"{where}.{key}")
    elif isinstance(want, list):
        assert len(got) == len(want), where
        for index, (a, b) in enumerate(zip(got, want, strict=True)):
            _assert_close(a, b, f"{where}[{index}]")
    else:
        assert got == want, f"{where}: {got!r} != {want!r}"


test_world_dict, test_world_dict_deep = fuzz(world_dicts())(_from_dict)


@st.composite
def mutated_world_text(draw: st.DrawFn) -> str:
    """A bundled world file with a few line- or character-level mutations."""
    world_id = draw(st.sampled_from(BUNDLED))
    lines = yaml.safe_dump(world_to_dict(load_world(world_id)), sort_keys=False).splitlines()
    for _ in range(draw(st.integers(1, 4))):
        index = draw(st.integers(0, len(lines) - 1))
        action = draw(st.sampled_from(["drop", "dup", "cut", "replace", "char"]))
        if action == "drop":
            del lines[index]
        elif action == "dup":
            lines.insert(index, lines[index])
        elif action == "cut":
            lines[index] = lines[index][: draw(st.integers(0, len(lines[index])))]
        elif action == "replace":
            lines[index] = draw(st.text(max_size=20))
        else:
            line = lines[index]
            at = draw(st.integers(0, len(line)))
            lines[index] = (
                line[:at]
                + draw(st.sampled_from(list(":-[]{}&*!|>'\"#%@`,?x0 \t")))
                + line[at + 1 :]
            )
        if not lines:
            break
    return "\n".join(lines)


def _from_file(text: str) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "fuzz.yaml"
        path.write_text(text, encoding="utf-8")
        try:
            world = load_world(path)
        except TaunavError as exc:
            _check_error(exc, str(path))
            return
        _check_valid(world)


test_world_file, test_world_file_deep = fuzz(mutated_world_text(), examples=40)(_from_file)


# -- found by the fuzzers ------------------------------------------------------------------


def _room(**changes: Any) -> dict[str, Any]:
    data: dict[str, Any] = {
        "name": "room",
        "walls": [{"points": [[0.0, -1.0], [4.0, -1.0], [4.0, 1.0], [0.0, 1.0], [0.0, -1.0]]}],
        "start": {"x": 1.0, "y": 0.0},
    }
    data.update(changes)
    return data


def test_a_world_of_1e200_m_is_refused_not_nan() -> None:
    # A wall point at 1e200 m passed (finite), then the clearance squared it to inf and
    # divided inf by inf: NaN clearance (a RuntimeWarning, an error under pytest).
    walls = [{"points": [[0.0, -1.0], [1e200, -1.0]]}, {"points": [[0.0, 1.0], [4.0, 1.0]]}]
    with pytest.raises(WorldError, match=r"w.yaml: walls\[0\].points: expected finite numbers "
                                         r"within \+-1e\+06 m"):  # fmt: skip
        world_from_dict(_room(walls=walls), source="w.yaml")


def test_a_box_of_1e300_m_is_refused() -> None:
    boxes = [{"center": [2.0, 0.5], "size_m": [1e300, 0.2]}]
    with pytest.raises(WorldError, match=r"w.yaml: boxes\[0\].size_m: expected a point"):
        world_from_dict(_room(boxes=boxes), source="w.yaml")


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"start": {"x": 10**400, "y": 0.0}}, "start.x"),
        ({"pillars": [{"center": [2.0, 10**400], "radius_m": 0.1}]}, r"pillars\[0\].center"),
        ({"pillars": [{"center": [2.0, 0.0], "radius_m": 10**400}]}, r"pillars\[0\].radius_m"),
        ({"time_limit_s": 10**400}, "time_limit_s"),
    ],
)
def test_an_integer_beyond_float_range_is_a_world_error(
    changes: dict[str, Any], field: str
) -> None:
    # YAML reads 400 digits as a Python int; float() of it raised a bare OverflowError.
    with pytest.raises(WorldError, match=rf"w.yaml: {field}: expected"):
        world_from_dict(_room(**changes), source="w.yaml")


def test_a_400_digit_number_in_a_world_file(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    big = "1" + "0" * 400
    text = f"name: big\nwalls: [{{points: [[0, -1], [4, -1]]}}]\nstart: {{x: {big}, y: 0}}\n"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(WorldError, match=r"big.yaml: start.x: expected a number, got 1000"):
        load_world(path)
