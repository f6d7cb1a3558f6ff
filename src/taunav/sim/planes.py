"""The floor and ceiling as the camera sees them: per-pixel rays, mip bands and drawing.

A horizontal plane is seen in the rows on its side of the horizon (``cy``): the plane point
behind row r lies ``rise * fy / |r - cy|`` ahead of the camera, ``rise`` being the camera's
height above the floor or the ceiling's height above the camera, and a column's ray adds
``(cx - col) / fx`` of that to the left. Those body-frame offsets are a table fixed by the
camera (:class:`Plane`); a frame rotates and shifts them to the pose and samples the plane's
texture with ``cv2.remap``, from the mip level each row's pixel footprint needs, so the far floor
blurs rather than aliases. Uniform planes are drawn once into the background frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Final

import numpy as np
import numpy.typing as npt

from taunav.sim.texture import MipChain, mip_chain, surface_texels, texture_rng
from taunav.sim.world import Surface, Texture, TextureKind

if TYPE_CHECKING:
    from types import ModuleType

    from taunav.sim.camera import CameraConfig
    from taunav.sim.world import Pose2D

__all__ = ["DEFAULT_FLOOR", "Plane", "background_image", "build_plane", "draw_plane"]

Float32Array = npt.NDArray[np.float32]
UInt8Image = npt.NDArray[np.uint8]

#: The floor of a world that names none: uniform gray 100.
DEFAULT_FLOOR: Final = Surface(Texture(TextureKind.UNIFORM, gray=100))


@dataclass(frozen=True)
class Plane:
    """A floor or ceiling as the camera sees it: its rows, body-frame ray table, mip bands."""

    rows: slice
    forward_m: Float32Array  # (rows, W) forward offset of the plane point behind each pixel
    left_m: Float32Array  # (rows, W) leftward offset
    mips: MipChain
    period_u_m: float
    period_v_m: float
    uniform: bool
    # (first row, end row) within `rows`, mip level, per-pixel weight of level + 1 (or None).
    bands: tuple[tuple[int, int, int, Float32Array | None], ...]


def build_plane(
    camera: CameraConfig, surface: Surface, *, ceiling: bool, texels_per_cell: int
) -> Plane:
    """Lay out a floor or ceiling for a camera: its texture's mip chain and per-pixel rays.

    Args:
        camera: The camera.
        surface: The floor or ceiling (its ``height_m`` is the ceiling's height).
        ceiling: Whether the surface is the ceiling (seen above the horizon) or the floor.
        texels_per_cell: Texel resolution of bernoulli and checker cells.

    Returns:
        The plane's rows, ray table and mip bands.
    """
    fx, fy, cx, cy = camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px
    mount = camera.mount_height_m
    rise = surface.height_m - mount if ceiling else mount
    rows = np.arange(camera.height_px, dtype=np.float64)
    offset = (cy - rows) if ceiling else (rows - cy)
    seen = np.flatnonzero(offset > 0.0)
    first, end = (int(seen[0]), int(seen[-1]) + 1) if seen.size else (0, 0)
    forward = rise * fy / offset[first:end]  # depth of the plane point in each row
    image = surface_texels(
        surface.texture,
        extent_u_m=1.0,
        extent_v_m=1.0,
        closed_u=True,
        wrap_v=True,
        rng=texture_rng(surface.texture, role=2 if ceiling else 1, index=0),
        texels_per_cell=texels_per_cell,
    )
    mips = mip_chain(image)
    density = max(mips.texels_per_m_u[0], mips.texels_per_m_v[0])
    # Footprint of a pixel on the plane: depth / fx across, and along the view direction
    # the change of depth from one row to the next, depth^2 / (rise fy). Isotropic levels
    # follow the larger one, so the far floor blurs rather than aliases.
    footprint = np.maximum(forward / fx, forward**2 / (abs(rise) * fy))
    lod = np.log2(np.maximum(footprint * density, 1e-12))
    top_level = len(mips.levels) - 1
    level = np.clip(np.floor(lod), 0, top_level).astype(int)
    weight = np.where(level >= top_level, 0.0, np.clip(lod - level, 0.0, 1.0))
    # Bands of rows sharing a level and whether they blend with the next one, so rows that
    # need one level cost one remap.
    blends = weight > 0.0
    bands = []
    start = 0
    for index in range(1, len(level) + 1):
        if index < len(level) and (level[index], blends[index]) == (
            level[start],
            blends[start],
        ):
            continue
        weights = None
        if blends[start]:
            band_weight = weight[start:index].astype(np.float32)[:, None]
            weights = np.ascontiguousarray(
                np.broadcast_to(band_weight, (index - start, camera.width_px))
            )
        bands.append((start, index, int(level[start]), weights))
        start = index
    left = forward[:, None] * ((cx - np.arange(camera.width_px, dtype=np.float64)) / fx)
    return Plane(
        rows=slice(first, end),
        forward_m=np.ascontiguousarray(
            np.broadcast_to(forward[:, None], left.shape), dtype=np.float32
        ),
        left_m=left.astype(np.float32),
        mips=mips,
        period_u_m=mips.levels[0].shape[1] / mips.texels_per_m_u[0],
        period_v_m=mips.levels[0].shape[0] / mips.texels_per_m_v[0],
        uniform=surface.texture.kind is TextureKind.UNIFORM,
        bands=tuple(bands),
    )


def background_image(
    camera: CameraConfig, floor: Plane, ceiling: Plane | None, *, sky_gray: int
) -> UInt8Image:
    """The frame before any texture is drawn: planes at their mean gray, sky above the horizon.

    Sky (or the ceiling's mean) above the horizon, the floor's mean below; uniform planes are
    drawn in full, since nothing on them changes from frame to frame.

    Args:
        camera: The camera.
        floor: The floor as :func:`build_plane` laid it out.
        ceiling: The ceiling, or None under open sky.
        sky_gray: Gray level of the sky, 0-255.

    Returns:
        Shape (height_px, width_px), uint8, read-only.
    """
    upper = ceiling.mips.mean_gray if ceiling else float(sky_gray)
    rows = np.arange(camera.height_px, dtype=np.float64)
    # The row through the horizon mixes both by coverage.
    below = np.clip(rows + 0.5 - camera.cy_px, 0.0, 1.0)
    far = below * floor.mips.mean_gray + (1.0 - below) * upper
    background = np.empty((camera.height_px, camera.width_px), dtype=np.uint8)
    background[:] = np.rint(far).astype(np.uint8)[:, None]
    for plane in (floor, ceiling):
        if plane is not None and plane.uniform:
            background[plane.rows] = np.uint8(round(plane.mips.mean_gray))
    background.setflags(write=False)
    return background


def draw_plane(out: UInt8Image, plane: Plane, pose: Pose2D, *, cv2: ModuleType) -> None:
    """Draw a textured plane's rows into a frame, each band of rows from its mip level(s).

    Args:
        out: The frame, shape (height_px, width_px), uint8, drawn in place.
        plane: The floor or ceiling (:func:`build_plane`).
        pose: Robot pose.
        cv2: The OpenCV module (imported by the caller, so importing this module stays light).
    """
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    # Move the texture origin by whole periods next to the robot: coordinates stay small
    # (cv2.remap takes 16-bit integer texel positions) and the pattern does not change.
    x_rel = pose.x_m - math.floor(pose.x_m / plane.period_u_m) * plane.period_u_m
    y_rel = pose.y_m - math.floor(pose.y_m / plane.period_v_m) * plane.period_v_m
    target = out[plane.rows]
    top_level = len(plane.mips.levels) - 1
    for start, end, level, weights in plane.bands:
        if level == top_level:
            target[start:end] = plane.mips.levels[level][0, 0]
            continue
        forward, left = plane.forward_m[start:end], plane.left_m[start:end]
        samples = []
        for lv in (level,) if weights is None else (level, level + 1):
            du, dv = plane.mips.texels_per_m_u[lv], plane.mips.texels_per_m_v[lv]
            map_x = cv2.addWeighted(forward, c * du, left, -s * du, x_rel * du - 0.5)
            map_y = cv2.addWeighted(forward, s * dv, left, c * dv, y_rel * dv - 0.5)
            samples.append(
                cv2.remap(
                    plane.mips.levels[lv],
                    map_x,
                    map_y,
                    cv2.INTER_LINEAR,
                    borderMode=cv2.BORDER_WRAP,
                )
            )
        if weights is None:
            target[start:end] = samples[0]
        else:
            target[start:end] = cv2.blendLinear(samples[0], samples[1], 1.0 - weights, weights)
