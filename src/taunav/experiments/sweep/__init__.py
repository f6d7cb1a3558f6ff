"""Sweeps: thousands of closed-loop episodes over worlds, seeds and configuration values.

``taunav sweep SPEC --out DIR`` expands a spec (:mod:`~taunav.experiments.sweep.spec`: worlds
by id, path or generated family; seeds; a grid and/or random sample over any configuration key
and ``world.p``) into tasks, runs them in a local process pool (``--jobs N``) or on Ray
(``--ray [ADDRESS]``: an existing cluster, or a local instance started for the run), and
records every finished episode durably (:mod:`~taunav.experiments.sweep.results`).

Design:

- A task is pure data (:class:`~taunav.experiments.sweep.spec.SweepTask`); its world is built
  once per distinct world in the driver and shipped with it (``ray.put`` once on Ray), so world
  files need not exist on remote workers. :func:`run_sweep_task` is the same function in every
  backend, so the same task gives the same metrics on a laptop and on a cluster: episodes are
  deterministic in their seed and each runs single-threaded in its own process.
- The driver alone writes: each result row is appended to ``results.jsonl`` with flush + fsync
  as it arrives; ``results.csv`` / ``results.parquet`` are rebuilt atomically from it (in task
  order) at the end, on Ctrl-C, and when a sweep is resumed. ``--resume`` skips tasks whose key
  is in the log, so nothing is run twice and nothing is lost but the running episodes; it
  refuses a directory whose ``sweep.json`` holds another spec hash.
- Besides every metric of ``metrics.json`` a row carries ``centreline_crossings`` (how often the
  robot crossed the centreline, outside a dead band: the measured sign of oscillation in the
  Tau Balancing gain study) and ``task_wall_s``.

The modules:

* :mod:`~taunav.experiments.sweep.parse` — reading and validating a spec file;
* :mod:`~taunav.experiments.sweep.spec` — the validated spec and its expansion into tasks;
* :mod:`~taunav.experiments.sweep.task` — one task run in this process, its row and crossings;
* :mod:`~taunav.experiments.sweep.folder` — the sweep folder, ``sweep.json`` and resume checks;
* :mod:`~taunav.experiments.sweep.cluster` — connecting to Ray;
* :mod:`~taunav.experiments.sweep.run` — the backends and :func:`run_sweep`;
* :mod:`~taunav.experiments.sweep.results` — the durable log, tables and summaries;
* :mod:`~taunav.experiments.sweep.plot` — plots of the results.

Importing this package does not import the episode runner or the simulator: the spec modules
(which do) are imported by name.
"""

from __future__ import annotations

from taunav.experiments.sweep.cluster import DEFAULT_RAY_TIMEOUT_S, RAY_INSTALL_HINT, connect_ray
from taunav.experiments.sweep.folder import leading_columns, prepare_sweep_dir
from taunav.experiments.sweep.run import Backend, SweepError, SweepOutcome, run_sweep
from taunav.experiments.sweep.task import (
    CROSSING_DEADBAND_M,
    centreline_crossings,
    run_sweep_task,
    signed_centreline_offset_m,
)

__all__ = [
    "CROSSING_DEADBAND_M",
    "DEFAULT_RAY_TIMEOUT_S",
    "RAY_INSTALL_HINT",
    "Backend",
    "SweepError",
    "SweepOutcome",
    "centreline_crossings",
    "connect_ray",
    "leading_columns",
    "prepare_sweep_dir",
    "run_sweep",
    "run_sweep_task",
    "signed_centreline_offset_m",
]
