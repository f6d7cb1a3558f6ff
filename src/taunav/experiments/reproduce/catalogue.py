"""The built-in studies of ``taunav reproduce``, in thesis order: :func:`default_registry`.

The Eulerian studies of ch. 6-8 and appendix A come first, then the Lagrangian ones of ch. 3.2.1
and the measured appendix A (:func:`lagrangian_studies`), then the flow and tau maps of figs.
5.6, 8.1, 8.4, 8.11 and 8.15 measured in the bundled worlds (:func:`map_studies`).
"""

from __future__ import annotations

from taunav.experiments.reproduce import (
    appendix_a_density,
    appendix_a_measured,
    chapter3_spa_timing,
    chapter3_ttt,
    chapter6_tau_balancing,
    chapter7_single_wall,
    chapter8_turns,
    claims,
    flow_maps,
)
from taunav.experiments.reproduce.lagrangian.session import Session
from taunav.experiments.reproduce.registry import Registry, Study

__all__ = ["default_registry", "lagrangian_studies", "map_studies"]


def lagrangian_studies() -> tuple[Study, ...]:
    """The Lagrangian studies for ``taunav reproduce``, in thesis order.

    Ids: ``fig3.4``, ``fig3.5``, ``fig3.6`` (TTT study, ch. 3.2.1), ``ttt-alpha-beta`` (the
    alpha / beta sweep) and ``figA.meas`` (measured appendix A). They share one memo of
    simulations, so running several costs each simulation once; every call returns a fresh
    memo.
    """
    session = Session()
    return (
        *chapter3_ttt.studies(session),
        *chapter3_spa_timing.studies(session),
        *appendix_a_measured.studies(session),
    )


def map_studies() -> tuple[Study, ...]:
    """The flow-map studies (figs. 5.6, 8.1, 8.4, 8.11, 8.15), sharing one memo of drives."""
    return flow_maps.studies(flow_maps.Scenes())


def default_registry() -> Registry:
    """The built-in studies: the Eulerian ones in thesis order, then the Lagrangian ones.

    The Lagrangian studies (figs. 3.4-3.6, ``ttt-alpha-beta``, ``figA.meas``) come from
    :func:`lagrangian_studies`, then the flow maps of figs. 5.6 and 8.1-8.15 from
    :func:`map_studies`; each call makes a fresh registry.
    """
    return Registry(
        (
            *claims.studies(),
            *chapter6_tau_balancing.studies(),
            *chapter7_single_wall.studies(),
            *chapter8_turns.studies(),
            *appendix_a_density.studies(),
            *lagrangian_studies(),
            *map_studies(),
        )
    )
