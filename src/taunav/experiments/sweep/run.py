"""Running a sweep: its tasks in this process, a local process pool or on Ray, recorded durably.

:func:`run_sweep` builds each distinct world once, runs the tasks not yet in the folder's log
and records each row as it arrives; the design (pure-data tasks, one writer, resume) is in
:mod:`taunav.experiments.sweep`.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import sys
import time
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any

from taunav.errors import ConfigError, TaunavError
from taunav.experiments.sweep.cluster import DEFAULT_RAY_TIMEOUT_S, connect_ray
from taunav.experiments.sweep.folder import _unique_rows, leading_columns, prepare_sweep_dir
from taunav.experiments.sweep.results import RESULTS_JSONL, ResultsLog, write_tables
from taunav.experiments.sweep.task import run_sweep_task

if TYPE_CHECKING:
    import os
    from collections.abc import Callable, Mapping, Sequence

    from taunav.experiments.sweep.spec import SweepSpec, SweepTask
    from taunav.sim.world import World

__all__ = ["Backend", "SweepError", "SweepOutcome", "run_sweep"]


class SweepError(TaunavError):
    """An episode of a sweep raised instead of returning metrics (a bug, not a failed run)."""


class Backend(Enum):
    """Where the episodes run."""

    LOCAL = "local"  # this machine: in-process (jobs 1) or a process pool
    RAY = "ray"  # Ray tasks: an existing cluster, or a local instance for the run


def _describe(task: SweepTask) -> str:
    return ", ".join(f"{k}={v}" for k, v in task.columns if v is not None)


def _failure(task: SweepTask, exc: BaseException) -> SweepError:
    return SweepError(f"episode ({_describe(task)}) failed: {type(exc).__name__}: {exc}")


def _run_serial(
    todo: Sequence[SweepTask],
    worlds: Mapping[tuple[str, float | None], World],
    record: Callable[[dict[str, Any]], None],
) -> None:
    for task in todo:
        try:
            row = run_sweep_task(task, worlds[task.world_id()])
        except (Exception, SystemExit) as exc:  # report which task failed, not a trace
            raise _failure(task, exc) from exc
        record(row)


def _run_pool(
    todo: Sequence[SweepTask],
    worlds: Mapping[tuple[str, float | None], World],
    record: Callable[[dict[str, Any]], None],
    *,
    jobs: int,
) -> None:
    recorded: set[Future[dict[str, Any]]] = set()

    def take(future: Future[dict[str, Any]], task: SweepTask) -> None:
        try:
            row = future.result()
        except BrokenProcessPool as exc:
            msg = f"a worker process died while running ({_describe(task)}): {exc}"
            raise SweepError(msg) from exc
        except Exception as exc:  # report which task failed, not a trace
            raise _failure(task, exc) from exc
        recorded.add(future)
        record(row)

    # spawn, not fork: a forked child can inherit OpenCV's thread pool with its locks held.
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=context) as pool:
        futures = {pool.submit(run_sweep_task, t, worlds[t.world_id()]): t for t in todo}
        try:
            for future in as_completed(futures):
                take(future, futures[future])
        except BaseException:
            # Ctrl-C or a failed episode: run nothing new, keep what finished meanwhile.
            pool.shutdown(wait=True, cancel_futures=True)
            for future, task in futures.items():
                if future in recorded or not future.done() or future.cancelled():
                    continue
                with contextlib.suppress(BaseException):
                    take(future, task)
            raise


def _run_ray(
    todo: Sequence[SweepTask],
    worlds: Mapping[tuple[str, float | None], World],
    record: Callable[[dict[str, Any]], None],
) -> None:
    import ray  # noqa: PLC0415  (optional extra)

    remote = ray.remote(num_cpus=1, max_retries=0)(run_sweep_task)
    world_refs = {key: ray.put(world) for key, world in worlds.items()}
    pending = {remote.remote(t, world_refs[t.world_id()]): t for t in todo}

    def take(ref: Any) -> None:
        task = pending.pop(ref)
        try:
            row = ray.get(ref)
        except Exception as exc:  # RayTaskError wraps the task's own error
            raise _failure(task, getattr(exc, "cause", None) or exc) from exc
        record(row)

    try:
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                take(ref)
    except BaseException:
        ready, _ = ray.wait(list(pending), num_returns=len(pending), timeout=0)
        for ref in ready:
            with contextlib.suppress(BaseException):
                take(ref)
        raise
    finally:
        for ref in pending:
            with contextlib.suppress(Exception):
                ray.cancel(ref, force=True)


@dataclass(frozen=True)
class SweepOutcome:
    """What a call of :func:`run_sweep` did.

    Attributes:
        out_dir: The sweep folder.
        rows: Every finished row (this run's and earlier ones), in task order.
        total: Tasks of the spec.
        resumed: Rows that were already done when this run started.
        interrupted: Ctrl-C stopped the run before every task was done.
        wall_s: Wall time of this run.
        csv_path: results.csv (None if no row exists yet).
        parquet_path: results.parquet (None if no row exists yet).
    """

    out_dir: Path
    rows: tuple[dict[str, Any], ...]
    total: int
    resumed: int
    interrupted: bool
    wall_s: float
    csv_path: Path | None
    parquet_path: Path | None

    @property
    def ran(self) -> int:
        """Episodes this run finished."""
        return len(self.rows) - self.resumed


def run_sweep(
    spec: SweepSpec,
    out_dir: str | os.PathLike[str],
    *,
    jobs: int = 1,
    backend: Backend = Backend.LOCAL,
    ray_address: str | None = None,
    ray_timeout_s: float = DEFAULT_RAY_TIMEOUT_S,
    resume: bool = False,
    progress: bool = True,
) -> SweepOutcome:
    """Run (or resume) a sweep into ``out_dir``.

    Args:
        spec: The validated spec.
        out_dir: Sweep folder (created if missing).
        jobs: LOCAL: worker processes (1 = in this process). RAY with a local instance: its
            CPUs. Ignored for an existing Ray cluster.
        backend: Where episodes run.
        ray_address: RAY: cluster address, or None for a local instance.
        ray_timeout_s: RAY: how long a cluster at ``ray_address`` may take to answer.
        resume: Continue the sweep already in ``out_dir`` (same spec), skipping finished tasks.
        progress: Show a progress bar with ETA on stderr.

    Returns:
        The outcome; ``interrupted`` if Ctrl-C stopped it (rows so far are saved).

    Raises:
        InputError: If ``out_dir`` holds another sweep, or one and ``resume`` is false.
        ConfigError: If jobs < 1, or Ray is missing or unreachable.
        SweepError: If an episode raised (finished rows are saved; resume re-runs the rest).
    """
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        msg = f"jobs: expected an integer >= 1, got {jobs!r}"
        raise ConfigError(msg)
    tasks = spec.tasks()
    started_ray = False
    if backend is Backend.RAY:
        started_ray = connect_ray(ray_address, num_cpus=jobs, timeout_s=ray_timeout_s)
    try:
        out = Path(out_dir)
        rows = prepare_sweep_dir(out, spec, tasks, resume=resume)
        return _execute(spec, tasks, out, rows, jobs=jobs, backend=backend, progress=progress)
    finally:
        if started_ray:
            import ray  # noqa: PLC0415

            ray.shutdown()


def _execute(
    spec: SweepSpec,
    tasks: Sequence[SweepTask],
    out: Path,
    rows: list[dict[str, Any]],
    *,
    jobs: int,
    backend: Backend,
    progress: bool,
) -> SweepOutcome:
    from tqdm import tqdm  # noqa: PLC0415

    resumed = len(rows)
    done = {row["task_key"] for row in rows}
    todo = [task for task in tasks if task.key not in done]
    worlds: dict[tuple[str, float | None], World] = {}
    for task in todo:
        if task.world_id() not in worlds:
            worlds[task.world_id()] = task.world.build(p=task.world_p)
    order = {task.key: index for index, task in enumerate(tasks)}
    leading = leading_columns(spec)

    def tables() -> tuple[Path, Path] | None:
        if not rows:
            return None
        return write_tables(out, sorted(rows, key=lambda r: order[r["task_key"]]), leading=leading)

    paths = tables()  # a resumed folder gets tables of what it already has
    interrupted = False
    start = time.perf_counter()
    bar = tqdm(
        total=len(tasks), initial=resumed, desc="episodes", unit="ep",
        disable=not progress, file=sys.stderr, dynamic_ncols=True,
    )  # fmt: skip
    with ResultsLog(out / RESULTS_JSONL) as log:

        def record(row: dict[str, Any]) -> None:
            log.append(row)
            rows.append(row)
            bar.update()

        try:
            if backend is Backend.RAY:
                _run_ray(todo, worlds, record)
            elif jobs == 1:
                _run_serial(todo, worlds, record)
            else:
                _run_pool(todo, worlds, record, jobs=jobs)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            bar.close()
            # The log is the truth: a Ctrl-C between a row's fsync and its bookkeeping here
            # must not leave the tables one row short of what --resume will skip.
            rows[:] = _unique_rows(ResultsLog(log.path).read())
            if len(rows) > resumed:
                paths = tables()
    return SweepOutcome(
        out_dir=out, rows=tuple(sorted(rows, key=lambda r: order[r["task_key"]])),
        total=len(tasks), resumed=resumed, interrupted=interrupted,
        wall_s=time.perf_counter() - start,
        csv_path=None if paths is None else paths[0],
        parquet_path=None if paths is None else paths[1],
    )  # fmt: skip
