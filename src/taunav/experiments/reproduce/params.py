"""Parameters of the Eulerian studies (ch. 6-8) where the thesis prints none.

Values consistent with the thesis's figures are chosen and stated in each figure's caption and in
the report: the eye's focal lengths come from the default camera (122 degree hFOV) and the
default region layout (far regions centred at 3/4 of the half-width, inner regions at 1/3), and
lengths from the bundled worlds (corridor half-width 1 m, L turn of width 2 m).
"""

from __future__ import annotations

import math

from taunav.theory.corridor import focal_from_image_fraction
from taunav.theory.turns import LTurn

__all__ = ["F_FAR", "F_MID", "PARAMS_TEXT", "R_CORRIDOR_M", "R_WALL_M", "TURN"]

#: Focal of the far-region eye: default camera (122 deg hFOV), far regions centred at 3/4 of the
#: half-width (x 0-3/12 of the image) -> phi_1 = 36.5 deg.
F_FAR = focal_from_image_fraction(hfov_deg=122.0, image_fraction=0.75)
#: Focal of the inner-region eye: inner regions centred at 1/3 of the half-width -> phi_2 = 59 deg.
F_MID = focal_from_image_fraction(hfov_deg=122.0, image_fraction=1.0 / 3.0)
#: Corridor half-width of the bundled corridor worlds.
R_CORRIDOR_M = 1.0
#: Distance of the single wall from the origin in figs. 7.4-7.5 (fig. 7.5 starts at x = 1).
R_WALL_M = 2.0
#: The L turn of the bundled l-turn world.
TURN = LTurn(width_m=2.0, corner_y_m=10.0)

#: The chosen focal lengths and speed, as the captions and the report state them.
PARAMS_TEXT = (
    f"f_f = tan(phi_1) = {F_FAR:.3f} (phi_1 = {math.degrees(math.atan(F_FAR)):.1f} deg), "
    f"f_m = tan(phi_2) = {F_MID:.3f} (phi_2 = {math.degrees(math.atan(F_MID)):.1f} deg), "
    f"v = 1 m/s"
)
