"""Renderer settings that are not the camera's (:class:`RenderOptions`).

Sky gray, texture filtering, edge antialiasing, layer count, texel resolution and the shading
of ``sensor.shading`` (the light carried at the camera; :mod:`taunav.sim.renderer`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from taunav.config.run import MipFilter
from taunav.config.sensor import check_shading
from taunav.errors import ConfigError

__all__ = ["MipFilter", "RenderOptions"]

FloatArray = npt.NDArray[np.float64]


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
        shading: Share of the light carried at the camera, in [0, 1] (``sensor.shading``; see
            the module docstring); 0 = flat.
        shading_falloff_m: Distance at which that light halves, metres
            (``sensor.shading_falloff_m``); 0 = no falloff.
    """

    sky_gray: int = 200
    mip_filter: MipFilter = MipFilter.LINEAR_U
    edge_antialiasing: bool = True
    max_layers: int = 6
    texels_per_cell: int = 16
    shading: float = 0.0
    shading_falloff_m: float = 0.0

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
        shading, falloff = check_shading(self.shading, self.shading_falloff_m)
        object.__setattr__(self, "shading", shading)
        object.__setattr__(self, "shading_falloff_m", falloff)

    def shading_gain(self, cos_incidence: FloatArray, distance_m: FloatArray) -> FloatArray:
        """Radiance gain (1 - s) + s cos(i) / (1 + d / d0) of surfaces seen at ``distance_m``."""
        s, falloff = self.shading, self.shading_falloff_m
        direct = np.abs(cos_incidence)
        if falloff > 0.0:
            direct = direct / (1.0 + distance_m / falloff)
        return np.asarray((1.0 - s) + s * direct, dtype=np.float64)
