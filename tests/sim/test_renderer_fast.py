"""The renderer's fast paths: the silhouette search and reused scratch arrays."""

from __future__ import annotations

import math

import numpy as np
import pytest

from taunav.sim.camera import CameraConfig
from taunav.sim.renderer import MipFilter, Renderer, RenderOptions
from taunav.sim.world import Pose2D, load_world

from .camera_support import AHEAD, ROUND, SKY, uniform, world_with


@pytest.mark.parametrize("left_m", [1.5, 1.213, 0.977])
def test_wall_end_pixel_is_blended_by_its_exact_coverage(left_m: float) -> None:
    # A uniform wall (gray 50) 2 m ahead from y = -3 to y = left_m, seen against the sky (200):
    # its left end projects to col = cx - fx * left_m / 2 = 200 - 100 left_m (ROUND camera). The
    # pixel p = floor(col + 0.5) spans [p - 0.5, p + 0.5]; the wall covers p + 0.5 - col of it,
    # so in a row above the horizon p = cover * 50 + (1 - cover) * 200, to the 1/256 px of the
    # silhouette search.
    world = world_with(walls=[{"points": [[2.0, -3.0], [2.0, left_m]], "texture": uniform(50)}])
    frame = Renderer(world, ROUND).render(AHEAD)
    col = 200.0 - 100.0 * left_m
    pixel = math.floor(col + 0.5)
    cover = pixel + 0.5 - col
    assert frame[100, pixel] == pytest.approx(cover * 50 + (1 - cover) * SKY, abs=1.0)
    assert frame[100, pixel - 1] == SKY
    assert frame[100, pixel + 1] == 50


def test_pillar_silhouettes_are_blended_on_both_sides() -> None:
    # Pillar radius 0.5 m, 4 m ahead: tangent columns cx -+ fx tan(asin(r / D)) = 200 -+ 25.20.
    world = world_with(pillars=[{"center": [4.0, 0.0], "radius_m": 0.5, "texture": uniform(50)}])
    frame = Renderer(world, ROUND).render(AHEAD)
    half = 200.0 * math.tan(math.asin(0.125))
    for edge, pillar_side in ((200.0 - half, +1), (200.0 + half, -1)):
        pixel = math.floor(edge + 0.5)
        # Fraction of the pixel on the pillar's side of the edge.
        cover = (pixel + 0.5 - edge) if pillar_side > 0 else (edge - (pixel - 0.5))
        assert frame[140, pixel] == pytest.approx(cover * 50 + (1 - cover) * SKY, abs=1.0)


@pytest.mark.parametrize("mip_filter", list(MipFilter))
def test_scratch_arrays_never_leak_between_frames(mip_filter: MipFilter) -> None:
    # Renders reuse scratch arrays internally; every frame is still its own array, the same
    # pose renders the same frame whatever was rendered in between, and writing into a
    # returned frame changes nothing that follows.
    camera = CameraConfig(width_px=188, height_px=120)
    options = RenderOptions(mip_filter=mip_filter)
    renderer = Renderer(load_world("l-turn"), camera, options=options)
    fresh = Renderer(load_world("l-turn"), camera, options=options)
    a, b = Pose2D(7.156, 0.0, math.pi / 2), Pose2D(7.0, 7.0, math.pi * 0.9)
    first = renderer.render(a)
    first[:] = 0
    renderer.render(b)
    small = Renderer(load_world("corridor"), camera, options=options)
    small.render(Pose2D(0.0, -7.0, math.pi / 2))
    again = renderer.render(a)
    np.testing.assert_array_equal(again, fresh.render(a))
    assert not np.shares_memory(again, renderer.render(a))
    assert again.flags.writeable
