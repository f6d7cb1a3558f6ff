"""The floor and ceiling as the camera sees them (taunav.sim.planes)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from taunav.sim.planes import DEFAULT_FLOOR, background_image, build_plane, draw_plane
from taunav.sim.world import Pose2D, Surface, Texture, TextureKind

from .camera_support import ROUND

CHECKER = Surface(Texture(TextureKind.CHECKER, cell_m=0.5))


def test_floor_rows_and_ray_table() -> None:
    # ROUND: cy = 150, fx = fy = 200, mounted at 0.3 m. The floor is seen in rows 151..299 (row
    # 150 is the horizon); row r's point lies 0.3 * 200 / (r - 150) ahead, and column c's ray
    # adds (200 - c) / 200 of that to the left.
    plane = build_plane(ROUND, CHECKER, ceiling=False, texels_per_cell=16)
    assert plane.rows == slice(151, 300)
    assert plane.forward_m.shape == plane.left_m.shape == (149, 400)
    assert plane.forward_m[19, 0] == pytest.approx(3.0, rel=1e-6)  # row 170
    assert plane.left_m[19, 0] == pytest.approx(3.0, rel=1e-6)
    assert plane.left_m[19, 200] == 0.0
    assert not plane.uniform
    # The bands tile the plane's rows in order; the far rows near the horizon take the coarser
    # mip levels, so the far floor blurs rather than aliases.
    bounds = [(start, end) for start, end, _, _ in plane.bands]
    assert bounds[0][0] == 0
    assert bounds[-1][1] == 149
    assert all(end == start for (_, end), (start, _) in itertools.pairwise(bounds))
    levels = [level for _, _, level, _ in plane.bands]
    assert levels == sorted(levels, reverse=True)
    assert levels[0] > levels[-1]


def test_ceiling_plane_rows() -> None:
    ceiling = Surface(Texture(TextureKind.UNIFORM, gray=60), height_m=2.5)
    plane = build_plane(ROUND, ceiling, ceiling=True, texels_per_cell=16)
    assert plane.rows == slice(0, 150)
    assert plane.forward_m[10, 0] == pytest.approx(2.2 * 200 / 140, rel=1e-6)
    assert plane.uniform


def test_background_mixes_the_horizon_row() -> None:
    floor = build_plane(ROUND, DEFAULT_FLOOR, ceiling=False, texels_per_cell=16)
    image = background_image(ROUND, floor, None, sky_gray=200)
    assert image.shape == (300, 400)
    assert not image.flags.writeable
    # Row 150 is half above and half below the horizon: (200 + 100) / 2.
    assert np.all(image[:150] == 200)
    assert np.all(image[150] == 150)
    assert np.all(image[151:] == 100)


def test_draw_plane_repeats_with_the_texture_period() -> None:
    import cv2  # noqa: PLC0415

    plane = build_plane(ROUND, CHECKER, ceiling=False, texels_per_cell=16)
    frames = []
    for shift_m in (0.0, 1.0):
        frame = np.zeros((300, 400), dtype=np.uint8)
        draw_plane(frame, plane, Pose2D(0.25 + shift_m * plane.period_u_m, 0.25, 0.3), cv2=cv2)
        frames.append(frame)
    assert not frames[0][:151].any()  # only the floor's rows are drawn
    assert frames[0][151:].std() > 10.0
    np.testing.assert_array_equal(frames[0], frames[1])
