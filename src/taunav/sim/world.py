"""World description (DESIGN.md section 4): the data a world file holds, its loader and checks.

Floor-plan coordinates x, y in metres; heading theta counter-clockwise from +x, radians inside
(files say `_deg`). Every vertical surface stands on the floor (z = 0) and rises to `height_m`.

A world comes from a YAML file (:func:`load_world`, a bundled id such as ``"corridor"`` or a path)
or from a mapping (:func:`world_from_dict`). Both validate everything and raise
:class:`~taunav.errors.WorldError` naming the file and the field, e.g.
``corridor.yaml: walls[1].texture.p: expected a number in [0, 1], got 1.5``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from enum import Enum
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import numpy.typing as npt

from taunav.errors import WorldError, did_you_mean
from taunav.types import Pose2D
from taunav.yamlio import load_yaml_text

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping, Sequence

__all__ = [
    "START_CLEARANCE_M",
    "Box",
    "Goal",
    "Pillar",
    "Pose2D",
    "StartNoise",
    "Surface",
    "Texture",
    "TextureKind",
    "Wall",
    "World",
    "box_corners",
    "bundled_world_ids",
    "load_world",
    "random_start",
    "world_circles",
    "world_clearance_m",
    "world_from_dict",
    "world_segments",
    "world_to_dict",
]

#: Clearance the start pose needs from every surface: about the radius of the Jackal footprint
#: (0.51 m x 0.43 m, DESIGN.md section 5), so a robot is never spawned inside an obstacle.
START_CLEARANCE_M: Final = 0.3

_DEFAULT_WALL_HEIGHT_M: Final = 2.5
_DEFAULT_BOX_HEIGHT_M: Final = 1.0
_DEFAULT_CEILING_HEIGHT_M: Final = 2.5
_LENGTH_EPS_M: Final = 1e-6


class _FieldError(WorldError):
    """A bad value in one field; the loader prefixes the file and the path of the field."""

    def __init__(self, owner: str, name: str, detail: str) -> None:
        super().__init__(f"{owner}.{name}: {detail}")
        self.name = name
        self.detail = detail


def _got(value: object) -> str:
    return repr(value) if isinstance(value, str) else str(value)


def _check_number(
    owner: str,
    name: str,
    value: object,
    *,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
) -> float:
    """Return value as a finite float within [low, high] (or (low, high] when low_open)."""
    if low is not None and high is not None:
        expected = f"a number in {'(' if low_open else '['}{low:g}, {high:g}]"
    elif low is not None:
        expected = f"a number {'>' if low_open else '>='} {low:g}"
    else:
        expected = "a number"
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise _FieldError(owner, name, f"expected {expected}, got {_got(value)}")
    number = float(value)
    below = low is not None and (number <= low if low_open else number < low)
    above = high is not None and number > high
    if not math.isfinite(number) or below or above:
        raise _FieldError(owner, name, f"expected {expected}, got {_got(value)}")
    return number


def _check_int(owner: str, name: str, value: object, *, low: int, high: int | None = None) -> int:
    expected = f"an integer in [{low}, {high}]" if high is not None else f"an integer >= {low}"
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise _FieldError(owner, name, f"expected {expected}, got {_got(value)}")
    number = int(value)
    if number < low or (high is not None and number > high):
        raise _FieldError(owner, name, f"expected {expected}, got {_got(value)}")
    return number


def _check_point(owner: str, name: str, value: object) -> tuple[float, float]:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        array = np.empty(0)
    if array.shape != (2,) or not np.all(np.isfinite(array)):
        raise _FieldError(owner, name, f"expected a point [x, y] of finite numbers, got {value!r}")
    return (float(array[0]), float(array[1]))


class TextureKind(Enum):
    """Texture families of DESIGN.md section 4."""

    BERNOULLI = "bernoulli"
    UNIFORM = "uniform"
    CHECKER = "checker"
    NOISE = "noise"
    IMAGE = "image"


@dataclass(frozen=True)
class Texture:
    """A surface texture.

    Attributes:
        kind: Texture family.
        p: BERNOULLI: probability that a cell holds a shape, in [0, 1].
        cell_m: BERNOULLI / CHECKER: cell size.
        gray: UNIFORM: gray level 0-255.
        scale_m: NOISE: feature size of the procedural texture.
        seed: BERNOULLI / NOISE: seed of the pattern (combined with the surface's index).
        path: IMAGE: PNG path (the loader resolves it against the world file).
        width_m: IMAGE: width of one repetition of the image.
    """

    kind: TextureKind
    p: float = 0.05
    cell_m: float = 0.08
    gray: int = 128
    scale_m: float = 0.3
    seed: int = 0
    path: str | None = None
    width_m: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.kind, TextureKind):
            raise _FieldError("Texture", "kind", f"expected a TextureKind, got {self.kind!r}")
        object.__setattr__(self, "p", _check_number("Texture", "p", self.p, low=0.0, high=1.0))
        for name in ("cell_m", "scale_m", "width_m"):
            value = _check_number("Texture", name, getattr(self, name), low=0.0, low_open=True)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "gray", _check_int("Texture", "gray", self.gray, low=0, high=255))
        object.__setattr__(self, "seed", _check_int("Texture", "seed", self.seed, low=0))
        if self.kind is TextureKind.IMAGE and not self.path:
            raise _FieldError("Texture", "path", "expected a PNG path for kind 'image'")


def _segments_cross(
    a0: npt.NDArray[np.float64],
    a1: npt.NDArray[np.float64],
    b0: npt.NDArray[np.float64],
    b1: npt.NDArray[np.float64],
) -> bool:
    """Whether closed segments a0-a1 and b0-b1 share a point (touching counts)."""

    def orient(
        p: npt.NDArray[np.float64], q: npt.NDArray[np.float64], r: npt.NDArray[np.float64]
    ) -> float:
        value = float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))
        scale = float(np.abs(q - p).max() * np.abs(r - p).max()) + 1e-300
        return 0.0 if abs(value) <= 1e-12 * scale else value

    def on_segment(
        p: npt.NDArray[np.float64], q: npt.NDArray[np.float64], r: npt.NDArray[np.float64]
    ) -> bool:
        lo, hi = np.minimum(p, q) - 1e-12, np.maximum(p, q) + 1e-12
        return bool(np.all(r >= lo) and np.all(r <= hi))

    d1, d2 = orient(b0, b1, a0), orient(b0, b1, a1)
    d3, d4 = orient(a0, a1, b0), orient(a0, a1, b1)
    if ((d1 > 0 > d2) or (d1 < 0 < d2)) and ((d3 > 0 > d4) or (d3 < 0 < d4)):
        return True
    return (
        (d1 == 0 and on_segment(b0, b1, a0))
        or (d2 == 0 and on_segment(b0, b1, a1))
        or (d3 == 0 and on_segment(a0, a1, b0))
        or (d4 == 0 and on_segment(a0, a1, b1))
    )


def _check_polyline(owner: str, name: str, value: object) -> tuple[tuple[float, float], ...]:
    """Validate a wall polyline: >= 2 finite points, no zero-length segment, no self-crossing."""
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        array = np.empty(0)
    if array.ndim != 2 or array.shape[1] != 2 or array.shape[0] < 2:
        detail = f"expected a list of at least 2 points [x, y], got {value!r}"
        raise _FieldError(owner, name, detail)
    if not np.all(np.isfinite(array)):
        raise _FieldError(owner, name, f"expected finite numbers, got {value!r}")
    lengths = np.hypot(*np.diff(array, axis=0).T)
    for index in np.flatnonzero(lengths <= _LENGTH_EPS_M):
        detail = (
            f"segment {index} from {array[index].tolist()} to {array[index + 1].tolist()} "
            "has zero length; expected distinct consecutive points"
        )
        raise _FieldError(owner, name, detail)
    count = array.shape[0] - 1
    closed = count >= 3 and bool(np.allclose(array[0], array[-1], rtol=0.0, atol=_LENGTH_EPS_M))
    for i in range(count):
        for j in range(i + 1, count):
            adjacent = j == i + 1 or (closed and i == 0 and j == count - 1)
            a0, a1, b0, b1 = array[i], array[i + 1], array[j], array[j + 1]
            if adjacent:
                # Neighbours share a corner; they intersect only if one folds back onto the other.
                ea, eb = a1 - a0, b1 - b0
                cross = float(ea[0] * eb[1] - ea[1] * eb[0])
                folds = abs(cross) <= 1e-12 * float(np.dot(ea, ea) + np.dot(eb, eb))
                if folds and float(np.dot(ea, eb)) < 0.0:
                    detail = f"segments {i} and {j} fold back onto each other (self-intersecting)"
                    raise _FieldError(owner, name, detail)
                continue
            if _segments_cross(a0, a1, b0, b1):
                detail = (
                    f"segments {i} and {j} intersect; expected a non-self-intersecting polyline"
                )
                raise _FieldError(owner, name, detail)
    return tuple((float(x), float(y)) for x, y in array)


@dataclass(frozen=True)
class Wall:
    """A vertical wall along a floor-plan polyline; points shape (K, 2), K >= 2, metres.

    Both faces of the wall show the texture; u runs along the polyline from its first point.
    """

    points: tuple[tuple[float, float], ...]
    texture: Texture
    height_m: float = _DEFAULT_WALL_HEIGHT_M

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", _check_polyline("Wall", "points", self.points))
        height = _check_number("Wall", "height_m", self.height_m, low=0.0, low_open=True)
        object.__setattr__(self, "height_m", height)

    @property
    def closed(self) -> bool:
        """Whether the polyline ends where it starts (its texture then wraps seamlessly)."""
        first, last = self.points[0], self.points[-1]
        near = math.hypot(first[0] - last[0], first[1] - last[1]) <= _LENGTH_EPS_M
        return len(self.points) >= 4 and near

    @property
    def length_m(self) -> float:
        """Length of the polyline."""
        array = np.asarray(self.points)
        return float(np.hypot(*np.diff(array, axis=0).T).sum())


@dataclass(frozen=True)
class Pillar:
    """A vertical cylinder (tree, column, post); u runs counter-clockwise from +x, r * angle."""

    center: tuple[float, float]
    radius_m: float
    texture: Texture
    height_m: float = _DEFAULT_WALL_HEIGHT_M

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _check_point("Pillar", "center", self.center))
        radius = _check_number("Pillar", "radius_m", self.radius_m, low=0.0, low_open=True)
        object.__setattr__(self, "radius_m", radius)
        height = _check_number("Pillar", "height_m", self.height_m, low=0.0, low_open=True)
        object.__setattr__(self, "height_m", height)


@dataclass(frozen=True)
class Box:
    """A box obstacle, rectangle in plan rotated by yaw_rad about its centre.

    size_m is (length along the box's own x axis, width along its y axis) before rotation.
    """

    center: tuple[float, float]
    size_m: tuple[float, float]
    texture: Texture
    yaw_rad: float = 0.0
    height_m: float = _DEFAULT_BOX_HEIGHT_M

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", _check_point("Box", "center", self.center))
        size = _check_point("Box", "size_m", self.size_m)
        if min(size) <= 0.0:
            detail = f"expected two sizes > 0, got {list(size)}"
            raise _FieldError("Box", "size_m", detail)
        object.__setattr__(self, "size_m", size)
        object.__setattr__(self, "yaw_rad", _check_number("Box", "yaw_rad", self.yaw_rad))
        height = _check_number("Box", "height_m", self.height_m, low=0.0, low_open=True)
        object.__setattr__(self, "height_m", height)


@dataclass(frozen=True)
class Surface:
    """Floor or ceiling: a horizontal plane at height_m (the floor is at 0)."""

    texture: Texture
    height_m: float = 0.0

    def __post_init__(self) -> None:
        height = _check_number("Surface", "height_m", self.height_m, low=0.0)
        object.__setattr__(self, "height_m", height)


@dataclass(frozen=True)
class StartNoise:
    """Per-seed uniform perturbation of the start pose (half-widths)."""

    xy_m: float = 0.0
    theta_rad: float = 0.0

    def __post_init__(self) -> None:
        for name in ("xy_m", "theta_rad"):
            value = _check_number("StartNoise", name, getattr(self, name), low=0.0)
            object.__setattr__(self, name, value)


@dataclass(frozen=True)
class Goal:
    """Goal disc."""

    x_m: float
    y_m: float
    radius_m: float = 1.0

    def __post_init__(self) -> None:
        for name in ("x_m", "y_m"):
            object.__setattr__(self, name, _check_number("Goal", name, getattr(self, name)))
        radius = _check_number("Goal", "radius_m", self.radius_m, low=0.0, low_open=True)
        object.__setattr__(self, "radius_m", radius)


@dataclass(frozen=True)
class World:
    """A whole world (DESIGN.md section 4).

    Construction checks the geometry: at least one vertical surface, and a start pose at least
    :data:`START_CLEARANCE_M` from every wall, box and pillar.
    """

    name: str
    description: str
    start: Pose2D
    walls: tuple[Wall, ...] = ()
    pillars: tuple[Pillar, ...] = ()
    boxes: tuple[Box, ...] = ()
    floor: Surface | None = None
    ceiling: Surface | None = None
    start_noise: StartNoise = field(default_factory=StartNoise)
    goal: Goal | None = None
    centreline: tuple[tuple[float, float], ...] | None = None
    time_limit_s: float = 120.0
    source: str | None = None  # file it was loaded from, for error messages

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise _FieldError("World", "name", f"expected a non-empty string, got {self.name!r}")
        for name in ("walls", "pillars", "boxes"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        if not (self.walls or self.pillars or self.boxes):
            detail = "expected at least one surface in walls, pillars or boxes, got none"
            raise _FieldError("World", "walls", detail)
        if self.centreline is not None:
            line = _check_polyline("World", "centreline", self.centreline)
            object.__setattr__(self, "centreline", line)
        limit = _check_number("World", "time_limit_s", self.time_limit_s, low=0.0, low_open=True)
        object.__setattr__(self, "time_limit_s", limit)
        clearance, nearest = _clearance_and_owner(
            self, np.array([[self.start.x_m, self.start.y_m]])
        )
        if clearance[0] < START_CLEARANCE_M:
            where = "inside" if clearance[0] < 0.0 else f"{clearance[0]:.2f} m from"
            detail = (
                f"(x, y) = ({self.start.x_m:g}, {self.start.y_m:g}) is {where} {nearest[0]}; "
                f"expected at least {START_CLEARANCE_M:g} m clearance (robot footprint)"
            )
            raise _FieldError("World", "start", detail)


# --------------------------------------------------------------------------------- geometry


def box_corners(box: Box) -> npt.NDArray[np.float64]:
    """Corners of a box in plan, shape (4, 2), metres, counter-clockwise from its (-x, -y) one."""
    half_x, half_y = box.size_m[0] / 2.0, box.size_m[1] / 2.0
    local = np.array([[-half_x, -half_y], [half_x, -half_y], [half_x, half_y], [-half_x, half_y]])
    c, s = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
    rotation = np.array([[c, -s], [s, c]])
    return np.asarray(local @ rotation.T + np.asarray(box.center), dtype=np.float64)


def _segments_with_owner(world: World) -> tuple[npt.NDArray[np.float64], list[str]]:
    rows: list[npt.NDArray[np.float64]] = []
    owners: list[str] = []
    for index, wall in enumerate(world.walls):
        points = np.asarray(wall.points, dtype=np.float64)
        rows.append(np.hstack([points[:-1], points[1:]]))
        owners += [f"walls[{index}]"] * (len(points) - 1)
    for index, box in enumerate(world.boxes):
        corners = box_corners(box)
        rows.append(np.hstack([corners, np.roll(corners, -1, axis=0)]))
        owners += [f"boxes[{index}]"] * 4
    if not rows:
        return np.zeros((0, 4), dtype=np.float64), owners
    return np.vstack(rows), owners


def world_segments(world: World) -> npt.NDArray[np.float64]:
    """All vertical planar segments of a world, for collision and clearance.

    Returns:
        Shape (S, 4), metres, rows x0, y0, x1, y1 in the floor plan: first every wall's polyline
        segments in order, then each box's four sides (counter-clockwise, see :func:`box_corners`).
        Pillars are not included; see :func:`world_circles`.
    """
    return _segments_with_owner(world)[0]


def world_circles(world: World) -> npt.NDArray[np.float64]:
    """Pillars as circles, shape (P, 3), metres: centre x, centre y, radius."""
    if not world.pillars:
        return np.zeros((0, 3), dtype=np.float64)
    return np.array(
        [[p.center[0], p.center[1], p.radius_m] for p in world.pillars], dtype=np.float64
    )


def _clearance_and_owner(
    world: World, points_xy: npt.NDArray[np.float64]
) -> tuple[npt.NDArray[np.float64], list[str]]:
    segments, owners = _segments_with_owner(world)
    circles = world_circles(world)
    count = points_xy.shape[0]
    distances = np.full((count, 0), np.inf)
    if segments.shape[0]:
        p0, p1 = segments[None, :, :2], segments[None, :, 2:]
        edge = p1 - p0
        rel = points_xy[:, None, :] - p0
        s = np.clip(np.sum(rel * edge, axis=2) / np.sum(edge * edge, axis=2), 0.0, 1.0)
        distances = np.hypot(*np.moveaxis(rel - s[..., None] * edge, 2, 0))
    for index, box in enumerate(world.boxes):
        # A point inside a box is in collision: report a negative clearance for its sides.
        c, s_ = math.cos(box.yaw_rad), math.sin(box.yaw_rad)
        rel = points_xy - np.asarray(box.center)
        local_x, local_y = rel[:, 0] * c + rel[:, 1] * s_, -rel[:, 0] * s_ + rel[:, 1] * c
        inside = (np.abs(local_x) < box.size_m[0] / 2) & (np.abs(local_y) < box.size_m[1] / 2)
        first = len(owners) - 4 * (len(world.boxes) - index)
        distances[inside, first : first + 4] *= -1.0
    if circles.shape[0]:
        centre_distance = np.hypot(
            points_xy[:, None, 0] - circles[None, :, 0], points_xy[:, None, 1] - circles[None, :, 1]
        )
        distances = np.hstack([distances, centre_distance - circles[None, :, 2]])
        owners = owners + [f"pillars[{index}]" for index in range(circles.shape[0])]
    # Inside anything wins over every positive distance; inside, the nearest side counts.
    key = np.where(distances < 0.0, -1e9 - distances, distances)
    nearest = np.argmin(key, axis=1)
    clearance = distances[np.arange(count), nearest]
    return clearance, [owners[int(k)] for k in nearest]


def world_clearance_m(world: World, points_xy: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Distance from floor-plan points to the nearest wall, box side or pillar surface.

    Args:
        world: The world.
        points_xy: Shape (N, 2) or (2,), metres.

    Returns:
        Shape (N,) (or a 0-d array for one point), metres; negative inside a box or a pillar.

    Raises:
        WorldError: If the points are not finite pairs.
    """
    array = np.asarray(points_xy, dtype=np.float64)
    single = array.shape == (2,)
    array = array.reshape(1, 2) if single else array
    if array.ndim != 2 or array.shape[1] != 2 or not np.all(np.isfinite(array)):
        msg = f"points_xy: expected finite points of shape (N, 2), got shape {array.shape}"
        raise WorldError(msg)
    clearance = _clearance_and_owner(world, array)[0]
    return clearance.reshape(()) if single else clearance


def random_start(world: World, rng: np.random.Generator) -> Pose2D:
    """The start pose perturbed uniformly within ``world.start_noise`` (half-widths).

    Args:
        world: The world.
        rng: Source of the perturbation (same generator state, same pose).

    Returns:
        x, y each shifted by U(-xy_m, xy_m) and theta by U(-theta_rad, theta_rad).
    """
    noise = world.start_noise
    dx, dy, dtheta = rng.uniform(-1.0, 1.0, size=3)
    return Pose2D(
        world.start.x_m + float(dx) * noise.xy_m,
        world.start.y_m + float(dy) * noise.xy_m,
        world.start.theta_rad + float(dtheta) * noise.theta_rad,
    )


# ---------------------------------------------------------------------------------- loading

_TOP_KEYS: Final = (
    "name", "description", "walls", "pillars", "boxes", "floor", "ceiling", "start",
    "start_noise", "goal", "centreline", "time_limit_s",
)  # fmt: skip
_TEXTURE_KEYS: Final = {
    TextureKind.BERNOULLI: ("kind", "p", "cell_m", "seed"),
    TextureKind.UNIFORM: ("kind", "gray"),
    TextureKind.CHECKER: ("kind", "cell_m"),
    TextureKind.NOISE: ("kind", "scale_m", "seed"),
    TextureKind.IMAGE: ("kind", "path", "width_m"),
}


class _Reader:
    """Walks the parsed YAML with the file name and the field path for every error."""

    def __init__(self, source: str, base_dir: Path | None) -> None:
        self.source = source
        self.base_dir = base_dir

    def fail(self, path: str, detail: str) -> WorldError:
        where = f"{self.source}: {path}" if path else self.source
        return WorldError(f"{where}: {detail}")

    def mapping(
        self, path: str, value: object, allowed: Sequence[str], required: Sequence[str] = ()
    ) -> Mapping[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(path, f"expected a mapping, got {_got(value)}")
        for key in value:
            if not isinstance(key, str) or key not in allowed:
                hint = did_you_mean(key, allowed) or f"; expected one of {', '.join(allowed)}"
                raise self.fail(f"{path}.{key}" if path else str(key), f"unknown key{hint}")
        for key in required:
            if key not in value:
                raise self.fail(f"{path}.{key}" if path else key, "missing required field")
        return value

    def sequence(self, path: str, value: object) -> list[Any]:
        if not isinstance(value, list):
            raise self.fail(path, f"expected a list, got {_got(value)}")
        return value

    def build(self, where: str, factory: Any, /, **kwargs: Any) -> Any:
        """Call a dataclass, turning its field errors into errors naming the file and field."""
        try:
            return factory(**kwargs)
        except _FieldError as exc:
            raise self.fail(f"{where}.{exc.name}" if where else exc.name, exc.detail) from None

    def number(self, path: str, value: object, **limits: Any) -> float:
        try:
            return _check_number("", "", value, **limits)
        except _FieldError as exc:
            raise self.fail(path, exc.detail) from None

    def texture(self, path: str, value: object) -> Texture:
        if value is None:
            return Texture(TextureKind.BERNOULLI)
        all_keys = sorted({key for keys in _TEXTURE_KEYS.values() for key in keys})
        data = self.mapping(path, value, all_keys, required=("kind",))
        kinds = [kind.value for kind in TextureKind]
        kind_name = data["kind"]
        if kind_name not in kinds:
            hint = did_you_mean(kind_name, kinds)
            detail = f"expected one of {', '.join(kinds)}, got {_got(kind_name)}{hint}"
            raise self.fail(f"{path}.kind", detail)
        kind = TextureKind(kind_name)
        for key in data:
            if key not in _TEXTURE_KEYS[kind]:
                users = [k.value for k, keys in _TEXTURE_KEYS.items() if key in keys]
                detail = f"not used by kind {kind.value!r} (used by {', '.join(users)})"
                raise self.fail(f"{path}.{key}", detail)
        kwargs = {key: data[key] for key in data if key != "kind"}
        if kind is TextureKind.IMAGE:
            kwargs["path"] = self.image_path(f"{path}.path", data.get("path"))
        return self.build(path, Texture, kind=kind, **kwargs)  # type: ignore[no-any-return]

    def image_path(self, path: str, value: object) -> str:
        if not isinstance(value, str) or not value:
            raise self.fail(path, f"expected a path to a PNG file, got {_got(value)}")
        resolved = Path(value).expanduser()
        if not resolved.is_absolute():
            resolved = (self.base_dir or Path.cwd()) / resolved
        if not resolved.is_file():
            raise self.fail(path, f"no such image file {str(resolved)!r}")
        return str(resolved)


def _read_walls(reader: _Reader, data: object) -> tuple[Wall, ...]:
    walls = []
    for index, item in enumerate(reader.sequence("walls", data)):
        path = f"walls[{index}]"
        entry = reader.mapping(path, item, ("points", "height_m", "texture"), ("points",))
        texture = reader.texture(f"{path}.texture", entry.get("texture"))
        height = entry.get("height_m", _DEFAULT_WALL_HEIGHT_M)
        walls.append(
            reader.build(path, Wall, points=entry["points"], texture=texture, height_m=height)
        )
    return tuple(walls)


def _read_pillars(reader: _Reader, data: object) -> tuple[Pillar, ...]:
    pillars = []
    keys = ("center", "radius_m", "height_m", "texture")
    for index, item in enumerate(reader.sequence("pillars", data)):
        path = f"pillars[{index}]"
        entry = reader.mapping(path, item, keys, ("center", "radius_m"))
        texture = reader.texture(f"{path}.texture", entry.get("texture"))
        pillars.append(
            reader.build(
                path,
                Pillar,
                center=entry["center"],
                radius_m=entry["radius_m"],
                texture=texture,
                height_m=entry.get("height_m", _DEFAULT_WALL_HEIGHT_M),
            )
        )
    return tuple(pillars)


def _read_boxes(reader: _Reader, data: object) -> tuple[Box, ...]:
    boxes = []
    keys = ("center", "size_m", "yaw_deg", "height_m", "texture")
    for index, item in enumerate(reader.sequence("boxes", data)):
        path = f"boxes[{index}]"
        entry = reader.mapping(path, item, keys, ("center", "size_m"))
        texture = reader.texture(f"{path}.texture", entry.get("texture"))
        yaw_deg = reader.number(f"{path}.yaw_deg", entry.get("yaw_deg", 0.0))
        boxes.append(
            reader.build(
                path,
                Box,
                center=entry["center"],
                size_m=entry["size_m"],
                texture=texture,
                yaw_rad=math.radians(yaw_deg),
                height_m=entry.get("height_m", _DEFAULT_BOX_HEIGHT_M),
            )
        )
    return tuple(boxes)


def _read_surface(reader: _Reader, path: str, data: object, *, ceiling: bool) -> Surface | None:
    if data is None:
        return None
    keys = ("texture", "height_m") if ceiling else ("texture",)
    entry = reader.mapping(path, data, keys)
    texture = reader.texture(f"{path}.texture", entry.get("texture", {"kind": "uniform"}))
    height = entry.get("height_m", _DEFAULT_CEILING_HEIGHT_M) if ceiling else 0.0
    if ceiling:
        height = reader.number(f"{path}.height_m", height, low=0.0, low_open=True)
    return reader.build(path, Surface, texture=texture, height_m=height)  # type: ignore[no-any-return]


def world_from_dict(
    data: Mapping[str, Any], *, source: str = "<dict>", base_dir: Path | None = None
) -> World:
    """Build and validate a world from a mapping shaped like a world file (DESIGN.md section 4).

    Args:
        data: The parsed world file.
        source: Name used in error messages (the file name).
        base_dir: Directory that relative image texture paths are resolved against (the world
            file's folder); None means the current directory.

    Returns:
        The world, with degrees converted to radians and image paths made absolute.

    Raises:
        WorldError: On any unknown key (with a "did you mean"), missing or malformed field,
            degenerate geometry or a start pose inside or too close to a surface.
    """
    reader = _Reader(source, base_dir)
    top = reader.mapping("", data, _TOP_KEYS, ("name", "start"))
    name = top["name"]
    if not isinstance(name, str) or not name.strip():
        raise reader.fail("name", f"expected a non-empty string, got {_got(name)}")
    description = top.get("description", "")
    if description is None:
        description = ""
    if not isinstance(description, str):
        raise reader.fail("description", f"expected a string, got {_got(description)}")
    walls = _read_walls(reader, top.get("walls") or [])
    pillars = _read_pillars(reader, top.get("pillars") or [])
    boxes = _read_boxes(reader, top.get("boxes") or [])
    if not (walls or pillars or boxes):
        raise reader.fail("walls", "expected at least one surface in walls, pillars or boxes")
    floor = _read_surface(reader, "floor", top.get("floor"), ceiling=False)
    ceiling = _read_surface(reader, "ceiling", top.get("ceiling"), ceiling=True)
    start_data = reader.mapping("start", top["start"], ("x", "y", "theta_deg"), ("x", "y"))
    start = reader.build(
        "start",
        Pose2D,
        x_m=reader.number("start.x", start_data["x"]),
        y_m=reader.number("start.y", start_data["y"]),
        theta_rad=math.radians(reader.number("start.theta_deg", start_data.get("theta_deg", 0.0))),
    )
    noise = StartNoise()
    if top.get("start_noise") is not None:
        noise_data = reader.mapping("start_noise", top["start_noise"], ("xy_m", "theta_deg"))
        noise = StartNoise(
            xy_m=reader.number("start_noise.xy_m", noise_data.get("xy_m", 0.0), low=0.0),
            theta_rad=math.radians(
                reader.number("start_noise.theta_deg", noise_data.get("theta_deg", 0.0), low=0.0)
            ),
        )
    goal = None
    if top.get("goal") is not None:
        goal_data = reader.mapping("goal", top["goal"], ("x", "y", "radius_m"), ("x", "y"))
        goal = reader.build(
            "goal",
            Goal,
            x_m=reader.number("goal.x", goal_data["x"]),
            y_m=reader.number("goal.y", goal_data["y"]),
            radius_m=goal_data.get("radius_m", 1.0),
        )
    try:
        return World(
            name=name,
            description=description,
            start=start,
            walls=walls,
            pillars=pillars,
            boxes=boxes,
            floor=floor,
            ceiling=ceiling,
            start_noise=noise,
            goal=goal,
            centreline=top.get("centreline"),
            time_limit_s=top.get("time_limit_s", 120.0),
            source=source,
        )
    except _FieldError as exc:
        raise reader.fail(exc.name, exc.detail) from None


def _texture_to_dict(texture: Texture) -> dict[str, Any]:
    data: dict[str, Any] = {"kind": texture.kind.value}
    for key in _TEXTURE_KEYS[texture.kind][1:]:
        data[key] = getattr(texture, key)
    return data


def world_to_dict(world: World) -> dict[str, Any]:
    """The world as a world-file mapping (DESIGN.md section 4): degrees, plain lists and numbers.

    ``world_from_dict(world_to_dict(world))`` rebuilds the world (angles up to the rounding of
    the degree conversion); ``yaml.safe_dump`` of it is a valid world file. Image paths are
    absolute.
    """

    def point(value: tuple[float, float]) -> list[float]:
        return [float(value[0]), float(value[1])]

    data: dict[str, Any] = {
        "name": world.name,
        "description": world.description,
        "walls": [
            {
                "points": [point(p) for p in wall.points],
                "height_m": wall.height_m,
                "texture": _texture_to_dict(wall.texture),
            }
            for wall in world.walls
        ],
        "pillars": [
            {
                "center": point(pillar.center),
                "radius_m": pillar.radius_m,
                "height_m": pillar.height_m,
                "texture": _texture_to_dict(pillar.texture),
            }
            for pillar in world.pillars
        ],
        "boxes": [
            {
                "center": point(box.center),
                "size_m": point(box.size_m),
                "yaw_deg": math.degrees(box.yaw_rad),
                "height_m": box.height_m,
                "texture": _texture_to_dict(box.texture),
            }
            for box in world.boxes
        ],
        "floor": None
        if world.floor is None
        else {"texture": _texture_to_dict(world.floor.texture)},
        "ceiling": None
        if world.ceiling is None
        else {
            "texture": _texture_to_dict(world.ceiling.texture),
            "height_m": world.ceiling.height_m,
        },
        "start": {
            "x": world.start.x_m,
            "y": world.start.y_m,
            "theta_deg": math.degrees(world.start.theta_rad),
        },
        "start_noise": {
            "xy_m": world.start_noise.xy_m,
            "theta_deg": math.degrees(world.start_noise.theta_rad),
        },
        "goal": None
        if world.goal is None
        else {"x": world.goal.x_m, "y": world.goal.y_m, "radius_m": world.goal.radius_m},
        "centreline": None if world.centreline is None else [point(p) for p in world.centreline],
        "time_limit_s": world.time_limit_s,
    }
    return data


def _worlds_dir() -> Any:
    return resources.files("taunav").joinpath("sim", "worlds")


def bundled_world_ids() -> tuple[str, ...]:
    """Ids of the worlds bundled with taunav (file stems in ``taunav/sim/worlds``), sorted."""
    folder = _worlds_dir()
    if not folder.is_dir():
        return ()
    names: Iterable[str] = (entry.name for entry in folder.iterdir())
    return tuple(sorted(name[: -len(".yaml")] for name in names if name.endswith(".yaml")))


def load_world(world: str | os.PathLike[str]) -> World:
    """Load a world from a bundled id (``"corridor"``) or from a path to a ``.yaml`` file.

    Args:
        world: A bundled id (see :func:`bundled_world_ids`) or a path to any world file.

    Returns:
        The validated world; ``source`` is the file name (bundled) or the path given.

    Raises:
        WorldError: If the world cannot be found or read, is not valid YAML, or fails validation.
    """
    text_path = os.fspath(world)
    ids = bundled_world_ids()
    if isinstance(world, str) and world in ids:
        source = f"{world}.yaml"
        entry = _worlds_dir().joinpath(source)
        with resources.as_file(entry) as file_path:
            return world_from_dict(
                load_yaml_text(
                    file_path.read_text(encoding="utf-8"), source=source, error=WorldError
                ),
                source=source,
                base_dir=file_path.parent,
            )
    path = Path(text_path).expanduser()
    if not path.is_file():
        if isinstance(world, str) and os.sep not in world and not path.suffix:
            hint = did_you_mean(world, ids)
            msg = f"world {world!r}: not a bundled world ({', '.join(ids)}) nor a file{hint}"
        else:
            hint = f"; did you mean the bundled world {path.stem!r}?" if path.stem in ids else ""
            msg = f"{text_path}: no such world file{hint}"
        raise WorldError(msg)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        msg = f"{text_path}: cannot read the world file ({exc})"
        raise WorldError(msg) from None
    data = load_yaml_text(text, source=text_path, error=WorldError)
    if data is None:
        msg = f"{text_path}: the file is empty; expected a world mapping"
        raise WorldError(msg)
    return world_from_dict(data, source=text_path, base_dir=path.resolve().parent)
