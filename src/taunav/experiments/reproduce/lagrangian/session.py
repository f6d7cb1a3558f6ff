"""The simulations the Lagrangian studies share, run once per set of studies.

:class:`Session` memoises the TTT runs and the density measurement: figs. 3.4-3.6 and the
alpha / beta sweep reuse each other's runs (in fast mode the sweep's (0.4, 0.25) cell is
fig. 3.6's run). One session per call of
:func:`~taunav.experiments.reproduce.catalogue.lagrangian_studies`; no module state.
"""

from __future__ import annotations

from taunav.experiments.reproduce.lagrangian.density import (
    DensityConfig,
    DensitySamples,
    measure_density,
)
from taunav.experiments.reproduce.lagrangian.ttt import (
    PATHS,
    SpaTiming,
    TttConfig,
    TttPath,
    TttRun,
    simulate_ttt,
    with_sense_phases,
)

__all__ = ["Session"]


class Session:
    """A memo of the Lagrangian simulations, shared by the studies."""

    def __init__(self) -> None:
        self._runs: dict[tuple[TttPath, SpaTiming | None, TttConfig], TttRun] = {}
        self._density: dict[bool, DensitySamples] = {}

    @staticmethod
    def ttt_config(*, fast: bool) -> TttConfig:
        """The TTT study's configuration: :meth:`TttConfig.fast` or the defaults."""
        return TttConfig.fast() if fast else TttConfig()

    def run(
        self, path: TttPath, spa: SpaTiming | None, *, fast: bool, config: TttConfig | None = None
    ) -> TttRun:
        """The run of ``path`` with ``spa`` (None = continuous), simulated once per key.

        Args:
            path: Straight, turning right or turning left.
            spa: Sense-Perceive-Act timing, or None for the continuous path.
            fast: Which default configuration (when ``config`` is None).
            config: The study's configuration; None = :meth:`ttt_config`.
        """
        config = self.ttt_config(fast=fast) if config is None else config
        key = (path, spa, config)
        if key not in self._runs:
            if path is TttPath.STRAIGHT and spa is not None:
                # The cycle never turns on the straight path: the frames are those of the
                # continuous run, only the pooling differs (tests pin the equality).
                base = self.run(path, None, fast=fast, config=config)
                self._runs[key] = with_sense_phases(base, spa, rate_hz=config.camera.rate_hz)
            else:
                self._runs[key] = simulate_ttt(path, spa=spa, config=config)
        return self._runs[key]

    def density(self, *, fast: bool) -> DensitySamples:
        """The measured appendix A samples (:meth:`DensityConfig.fast` or the defaults)."""
        if fast not in self._density:
            config = DensityConfig.fast() if fast else DensityConfig()
            self._density[fast] = measure_density(config)
        return self._density[fast]

    def continuous(self, *, fast: bool) -> dict[TttPath, TttRun]:
        """The continuous (no SPA) run of each path, in figure order."""
        return {path: self.run(path, None, fast=fast) for path in PATHS}

    def caption(self, *, fast: bool) -> str:
        """The figure caption stating the TTT study's set-up."""
        cfg = self.ttt_config(fast=fast)
        cam = cfg.camera
        return (
            f"World ttt-single-feature; feature = box corner {cfg.feature_m} m on the left "
            f"wall; ideal unicycle at v = {cfg.speed_mps:g} m/s, |u| = {cfg.turn_rate_radps:g} "
            f"rad/s on the turning paths (not printed in the thesis); camera {cam.width_px}x"
            f"{cam.height_px}, {cam.hfov_deg:g} deg, {cam.rate_hz:g} Hz; FeatureTracker (ORB + "
            "pyramidal LK), perceived |tau| = |p|/|p_dot| of the tracked feature nearest the "
            "corner's projection; geometric tau = eq. 3.2 at the corner."
        )
