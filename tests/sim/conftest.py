"""Fixtures of the simulator tests."""

from __future__ import annotations

import pytest

from taunav.sim.camera import CameraConfig
from taunav.sim.renderer import Renderer
from taunav.sim.world import load_world


@pytest.fixture(scope="module")
def corridor_renderer() -> Renderer:
    """The bundled corridor through a small (188x120) MYNT-like camera."""
    return Renderer(load_world("corridor"), CameraConfig(width_px=188, height_px=120))
