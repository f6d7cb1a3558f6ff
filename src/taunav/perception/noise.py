"""The camera's pixel noise, measured on the frames, and the floors it sets for tracking.

Noise is what turns a uniform far wall into phantom obstacles: the detector finds corners in
it, and LK follows them with a random flow whose magnitude gives small taus. Both floors of
:class:`~taunav.config.perception.TrackerConfig` (``noise_eig_factor``, ``noise_fast_factor``)
are multiples of the noise sigma this module measures, so they adapt to the camera and the
light without a threshold tuned per scene.

The estimate is Immerkaer's ("Fast noise variance estimation", CVIU 1996): the mask

    N = [[1, -2, 1], [-2, 4, -2], [1, -2, 1]]

(the difference of two Laplacians) cancels every locally planar intensity, so on smooth image
parts its response is noise alone, with standard deviation 6 sigma (the mask's squared weights
sum to 36). Immerkaer averages |I * N| over the image; edges and texture inflate that mean, so
the median over a fixed grid of sample pixels is taken instead (median |z| = 0.6745 for a
standard normal z), which holds while more than half of the samples lie on smooth parts.
"""

from __future__ import annotations

import functools
import math
from typing import Final

import numpy as np
import numpy.typing as npt

__all__ = ["NOISE_FLOW_STD", "NOISE_MIN_EIG_PER_GRAY2", "estimate_noise_std", "frame_mean_gray"]

#: Median over windows of pure Gaussian noise of OpenCV LK's minimum eigenvalue (the value it
#: compares with ``minEigThreshold``: the spatial gradient matrix's smallest eigenvalue over the
#: window's pixel count), per gray level^2 of noise variance. Measured with
#: ``cv2.calcOpticalFlowPyrLK(..., flags=OPTFLOW_LK_GET_MIN_EIGENVALS)`` on 3,000 9x9 windows
#: of a uniform image plus noise of sigma 2, 5 and 9: 9.5e-5 to 9.8e-5 (99th percentile 2e-4).
NOISE_MIN_EIG_PER_GRAY2: Final = 1.0e-4

#: LK's displacement error per axis at a window of noise sigma_n and minimum eigenvalue lambda
#: (OpenCV's, less the noise's own NOISE_MIN_EIG_PER_GRAY2 x sigma_n^2) is this x sigma_n /
#: sqrt(lambda), pixels. Measured with two noisy copies of a static blurred random texture
#: (3,000 9x9 windows, contrast 1, 0.3 and 0.1, sigma 2, 5 and 9): the median displacement is
#: 1.18x this (a Rayleigh median) to within 15 % in every case.
NOISE_FLOW_STD: Final = 4.0e-3

#: Sample pixels along each image axis of the noise estimate (64 x 64 = 4,096 samples).
_GRID: Final = 64
#: sigma = median |I * N| / (6 * 0.6745) for Gaussian noise.
_MEDIAN_TO_SIGMA: Final = 1.0 / (6.0 * 0.6744897501960817)


def _grid(size: int, count: int) -> npt.NDArray[np.intp]:
    """Up to ``count`` evenly spaced interior indices 1 .. size - 2."""
    return np.unique(np.linspace(1, size - 2, num=min(count, size - 2)).astype(np.intp))


@functools.lru_cache(maxsize=8)
def _neighbourhoods(height: int, width: int) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.intp]]:
    """Rows and columns of the samples' 3x3 neighbourhoods: offsets -1, 0, +1, each a block.

    Cached per image size (a camera keeps its size): the grid cost a fifth of the estimate.
    """
    rows = _grid(height, _GRID)
    cols = _grid(width, _GRID)
    gather_rows = np.concatenate((rows - 1, rows, rows + 1))
    gather_cols = np.concatenate((cols - 1, cols, cols + 1))
    gather_rows.setflags(write=False)
    gather_cols.setflags(write=False)
    return gather_rows, gather_cols


def estimate_noise_std(gray: npt.NDArray[np.uint8]) -> float:
    """Pixel noise sigma of a gray frame, gray levels (module docstring).

    Args:
        gray: Shape (H, W) uint8 image.

    Returns:
        The estimate, >= 0; 0 for images smaller than 3x3 and for noiseless renders whose
        smooth parts are exactly flat.
    """
    height, width = gray.shape[:2]
    if height < 3 or width < 3:
        return 0.0
    gather_rows, gather_cols = _neighbourhoods(height, width)
    # The 3x3 neighbourhoods of the samples in one gather, (3, rows, 3, cols) with the row
    # offsets -1, 0, +1 first; int16 holds |I * N| <= 16 x 255.
    near = gray[gather_rows][:, gather_cols].astype(np.int16)
    up, mid, down = near.reshape(3, gather_rows.size // 3, 3, gather_cols.size // 3)
    response = (
        4 * mid[:, 1]
        - 2 * (mid[:, 0] + mid[:, 2] + up[:, 1] + down[:, 1])
        + (up[:, 0] + up[:, 2] + down[:, 0] + down[:, 2])
    )
    sigma = float(np.median(np.abs(response))) * _MEDIAN_TO_SIGMA
    return sigma if math.isfinite(sigma) else 0.0


def frame_mean_gray(gray: npt.NDArray[np.uint8]) -> float:
    """Mean gray level over every 8th row and column: the frame's exposure, for compensation."""
    return float(np.mean(gray[::8, ::8], dtype=np.float64))
