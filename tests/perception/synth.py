"""Synthetic inputs with known answers for the perception tests."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from taunav.types import FlowField

MIDDLEBURY = Path(__file__).resolve().parent.parent / "data" / "middlebury"


def texture(rng: np.random.Generator, *, width_px: int, height_px: int, sigma_px: float = 1.5):
    """Seeded random texture, Gaussian-blurred, stretched to 0-255 (uint8, shape (H, W))."""
    noise = rng.random((height_px, width_px)).astype(np.float32)
    blurred = cv2.GaussianBlur(noise, (0, 0), sigma_px)
    return cv2.normalize(blurred, None, 0, 255, cv2.NORM_MINMAX).astype(np.uint8)


def zoom(image: np.ndarray, scale: float) -> np.ndarray:
    """Zoom by ``scale`` about the pixel-centre image centre ((W-1)/2, (H-1)/2).

    cv2.warpAffine maps a source point p (relative to the centre) to scale * p, so a feature's
    position relative to the centre is multiplied by ``scale``.
    """
    height, width = image.shape[:2]
    cx, cy = (width - 1) / 2, (height - 1) / 2
    matrix = np.array([[scale, 0.0, (1 - scale) * cx], [0.0, scale, (1 - scale) * cy]])
    return cv2.warpAffine(
        image, matrix, (width, height), flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REFLECT
    )


def expansion_field(
    x_px, y_px, *, tau_s: float, width_px: int, height_px: int, dt_s: float = 0.05, stamp_s=1.0
) -> FlowField:
    """Pure expansion about the image centre with velocity v = p / tau (p from the centre)."""
    x = np.asarray(x_px, dtype=np.float64)
    y = np.asarray(y_px, dtype=np.float64)
    cx, cy = (width_px - 1) / 2, (height_px - 1) / 2
    return FlowField(
        width_px=width_px,
        height_px=height_px,
        dt_s=dt_s,
        x_px=x,
        y_px=y,
        vx_pxps=(x - cx) / tau_s,
        vy_pxps=(y - cy) / tau_s,
        stamp_s=stamp_s,
    )


def read_flo(path: Path) -> np.ndarray:
    """Middlebury .flo: float32 magic 202021.25, int32 W, int32 H, then H*W (u, v) float32."""
    data = path.read_bytes()
    magic = np.frombuffer(data, np.float32, count=1)[0]
    assert magic == np.float32(202021.25), f"{path}: bad .flo magic {magic}"
    width, height = (int(v) for v in np.frombuffer(data, np.int32, count=2, offset=4))
    flow = np.frombuffer(data, np.float32, count=width * height * 2, offset=12)
    return flow.reshape(height, width, 2)
