"""Shared code of the benchmark scripts (not a benchmark itself: ``make bench`` runs only
``benchmarks/*.py``).

- :mod:`lib.machine`: one-core setup, the machine and library description every JSON carries,
  medians of repeated timings, peak memory.
- :mod:`lib.sequences`: the seeded frame sequences (straight corridor, L turn on an SPA-like
  path) with their poses and sense windows.
- :mod:`lib.accuracy`: region tau of a tracker configuration against the renderer's geometric
  tau (eq. 3.2), pooled per sense phase.
- :mod:`lib.kernels`: the OpenCV calls of a tracker, recorded with their arguments and replayed
  without the Python around them (the floor).
- :mod:`lib.soak`: the soak's summaries: memory growth, intervals between commands, laps.
"""

__all__ = ["accuracy", "kernels", "machine", "sequences", "soak"]
