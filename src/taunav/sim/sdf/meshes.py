"""Mesh models, which cannot be rendered, approximated by floor-plan shapes (``MESH_RULES``).

A rule matches a model's name or mesh URI and gives its shapes in the model frame, scaled by
the mesh ``<scale>`` where that is a size; the rules are listed in :mod:`taunav.sim.sdf`.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Final

from taunav.sim.sdf.materials import _noise

__all__ = ["MESH_RULES", "MeshRule"]


_Point = tuple[float, float]
#: (end 0, end 1, height_m, texture)
_WallShape = tuple[_Point, _Point, float, dict[str, Any]]
#: (centre, radius_m, height_m, texture)
_PillarShape = tuple[_Point, float, float, dict[str, Any]]
#: (centre, (length_m, width_m), yaw_rad, height_m, texture)
_BoxShape = tuple[_Point, _Point, float, float, dict[str, Any]]


@dataclass(frozen=True)
class _Shapes:
    """Floor-plan shapes produced by one model (model frame, metres)."""

    walls: tuple[_WallShape, ...] = ()
    pillars: tuple[_PillarShape, ...] = ()
    boxes: tuple[_BoxShape, ...] = ()


@dataclass(frozen=True)
class MeshRule:
    """How a mesh model is approximated.

    Attributes:
        pattern: Regular expression searched (case-insensitive) in the model name and mesh URIs.
        summary: What the approximation is, for the warning.
        shapes: Shapes in the model frame, given the mesh scale (sx, sy, sz).
        scaled: Whether the mesh ``<scale>`` applies to the shapes (False where the scale only
            converts the mesh's units, as prius_hybrid's 0.01 for centimetres).
    """

    pattern: str
    summary: str
    shapes: Callable[[tuple[float, float, float]], _Shapes]
    scaled: bool = True


def _pillar_rule(
    radius_m: float, height_m: float, texture: dict[str, Any]
) -> Callable[[tuple[float, float, float]], _Shapes]:
    def shapes(scale: tuple[float, float, float]) -> _Shapes:
        radius = radius_m * max(scale[0], scale[1])
        return _Shapes(pillars=(((0.0, 0.0), radius, height_m * scale[2], texture),))

    return shapes


def _box_rule(
    size_m: tuple[float, float], height_m: float, texture: dict[str, Any]
) -> Callable[[tuple[float, float, float]], _Shapes]:
    def shapes(scale: tuple[float, float, float]) -> _Shapes:
        size = (size_m[0] * scale[0], size_m[1] * scale[1])
        return _Shapes(boxes=(((0.0, 0.0), size, 0.0, height_m * scale[2], texture),))

    return shapes


def _bridge_shapes(scale: tuple[float, float, float]) -> _Shapes:
    # Deck along the model's y axis (in bridge_tree.world the tree-lined path leads into it at
    # that heading), 16 m long, railings 3.2 m apart and 2 m high: the sizes are guessed.
    half_length = 8.0 * scale[1]
    half_width = 1.6 * scale[0]
    texture = _noise(0.12)
    return _Shapes(
        walls=tuple(
            ((side * half_width, -half_length), (side * half_width, half_length), 2.0, texture)
            for side in (-1.0, 1.0)
        )
    )


#: Mesh models approximated on import, first match wins.
MESH_RULES: Final[tuple[MeshRule, ...]] = (
    MeshRule("truss_bridge", "two side railings 3.2 m apart, 16 m long", _bridge_shapes),
    MeshRule("pine_tree", "a pillar of radius 0.3 m", _pillar_rule(0.3, 4.5, _noise(0.08))),
    MeshRule("oak_tree", "a pillar of radius 0.4 m", _pillar_rule(0.4, 5.0, _noise(0.1))),
    MeshRule("tree", "a pillar of radius 0.3 m", _pillar_rule(0.3, 4.5, _noise(0.08))),
    MeshRule("person", "a pillar of radius 0.25 m", _pillar_rule(0.25, 1.8, _noise(0.05))),
    # prius_hybrid: wheels at model y = -1.41 / +1.45, so its length runs along the model y axis.
    MeshRule(
        "prius",
        "a 1.8 m x 4.5 m box",
        _box_rule((1.8, 4.5), 1.5, _noise(0.3)),
        scaled=False,
    ),
    MeshRule(
        r"(^|[_/ ])car([_/ ]|$)|hatchback|suv|pickup",
        "a 4.5 m x 1.8 m box",
        _box_rule((4.5, 1.8), 1.5, _noise(0.3)),
        scaled=False,
    ),
    MeshRule(
        "house",
        "a 7 m x 5 m box, 4 m high (size guessed, times the mesh scale)",
        _box_rule((7.0, 5.0), 4.0, _noise(0.25)),
    ),
    MeshRule(
        "fountain",
        "a pillar of radius 1.0 m (size guessed)",
        _pillar_rule(1.0, 1.2, _noise(0.1)),
    ),
)


def _match_rule(name: str, uris: list[str]) -> MeshRule | None:
    model_names = [name] + [u.removeprefix("model://").split("/")[0] for u in uris]
    for rule in MESH_RULES:
        if any(re.search(rule.pattern, candidate, re.I) for candidate in model_names):
            return rule
    return None
