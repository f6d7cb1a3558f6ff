"""The Lagrangian simulations: the TTT study of thesis 3.2.1 and the measured appendix A.

Both drive the built-in simulator (:mod:`taunav.sim`) and measure with the real perception
pipeline (:class:`~taunav.perception.FeatureTracker`: ORB + pyramidal Lucas-Kanade, then
:func:`~taunav.perception.tau_from_flow`), against the simulator's exact geometry.

- :mod:`.ttt`: one feature passed on three paths, with and without the Sense-Perceive-Act cycle.
- :mod:`.pooling`: a sense phase's pooled tau and the relative errors.
- :mod:`.density`: region tau errors against the number of features, Bernoulli walls.
- :mod:`.spread`: their spread per N and its power law.
- :mod:`.session`: a memo of the simulations the studies share.
- :mod:`.common`: configuration checks, array types, the ideal unicycle.

The studies that draw the figures and check the claims are the chapter modules of
:mod:`taunav.experiments.reproduce` (``chapter3_ttt``, ``chapter3_spa_timing``,
``appendix_a_measured``).
"""

from __future__ import annotations

from taunav.experiments.reproduce.lagrangian.density import (
    DensityConfig,
    DensitySamples,
    bernoulli_corridor,
    measure_density,
)
from taunav.experiments.reproduce.lagrangian.pooling import (
    PooledTaus,
    pool_sense_phases,
    pool_windows,
    relative_error,
)
from taunav.experiments.reproduce.lagrangian.session import Session
from taunav.experiments.reproduce.lagrangian.spread import (
    PowerLawFit,
    SizeSpread,
    fit_power_law,
    pipeline_min_features,
    spread_by_size,
)
from taunav.experiments.reproduce.lagrangian.ttt import (
    THESIS_ALPHA_S,
    THESIS_BETA_S,
    THESIS_RATIO,
    SpaTiming,
    TttConfig,
    TttPath,
    TttRun,
    simulate_ttt,
    with_sense_phases,
)

__all__ = [
    "THESIS_ALPHA_S",
    "THESIS_BETA_S",
    "THESIS_RATIO",
    "DensityConfig",
    "DensitySamples",
    "PooledTaus",
    "PowerLawFit",
    "Session",
    "SizeSpread",
    "SpaTiming",
    "TttConfig",
    "TttPath",
    "TttRun",
    "bernoulli_corridor",
    "fit_power_law",
    "measure_density",
    "pipeline_min_features",
    "pool_sense_phases",
    "pool_windows",
    "relative_error",
    "simulate_ttt",
    "spread_by_size",
    "with_sense_phases",
]
