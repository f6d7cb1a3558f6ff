"""The "movers" family: the straight corridor with an object moving in it (issue #15 item 3).

Not navigation worlds of the suite (the bundled 13 stay as they are): a study of what the
controller does when something moves, run by ``benchmarks/movers.py``. Frame as the bundled
corridor (``corridor.yaml``): walls at x = +-1.85 m from y = -8.625 to 8.625, start (0, -7.6)
heading +y, goal (0, 7.1).

- ``cross-d{D}-v{V}``: a pillar (radius 0.25 m) crossing the corridor back and forth
  (pingpong) between x = -1.5 and 1.5 m, D metres ahead of the start, at V m/s; D in 3, 5, 7,
  V in 0.3, 0.6, 1.0. It starts at the left wall.
- ``oncoming-box``: a 0.6 m x 0.6 m box coming down the corridor's centreline at 0.5 m/s from
  y = 8 to y = -5 (2.6 m short of the start: a start must be clear of every mover's path),
  where it stops.
"""

from __future__ import annotations

from typing import Any, Final

from taunav.sim.world import World, world_from_dict

__all__ = ["CROSSING_DISTANCES_M", "CROSSING_SPEEDS_MPS", "mover_worlds"]

#: How far ahead of the start the pillar crosses.
CROSSING_DISTANCES_M: Final = (3.0, 5.0, 7.0)
#: How fast it crosses.
CROSSING_SPEEDS_MPS: Final = (0.3, 0.6, 1.0)

_START_Y_M: Final = -7.6


def _corridor(name: str, description: str, movers: list[dict[str, Any]]) -> World:
    data = {
        "name": name,
        "description": description,
        "walls": [
            {
                "points": [[-1.85, -8.625], [-1.85, 8.625]],
                "texture": {"kind": "bernoulli", "p": 0.05, "cell_m": 0.08, "seed": 1},
            },
            {
                "points": [[1.85, -8.625], [1.85, 8.625]],
                "texture": {"kind": "bernoulli", "p": 0.05, "cell_m": 0.08, "seed": 2},
            },
        ],
        "floor": {"texture": {"kind": "uniform", "gray": 100}},
        "start": {"x": 0.0, "y": _START_Y_M, "theta_deg": 90.0},
        "start_noise": {"xy_m": 0.4, "theta_deg": 10.0},
        "goal": {"x": 0.0, "y": 7.1, "radius_m": 1.0},
        "centreline": [[0.0, _START_Y_M], [0.0, 8.625]],
        "time_limit_s": 60.0,
        "movers": movers,
    }
    return world_from_dict(data, source=f"movers/{name}")


def mover_worlds() -> dict[str, World]:
    """The family's worlds by name, in a fixed order (crossings by distance, then speed)."""
    worlds = {}
    for distance_m in CROSSING_DISTANCES_M:
        for speed_mps in CROSSING_SPEEDS_MPS:
            name = f"cross-d{distance_m:g}-v{speed_mps:g}"
            y_m = _START_Y_M + distance_m
            pillar = {
                "kind": "pillar",
                "radius_m": 0.25,
                "height_m": 1.8,
                "texture": {"kind": "noise", "seed": 7},
                "path": [[-1.5, y_m], [1.5, y_m]],
                "speed_mps": speed_mps,
                "loop": "pingpong",
            }
            description = f"a pillar crossing {distance_m:g} m ahead at {speed_mps:g} m/s"
            worlds[name] = _corridor(name, description, [pillar])
    box = {
        "kind": "box",
        "size_m": [0.6, 0.6],
        "height_m": 1.0,
        "texture": {"kind": "bernoulli", "p": 0.15, "seed": 3},
        "path": [[0.0, 8.0], [0.0, -5.0]],
        "speed_mps": 0.5,
    }
    worlds["oncoming-box"] = _corridor("oncoming-box", "a box coming down the corridor", [box])
    return worlds
