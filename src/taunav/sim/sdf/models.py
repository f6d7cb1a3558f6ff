"""SDF models and includes -> floor-plan shapes in world coordinates (walls, pillars, boxes).

Poses compose from the model down to each visual (or collision) and ``<state>`` poses win; a
robot model gives the start. What is read and how each geometry maps is in
:mod:`taunav.sim.sdf`.
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.errors import WorldError
from taunav.sim.sdf.materials import _Materials
from taunav.sim.sdf.meshes import _BoxShape, _match_rule, _PillarShape
from taunav.sim.sdf.parse import (
    Matrix,
    SdfImportWarning,
    _floats,
    _mesh_scale,
    _mesh_uris,
    _pose,
    _yaw,
)
from taunav.sim.world import Pose2D

if TYPE_CHECKING:
    import xml.etree.ElementTree as ET
    from pathlib import Path

    from taunav.sim.sdf.meshes import MeshRule

__all__ = ["ROBOT_MODEL_PATTERN"]


#: Thin-wall test: a box whose thinner plan side is below this is a wall candidate.
WALL_MAX_THICKNESS_M: Final = 0.3
#: Thin-wall test: and whose top is at least this high.
WALL_MIN_HEIGHT_M: Final = 1.0
#: Boxes whose top is below this (and that are not the floor) are skipped.
MIN_OBSTACLE_HEIGHT_M: Final = 0.1


#: Robot models whose pose becomes the start (case-insensitive search in the model name).
ROBOT_MODEL_PATTERN: Final = re.compile(r"jackal|husky|turtlebot|ridgeback|warthog|robot", re.I)

_SILENT_MODELS: Final = re.compile(r"ground_plane|^sun$", re.I)


@dataclass
class _Collected:
    """Shapes gathered from the file, in world coordinates (mutable while importing)."""

    walls: list[tuple[Matrix, Matrix, float, dict[str, Any]]]
    pillars: list[_PillarShape]
    boxes: list[_BoxShape]
    floor_gray: int | None = None
    start: Pose2D | None = None
    start_model: str | None = None
    approximated: int = 0
    skipped: int = 0


def _apply_rule(
    rule: MeshRule,
    transform: Matrix,
    scale: tuple[float, float, float],
    out: _Collected,
) -> None:
    shapes = rule.shapes(scale if rule.scaled else (1.0, 1.0, 1.0))
    yaw = _yaw(transform)

    def to_world(point: tuple[float, float]) -> Matrix:
        return np.asarray(transform @ [point[0], point[1], 0.0, 1.0], dtype=np.float64)[:2]

    for p0, p1, height, texture in shapes.walls:
        out.walls.append((to_world(p0), to_world(p1), height, dict(texture)))
    for centre, radius, height, texture in shapes.pillars:
        c = to_world(centre)
        out.pillars.append(((float(c[0]), float(c[1])), radius, height, dict(texture)))
    for centre, size, box_yaw, height, texture in shapes.boxes:
        c = to_world(centre)
        out.boxes.append(((float(c[0]), float(c[1])), size, box_yaw + yaw, height, dict(texture)))


def _geometry_shapes(
    geometry: ET.Element,
    transform: Matrix,
    texture: dict[str, Any],
    material: ET.Element | None,
    out: _Collected,
    *,
    where: str,
) -> bool:
    """Add the shapes of one ``<geometry>``; False if it is a mesh (or unsupported)."""
    rotation = transform[:3, :3]
    centre = transform[:3, 3]
    for shape in geometry:
        tag = shape.tag
        if tag == "plane":
            return True
        if tag == "box":
            size = _floats(shape.findtext("size"), count=3, where=f"{where} <box><size>")
            if min(size) <= 0.0:
                msg = f"{where} <box><size>: expected positive sizes, got {size}"
                raise WorldError(msg)
            _add_box(size, rotation, centre, texture=texture, material=material, out=out)
            return True
        if tag in {"cylinder", "capsule"}:
            radius = _floats(shape.findtext("radius"), count=1, where=f"{where} <radius>")[0]
            length = _floats(shape.findtext("length"), count=1, where=f"{where} <length>")[0]
            if radius <= 0.0 or length <= 0.0:
                msg = f"{where} <{tag}>: expected a positive radius and length"
                raise WorldError(msg)
            axis = rotation[:, 2]
            if abs(float(axis[2])) >= math.cos(math.radians(20.0)):
                top = float(centre[2]) + length / 2.0 + (radius if tag == "capsule" else 0.0)
                if top >= MIN_OBSTACLE_HEIGHT_M:
                    xy = (float(centre[0]), float(centre[1]))
                    out.pillars.append((xy, radius, top, texture))
            else:
                size = [2 * radius, 2 * radius, length]
                _add_box(size, rotation, centre, texture=texture, material=None, out=out)
            return True
        if tag == "sphere":
            radius = _floats(shape.findtext("radius"), count=1, where=f"{where} <radius>")[0]
            if radius <= 0.0:
                msg = f"{where} <sphere>: expected a positive radius"
                raise WorldError(msg)
            top = float(centre[2]) + radius
            if top >= MIN_OBSTACLE_HEIGHT_M:
                out.pillars.append(((float(centre[0]), float(centre[1])), radius, top, texture))
            return True
        return False
    return True  # an empty <geometry> has nothing to add


def _add_box(
    size: list[float],
    rotation: Matrix,
    centre: Matrix,
    *,
    texture: dict[str, Any],
    material: ET.Element | None,
    out: _Collected,
) -> None:
    # The local axis closest to vertical is the height; the other two span the plan.
    vertical = int(np.argmax(np.abs(rotation[2, :])))
    half = np.asarray(size, dtype=np.float64) / 2.0
    z_extent = float(np.sum(np.abs(rotation[2, :]) * half))
    bottom, top = float(centre[2]) - z_extent, float(centre[2]) + z_extent
    plan_axes = [k for k in range(3) if k != vertical]
    lengths = []
    directions = []
    for k in plan_axes:
        direction = rotation[:2, k]
        norm = float(np.hypot(direction[0], direction[1]))
        lengths.append(size[k] * norm)
        directions.append(direction / norm if norm > 1e-12 else np.array([1.0, 0.0]))
    xy = (float(centre[0]), float(centre[1]))
    if top < 0.2 and lengths[0] * lengths[1] >= 25.0:
        out.floor_gray = _Materials.floor_gray(material)
        return
    if top < MIN_OBSTACLE_HEIGHT_M or bottom > WALL_MIN_HEIGHT_M * 2:
        # Ground markings (nothing to hit) and overhead shapes (they cannot stand on the floor).
        return
    long_index = 0 if lengths[0] >= lengths[1] else 1
    thin = min(lengths) < WALL_MAX_THICKNESS_M
    if thin and top >= WALL_MIN_HEIGHT_M:
        axis = directions[long_index] * (lengths[long_index] / 2.0)
        c = np.array(xy)
        out.walls.append((c - axis, c + axis, top, texture))
        return
    yaw = math.atan2(float(directions[0][1]), float(directions[0][0]))
    out.boxes.append((xy, (lengths[0], lengths[1]), yaw, top, texture))


def _import_model(
    model: ET.Element,
    parent: Matrix,
    states: dict[str, tuple[Matrix, dict[str, Matrix]]],
    materials: _Materials,
    out: _Collected,
    *,
    source: Path,
    name_prefix: str = "",
) -> None:
    name = model.get("name", "")
    full_name = f"{name_prefix}{name}"
    where = f"{source}: model {full_name!r}"
    state = states.get(full_name) if not name_prefix else None
    transform = state[0] if state is not None else parent @ _pose(model, where=where)
    link_states = state[1] if state is not None else {}

    if _SILENT_MODELS.search(name):
        return
    if out.start is None and ROBOT_MODEL_PATTERN.search(name):
        out.start = Pose2D(float(transform[0, 3]), float(transform[1, 3]), _yaw(transform))
        out.start_model = full_name
        return
    uris = _mesh_uris(model)
    has_mesh = model.find(".//mesh") is not None
    if has_mesh:
        rule = _match_rule(name, uris)
        if rule is not None:
            _apply_rule(rule, transform, _mesh_scale(model, where=where), out)
            out.approximated += 1
            warnings.warn(
                f"{source}: model {full_name!r}: its mesh cannot be rendered; approximated "
                f"as {rule.summary}",
                SdfImportWarning,
                stacklevel=3,
            )
            return

    skipped_mesh = False
    for link in model.findall("link"):
        link_name = link.get("name", "")
        link_where = f"{where} link {link_name!r}"
        link_transform = link_states.get(link_name)
        if link_transform is None:
            link_transform = transform @ _pose(link, where=link_where)
        parts = link.findall("visual") or link.findall("collision")
        for part in parts:
            part_where = f"{link_where} {part.tag} {part.get('name', '')!r}"
            part_transform = link_transform @ _pose(part, where=part_where)
            geometry = part.find("geometry")
            if geometry is None:
                continue
            material = part.find("material")
            texture = materials.texture(material)
            if not _geometry_shapes(
                geometry, part_transform, texture, material, out, where=part_where
            ):
                skipped_mesh = True
    for nested in model.findall("model"):
        _import_model(
            nested, transform, states, materials, out, source=source, name_prefix=f"{full_name}::"
        )
    if skipped_mesh:
        out.skipped += 1
        warnings.warn(
            f"{source}: model {full_name!r}: its mesh ({', '.join(uris[:1]) or 'no uri'}) cannot "
            "be rendered and no rule approximates it; skipped",
            SdfImportWarning,
            stacklevel=3,
        )


def _import_include(
    include: ET.Element,
    states: dict[str, tuple[Matrix, dict[str, Matrix]]],
    out: _Collected,
    *,
    source: Path,
) -> None:
    uri = (include.findtext("uri") or "").strip()
    model_name = uri.removeprefix("model://").strip("/").split("/")[0]
    name = (include.findtext("name") or model_name).strip()
    where = f"{source}: include {name!r}"
    state = states.get(name)
    transform = state[0] if state is not None else _pose(include, where=where)
    if _SILENT_MODELS.search(model_name) or _SILENT_MODELS.search(name):
        return
    if out.start is None and (ROBOT_MODEL_PATTERN.search(name) or ROBOT_MODEL_PATTERN.search(uri)):
        out.start = Pose2D(float(transform[0, 3]), float(transform[1, 3]), _yaw(transform))
        out.start_model = name
        return
    rule = _match_rule(name, [uri])
    if rule is not None:
        _apply_rule(rule, transform, (1.0, 1.0, 1.0), out)
        out.approximated += 1
        warnings.warn(
            f"{source}: included model {name!r} ({uri}) is not read; approximated as "
            f"{rule.summary}",
            SdfImportWarning,
            stacklevel=3,
        )
        return
    out.skipped += 1
    warnings.warn(
        f"{source}: included model {name!r} ({uri}) is not read and no rule approximates it; "
        "skipped",
        SdfImportWarning,
        stacklevel=3,
    )
