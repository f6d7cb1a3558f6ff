"""World model (DESIGN.md section 4): the frozen dataclasses a world is made of, and their checks.

Floor-plan coordinates x, y in metres; heading theta counter-clockwise from +x, radians inside
(files say `_deg`). Every vertical surface stands on the floor (z = 0) and rises to `height_m`.
Every dataclass validates its fields on construction and raises
:class:`~taunav.errors.WorldError` naming the class and the field; the file reader
(:mod:`taunav.sim.world_schema`) turns those into errors naming the file and the field path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Final

import numpy as np
import numpy.typing as npt

from taunav.errors import WorldError
from taunav.sim.world_geometry import clearance_and_owner
from taunav.types import Pose2D

__all__ = [
    "START_CLEARANCE_M",
    "Box",
    "Goal",
    "LoopMode",
    "Mover",
    "MoverKind",
    "Pillar",
    "StartNoise",
    "Surface",
    "Texture",
    "TextureKind",
    "Wall",
    "World",
]

#: Clearance the start pose needs from every surface: about the radius of the Jackal footprint
#: (0.51 m x 0.43 m, DESIGN.md section 5), so a robot is never spawned inside an obstacle.
START_CLEARANCE_M: Final = 0.3

_DEFAULT_WALL_HEIGHT_M: Final = 2.5
_DEFAULT_BOX_HEIGHT_M: Final = 1.0
_DEFAULT_CEILING_HEIGHT_M: Final = 2.5
_LENGTH_EPS_M: Final = 1e-6
#: Largest coordinate or length a world may use: 1000 km. Geometry squares lengths (clearance,
#: segment crossings), so a coordinate of 1e200 m overflowed to inf and then NaN.
_MAX_EXTENT_M: Final = 1e6
_MAX_PATH_POINTS: Final = 10_000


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
    within: float | None = _MAX_EXTENT_M,
) -> float:
    """Return value as a finite float within [low, high] (or (low, high] when low_open).

    ``within`` bounds ``|value|`` besides (default: the largest world extent, so no geometry
    overflows); its message is separate, as it is a sanity bound rather than the domain.
    """
    if low is not None and high is not None:
        expected = f"a number in {'(' if low_open else '['}{low:g}, {high:g}]"
    elif low is not None:
        expected = f"a number {'>' if low_open else '>='} {low:g}"
    else:
        expected = "a number"
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise _FieldError(owner, name, f"expected {expected}, got {_got(value)}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond float range (YAML reads 400 digits as an int)
        number = math.inf
    below = low is not None and (number <= low if low_open else number < low)
    above = high is not None and number > high
    if not math.isfinite(number) or below or above:
        raise _FieldError(owner, name, f"expected {expected}, got {_got(value)}")
    if within is not None and abs(number) > within:
        detail = f"expected {expected} within +-{within:g}, got {_got(value)}"
        raise _FieldError(owner, name, detail)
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
    except (TypeError, ValueError, OverflowError):  # OverflowError: an int beyond float range
        array = np.empty(0)
    if array.shape != (2,) or not np.all(np.abs(array) <= _MAX_EXTENT_M):  # NaN fails too
        detail = f"expected a point [x, y] of numbers within +-{_MAX_EXTENT_M:g}, got {value!r}"
        raise _FieldError(owner, name, detail)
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
    except (TypeError, ValueError, OverflowError):  # OverflowError: an int beyond float range
        array = np.empty(0)
    if array.ndim != 2 or array.shape[1] != 2 or array.shape[0] < 2:
        detail = f"expected a list of at least 2 points [x, y], got {value!r}"
        raise _FieldError(owner, name, detail)
    if not np.all(np.abs(array) <= _MAX_EXTENT_M):  # NaN fails too
        detail = f"expected finite numbers within +-{_MAX_EXTENT_M:g} m, got {value!r}"
        raise _FieldError(owner, name, detail)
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


class MoverKind(Enum):
    """Shape of a mover."""

    PILLAR = "pillar"
    BOX = "box"


class LoopMode(Enum):
    """What a mover does at the end of its path."""

    ONCE = "once"  # stays at the end
    LOOP = "loop"  # on round the path closed back to path[0]
    PINGPONG = "pingpong"  # back along the path, and so on


def _check_path(value: object) -> tuple[tuple[float, float], ...]:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        array = np.empty(0)
    if array.ndim != 2 or array.shape[1] != 2 or not 2 <= array.shape[0] <= _MAX_PATH_POINTS:
        detail = f"expected a list of at least 2 points [x, y], got {value!r}"
        raise _FieldError("Mover", "path", detail)
    points = tuple(_check_point("Mover", "path", row) for row in array)
    lengths = np.hypot(*np.diff(np.asarray(points), axis=0).T)
    for index in np.flatnonzero(lengths <= _LENGTH_EPS_M):
        detail = (
            f"segment {index} from {list(points[index])} to {list(points[index + 1])} "
            "has zero length; expected distinct consecutive points"
        )
        raise _FieldError("Mover", "path", detail)
    return points


@dataclass(frozen=True)
class Mover:
    """A pillar or box moving along a floor-plan polyline (see the module docstring).

    Attributes:
        kind: PILLAR (needs radius_m) or BOX (needs size_m: length along its path, width).
        path: Floor-plan polyline, >= 2 points, metres.
        speed_mps: Speed along the path, > 0.
        texture: Its texture, attached to the object (it moves with it).
        radius_m: PILLAR: radius, > 0.
        size_m: BOX: (length along the path direction, width across it), both > 0.
        height_m: Height; default 2.5 m (pillar) or 1.0 m (box), like the static ones.
        start_delay_s: Waits at path[0] until then, >= 0.
        loop: What it does at the path's end.
    """

    kind: MoverKind
    path: tuple[tuple[float, float], ...]
    speed_mps: float
    texture: Texture
    radius_m: float | None = None
    size_m: tuple[float, float] | None = None
    height_m: float | None = None
    start_delay_s: float = 0.0
    loop: LoopMode = LoopMode.ONCE

    def __post_init__(self) -> None:
        if not isinstance(self.kind, MoverKind):
            raise _FieldError("Mover", "kind", f"expected a MoverKind, got {self.kind!r}")
        if not isinstance(self.loop, LoopMode):
            raise _FieldError("Mover", "loop", f"expected a LoopMode, got {self.loop!r}")
        object.__setattr__(self, "path", _check_path(self.path))
        speed = _check_number("Mover", "speed_mps", self.speed_mps, low=0.0, low_open=True)
        object.__setattr__(self, "speed_mps", speed)
        delay = _check_number("Mover", "start_delay_s", self.start_delay_s, low=0.0)
        object.__setattr__(self, "start_delay_s", delay)
        pillar = self.kind is MoverKind.PILLAR
        needed, unused = ("radius_m", "size_m") if pillar else ("size_m", "radius_m")
        if getattr(self, needed) is None:
            raise _FieldError("Mover", needed, f"required for kind {self.kind.value!r}")
        if getattr(self, unused) is not None:
            detail = f"not used by kind {self.kind.value!r}, got {_got(getattr(self, unused))}"
            raise _FieldError("Mover", unused, detail)
        if pillar:
            radius = _check_number("Mover", "radius_m", self.radius_m, low=0.0, low_open=True)
            object.__setattr__(self, "radius_m", radius)
        else:
            size = _check_point("Mover", "size_m", self.size_m)
            if min(size) <= 0.0:
                raise _FieldError("Mover", "size_m", f"expected two sizes > 0, got {list(size)}")
            object.__setattr__(self, "size_m", size)
        default = _DEFAULT_WALL_HEIGHT_M if pillar else _DEFAULT_BOX_HEIGHT_M
        height = default if self.height_m is None else self.height_m
        height = _check_number("Mover", "height_m", height, low=0.0, low_open=True)
        object.__setattr__(self, "height_m", height)

    @property
    def route(self) -> tuple[tuple[float, float], ...]:
        """The polyline travelled: the path, closed back to path[0] for LOOP."""
        first, last = self.path[0], self.path[-1]
        closed = math.hypot(first[0] - last[0], first[1] - last[1]) <= _LENGTH_EPS_M
        if self.loop is LoopMode.LOOP and not closed:
            return (*self.path, first)
        return self.path

    @property
    def reach_m(self) -> float:
        """Farthest a point of the object lies from its centre (radius, half-diagonal)."""
        if self.radius_m is not None:
            return self.radius_m
        size = self.size_m or (0.0, 0.0)
        return math.hypot(size[0] / 2.0, size[1] / 2.0)

    @property
    def turns(self) -> bool:
        """Whether the object's yaw ever changes: a box on a path with more than one direction."""
        if self.kind is MoverKind.PILLAR:
            return False
        edges = np.diff(np.asarray(self.route), axis=0)
        yaws = np.arctan2(edges[:, 1], edges[:, 0])
        return bool(np.any(yaws != yaws[0]))

    def path_clearance_m(self, x_m: float, y_m: float) -> float:
        """Distance from a point to the area the object sweeps (negative inside it)."""
        route = np.asarray(self.route)
        p0, edge = route[:-1], np.diff(route, axis=0)
        rel = np.array([x_m, y_m]) - p0
        t = np.clip(np.sum(rel * edge, axis=1) / np.sum(edge * edge, axis=1), 0.0, 1.0)
        gap = np.hypot(*(rel - t[:, None] * edge).T)
        return float(gap.min()) - self.reach_m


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
            value = _check_number(
                "Goal",
                name,
                getattr(self, name),
            )
            object.__setattr__(self, name, value)
        radius = _check_number("Goal", "radius_m", self.radius_m, low=0.0, low_open=True)
        object.__setattr__(self, "radius_m", radius)


@dataclass(frozen=True)
class World:
    """A whole world (DESIGN.md section 4).

    Construction checks the geometry: at least one vertical surface, and a start pose at least
    :data:`START_CLEARANCE_M` from every wall, box and pillar, and from the whole area every
    mover (:class:`Mover`) sweeps along its path.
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
    movers: tuple[Mover, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise _FieldError("World", "name", f"expected a non-empty string, got {self.name!r}")
        for name in ("walls", "pillars", "boxes", "movers"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        if not (self.walls or self.pillars or self.boxes or self.movers):
            detail = "expected at least one surface in walls, pillars, boxes or movers, got none"
            raise _FieldError("World", "walls", detail)
        if self.centreline is not None:
            line = _check_polyline("World", "centreline", self.centreline)
            object.__setattr__(self, "centreline", line)
        limit = _check_number("World", "time_limit_s", self.time_limit_s, low=0.0, low_open=True)
        object.__setattr__(self, "time_limit_s", limit)
        _check_point("World", "start", (self.start.x_m, self.start.y_m))
        clearance, nearest = clearance_and_owner(self, np.array([[self.start.x_m, self.start.y_m]]))
        if clearance[0] < START_CLEARANCE_M:
            where = "inside" if clearance[0] < 0.0 else f"{clearance[0]:.2f} m from"
            detail = (
                f"(x, y) = ({self.start.x_m:g}, {self.start.y_m:g}) is {where} {nearest[0]}; "
                f"expected at least {START_CLEARANCE_M:g} m clearance (robot footprint)"
            )
            raise _FieldError("World", "start", detail)
        for index, mover in enumerate(self.movers):
            gap = mover.path_clearance_m(self.start.x_m, self.start.y_m)
            if gap < START_CLEARANCE_M:
                detail = (
                    f"(x, y) = ({self.start.x_m:g}, {self.start.y_m:g}) is {gap:.2f} m from the "
                    f"path of movers[{index}] (swept by its {mover.reach_m:g} m reach); expected "
                    f"at least {START_CLEARANCE_M:g} m clearance from every mover's whole path"
                )
                raise _FieldError("World", "start", detail)
