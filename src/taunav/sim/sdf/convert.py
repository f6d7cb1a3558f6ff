"""The imported shapes -> a world dictionary (DESIGN.md section 4) and a :class:`World`.

Collinear wall pieces are merged, a start is chosen (a robot model's pose, else the origin, or
the free point nearest it) and every value is rounded to 0.1 mm. How models, geometry and
materials map is in :mod:`taunav.sim.sdf`.
"""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.errors import WorldError
from taunav.sim.sdf.materials import _DEFAULT_FLOOR_GRAY, _Materials, _uniform
from taunav.sim.sdf.models import _Collected, _import_include, _import_model
from taunav.sim.sdf.parse import Matrix, _identity, _parse, _state_poses
from taunav.sim.world import START_CLEARANCE_M, Pose2D, World, world_from_dict

if TYPE_CHECKING:
    import os
    from collections.abc import Iterator

    from taunav.sim.sdf.meshes import _BoxShape, _PillarShape

__all__ = ["load_sdf_world", "world_dict_from_sdf"]


#: Largest gap between two collinear wall pieces that are merged into one wall.
WALL_MERGE_GAP_M: Final = 0.05

#: Clearance sought for a start chosen by the importer: the loader's minimum plus a margin.
FREE_START_CLEARANCE_M: Final = START_CLEARANCE_M + 0.2


# -- wall merging -------------------------------------------------------------------------------


def _texture_key(texture: dict[str, Any]) -> tuple[tuple[str, Any], ...]:
    return tuple(sorted(texture.items()))


def _merge_walls(
    walls: list[tuple[Matrix, Matrix, float, dict[str, Any]]],
) -> list[tuple[Matrix, Matrix, float, dict[str, Any]]]:
    """Merge collinear wall pieces that overlap or nearly touch (same height and texture)."""
    pending = list(walls)
    merged = True
    while merged:
        merged = False
        for i, j in _pairs(len(pending)):
            joined = _join(pending[i], pending[j])
            if joined is not None:
                pending[i] = joined
                del pending[j]
                merged = True
                break
    return pending


def _pairs(count: int) -> Iterator[tuple[int, int]]:
    for i in range(count):
        for j in range(i + 1, count):
            yield i, j


def _join(
    a: tuple[Matrix, Matrix, float, dict[str, Any]],
    b: tuple[Matrix, Matrix, float, dict[str, Any]],
) -> tuple[Matrix, Matrix, float, dict[str, Any]] | None:
    if abs(a[2] - b[2]) > 0.01 or _texture_key(a[3]) != _texture_key(b[3]):
        return None
    a0, a1 = a[0], a[1]
    length = float(np.hypot(*(a1 - a0)))
    if length < 1e-9:
        return None
    direction = (a1 - a0) / length
    normal = np.array([-direction[1], direction[0]])
    for point in (b[0], b[1]):
        if abs(float((point - a0) @ normal)) > 0.02:
            return None
    t = sorted([0.0, length, float((b[0] - a0) @ direction), float((b[1] - a0) @ direction)])
    tb = sorted([float((b[0] - a0) @ direction), float((b[1] - a0) @ direction)])
    gap = max(tb[0] - length, -tb[1], 0.0)
    if gap > WALL_MERGE_GAP_M:
        return None
    return (a0 + t[0] * direction, a0 + t[-1] * direction, max(a[2], b[2]), a[3])


# -- start ---------------------------------------------------------------------------------------


def _clearance_m(
    points: Matrix,
    walls: list[tuple[Matrix, Matrix, float, dict[str, Any]]],
    pillars: list[_PillarShape],
    boxes: list[_BoxShape],
) -> Matrix:
    """Distance of points (N, 2) to the nearest surface; negative inside a box or pillar."""
    best = np.full(points.shape[0], np.inf)
    segments = [(p0, p1) for p0, p1, _, _ in walls]
    for centre, (length, width), yaw, _, _ in boxes:
        c, s = math.cos(yaw), math.sin(yaw)
        local = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [length / 2, width / 2]
        corners = local @ np.array([[c, s], [-s, c]]) + np.asarray(centre)
        segments += [(corners[k], corners[(k + 1) % 4]) for k in range(4)]
        rel = points - np.asarray(centre)
        inside = (np.abs(rel @ [c, s]) < length / 2) & (np.abs(rel @ [-s, c]) < width / 2)
        best = np.where(inside, -1.0, best)
    for p0, p1 in segments:
        edge = p1 - p0
        t = np.clip(((points - p0) @ edge) / max(float(edge @ edge), 1e-12), 0.0, 1.0)
        distance = np.hypot(*(points - p0 - t[:, None] * edge).T)
        best = np.where(best < 0.0, best, np.minimum(best, distance))
    for centre, radius, _, _ in pillars:
        distance = np.hypot(*(points - np.asarray(centre)).T) - radius
        best = np.where(best < 0.0, best, np.minimum(best, distance))
    return best


def _free_point_near_origin(out: _Collected, walls: list[Any]) -> tuple[float, float] | None:
    """Nearest point to the origin, on rings 0.25 m apart, with room for the robot."""
    for ring in range(81):
        radius = 0.25 * ring
        count = max(1, 8 * ring)
        angles = np.arange(count) * (2.0 * math.pi / count)
        points = np.column_stack([radius * np.cos(angles), radius * np.sin(angles)])
        clearance = _clearance_m(points, walls, out.pillars, out.boxes)
        free = np.flatnonzero(clearance >= FREE_START_CLEARANCE_M)
        if free.size:
            x, y = points[free[0]]
            return (float(x), float(y))
    return None


# -- public API ---------------------------------------------------------------------------------


def _round(value: float) -> float:
    rounded = round(float(value), 4)
    return 0.0 if rounded == 0.0 else rounded  # no "-0.0" in the file


def _slug(text: str) -> str:
    slug = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    return slug or "imported"


def world_dict_from_sdf(
    path: str | os.PathLike[str], *, name: str | None = None, start: Pose2D | None = None
) -> dict[str, Any]:
    """Read a Gazebo SDF world file into a world dictionary (DESIGN.md section 4).

    See the module docstring for how models, geometry and materials map. Warnings
    (:class:`SdfImportWarning`) report each approximated or skipped mesh model and each
    unknown material.

    Args:
        path: The ``.world`` / ``.sdf`` file.
        name: World name; default the file stem in lower case with ``-`` separators.
        start: Start pose to use instead of the robot model's or the origin.

    Returns:
        A dictionary with the keys of a world YAML file (floats rounded to 0.1 mm), ready for
        ``world_from_dict`` or ``yaml.safe_dump``.

    Raises:
        WorldError: If the file is missing, not XML/SDF, has no ``<world>``, or holds a
            malformed pose or size (the message names the model and link).
    """
    source = Path(path)
    root = _parse(source)
    world = root.find("world")
    if world is None:
        msg = f"{source}: expected a <world> element inside <sdf>"
        raise WorldError(msg)
    states = _state_poses(world, where=str(source))
    materials = _Materials(source)
    out = _Collected(walls=[], pillars=[], boxes=[])
    for model in world.findall("model"):
        _import_model(model, _identity(), states, materials, out, source=source)
    for include in world.findall("include"):
        _import_include(include, states, out, source=source)

    walls = _merge_walls(out.walls)
    seed = 0

    def next_seed(texture: dict[str, Any]) -> dict[str, Any]:
        nonlocal seed
        if texture["kind"] in {"bernoulli", "noise"}:
            seed += 1
            return {**texture, "seed": seed}
        return dict(texture)

    if start is not None:
        start_pose, where = start, "given by the caller"
    elif out.start is not None:
        start_pose, where = out.start, f"at robot model {out.start_model!r}"
    else:
        start_pose, where = Pose2D(0.0, 0.0, 0.0), "at the origin facing +x (no robot model)"
        origin = np.zeros((1, 2))
        if _clearance_m(origin, walls, out.pillars, out.boxes)[0] < FREE_START_CLEARANCE_M:
            free = _free_point_near_origin(out, walls)
            if free is not None:
                start_pose = Pose2D(free[0], free[1], 0.0)
                where = (
                    f"at ({free[0]:.2f}, {free[1]:.2f}) facing +x, the free point nearest the "
                    "origin (no robot model; the origin is too close to a surface)"
                )
    version = root.get("version", "?")
    counts = f"{len(walls)} walls, {len(out.pillars)} pillars, {len(out.boxes)} boxes"
    notes = []
    if out.approximated:
        notes.append(f"{out.approximated} mesh models approximated")
    if out.skipped:
        notes.append(f"{out.skipped} skipped")
    description = (
        f"Imported from Gazebo world {source.name} (SDF {version}): {counts}"
        + (f" ({', '.join(notes)})" if notes else "")
        + f"; start {where}"
    )
    return {
        "name": name if name is not None else _slug(source.stem),
        "description": description,
        "walls": [
            {
                "points": [[_round(p0[0]), _round(p0[1])], [_round(p1[0]), _round(p1[1])]],
                "height_m": _round(height),
                "texture": next_seed(texture),
            }
            for p0, p1, height, texture in walls
        ],
        "pillars": [
            {
                "center": [_round(c[0]), _round(c[1])],
                "radius_m": _round(radius),
                "height_m": _round(height),
                "texture": next_seed(texture),
            }
            for c, radius, height, texture in out.pillars
        ],
        "boxes": [
            {
                "center": [_round(c[0]), _round(c[1])],
                "size_m": [_round(size[0]), _round(size[1])],
                "yaw_deg": _round(math.degrees(yaw)),
                "height_m": _round(height),
                "texture": next_seed(texture),
            }
            for c, size, yaw, height, texture in out.boxes
        ],
        "floor": {
            "texture": _uniform(
                out.floor_gray if out.floor_gray is not None else _DEFAULT_FLOOR_GRAY
            )
        },
        "ceiling": None,
        "start": {
            "x": _round(start_pose.x_m),
            "y": _round(start_pose.y_m),
            "theta_deg": _round(math.degrees(start_pose.theta_rad)),
        },
    }


def load_sdf_world(
    path: str | os.PathLike[str], *, name: str | None = None, start: Pose2D | None = None
) -> World:
    """Import a Gazebo SDF world file as a :class:`World` (via ``world_from_dict``).

    Args:
        path: The ``.world`` / ``.sdf`` file.
        name: World name; default from the file name.
        start: Start pose to use instead of the robot model's or the origin.

    Raises:
        WorldError: As :func:`world_dict_from_sdf`, or if the result does not validate.
    """
    source = Path(path)
    data = world_dict_from_sdf(source, name=name, start=start)
    return world_from_dict(data, source=str(source), base_dir=source.parent)
