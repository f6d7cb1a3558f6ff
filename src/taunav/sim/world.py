"""World description (DESIGN.md section 4): the data a world file holds, its loader and checks.

One name for the world API, split by concept into

- :mod:`taunav.sim.world_model`: the frozen dataclasses (walls, pillars, boxes, textures, ...);
- :mod:`taunav.sim.world_geometry`: segments, circles, clearance, perturbed start poses;
- :mod:`taunav.sim.world_schema`: the world-file format, a mapping to a world and back;
- :mod:`taunav.sim.world_files`: the bundled worlds and loading from a file.

A world comes from a YAML file (:func:`load_world`, a bundled id such as ``"corridor"`` or a path)
or from a mapping (:func:`world_from_dict`). Both validate everything and raise
:class:`~taunav.errors.WorldError` naming the file and the field, e.g.
``corridor.yaml: walls[1].texture.p: expected a number in [0, 1], got 1.5``.
"""

from __future__ import annotations

from taunav.sim.world_files import bundled_world_ids, load_world
from taunav.sim.world_geometry import (
    box_corners,
    random_start,
    world_circles,
    world_clearance_m,
    world_segments,
)
from taunav.sim.world_model import (
    START_CLEARANCE_M,
    Box,
    Goal,
    Pillar,
    StartNoise,
    Surface,
    Texture,
    TextureKind,
    Wall,
    World,
)
from taunav.sim.world_schema import (  # the key tables: docs/worlds.md is checked against them
    _TEXTURE_KEYS,  # noqa: F401
    _TOP_KEYS,  # noqa: F401
    world_from_dict,
    world_to_dict,
)
from taunav.types import Pose2D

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
