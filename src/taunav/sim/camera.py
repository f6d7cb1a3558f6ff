"""The simulated monocular camera: configuration, projection, renderer and ground truth.

Camera frame (DESIGN.md sections 3 and 5): mounted ``mount_height_m`` above the floor at the
robot's centre, level, looking along the robot's heading. A pixel (col, row) in OpenCV
convention (column right, row down, pixel centres at integer coordinates) looks along

    forward + (cx - col) / fx * left + (cy - row) / fy * up,

so image left is the robot's left and image up is world up. Depth is the distance along the
optical axis (the forward component), which makes the geometric time-to-transit of eq. 3.2 of a
pixel's world point exactly ``depth_m / speed_mps``.

:class:`Renderer` draws 2.5D worlds (vertical walls, box sides and pillars on a floor, under an
optional ceiling or open sky) by casting one ray per image column, in numpy and ``cv2.remap``,
with mip-mapped (ripmap) texture filtering so moving textures do not alias into spurious flow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from functools import cached_property
from typing import Any, Final

import numpy as np
import numpy.typing as npt

from taunav.errors import ConfigError, InputError
from taunav.sim import raycast as _rc
from taunav.sim.planes import DEFAULT_FLOOR, background_image, build_plane, draw_plane
from taunav.sim.raycast import Layer, compile_scene
from taunav.sim.texture import TextureAtlas, surface_texels, texture_rng
from taunav.sim.world import Pose2D, World

__all__ = [
    "CEILING_ID",
    "FLOOR_ID",
    "SKY_ID",
    "CameraConfig",
    "CameraPreset",
    "GroundTruth",
    "MipFilter",
    "RayHits",
    "RenderOptions",
    "Renderer",
    "SurfaceKind",
    "geometric_tau_s",
    "project_points",
]

FloatArray = npt.NDArray[np.float64]
Float32Array = npt.NDArray[np.float32]
IndexArray = npt.NDArray[np.intp]
UInt8Image = npt.NDArray[np.uint8]

#: Surface id of pixels that see the sky (no surface).
SKY_ID: Final = -1
#: Surface id of the floor.
FLOOR_ID: Final = -2
#: Surface id of the ceiling.
CEILING_ID: Final = -3

# Silhouette edges are located to 1 / 16**2 = 1/256 px, finer than uint8 coverage.
_EDGE_SEARCH_WAYS: Final = 16
_EDGE_SEARCH_ROUNDS: Final = 2
# A surface's texture is sampled in column chunks, each over the rows its columns need, built
# from this many tiles of columns (each at least 16 wide)...
_CHUNK_TILES: Final = 24
# ...merged unless splitting saves more than this many sampled pixels (a chunk's few remap
# and blend calls cost about as much as sampling that many pixels).
_CHUNK_COST_PX: Final = 2048


class CameraPreset(Enum):
    """Named cameras (DESIGN.md section 5; thesis tables 9.1 and 9.2)."""

    #: MYNT EYE S1030 (thesis table 9.2, the real robot's camera): 752x480, 122 deg hFOV, 60 Hz.
    MYNT_S1030 = "mynt-s1030"
    #: Intel RealSense D435i RGB (thesis table 9.1): 1920x1080, 64 deg hFOV, 30 Hz.
    REALSENSE_D435I_RGB = "realsense-d435i-rgb"
    #: The default fields, to be overridden one by one.
    CUSTOM = "custom"


_PRESETS: Final[dict[CameraPreset, dict[str, Any]]] = {
    CameraPreset.MYNT_S1030: {
        "width_px": 752,
        "height_px": 480,
        "hfov_deg": 122.0,
        "rate_hz": 60.0,
    },
    CameraPreset.REALSENSE_D435I_RGB: {
        "width_px": 1920,
        "height_px": 1080,
        "hfov_deg": 64.0,
        "rate_hz": 30.0,
    },
    CameraPreset.CUSTOM: {},
}


def _config_number(name: str, value: object, *, low: float, high: float | None = None) -> float:
    """Return value as a float in (low, high), else raise ConfigError naming camera.<name>."""
    number = math.nan
    if not isinstance(value, bool) and isinstance(value, int | float | np.integer | np.floating):
        number = float(value)
    if not math.isfinite(number) or number <= low or (high is not None and number >= high):
        bounds = f"in ({low:g}, {high:g})" if high is not None else f"> {low:g}"
        msg = f"camera.{name}: expected a number {bounds}, got {value!r}"
        raise ConfigError(msg)
    return number


def _config_size(name: str, value: object) -> int:
    number = _config_number(name, value, low=1.0, high=16385.0)
    if number != int(number):
        msg = f"camera.{name}: expected a whole number of pixels >= 2, got {value!r}"
        raise ConfigError(msg)
    return int(number)


@dataclass(frozen=True, kw_only=True)
class CameraConfig:
    """A level pinhole camera on the robot (default: the MYNT EYE S1030 preset).

    The intrinsics follow from ``hfov_deg`` with square pixels and the principal point at the
    image centre (``width_px / 2``, ``height_px / 2``) unless overridden; read the resolved
    values from :attr:`fx_px`, :attr:`fy_px`, :attr:`cx_px`, :attr:`cy_px`. The overrides are
    kept as given, so ``dataclasses.replace(camera, hfov_deg=...)`` re-derives the focal length.

    Attributes:
        width_px: Image width, pixels (CLI key ``camera.width_px``).
        height_px: Image height, pixels (``camera.height_px``).
        hfov_deg: Horizontal field of view, degrees, in (0, 180) (``camera.hfov_deg``); not
            used when ``focal_x_px`` is given.
        rate_hz: Frame rate.
        mount_height_m: Height of the optical centre above the floor.
        focal_x_px: Override of the horizontal focal length, pixels; None derives it.
        focal_y_px: Override of the vertical focal length; None means equal to fx (square).
        principal_x_px: Override of the principal point's column; None means width_px / 2.
        principal_y_px: Override of the principal point's row; None means height_px / 2.
    """

    width_px: int = 752
    height_px: int = 480
    hfov_deg: float = 122.0
    rate_hz: float = 60.0
    mount_height_m: float = 0.3
    focal_x_px: float | None = None
    focal_y_px: float | None = None
    principal_x_px: float | None = None
    principal_y_px: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "width_px", _config_size("width_px", self.width_px))
        object.__setattr__(self, "height_px", _config_size("height_px", self.height_px))
        hfov = _config_number("hfov_deg", self.hfov_deg, low=0.0, high=180.0)
        object.__setattr__(self, "hfov_deg", hfov)
        object.__setattr__(self, "rate_hz", _config_number("rate_hz", self.rate_hz, low=0.0))
        mount = _config_number("mount_height_m", self.mount_height_m, low=0.0)
        object.__setattr__(self, "mount_height_m", mount)
        for name in ("focal_x_px", "focal_y_px"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _config_number(name, getattr(self, name), low=0.0))
        for name in ("principal_x_px", "principal_y_px"):
            if getattr(self, name) is not None:
                value = _config_number(name, getattr(self, name), low=-math.inf)
                object.__setattr__(self, name, value)

    @classmethod
    def from_preset(cls, preset: CameraPreset | str, **overrides: Any) -> CameraConfig:
        """A preset's camera with some fields overridden.

        Args:
            preset: A :class:`CameraPreset` or its value (``"mynt-s1030"``, ...).
            **overrides: Field values replacing the preset's.

        Raises:
            ConfigError: On an unknown preset or field, or a bad value.
        """
        if not isinstance(preset, CameraPreset):
            names = [p.value for p in CameraPreset]
            if preset not in names:
                msg = f"camera.preset: expected one of {', '.join(names)}, got {preset!r}"
                raise ConfigError(msg)
            preset = CameraPreset(preset)
        fields = set(cls.__dataclass_fields__)
        unknown = sorted(set(overrides) - fields)
        if unknown:
            msg = f"camera.{unknown[0]}: unknown key; expected one of {', '.join(sorted(fields))}"
            raise ConfigError(msg)
        return cls(**{**_PRESETS[preset], **overrides})

    @property
    def fx_px(self) -> float:
        """Horizontal focal length, pixels: (width / 2) / tan(hfov / 2) unless overridden."""
        if self.focal_x_px is not None:
            return self.focal_x_px
        return 0.5 * self.width_px / math.tan(math.radians(self.hfov_deg) / 2.0)

    @property
    def fy_px(self) -> float:
        """Vertical focal length, pixels (square pixels: fx unless overridden)."""
        return self.fx_px if self.focal_y_px is None else self.focal_y_px

    @property
    def cx_px(self) -> float:
        """Principal point column, pixels (width / 2 unless overridden)."""
        return 0.5 * self.width_px if self.principal_x_px is None else self.principal_x_px

    @property
    def cy_px(self) -> float:
        """Principal point row, pixels (height / 2 unless overridden)."""
        return 0.5 * self.height_px if self.principal_y_px is None else self.principal_y_px

    @property
    def vfov_deg(self) -> float:
        """Vertical field of view implied by the intrinsics, degrees (edge to edge)."""
        top = math.atan(self.cy_px / self.fy_px)
        bottom = math.atan((self.height_px - self.cy_px) / self.fy_px)
        return math.degrees(top + bottom)

    @property
    def period_s(self) -> float:
        """Time between frames, 1 / rate_hz."""
        return 1.0 / self.rate_hz

    def camera_matrix(self) -> FloatArray:
        """The 3x3 intrinsic matrix K (OpenCV convention)."""
        return np.array(
            [[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]]
        )


def _pose_frame(pose: Pose2D) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Camera origin (x, y), unit forward and unit left vectors in the floor plan."""
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    return np.array([pose.x_m, pose.y_m]), np.array([c, s]), np.array([-s, c])


def _points(name: str, value: npt.ArrayLike, *, min_columns: int) -> FloatArray:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        msg = f"{name}: expected an array of numbers, got {value!r}"
        raise InputError(msg) from exc
    if array.ndim == 1:
        array = array.reshape(1, -1)
    if array.ndim != 2 or not min_columns <= array.shape[1] <= 3:
        msg = f"{name}: expected shape (N, {min_columns}) or (N, 3), got {np.shape(value)}"
        raise InputError(msg)
    if not np.all(np.isfinite(array)):
        msg = f"{name}: expected finite coordinates, found NaN or inf"
        raise InputError(msg)
    return array


def _check_speed(speed_mps: float) -> float:
    if isinstance(speed_mps, bool) or not isinstance(speed_mps, int | float | np.floating):
        msg = f"speed_mps: expected a finite non-zero number, got {speed_mps!r}"
        raise InputError(msg)
    if not (math.isfinite(speed_mps) and speed_mps != 0.0):
        msg = f"speed_mps: expected a finite non-zero speed, got {speed_mps!r}"
        raise InputError(msg)
    return float(speed_mps)


def geometric_tau_s(pose: Pose2D, speed_mps: float, points_xy: npt.ArrayLike) -> FloatArray:
    """Geometric time-to-transit of world points (thesis eq. 3.2).

    tau_g = (cos(theta) (x_f - x) + sin(theta) (y_f - y)) / v: the time the robot, holding its
    speed and heading, needs to cross the line through the point perpendicular to its heading.
    The lateral offset of the point does not enter.

    Args:
        pose: Robot pose (x, y, theta).
        speed_mps: Forward speed v, non-zero.
        points_xy: Shape (N, 2) or (N, 3) (z ignored), or one point, metres, world frame.

    Returns:
        Shape (N,), seconds; positive ahead of the robot when v > 0.

    Raises:
        InputError: If the speed is zero or not finite, or the points are malformed.
    """
    speed = _check_speed(speed_mps)
    array = _points("points_xy", points_xy, min_columns=2)
    c, s = math.cos(pose.theta_rad), math.sin(pose.theta_rad)
    return (c * (array[:, 0] - pose.x_m) + s * (array[:, 1] - pose.y_m)) / speed


def project_points(
    camera: CameraConfig, pose: Pose2D, points_m: npt.ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Project world points into the image of the camera at ``pose``.

    col = cx - fx * left / depth and row = cy - fy * (z - mount_height) / depth, where depth and
    left are the point's forward and leftward offsets from the camera (so a point to the robot's
    left appears left of the principal point).

    Args:
        camera: The camera.
        pose: Robot pose.
        points_m: Shape (N, 3) (x, y, z) or (N, 2) (z = 0, on the floor), metres.

    Returns:
        x_px (N,), y_px (N,) and depth_m (N,); points at or behind the camera (depth <= 0) get
        x_px = y_px = NaN.
    """
    array = _points("points_m", points_m, min_columns=2)
    origin, forward, left = _pose_frame(pose)
    rel = array[:, :2] - origin
    depth = rel @ forward
    lateral = rel @ left
    z = array[:, 2] if array.shape[1] == 3 else np.zeros(len(array))
    up = z - camera.mount_height_m
    ahead = depth > 0.0
    safe = np.where(ahead, depth, 1.0)
    x_px = np.where(ahead, camera.cx_px - camera.fx_px * lateral / safe, np.nan)
    y_px = np.where(ahead, camera.cy_px - camera.fy_px * up / safe, np.nan)
    return x_px, y_px, depth


# ------------------------------------------------------------------------------ rendering


class MipFilter(Enum):
    """How the renderer filters textures between mip levels.

    Levels are chosen per image column from the texel footprint along u (along the surface) and
    along v (up the surface) separately.
    """

    #: The next coarser level on each axis (never aliases, slightly soft): one texture fetch.
    NEAREST = "nearest"
    #: Blend the two nearest levels along u (the axis whose footprint changes fast on walls seen
    #: at an angle), next coarser level along v: two fetches.
    LINEAR_U = "linear-u"
    #: Blend the nearest levels along both axes (full trilinear): four fetches.
    LINEAR = "linear"


class SurfaceKind(Enum):
    """What a surface id refers to."""

    WALL = "wall"
    BOX = "box"
    PILLAR = "pillar"
    FLOOR = "floor"
    CEILING = "ceiling"
    SKY = "sky"


@dataclass(frozen=True, kw_only=True)
class RenderOptions:
    """Renderer settings that are not the camera's.

    Attributes:
        sky_gray: Gray level of the sky (featureless), 0-255.
        mip_filter: Texture filtering between mip levels.
        edge_antialiasing: Blend the pixels that surface edges cross (top, foot and vertical
            silhouettes) by their coverage, so edges move smoothly, not in whole-pixel steps.
        max_layers: Most surfaces seen one above the other in a column (a wall over a box).
        texels_per_cell: Texel resolution of bernoulli and checker cells.
    """

    sky_gray: int = 200
    mip_filter: MipFilter = MipFilter.LINEAR_U
    edge_antialiasing: bool = True
    max_layers: int = 6
    texels_per_cell: int = 16

    def __post_init__(self) -> None:
        gray: object = self.sky_gray
        if isinstance(gray, bool) or not isinstance(gray, int) or not 0 <= gray <= 255:
            msg = f"render.sky_gray: expected an integer in [0, 255], got {gray!r}"
            raise ConfigError(msg)
        mip_filter: object = self.mip_filter  # callers may pass a string by mistake
        if not isinstance(mip_filter, MipFilter):
            names = ", ".join(f.value for f in MipFilter)
            msg = f"render.mip_filter: expected a MipFilter ({names}), got {mip_filter!r}"
            raise ConfigError(msg)
        layers: object = self.max_layers
        if isinstance(layers, bool) or not isinstance(layers, int) or not 1 <= layers <= 64:
            msg = f"render.max_layers: expected an integer in [1, 64], got {layers!r}"
            raise ConfigError(msg)
        per_cell: object = self.texels_per_cell
        if isinstance(per_cell, bool) or not isinstance(per_cell, int) or not 2 <= per_cell <= 64:
            msg = f"render.texels_per_cell: expected an integer in [2, 64], got {per_cell!r}"
            raise ConfigError(msg)


@dataclass(frozen=True)
class _Fetch:
    """One texture fetch per column: atlas x, and atlas y = a + b * row; blend weight."""

    x: Float32Array
    a: Float32Array
    b: Float32Array
    weight: Float32Array


@dataclass(frozen=True)
class RayHits:
    """What rays through given image points hit (see :meth:`Renderer.ray_hits`).

    Attributes:
        depth_m: Shape (N,), depth along the optical axis; inf for the sky.
        surface_id: Shape (N,), surface id, or SKY_ID / FLOOR_ID / CEILING_ID.
        points_m: Shape (N, 3), world point (x, y, z); NaN for the sky.
    """

    depth_m: FloatArray
    surface_id: IndexArray
    points_m: FloatArray


@dataclass(frozen=True)
class GroundTruth:
    """Exact geometry behind one rendered frame; per-pixel arrays are made on first use.

    Per-pixel values refer to pixel centres, as the renderer's coverage rule does.

    Attributes:
        pose: Robot pose of the frame.
        camera: The camera.
    """

    pose: Pose2D
    camera: CameraConfig
    _renderer: Renderer = field(repr=False, compare=False)
    _layers: tuple[Layer, ...] = field(repr=False, compare=False)

    @cached_property
    def _maps(self) -> tuple[FloatArray, IndexArray]:
        renderer = self._renderer
        rows = renderer.row_index
        shape = (self.camera.height_px, self.camera.width_px)
        depth = np.broadcast_to(renderer.background_depth_m[:, None], shape).copy()
        ids = np.broadcast_to(renderer.background_id[:, None], shape).copy()
        for layer in reversed(self._layers):
            mask = (rows >= layer.top_row[None, :]) & (rows <= layer.bottom_row[None, :])
            np.copyto(depth, np.broadcast_to(layer.depth_m[None, :], shape), where=mask)
            np.copyto(ids, np.broadcast_to(layer.surface_id[None, :], shape), where=mask)
        depth.setflags(write=False)
        ids.setflags(write=False)
        return depth, ids

    @property
    def depth_m(self) -> FloatArray:
        """Shape (H, W), depth along the optical axis, metres; inf where the pixel sees sky."""
        return self._maps[0]

    @property
    def surface_id(self) -> IndexArray:
        """Shape (H, W), id of the surface behind each pixel (see Renderer.surface_kind)."""
        return self._maps[1]

    @cached_property
    def points_m(self) -> FloatArray:
        """Shape (H, W, 3), world point (x, y, z) behind each pixel centre, metres; NaN for sky."""
        renderer = self._renderer
        origin, forward, left = _pose_frame(self.pose)
        depth = np.where(np.isfinite(self.depth_m), self.depth_m, np.nan)
        slope_left = renderer.slopes[None, :]
        points = np.empty((*depth.shape, 3))
        points[..., 0] = origin[0] + depth * (forward[0] + slope_left * left[0])
        points[..., 1] = origin[1] + depth * (forward[1] + slope_left * left[1])
        points[..., 2] = self.camera.mount_height_m + depth * renderer.slopes_up[:, None]
        points.setflags(write=False)
        return points

    def geometric_tau_s(self, speed_mps: float) -> FloatArray:
        """Per-pixel geometric time-to-transit (eq. 3.2) at forward speed ``speed_mps``.

        The camera sits at the robot's (x, y) looking along its heading, so
        cos(theta) (x_f - x) + sin(theta) (y_f - y) is the forward offset of the pixel's point,
        its depth: tau_g = depth_m / v.

        Returns:
            Shape (H, W), seconds; +-inf where the pixel sees sky.

        Raises:
            InputError: If the speed is zero or not finite.
        """
        return self.depth_m / _check_speed(speed_mps)

    def world_point(self, col_px: npt.ArrayLike, row_px: npt.ArrayLike) -> FloatArray:
        """World point seen through (sub)pixel positions, cast exactly (not read off the grid).

        Args:
            col_px: Shape (N,) or scalar, image columns.
            row_px: Same shape, image rows.

        Returns:
            Shape (N, 3) (or (3,) for scalars), metres; NaN where the ray sees sky.
        """
        points = self._renderer.ray_hits(self.pose, col_px, row_px).points_m
        return points[0] if np.ndim(col_px) == 0 and np.ndim(row_px) == 0 else points


class Renderer:
    """Renders a world through a camera; build once per world and camera, then call per frame.

    Construction lays out every surface's texture (seeded by the texture's seed and the
    surface's id, so a world always looks the same), builds the ripmap atlas and the per-pixel
    ray tables of floor and ceiling. :meth:`render` then costs one ray cast per column and a
    few ``cv2.remap`` calls; :meth:`ground_truth` is separate so rendering alone stays fast.

    Surface ids: walls 0..W-1 in file order, then boxes, then pillars; :data:`FLOOR_ID`,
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

    def __init__(
        self, world: World, camera: CameraConfig, *, options: RenderOptions | None = None
    ) -> None:
        import cv2  # noqa: PLC0415 (heavy import kept out of module import)

        self._cv2 = cv2
        self.world = world
        self.camera = camera
        self.options = RenderOptions() if options is None else options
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
        self._background = background_image(
            camera, self._floor, self._ceiling, sky_gray=self.options.sky_gray
        )
        self.background_depth_m, self.background_id = self._background_truth()

    def _background_truth(self) -> tuple[FloatArray, IndexArray]:
        """Per-row depth and id of floor, ceiling or sky (exact, in float64)."""
        camera = self.camera
        rows = np.arange(camera.height_px, dtype=np.float64)
        depth = np.full(camera.height_px, np.inf)
        ids = np.full(camera.height_px, SKY_ID, dtype=np.intp)
        below = rows > camera.cy_px
        depth[below] = camera.mount_height_m * camera.fy_px / (rows[below] - camera.cy_px)
        ids[below] = FLOOR_ID
        if self._ceiling is not None:
            above = rows < camera.cy_px
            rise = self._scene.ceiling_m - camera.mount_height_m
            depth[above] = rise * camera.fy_px / (camera.cy_px - rows[above])
            ids[above] = CEILING_ID
        depth.setflags(write=False)
        ids.setflags(write=False)
        return depth, ids

    # ------------------------------------------------------------------- walls

    def _layers(self, pose: Pose2D) -> tuple[FloatArray, FloatArray, list[Layer]]:
        """Ray origin, column ray directions and the visible layers of every column."""
        camera = self.camera
        origin = np.array([pose.x_m, pose.y_m])
        dirs = _rc.ray_directions(self.slopes, pose.theta_rad)
        depth = self._scene.depths(origin, dirs)
        if depth.shape[1] == 0:
            return origin, dirs, []
        if self._single_layer:
            index = depth.argmin(axis=1)
            peeled = [(index, depth[self._columns, index])]
        else:
            peeled = _rc.visible_layers(depth, self._rise_m, max_layers=self.options.max_layers)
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
    ) -> list[_Fetch]:
        """Texture fetches of a layer: mip levels from each column's texel footprint."""
        camera = self.camera
        atlas = self._atlas
        valid = layer.valid
        depth = layer.safe_depth_m
        candidate = layer.candidate
        u, normal, tangent = self._scene.hit_frames(origin, dirs, candidate, depth)
        left = np.array([-math.sin(pose.theta_rad), math.cos(pose.theta_rad)])  # as _pose_frame
        du_m = _rc.u_footprint_m(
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
        return fetches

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
            size = self.camera.height_px * self.camera.width_px
            buffer = np.empty(size, dtype=dtype)
            self._buffers[name] = buffer
        width = self.camera.width_px if cols is None else cols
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
        bounds = [*starts.tolist(), self.camera.width_px]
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
        chunks.append((col0, self.camera.width_px, low, high))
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
        width = self.camera.width_px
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
        image = self._sample(self._fetches(pose, origin, dirs, layer), first, end, chunks)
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
        camera = self.camera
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
            dirs = _rc.ray_directions((camera.cx_px - columns) / camera.fx_px, pose.theta_rad)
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

    def render(self, pose: Pose2D) -> UInt8Image:
        """The camera frame at ``pose``.

        Returns:
            Shape (height_px, width_px), uint8 gray, a new array.
        """
        out = self._background.copy()
        for plane in (self._floor, self._ceiling):
            if plane is not None and not plane.uniform:
                draw_plane(out, plane, pose, cv2=self._cv2)
        origin, dirs, layers = self._layers(pose)
        for layer in reversed(layers):  # painter's order: farthest first
            self._draw_layer(out, pose, origin, dirs, layer)
        if layers and self.options.edge_antialiasing:
            self._draw_silhouettes(out, pose, layers[0])
        return out

    def ground_truth(self, pose: Pose2D) -> GroundTruth:
        """Depth, surface ids and world points of the frame at ``pose`` (per-pixel maps lazy)."""
        _, _, layers = self._layers(pose)
        return GroundTruth(pose, self.camera, self, tuple(layers))

    def ray_hits(self, pose: Pose2D, x_px: npt.ArrayLike, y_px: npt.ArrayLike) -> RayHits:
        """Cast rays through arbitrary (sub)pixel positions, e.g. tracked features, exactly.

        Args:
            pose: Robot pose.
            x_px: Shape (N,) or scalar, image columns.
            y_px: Same shape, image rows.

        Returns:
            The nearest surface each ray meets.

        Raises:
            InputError: If the coordinates are not finite or their shapes differ.
        """
        cols = np.asarray(x_px, dtype=np.float64).reshape(-1)
        rows = np.asarray(y_px, dtype=np.float64).reshape(-1)
        finite = bool(np.all(np.isfinite(cols)) and np.all(np.isfinite(rows)))
        if cols.shape != rows.shape or not finite:
            got = f"{np.shape(x_px)} and {np.shape(y_px)}"
            msg = f"ray_hits: expected finite x_px, y_px of one shape, got {got}"
            raise InputError(msg)
        camera = self.camera
        mount = camera.mount_height_m
        slope_up = (camera.cy_px - rows) / camera.fy_px
        origin, _, _ = _pose_frame(pose)
        dirs = _rc.ray_directions((camera.cx_px - cols) / camera.fx_px, pose.theta_rad)
        depth = self._scene.depths(origin, dirs)
        met = np.isfinite(depth)
        z = mount + np.where(met, depth, 0.0) * slope_up[:, None]
        # A ray meets a vertical surface where the point it reaches is between floor and top.
        hit = met & (z >= 0.0) & (z <= self._scene.visible_height_m[None, :])
        depth = np.where(hit, depth, np.inf)
        count = len(cols)
        best = np.full(count, np.inf)
        ids = np.full(count, SKY_ID, dtype=np.intp)
        if depth.shape[1]:
            nearest = np.argmin(depth, axis=1)
            best = depth[np.arange(count), nearest]
            ids = np.where(np.isfinite(best), self._scene.surface_id[nearest], SKY_ID)
        down, up = slope_up < 0.0, slope_up > 0.0
        floor_depth = np.full(count, np.inf)
        floor_depth[down] = mount / -slope_up[down]
        ceiling_depth = np.full(count, np.inf)
        ceiling_depth[up] = (self._scene.ceiling_m - mount) / slope_up[up]
        for plane_depth, plane_id in ((floor_depth, FLOOR_ID), (ceiling_depth, CEILING_ID)):
            nearer = plane_depth < best
            best = np.where(nearer, plane_depth, best)
            ids = np.where(nearer, plane_id, ids)
        depth_or_nan = np.where(np.isfinite(best), best, np.nan)
        points = np.empty((count, 3))
        points[:, :2] = origin[None, :] + depth_or_nan[:, None] * dirs
        points[:, 2] = mount + depth_or_nan * slope_up
        return RayHits(depth_m=best, surface_id=ids.astype(np.intp), points_m=points)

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
        if surface_id < n_walls:
            return SurfaceKind.WALL, surface_id
        if surface_id < n_walls + n_boxes:
            return SurfaceKind.BOX, surface_id - n_walls
        return SurfaceKind.PILLAR, surface_id - n_walls - n_boxes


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
