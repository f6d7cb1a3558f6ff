"""Shared pins of the camera, renderer and ground-truth tests: a round camera and tiny worlds."""

from __future__ import annotations

from typing import Any

from taunav.sim.camera import CameraConfig
from taunav.sim.world import Pose2D, World, world_from_dict

__all__ = ["AHEAD", "FLOOR", "ROUND", "SKY", "frontal_wall", "uniform", "world_with"]

# A camera with round numbers: fx = fy = 200 px, principal point (200, 150) (given: the default
# would be the image centre (199.5, 149.5)), mounted at 0.3 m.
ROUND = CameraConfig(
    width_px=400, height_px=300, focal_x_px=200.0, principal_x_px=200.0, principal_y_px=150.0
)
SKY, FLOOR = 200, 100  # default sky gray and the floor gray used below
AHEAD = Pose2D(0.0, 0.0, 0.0)  # at the origin looking along +x


def world_with(**changes: Any) -> World:
    """A world with a uniform floor (gray FLOOR), starting at the origin, plus ``changes``."""
    data: dict[str, Any] = {
        "name": "pins",
        "floor": {"texture": {"kind": "uniform", "gray": FLOOR}},
        "start": {"x": 0.0, "y": 0.0},
    }
    data.update(changes)
    return world_from_dict(data)


def uniform(gray: int) -> dict[str, Any]:
    """A uniform texture of one gray level, as a world file gives it."""
    return {"kind": "uniform", "gray": gray}


def frontal_wall(distance_m: float, height_m: float, *, gray: int = 50) -> World:
    """A 40 m wide uniform wall facing the camera at AHEAD, ``distance_m`` ahead."""
    return world_with(
        walls=[
            {
                "points": [[distance_m, -20.0], [distance_m, 20.0]],
                "height_m": height_m,
                "texture": uniform(gray),
            }
        ]
    )
