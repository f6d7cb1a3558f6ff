"""The simulated camera's renderer: 2.5D worlds drawn by one ray cast per image column.

:class:`Renderer` draws vertical walls, box sides and pillars on a floor, under an optional
ceiling or open sky, in numpy and ``cv2.remap``: each column's ray is cast against the world
(:mod:`taunav.sim.raycast`), the surfaces it sees are peeled into layers drawn farthest first,
each sampled from a texture atlas at the mip (ripmap) levels its texel footprint needs, so
moving textures do not alias into spurious flow; surface edges are blended by their exact
coverage. Floor and ceiling are :mod:`taunav.sim.planes`; the exact geometry behind a frame is
:mod:`taunav.sim.ground_truth`.

Two effects of a real camera belong here, where the geometry is known (``sensor.shading`` and
the lens of ``camera.k1``, ``camera.k2``; docs/sensor.md), both off by default, and then the
frames are the same bit for bit as without them:

- Shading (:attr:`RenderOptions.shading`): the gray levels of textures are reflectances, lit by
  a light at the camera with a share ``s`` and by an even ambient light with the rest, so a
  surface's radiance is scaled by ``(1 - s) + s cos(i) / (1 + d / d0)``, ``i`` the angle between
  the ray and the surface normal, ``d`` the distance and ``d0`` the falloff distance (no falloff
  when 0). Walls, boxes and pillars take the incidence and distance of their column's
  horizontal ray (a vertical surface's shading is constant up a column, as under a vertical
  strip light), floor and ceiling those of each pixel's ray. The gain is applied as uint8
  fixed point (steps of 1/255).
- Lens distortion: the ideal pinhole image of a canvas wide enough for the lens is rendered and
  remapped to the distorted frame (:class:`~taunav.sim.camera.Lens`).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Final

import numpy as np
import numpy.typing as npt

from taunav.config.run import MipFilter
from taunav.errors import InputError
from taunav.sim.camera import Lens
from taunav.sim.ground_truth import (
    CEILING_ID,
    FLOOR_ID,
    SKY_ID,
    GroundTruth,
    SurfaceKind,
    background_truth,
    cast_rays,
)
from taunav.sim.planes import DEFAULT_FLOOR, Plane, background_image, build_plane, draw_plane
from taunav.sim.raycast import Layer, compile_scene, ray_directions, u_footprint_m, visible_layers
from taunav.sim.render_options import RenderOptions
from taunav.sim.texture import TextureAtlas, surface_texels, texture_rng

if TYPE_CHECKING:
    from taunav.sim.camera import CameraConfig
    from taunav.sim.ground_truth import RayHits
    from taunav.sim.world import Pose2D, World

__all__ = ["MipFilter", "RenderOptions", "Renderer"]

FloatArray = npt.NDArray[np.float64]
Float32Array = npt.NDArray[np.float32]
IndexArray = npt.NDArray[np.intp]
UInt8Image = npt.NDArray[np.uint8]

# Silhouette edges are located to 1 / 16**2 = 1/256 px, finer than uint8 coverage.
_EDGE_SEARCH_WAYS: Final = 16
_EDGE_SEARCH_ROUNDS: Final = 2
# A surface's texture is sampled in column chunks, each over the rows its columns need, built
# from this many tiles of columns (each at least 16 wide)...
_CHUNK_TILES: Final = 24
# ...merged unless splitting saves more than this many sampled pixels (a chunk's few remap
# and blend calls cost about as much as sampling that many pixels).
_CHUNK_COST_PX: Final = 2048


@dataclass(frozen=True)
class _Fetch:
    """One texture fetch per column: atlas x, and atlas y = a + b * row; blend weight."""

    x: Float32Array
    a: Float32Array
    b: Float32Array
    weight: Float32Array


class Renderer:
    """Renders a world through a camera; build once per world and camera, then call per frame.

    Construction lays out every surface's texture (seeded by the texture's seed and the
    surface's id, so a world always looks the same), builds the ripmap atlas and the per-pixel
    ray tables of floor and ceiling. :meth:`render` then costs one ray cast per column and a
    few ``cv2.remap`` calls; :meth:`ground_truth` is separate so rendering alone stays fast.

    Surface ids: walls 0..W-1 in file order, then boxes, pillars and movers; :data:`FLOOR_ID`,
    :data:`CEILING_ID` and :data:`SKY_ID` are negative. Known limits of the 2.5D model: the
    top faces of surfaces lower than the camera are not drawn, and only the nearest surface's
    vertical silhouettes are anti-aliased (a far wall's end seen above a box is not).

    A renderer reuses frame-sized scratch arrays from one render to the next (every frame it
    returns is still a new array): use one renderer per thread.

    Args:
        world: The world.
        camera: The camera.
        options: Renderer settings.
    """

    #: Time the scene's movers are at (views from at() have their own).
    _t_s: float = 0.0

    def __init__(
        self, world: World, camera: CameraConfig, *, options: RenderOptions | None = None
    ) -> None:
        import cv2  # noqa: PLC0415 (heavy import kept out of module import)

        self._cv2 = cv2
        self.world = world
        #: The camera whose frames :meth:`render` returns (distorted if it has k1, k2).
        self.camera = camera
        self.options = RenderOptions() if options is None else options
        #: The lens of a distorted camera (None without distortion): the renderer draws the
        #: ideal pinhole image of ``lens.canvas`` and remaps it to the frame.
        self.lens: Lens | None = Lens.of(camera) if camera.has_distortion else None
        if self.lens is not None:
            # Fixed-point maps: remap's fast path (1/32 px steps, finer than the noise floor).
            self._lens_maps = cv2.convertMaps(
                self.lens.map_x, self.lens.map_y, cv2.CV_16SC2, nninterpolation=False
            )
        view = camera if self.lens is None else self.lens.canvas
        self._view = view
        camera = view
        self._scene, layouts, names = compile_scene(world)
        #: Name of each surface id >= 0, e.g. "walls[0]".
        self.surface_names: tuple[str, ...] = names
        images = [
            surface_texels(
                layout.texture,
                extent_u_m=layout.extent_u_m,
                extent_v_m=layout.height_m,
                closed_u=layout.closed,
                wrap_v=False,
                rng=texture_rng(layout.texture, role=0, index=index),
                texels_per_cell=self.options.texels_per_cell,
            )
            for index, layout in enumerate(layouts)
        ]
        self._atlas = TextureAtlas.build(images)
        width, height = camera.width_px, camera.height_px
        #: Shape (W,), lateral slope (cx - col) / fx of each column's ray (left positive).
        self.slopes: FloatArray = (camera.cx_px - np.arange(width, dtype=np.float64)) / camera.fx_px
        #: Shape (H,), vertical slope (cy - row) / fy of each row's ray (up positive).
        self.slopes_up: FloatArray = (camera.cy_px - np.arange(height, dtype=np.float64)) / (
            camera.fy_px
        )
        self._ray_length = np.sqrt(1.0 + self.slopes**2)
        #: Shape (H, 1), row index as float64, for per-pixel masks.
        self.row_index: FloatArray = np.arange(height, dtype=np.float64)[:, None]
        self._rows_f32 = np.arange(height, dtype=np.float32)[:, None]
        self._rows_i16 = np.arange(height, dtype=np.int16)[:, None]
        self._buffers: dict[str, npt.NDArray[Any]] = {}
        self._edge_steps = np.arange(1, _EDGE_SEARCH_WAYS, dtype=np.float64)
        self._columns = np.arange(width)
        tile = max(16, -(-width // _CHUNK_TILES))
        self._tile_starts = np.arange(0, width, tile)
        # Equal heights above the camera: a nearer surface hides farther ones entirely.
        visible = self._scene.visible_height_m
        self._single_layer = bool(
            visible.size == 0
            or (np.all(visible == visible[0]) and visible[0] > camera.mount_height_m)
        )
        self._rise_m = visible - camera.mount_height_m
        per_cell = self.options.texels_per_cell
        floor = world.floor or DEFAULT_FLOOR
        self._floor = build_plane(camera, floor, ceiling=False, texels_per_cell=per_cell)
        self._ceiling = (
            build_plane(camera, world.ceiling, ceiling=True, texels_per_cell=per_cell)
            if world.ceiling
            else None
        )
        background = background_image(
            camera, self._floor, self._ceiling, sky_gray=self.options.sky_gray
        )
        # Per-pixel uint8 gains (x 1/255) of floor and ceiling rows when shading.
        self._plane_gains: list[tuple[slice, UInt8Image]] = []
        if self.options.shading > 0.0:
            background = background.copy()
            planes = [(self._floor, camera.mount_height_m)]
            if world.ceiling is not None and self._ceiling is not None:
                planes.append((self._ceiling, world.ceiling.height_m - camera.mount_height_m))
            for plane, rise_m in planes:
                gain = self._plane_gain(plane, rise_m)
                rows = background[plane.rows]
                cv2.multiply(rows, gain, dst=rows, scale=1.0 / 255.0)
                if not plane.uniform:
                    self._plane_gains.append((plane.rows, gain))
            background.setflags(write=False)
        self._background = background
        ceiling_m = self._scene.ceiling_m if self._ceiling is not None else None
        self.background_depth_m, self.background_id = background_truth(camera, ceiling_m)

    def _plane_gain(self, plane: Plane, rise_m: float) -> UInt8Image:
        """Shading of a floor or ceiling's rows: uint8 gains, 255 = 1."""
        forward = plane.forward_m.astype(np.float64)
        left = plane.left_m.astype(np.float64)
        distance = np.sqrt(forward**2 + left**2 + rise_m**2)
        gain = self.options.shading_gain(abs(rise_m) / distance, distance)
        return np.ascontiguousarray(np.rint(255.0 * gain).clip(0, 255).astype(np.uint8))

    def _column_gain(self, dirs: FloatArray, normal: FloatArray, depth: FloatArray) -> UInt8Image:
        """Shading of a vertical surface per column: uint8 gains (255 = 1), shape (W,)."""
        length = self._ray_length  # |f + a l| of each column's plan ray
        cos_incidence = np.abs(dirs[:, 0] * normal[:, 0] + dirs[:, 1] * normal[:, 1]) / length
        gain = self.options.shading_gain(cos_incidence, depth * length)
        return np.rint(255.0 * gain).clip(0, 255).astype(np.uint8)

    # ------------------------------------------------------------------- walls

    def _layers(self, pose: Pose2D) -> tuple[FloatArray, FloatArray, list[Layer]]:
        """Ray origin, column ray directions and the visible layers of every column."""
        camera = self._view
        origin = np.array([pose.x_m, pose.y_m])
        dirs = ray_directions(self.slopes, pose.theta_rad)
        depth = self._scene.depths(origin, dirs)
        if depth.shape[1] == 0:
            return origin, dirs, []
        if self._single_layer:
            index = depth.argmin(axis=1)
            peeled = [(index, depth[self._columns, index])]
        else:
            peeled = visible_layers(depth, self._rise_m, max_layers=self.options.max_layers)
        fy, cy, mount = camera.fy_px, camera.cy_px, camera.mount_height_m
        layers = []
        for candidate, best in peeled:
            valid = np.isfinite(best)
            safe = np.where(valid, best, 1.0)
            top = cy - (self._scene.visible_height_m[candidate] - mount) * fy / safe
            layers.append(
                Layer(
                    valid=valid,
                    depth_m=np.where(valid, best, np.inf),
                    safe_depth_m=safe,
                    candidate=candidate,
                    surface_id=self._scene.surface_id[candidate],
                    top_row=np.where(valid, top, np.inf),
                    bottom_row=np.where(valid, cy + mount * fy / safe, -np.inf),
                )
            )
        return origin, dirs, layers

    def _fetches(
        self, pose: Pose2D, origin: FloatArray, dirs: FloatArray, layer: Layer
    ) -> tuple[list[_Fetch], FloatArray]:
        """Texture fetches of a layer (mip levels from each column's texel footprint), normals."""
        camera = self._view
        atlas = self._atlas
        valid = layer.valid
        depth = layer.safe_depth_m
        candidate = layer.candidate
        u, normal, tangent = self._scene.hit_frames(origin, dirs, candidate, depth)
        left = np.array([-math.sin(pose.theta_rad), math.cos(pose.theta_rad)])  # as pose_frame
        du_m = u_footprint_m(
            depth, dirs, normal=normal, tangent=tangent, left=left, fx_px=camera.fx_px
        )
        tex = layer.surface_id
        lod_u = np.log2(np.maximum(du_m * atlas.texels_per_m_u[tex, 0, 0], 1e-12))
        lod_v = np.log2(np.maximum(depth / camera.fy_px * atlas.texels_per_m_v[tex, 0, 0], 1e-12))
        mode = self.options.mip_filter
        u_levels = _split_levels(
            lod_u, atlas.levels_u[tex] - 1, linear=mode is not MipFilter.NEAREST
        )
        v_levels = _split_levels(lod_v, atlas.levels_v[tex] - 1, linear=mode is MipFilter.LINEAR)
        u_mod = np.mod(u, atlas.period_u_m[tex])
        height = self._scene.height_m[candidate]
        fy, cy, mount = camera.fy_px, camera.cy_px, camera.mount_height_m
        # v (metres down from the surface's top) of row r is (h - mount) + (r - cy) t / fy.
        v_top = (height - mount) - cy * depth / fy
        v_per_row = depth / fy
        fetches: list[_Fetch] = []
        for lv, weight_v in v_levels:
            for lu, weight_u in u_levels:
                weight = weight_v * weight_u
                if fetches and not (weight[valid] > 0.0).any():
                    continue
                per_u = atlas.texels_per_m_u[tex, lv, lu]
                per_v = atlas.texels_per_m_v[tex, lv, lu]
                x = atlas.x0[tex, lv, lu] + u_mod * per_u - 0.5
                a = atlas.y0[tex, lv, lu] + v_top * per_v - 0.5
                b = v_per_row * per_v
                fetches.append(
                    _Fetch(
                        x.astype(np.float32),
                        a.astype(np.float32),
                        b.astype(np.float32),
                        weight.astype(np.float32),
                    )
                )
        return fetches, normal

    def _scratch(
        self, name: str, dtype: type[np.generic], rows: int, cols: int | None = None
    ) -> npt.NDArray[Any]:
        """A C-contiguous (rows, cols) array on a full-frame scratch buffer kept across frames.

        Fresh frame-sized temporaries cost more than the arithmetic on them (the allocator
        hands back pages the kernel must zero again), so the per-pixel passes of a render
        reuse these. They hold nothing between calls; they make a Renderer unfit for use
        from two threads at once. ``cols`` None = the image width.
        """
        buffer = self._buffers.get(name)
        if buffer is None:
            size = self._view.height_px * self._view.width_px
            buffer = np.empty(size, dtype=dtype)
            self._buffers[name] = buffer
        width = self._view.width_px if cols is None else cols
        return buffer[: rows * width].reshape(rows, width)

    def _chunks(
        self, need_low: IndexArray, need_high: IndexArray
    ) -> list[tuple[int, int, int, int]]:
        """Column chunks (col0, col1, row0, row1) covering the rows each column needs.

        Column c needs rows need_low[c] <= r < need_high[c] (none if need_high <= need_low).
        Tiles of columns are merged left to right while one chunk costs fewer pixels (plus
        _CHUNK_COST_PX for each chunk that samples anything) than two: a wall seen down a
        corridor needs tall columns at the image sides and short ones in the middle.
        """
        starts = self._tile_starts
        lows = np.minimum.reduceat(need_low, starts).tolist()
        highs = np.maximum.reduceat(need_high, starts).tolist()
        bounds = [*starts.tolist(), self._view.width_px]
        chunks: list[tuple[int, int, int, int]] = []
        col0, low, high = 0, lows[0], highs[0]
        for index in range(1, len(lows)):
            tile0, tile1 = bounds[index], bounds[index + 1]
            tile_low, tile_high = lows[index], highs[index]
            merged_low, merged_high = min(low, tile_low), max(high, tile_high)
            merged = (tile1 - col0) * max(0, merged_high - merged_low)
            apart = (tile0 - col0) * max(0, high - low) + (tile1 - tile0) * max(
                0, tile_high - tile_low
            )
            if high > low and tile_high > tile_low:
                apart += _CHUNK_COST_PX
            if merged <= apart:
                low, high = merged_low, merged_high
                continue
            chunks.append((col0, tile0, low, high))
            col0, low, high = tile0, tile_low, tile_high
        chunks.append((col0, self._view.width_px, low, high))
        return [chunk for chunk in chunks if chunk[3] > chunk[2]]

    def _sample(
        self, fetches: list[_Fetch], first: int, end: int, chunks: list[tuple[int, int, int, int]]
    ) -> UInt8Image:
        """Texture of rows first..end-1, blending the fetches by their weights.

        Only the rows and columns of ``chunks`` (col0, col1, row0, row1) are sampled; the rest
        of the result is left undefined. The first fetch is sampled in every chunk column; each
        later one only over the span of columns where it has weight (a magnified or fully
        minified surface needs one level). Every pixel is the same whatever the chunks: remap
        and blendLinear work pixel by pixel.

        Returns:
            A scratch array (valid until the next call), shape (end - first, W).
        """
        cv2 = self._cv2
        width = self._view.width_px
        image: UInt8Image = self._scratch("image", np.uint8, end - first)
        total = np.zeros(width, dtype=np.float32)
        share = total
        for index, fetch in enumerate(fetches):
            mix = total + fetch.weight
            lead = index == 0
            if lead:
                span0, span1 = 0, width
            else:
                # Running weighted mean: new = old + (sample - old) * w / (w_total + w).
                share = np.where(mix > 0.0, fetch.weight / np.where(mix > 0.0, mix, 1.0), 0.0)
                needed = np.flatnonzero(share > 0.0)
                total = mix
                if needed.size == 0:
                    continue
                span0, span1 = int(needed[0]), int(needed[-1]) + 1
            for col0, col1, row0, row1 in chunks:
                c0, c1 = max(col0, span0), min(col1, span1)
                if c0 >= c1:
                    continue
                n_rows, n_cols = row1 - row0, c1 - c0
                map_x = self._scratch("map_x", np.float32, n_rows, n_cols)
                map_y = self._scratch("map_y", np.float32, n_rows, n_cols)
                map_x[:] = fetch.x[c0:c1]
                np.multiply(self._rows_f32[row0:row1], fetch.b[c0:c1], out=map_y)
                np.add(map_y, fetch.a[c0:c1], out=map_y)
                view = image[row0 - first : row1 - first, c0:c1]
                target = view if lead else self._scratch("sample", np.uint8, n_rows, n_cols)
                sample = cv2.remap(
                    self._atlas.texels,
                    map_x,
                    map_y,
                    cv2.INTER_LINEAR,
                    dst=target,
                    borderMode=cv2.BORDER_REPLICATE,
                )
                if lead:
                    continue
                weights = self._scratch("weight", np.float32, n_rows, n_cols)
                weights[:] = share[c0:c1]
                rest = self._scratch("rest", np.float32, n_rows, n_cols)
                np.subtract(1.0, weights, out=rest)
                part = self._scratch("part", np.uint8, n_rows, n_cols)
                part[:] = view
                view[:] = cv2.blendLinear(part, sample, rest, weights, dst=part)
            if lead:
                total = mix
        return image

    def _draw_layer(
        self, out: UInt8Image, pose: Pose2D, origin: FloatArray, dirs: FloatArray, layer: Layer
    ) -> None:
        height = out.shape[0]
        valid = layer.valid
        if not valid.any():
            return
        # top is +inf and bottom -inf where the layer does not exist.
        top, bottom = layer.top_row, layer.bottom_row
        first = max(0, math.floor(float(top.min()) + 0.5))
        end = min(height, math.floor(float(bottom.max()) + 0.5) + 1)
        if first >= end:
            return
        # Rows each column needs: its coverage and the two edge pixels blended into it.
        top_row_all = np.floor(top + 0.5)
        bottom_row_all = np.floor(bottom + 0.5)
        need_low = top_row_all.clip(first, end).astype(np.intp)
        need_high = (bottom_row_all + 1.0).clip(first, end).astype(np.intp)
        chunks = self._chunks(need_low, need_high)
        fetches, normal = self._fetches(pose, origin, dirs, layer)
        image = self._sample(fetches, first, end, chunks)
        if self.options.shading > 0.0:
            gains = self._scratch("gain", np.uint8, end - first)
            gains[:] = self._column_gain(dirs, normal, layer.safe_depth_m)
            cv2 = self._cv2
            cv2.multiply(image, gains, dst=image, scale=1.0 / 255.0)
        band = out[first:end]
        # Row r is covered where top <= r <= bottom, i.e. ceil(top) <= r <= floor(bottom): in
        # int16 (sizes are at most 16384) the two comparisons are a quarter of the float64 work.
        n_rows = end - first
        low = np.ceil(top).clip(first - 1, end).astype(np.int16)
        high = np.floor(bottom).clip(first - 1, end).astype(np.int16)
        rows = self._rows_i16[first:end]
        mask = self._scratch("mask", np.bool_, n_rows)
        below = self._scratch("mask_below", np.bool_, n_rows)
        np.greater_equal(rows, low, out=mask)
        np.less_equal(rows, high, out=below)
        np.logical_and(mask, below, out=mask)
        mask_u8 = mask.view(np.uint8)
        cv2 = self._cv2
        if not self.options.edge_antialiasing:
            cv2.copyTo(image, mask_u8, band)
            return
        columns = self._columns[valid]
        top_v, bottom_v = top[valid], bottom[valid]
        # Exact coverage of the edge pixels: row r spans [r - 0.5, r + 0.5] and the surface
        # [top, bottom]; what was behind is read before the surface is drawn.
        top_row = top_row_all[valid].astype(np.intp)
        bottom_row = bottom_row_all[valid].astype(np.intp)
        top_cover = np.minimum(top_row + 0.5, bottom_v) - top_v
        bottom_cover = bottom_v - np.maximum(bottom_row - 0.5, top_v)
        edges = []
        for row, cover in ((top_row, top_cover), (bottom_row, bottom_cover)):
            inside = (row >= first) & (row < end)
            r, col = row[inside] - first, columns[inside]
            behind = band[r, col].astype(np.float64)
            edges.append((r, col, cover[inside].clip(0.0, 1.0), behind))
        cv2.copyTo(image, mask_u8, band)
        for r, col, cover, behind in edges:
            band[r, col] = np.rint(cover * image[r, col] + (1.0 - cover) * behind).astype(np.uint8)

    def _draw_silhouettes(self, out: UInt8Image, pose: Pose2D, nearest: Layer) -> None:
        """Blend the pixel columns that a vertical silhouette edge crosses, by coverage.

        Between two neighbouring columns whose nearest surface differs, the edge x_e is found
        to 1/256 px by two rounds of a 16-way search (four bisection steps each, in one
        vectorised cast): rays at 15 equal sub-steps are cast against the two columns' surfaces
        only (a surface narrower than a pixel that neither column sees is not drawn at all),
        and the edge lies after the last step that still sees the left column's surface
        nearest.
        The pixel p containing it spans [p - 0.5, p + 0.5]: the left column's surface covers
        x_e + 0.5 - p of it, the rest shows the right column's. Without this, wall ends and
        box corners would move in whole pixel steps and their features would jitter.
        """
        key = np.where(nearest.valid, nearest.candidate, -1)
        edges = np.flatnonzero(key[1:] != key[:-1])
        if edges.size == 0:
            return
        camera = self._view
        origin = np.array([pose.x_m, pose.y_m])
        ways = _EDGE_SEARCH_WAYS
        n_rays = edges.size * (ways - 1)
        # Each sub-step ray is cast against the left column's candidate, then the right's.
        keys = np.repeat(np.concatenate([key[edges], key[edges + 1]]), ways - 1)
        pairing = self._scene.pairing(keys, rays=n_rays)
        left_none = keys[:n_rays] < 0
        low = edges.astype(np.float64)
        step = 1.0
        for _ in range(_EDGE_SEARCH_ROUNDS):
            step /= ways
            columns = (low[:, None] + step * self._edge_steps[None, :]).reshape(-1)
            dirs = ray_directions((camera.cx_px - columns) / camera.fx_px, pose.theta_rad)
            depth = pairing.depths(origin, dirs)
            left_depth, right_depth = depth[:n_rays], depth[n_rays:]
            on_left = np.where(
                left_none,
                ~np.isfinite(right_depth),
                np.isfinite(left_depth) & (left_depth <= right_depth),
            ).reshape(edges.size, ways - 1)
            low = low + step * on_left.cumprod(axis=1, dtype=np.int8).sum(axis=1)
        edge_px = low + 0.5 * step
        pixel = np.floor(edge_px + 0.5).astype(np.intp)
        left_weight = (edge_px + 0.5 - pixel).clip(0.0, 1.0)[None, :]
        left_colour = out[:, edges].astype(np.float64)
        right_colour = out[:, edges + 1].astype(np.float64)
        blended = left_weight * left_colour + (1.0 - left_weight) * right_colour
        out[:, pixel] = np.rint(blended).astype(np.uint8)

    # ------------------------------------------------------------------- public

    @property
    def t_s(self) -> float:
        """Time the movers are at in this renderer (0 unless it is a view from :meth:`at`)."""
        return self._t_s

    def at(self, t_s: float | None) -> Renderer:
        """This renderer with the world's movers at their poses at time `t_s` (seconds).

        A view sharing everything (textures, tables, scratch arrays) but the moved geometry,
        so a :class:`GroundTruth` it makes stays at `t_s` however the renderer is used later.
        The renderer itself for a world without movers, `t_s` None or its own time.
        """
        if not self._scene.movers or t_s is None or t_s == self._t_s:
            return self
        view = copy.copy(self)
        view._scene = self._scene.at(t_s)  # every mover placed anew
        view._t_s = float(t_s)
        return view

    def render(self, pose: Pose2D, *, t_s: float | None = None) -> UInt8Image:
        """The camera frame at ``pose``, with the world's movers where they are at ``t_s``.

        ``t_s`` None: this renderer's time (:attr:`t_s`; a static world's frames have none).

        Returns:
            Shape (height_px, width_px), uint8 gray, a new array.
        """
        return self.at(t_s)._render(pose)

    def _render(self, pose: Pose2D) -> UInt8Image:
        out = self._background.copy()
        for plane in (self._floor, self._ceiling):
            if plane is not None and not plane.uniform:
                draw_plane(out, plane, pose, cv2=self._cv2)
        for rows, gain in self._plane_gains:
            target = out[rows]
            self._cv2.multiply(target, gain, dst=target, scale=1.0 / 255.0)
        origin, dirs, layers = self._layers(pose)
        for layer in reversed(layers):  # painter's order: farthest first
            self._draw_layer(out, pose, origin, dirs, layer)
        if layers and self.options.edge_antialiasing:
            self._draw_silhouettes(out, pose, layers[0])
        if self.lens is None:
            return out
        map_xy, map_fraction = self._lens_maps
        frame: UInt8Image = np.empty((self.camera.height_px, self.camera.width_px), np.uint8)
        cv2 = self._cv2
        cv2.remap(
            out, map_xy, map_fraction, cv2.INTER_LINEAR, dst=frame, borderMode=cv2.BORDER_REPLICATE
        )
        return frame

    def ground_truth(self, pose: Pose2D, *, t_s: float | None = None) -> GroundTruth:
        """Depth, surface ids and world points of the frame at ``pose`` and time ``t_s``.

        Per-pixel maps are made lazily, still at ``t_s``.
        """
        view = self.at(t_s)
        _, _, layers = view._layers(pose)
        return GroundTruth(pose, self.camera, view, tuple(layers))

    def ray_hits(
        self, pose: Pose2D, x_px: npt.ArrayLike, y_px: npt.ArrayLike, *, t_s: float | None = None
    ) -> RayHits:
        """Cast rays through arbitrary (sub)pixel positions, e.g. tracked features, exactly.

        :func:`~taunav.sim.ground_truth.cast_rays` against this renderer's world (its movers
        at ``t_s``) and camera: the same arguments after ``scene`` and ``camera``, the same
        result and errors.
        """
        return cast_rays(self.at(t_s)._scene, self.camera, pose, x_px, y_px)

    def surface_kind(self, surface_id: int) -> tuple[SurfaceKind, int]:
        """What a surface id refers to: (kind, index in the world's list; 0 for planes and sky).

        Raises:
            InputError: If the id is not one of this renderer's.
        """
        special = {
            SKY_ID: SurfaceKind.SKY,
            FLOOR_ID: SurfaceKind.FLOOR,
            CEILING_ID: SurfaceKind.CEILING,
        }
        if surface_id in special:
            return special[surface_id], 0
        if not 0 <= surface_id < len(self.surface_names):
            msg = f"surface_id: expected -3..{len(self.surface_names) - 1}, got {surface_id}"
            raise InputError(msg)
        n_walls, n_boxes = len(self.world.walls), len(self.world.boxes)
        n_pillars = len(self.world.pillars)
        if surface_id < n_walls:
            return SurfaceKind.WALL, surface_id
        if surface_id < n_walls + n_boxes:
            return SurfaceKind.BOX, surface_id - n_walls
        if surface_id < n_walls + n_boxes + n_pillars:
            return SurfaceKind.PILLAR, surface_id - n_walls - n_boxes
        return SurfaceKind.MOVER, surface_id - n_walls - n_boxes - n_pillars


def _split_levels(
    lod: FloatArray, top: IndexArray, *, linear: bool
) -> list[tuple[IndexArray, FloatArray]]:
    """(level, weight) pairs per column for a level of detail lod = log2(texels per pixel).

    Linear: the two levels around lod, weighted by its fraction; else the next coarser level,
    so a texel is never smaller than a pixel (no aliasing). Levels are clipped to [0, top].
    """
    if not linear:
        level = np.ceil(lod - 1e-9).clip(0, top).astype(np.intp)
        return [(level, np.ones_like(lod))]
    level = np.floor(lod).clip(0, top).astype(np.intp)
    weight = np.where(level >= top, 0.0, (lod - level).clip(0.0, 1.0))
    return [(level, 1.0 - weight), (np.minimum(level + 1, top), weight)]
