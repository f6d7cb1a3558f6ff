"""One simulated frame through each sensor profile, side by side (docs/images/sensor_profiles.png).

The corridor at the MYNT EYE S1030's 752x480, half a second after the start of seed 0 at the
cruising speed (so the motion blur of ``indoor`` and ``dim`` shows), through ``ideal``,
``indoor`` and ``dim`` (docs/sensor.md); a fourth panel adds a barrel lens to ``indoor``
(camera.focal_x_px = 360, camera.k1 = -0.24, camera.k2 = 0.05).

Usage::

    .venv/bin/python scripts/sensor_profiles.py [--out docs/images/sensor_profiles.png]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt

from taunav.config import run_config
from taunav.sim.env import make_from_config

ROOT = Path(__file__).resolve().parent.parent

#: A MYNT-like calibration: a longer pinhole focal length and a barrel lens (about 111 deg).
LENS: dict[str, object] = {"camera.focal_x_px": 360.0, "camera.k1": -0.24, "camera.k2": 0.05}

#: (label, overrides) of each panel.
PANELS: tuple[tuple[str, dict[str, object]], ...] = (
    ("ideal", {"sensor.profile": "ideal"}),
    ("indoor", {"sensor.profile": "indoor"}),
    ("dim", {"sensor.profile": "dim"}),
    ("indoor, lens fx=360 px k1=-0.24 k2=0.05", {"sensor.profile": "indoor", **LENS}),
)


def frame(world: str, overrides: dict[str, object], *, steps: int) -> npt.NDArray[np.uint8]:
    """The frame after ``steps`` frames straight ahead at 0.5 m/s from seed 0's start."""
    env = make_from_config(world, run_config(overrides))
    image, _ = env.reset(seed=0)
    for _ in range(steps):
        image, _, _, _ = env.step((0.5, 0.0))
    return image


def labelled(image: npt.NDArray[np.uint8], label: str) -> npt.NDArray[np.uint8]:
    """The frame with a caption bar above it."""
    bar = np.full((36, image.shape[1]), 255, dtype=np.uint8)
    cv2.putText(bar, label, (10, 26), cv2.FONT_HERSHEY_SIMPLEX, 0.8, 0, 2, cv2.LINE_AA)
    return np.vstack([bar, image])


def main() -> None:
    """Write the picture."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs/images/sensor_profiles.png")
    parser.add_argument("--world", default="corridor")
    args = parser.parse_args()
    panels = [labelled(frame(args.world, o, steps=30), label) for label, o in PANELS]
    gap = np.full((panels[0].shape[0], 8), 255, dtype=np.uint8)
    top = np.hstack([panels[0], gap, panels[1]])
    bottom = np.hstack([panels[2], gap, panels[3]])
    sheet = np.vstack([top, np.full((8, top.shape[1]), 255, dtype=np.uint8), bottom])
    args.out.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(args.out), sheet, [cv2.IMWRITE_PNG_COMPRESSION, 9])
    sys.stdout.write(f"wrote {args.out} ({sheet.shape[1]}x{sheet.shape[0]})\n")


if __name__ == "__main__":
    main()
