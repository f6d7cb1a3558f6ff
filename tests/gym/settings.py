"""Shared settings of the Gymnasium tests."""

from __future__ import annotations

from typing import Any, Final

#: 188 x 120 (a quarter of the MYNT EYE's 752 x 480) keeps episodes fast; the tau controller
#: still drives well at it.
SMALL: Final[dict[str, Any]] = {"camera.width_px": 188, "camera.height_px": 120}
