"""Generated world families: corridors whose width, bend angle and texture density are parameters.

A sweep over geometry or texture density needs worlds built from numbers rather than read from
files. Each family is a frozen dataclass of parameters whose :meth:`world` method builds the
world through :func:`~taunav.sim.world.world_from_dict`, so a generated world passes exactly
the validation a world file does.

Frame (DESIGN.md section 4): the robot starts at the origin heading +y (theta = 90 deg). The
corridor's first leg runs along +y for ``leg_m``; a :class:`BendFamily` then turns left
(counter-clockwise) by ``bend_deg`` and runs ``exit_m`` more to the goal. Both walls are
``width_m / 2`` either side of the centreline, mitred at the corner, start ``BACK_M`` behind the
start and end ``TAIL_M`` past the goal, and carry Bernoulli textures of density ``p`` (thesis
4.3.1, fig. 4.2) with the bundled worlds' seeds (left wall 1, right wall 2). Ends are open, as in
the bundled straight corridor.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, Any, Final

from taunav.errors import WorldError
from taunav.sim.world import World, world_from_dict

if TYPE_CHECKING:
    from collections.abc import Mapping

__all__ = [
    "BACK_M",
    "TAIL_M",
    "BendFamily",
    "CorridorFamily",
    "WorldFamily",
    "family_parameters",
    "family_world",
]

#: Wall length behind the start pose: the bundled corridor starts 1 m inside its walls.
BACK_M: Final = 1.0
#: Wall length past the goal: the bundled corridor's walls run 1.5 m past its goal.
TAIL_M: Final = 1.5
#: Start noise of the bundled corridor (per-seed perturbation, half-widths).
_START_NOISE: Final = {"xy_m": 0.4, "theta_deg": 10.0}
#: Time limit per metre of centreline: the bundled corridor allows 120 s for 14.7 m at 0.5 m/s,
#: about four times the nominal travel time.
_SECONDS_PER_M: Final = 8.0
_MAX_BEND_DEG: Final = 150.0


class WorldFamily(Enum):
    """Names of the generated families (the ``family:`` value of a sweep's world entry)."""

    CORRIDOR = "corridor"
    BEND = "bend"


def _positive(owner: str, name: str, value: object, *, low: float = 0.0) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        msg = f"{owner}.{name}: expected a number > {low:g}, got {value!r}"
        raise WorldError(msg)
    number = float(value)
    if not (math.isfinite(number) and number > low):
        msg = f"{owner}.{name}: expected a number > {low:g}, got {value!r}"
        raise WorldError(msg)
    return number


def _angle(owner: str, name: str, value: object, *, low: float) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not (low <= float(value) <= _MAX_BEND_DEG)
    ):
        msg = f"{owner}.{name}: expected a number in [{low:g}, {_MAX_BEND_DEG:g}], got {value!r}"
        raise WorldError(msg)
    return float(value)


def _probability(owner: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        msg = f"{owner}.p: expected a number in [0, 1], got {value!r}"
        raise WorldError(msg)
    number = float(value)
    if not (math.isfinite(number) and 0.0 <= number <= 1.0):
        msg = f"{owner}.p: expected a number in [0, 1], got {value!r}"
        raise WorldError(msg)
    return number


def _texture(p: float, cell_m: float, seed: int) -> dict[str, Any]:
    return {"kind": "bernoulli", "p": p, "cell_m": cell_m, "seed": seed}


def _offset_polyline(
    points: list[tuple[float, float]], offset_m: float
) -> list[tuple[float, float]]:
    """The polyline shifted ``offset_m`` to its left (negative: right), mitred at corners.

    At a corner with unit left normals n1, n2 the mitre point is c + h (n1 + n2) / (1 + n1.n2):
    it lies on both shifted legs, at h / cos(bend / 2) from the corner.
    """
    normals = []
    for (x0, y0), (x1, y1) in itertools.pairwise(points):
        length = math.hypot(x1 - x0, y1 - y0)
        normals.append((-(y1 - y0) / length, (x1 - x0) / length))
    shifted = [(points[0][0] + offset_m * normals[0][0], points[0][1] + offset_m * normals[0][1])]
    for index in range(1, len(points) - 1):
        (ax, ay), (bx, by) = normals[index - 1], normals[index]
        scale = offset_m / (1.0 + ax * bx + ay * by)
        cx, cy = points[index]
        shifted.append((cx + scale * (ax + bx), cy + scale * (ay + by)))
    last, normal = points[-1], normals[-1]
    shifted.append((last[0] + offset_m * normal[0], last[1] + offset_m * normal[1]))
    return shifted


def _as_lists(points: list[tuple[float, float]]) -> list[list[float]]:
    return [[x, y] for x, y in points]


def _corridor_data(
    *,
    name: str,
    description: str,
    width_m: float,
    legs_m: tuple[float, ...],
    bends_rad: tuple[float, ...],
    p: float,
    cell_m: float,
    time_limit_s: float | None,
) -> dict[str, Any]:
    """World data of a corridor from the origin along +y, turned between its legs.

    ``legs_m`` are the centreline's pieces, ``bends_rad`` the signed turns (+ = left) between
    them: one more leg than bends.
    """
    turned = 0.0  # from +y, + = left: the direction is (-sin, cos), exact along +y
    centreline = [(0.0, 0.0)]
    for index, leg_m in enumerate(legs_m):
        x, y = centreline[-1]
        centreline.append((x - leg_m * math.sin(turned), y + leg_m * math.cos(turned)))
        if index < len(bends_rad):
            turned += bends_rad[index]
    goal = centreline[-1]
    tail = (goal[0] - TAIL_M * math.sin(turned), goal[1] + TAIL_M * math.cos(turned))
    spine = [(0.0, -BACK_M), *centreline[1:-1], tail]
    half = width_m / 2.0
    length_m = sum(legs_m)
    limit = time_limit_s if time_limit_s is not None else max(60.0, _SECONDS_PER_M * length_m)
    return {
        "name": name,
        "description": description,
        "walls": [
            {
                "points": _as_lists(_offset_polyline(spine, half)),
                "texture": _texture(p, cell_m, 1),
            },
            {
                "points": _as_lists(_offset_polyline(spine, -half)),
                "texture": _texture(p, cell_m, 2),
            },
        ],
        "floor": {"texture": {"kind": "uniform", "gray": 100}},
        "ceiling": None,
        "start": {"x": 0.0, "y": 0.0, "theta_deg": 90.0},
        "start_noise": dict(_START_NOISE),
        "goal": {"x": goal[0], "y": goal[1], "radius_m": 1.0},
        "centreline": _as_lists(centreline),
        "time_limit_s": limit,
    }


@dataclass(frozen=True)
class CorridorFamily:
    """A straight corridor (as the bundled ``corridor``, thesis fig. 8.2) with free dimensions.

    Attributes:
        width_m: Wall-to-wall width, metres, > 0.6 (the robot needs 0.3 m either side at start).
        length_m: Centreline length from the start to the goal, metres, > 1.
        p: Bernoulli texture density of both walls, in [0, 1] (thesis 4.3.1).
        cell_m: Texture cell size, metres, > 0.
        time_limit_s: Episode time limit, seconds; None = 8 s per metre, at least 60 s.
    """

    width_m: float = 3.7
    length_m: float = 14.7
    p: float = 0.05
    cell_m: float = 0.08
    time_limit_s: float | None = None

    def __post_init__(self) -> None:
        owner = "family corridor"
        object.__setattr__(self, "width_m", _positive(owner, "width_m", self.width_m, low=0.6))
        object.__setattr__(self, "length_m", _positive(owner, "length_m", self.length_m, low=1))
        object.__setattr__(self, "p", _probability(owner, self.p))
        object.__setattr__(self, "cell_m", _positive(owner, "cell_m", self.cell_m))
        if self.time_limit_s is not None:
            limit = _positive(owner, "time_limit_s", self.time_limit_s)
            object.__setattr__(self, "time_limit_s", limit)

    def world(self) -> World:
        """Build and validate the world."""
        data = _corridor_data(
            name="corridor-family",
            description=(
                f"generated straight corridor {self.width_m:g} m x {self.length_m:g} m, "
                f"Bernoulli walls p={self.p:g}"
            ),
            width_m=self.width_m,
            legs_m=(self.length_m,),
            bends_rad=(),
            p=self.p,
            cell_m=self.cell_m,
            time_limit_s=self.time_limit_s,
        )
        return world_from_dict(data, source="family corridor")


@dataclass(frozen=True)
class BendFamily:
    """A corridor with one left bend and optionally a second (the U and Z turns).

    ``bend_deg`` = 90 alone is the L turn of thesis fig. 8.8; ``then_deg`` adds a second corner
    ``gap_m`` further on.
    ``bend_deg=90, then_deg=90`` is a U-turn around a divider ``gap_m - width_m`` thick;
    ``bend_deg=90, then_deg=-90`` a Z-turn (left, then right) whose middle leg is ``gap_m``
    long.

    Attributes:
        width_m: Wall-to-wall width, metres, > 0.6.
        leg_m: Centreline length from the start to the (first) corner, metres, > 1.
        exit_m: Centreline length from the last corner to the goal, metres, > 1.
        bend_deg: Left turn at the corner, degrees, in [0, 150]; 0 = straight.
        then_deg: Turn at the second corner, degrees, in [-150, 150], + = left, - = right;
            0 = no second corner. ``bend_deg + then_deg`` is at most 180 (no leg folds back
            across an earlier one).
        gap_m: Centreline length between the two corners, metres; used when ``then_deg`` is
            not 0, and then longer by 0.2 m than both corners' mitre reaches
            (``width_m / 2 * tan(|angle| / 2)`` each): the inner walls keep 0.2 m apart.
        p: Bernoulli texture density of both walls, in [0, 1].
        cell_m: Texture cell size, metres, > 0.
        time_limit_s: Episode time limit, seconds; None = 8 s per metre, at least 60 s.
    """

    width_m: float = 2.7
    leg_m: float = 14.2
    exit_m: float = 13.8
    bend_deg: float = 90.0
    then_deg: float = 0.0
    gap_m: float = 3.2
    p: float = 0.05
    cell_m: float = 0.08
    time_limit_s: float | None = None

    def __post_init__(self) -> None:
        owner = "family bend"
        object.__setattr__(self, "width_m", _positive(owner, "width_m", self.width_m, low=0.6))
        object.__setattr__(self, "leg_m", _positive(owner, "leg_m", self.leg_m, low=1.0))
        object.__setattr__(self, "exit_m", _positive(owner, "exit_m", self.exit_m, low=1.0))
        object.__setattr__(self, "gap_m", _positive(owner, "gap_m", self.gap_m))
        object.__setattr__(self, "bend_deg", _angle(owner, "bend_deg", self.bend_deg, low=0.0))
        object.__setattr__(
            self, "then_deg", _angle(owner, "then_deg", self.then_deg, low=-_MAX_BEND_DEG)
        )
        object.__setattr__(self, "p", _probability(owner, self.p))
        object.__setattr__(self, "cell_m", _positive(owner, "cell_m", self.cell_m))
        if self.time_limit_s is not None:
            limit = _positive(owner, "time_limit_s", self.time_limit_s)
            object.__setattr__(self, "time_limit_s", limit)
        if self.bend_deg + self.then_deg > 180.0:
            msg = (
                f"{owner}: bend_deg + then_deg = {self.bend_deg + self.then_deg:g} turns the "
                "exit back across the first leg; expected at most 180"
            )
            raise WorldError(msg)
        # The inner wall's mitre point is (w/2) tan(bend/2) before the corner along each leg;
        # past the start (or the goal) the inner wall would fold back on itself.
        reach_m = self.width_m / 2.0 * math.tan(math.radians(self.bend_deg) / 2.0)
        then_m = self.width_m / 2.0 * math.tan(math.radians(abs(self.then_deg)) / 2.0)
        last_m = then_m if self.then_deg else reach_m
        if reach_m >= self.leg_m - 0.5 or last_m >= self.exit_m - 0.5:
            msg = (
                f"{owner}: bend_deg={self.bend_deg:g} with width_m={self.width_m:g} needs legs "
                f"longer than {max(reach_m, last_m) + 0.5:.2f} m, got leg_m={self.leg_m:g}, "
                f"exit_m={self.exit_m:g}"
            )
            raise WorldError(msg)
        if self.then_deg and self.gap_m < reach_m + then_m + 0.2:
            msg = (
                f"{owner}: bend_deg={self.bend_deg:g} and then_deg={self.then_deg:g} with "
                f"width_m={self.width_m:g} need gap_m >= {reach_m + then_m + 0.2:.2f}, "
                f"got {self.gap_m:g}"
            )
            raise WorldError(msg)

    def world(self) -> World:
        """Build and validate the world."""
        # Straight-through corners are left out: a 0 degree bend is the straight corridor.
        legs = [self.leg_m]
        bends = []
        turns = [self.bend_deg, self.then_deg] if self.then_deg else [self.bend_deg]
        gaps = [self.gap_m, self.exit_m] if self.then_deg else [self.exit_m]
        for turn_deg, gap_m in zip(turns, gaps, strict=True):
            if turn_deg:
                bends.append(math.radians(turn_deg))
                legs.append(gap_m)
            else:
                legs[-1] += gap_m
        second = (
            f", then a {abs(self.then_deg):g} deg {'left' if self.then_deg > 0 else 'right'} "
            f"bend {self.gap_m:g} m on"
            if self.then_deg
            else ""
        )
        data = _corridor_data(
            name="bend-family",
            description=(
                f"generated corridor {self.width_m:g} m wide with a {self.bend_deg:g} deg left "
                f"bend after {self.leg_m:g} m{second}, {self.exit_m:g} m to the goal, "
                f"Bernoulli walls p={self.p:g}"
            ),
            width_m=self.width_m,
            legs_m=tuple(legs),
            bends_rad=tuple(bends),
            p=self.p,
            cell_m=self.cell_m,
            time_limit_s=self.time_limit_s,
        )
        return world_from_dict(data, source="family bend")


def family_parameters(family: WorldFamily) -> tuple[str, ...]:
    """Names of the parameters a family takes (its dataclass fields), in declaration order."""
    cls = CorridorFamily if family is WorldFamily.CORRIDOR else BendFamily
    return tuple(cls.__dataclass_fields__)


def family_world(family: WorldFamily, params: Mapping[str, Any]) -> World:
    """Build a world of ``family`` with ``params`` (missing ones take the family's defaults).

    Raises:
        WorldError: On an unknown parameter (naming the valid ones) or a bad value.
    """
    names = family_parameters(family)
    unknown = [key for key in params if key not in names]
    if unknown:
        msg = (
            f"family {family.value}: unknown parameter {unknown[0]!r}; "
            f"expected some of {', '.join(names)}"
        )
        raise WorldError(msg)
    if family is WorldFamily.CORRIDOR:
        return CorridorFamily(**params).world()
    return BendFamily(**params).world()
