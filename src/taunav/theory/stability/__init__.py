"""Closed-loop subsystems of Tau Balancing and Single Wall: rest points, linearisations, gains.

The three subsystems of the thesis, each in the (x, theta) plane with the unicycle (3.1):

* :class:`TauBalancing` — u = k (tau_l - tau_r), eq. (6.1), subsystem (6.3);
* :class:`TwoPairTauBalancing` — u = k_f (tau_fl - tau_fr) + k_m (tau_l - tau_r), eq. (6.4),
  subsystem (6.5), with one eye of focal f_f for the far regions and one of focal f_m for the
  inner ones;
* :class:`SingleWall` — u = -k (tau_r - c), eq. (7.3), subsystem (7.4), or u = k (tau_l - c),
  eq. (7.6), for the wall on the left.

Each exposes its linearisation both as the thesis prints it (``*_printed``; the thesis takes
v = 1) and as derived here from the closed forms of :mod:`taunav.theory.corridor` for any v;
:func:`jacobian_numeric` differentiates the field itself, so the two can be checked against each
other. Where the thesis's derived result does not follow from its matrix (the eigenvalues and the
no-oscillation condition of (6.5)), the derived method is the correct one and the printed one is
kept for comparison; ERRATA.md records the evidence.

The modules:

* :mod:`~taunav.theory.stability.planar` — a law's (x, theta) field, its rest points, numerical
  Jacobian and eigenvalues;
* :mod:`~taunav.theory.stability.laws` — the three subsystems and their linearisations;
* :mod:`~taunav.theory.stability.hold` — the sample-and-hold map g of ch. 7.4 (eq. 7.7) and the
  gain range that makes it a contraction.
"""

from __future__ import annotations

from taunav.theory.stability.hold import (
    contraction_gain_limit,
    hold_map,
    hold_map_derivative,
    hold_map_derivative_printed,
    hold_map_lipschitz,
)
from taunav.theory.stability.laws import SingleWall, TauBalancing, TwoPairTauBalancing
from taunav.theory.stability.planar import (
    ComplexPair,
    PlanarLaw,
    eigenvalues_of,
    find_rest_points,
    jacobian_numeric,
    subsystem_field,
)

__all__ = [
    "ComplexPair",
    "PlanarLaw",
    "SingleWall",
    "TauBalancing",
    "TwoPairTauBalancing",
    "contraction_gain_limit",
    "eigenvalues_of",
    "find_rest_points",
    "hold_map",
    "hold_map_derivative",
    "hold_map_derivative_printed",
    "hold_map_lipschitz",
    "jacobian_numeric",
    "subsystem_field",
]
