"""Sweep results: the durable per-episode log, the CSV/Parquet tables built from it, summaries.

Layout of a sweep directory:

- ``sweep.json``: the spec hash, the normalised spec and the digests of its worlds (written once,
  when the sweep starts; ``--resume`` refuses a directory whose hash differs);
- ``results.jsonl``: one JSON object per finished episode, appended with flush + fsync as each
  finishes, so a crash loses at most the episodes that were running; a torn last line (a crash
  mid-write) is cut off when the log is reopened;
- ``results.csv`` and ``results.parquet``: the same rows in task order, flattened
  (``mode_fractions`` becomes ``mode_fractions.<mode>`` columns, 0 where a mode never occurred),
  rebuilt atomically from the log at the end, on interrupt and on resume.

A row holds ``task_key``, ``world``, ``seed``, one column per swept key (named as the key), every
metric of ``metrics.json`` (the metrics' own ``world`` name as ``world_name``), the derived
``centreline_crossings`` and the task's wall time ``task_wall_s``.
"""

from __future__ import annotations

import csv
import importlib
import io
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Final

import numpy as np

from taunav.errors import InputError
from taunav.io.atomic import atomic_path, write_text_atomic

if TYPE_CHECKING:
    from collections.abc import Iterable, Mapping, Sequence
    from types import TracebackType

__all__ = [
    "MODE_PREFIX",
    "RESULTS_CSV",
    "RESULTS_JSONL",
    "RESULTS_PARQUET",
    "SWEEP_JSON",
    "GroupSummary",
    "ResultsLog",
    "flatten_row",
    "format_summary",
    "mean_interval",
    "read_results",
    "summarise_groups",
    "table_columns",
    "wilson_interval",
    "write_tables",
]

RESULTS_JSONL: Final = "results.jsonl"
RESULTS_CSV: Final = "results.csv"
RESULTS_PARQUET: Final = "results.parquet"
SWEEP_JSON: Final = "sweep.json"
#: Prefix of the flattened ``mode_fractions`` columns.
MODE_PREFIX: Final = "mode_fractions."

_TRUE: Final = "true"
_FALSE: Final = "false"


class ResultsLog:
    """Append-only JSON-lines log of finished episodes; every append is on disk when it returns.

    Use as a context manager. Opening cuts off a torn last line (one without its newline).
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self._file: io.TextIOWrapper | None = None

    def __enter__(self) -> ResultsLog:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._repair()
        self._file = self.path.open("a", encoding="utf-8")
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None

    def _repair(self) -> None:
        if not self.path.exists():
            return
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            # The process died mid-write: the partial row is not a result.
            with self.path.open("r+b") as file:
                file.truncate(data.rfind(b"\n") + 1)
                file.flush()
                os.fsync(file.fileno())

    def read(self) -> list[dict[str, Any]]:
        """Every complete row, in the order written (a torn last line is skipped).

        Raises:
            InputError: If a complete line is not a JSON object with a ``task_key``.
        """
        if not self.path.exists():
            return []
        rows = []
        text = self.path.read_text(encoding="utf-8")
        lines = text.split("\n")
        complete = lines[:-1]  # after the last newline: empty, or a torn line
        for number, line in enumerate(complete, start=1):
            if not line.strip():
                continue
            try:
                row = json.loads(line)
            except json.JSONDecodeError as exc:
                msg = f"{self.path}: line {number}: not a JSON row ({exc.msg})"
                raise InputError(msg) from None
            if not isinstance(row, dict) or "task_key" not in row:
                msg = f"{self.path}: line {number}: expected a result row with a task_key"
                raise InputError(msg)
            rows.append(row)
        return rows

    def append(self, row: Mapping[str, Any]) -> None:
        """Write one row and force it to disk (flush + fsync)."""
        if self._file is None:
            msg = f"{self.path}: the results log is not open"
            raise InputError(msg)
        self._file.write(json.dumps(row, allow_nan=False, separators=(",", ":")) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())


def flatten_row(row: Mapping[str, Any]) -> dict[str, Any]:
    """A row with ``mode_fractions`` spread into ``mode_fractions.<mode>`` columns."""
    flat: dict[str, Any] = {}
    for key, value in row.items():
        if key == "mode_fractions" and isinstance(value, dict):
            for mode, fraction in sorted(value.items()):
                flat[f"{MODE_PREFIX}{mode}"] = fraction
        else:
            flat[key] = value
    return flat


def table_columns(rows: Sequence[Mapping[str, Any]], *, leading: Sequence[str] = ()) -> list[str]:
    """Columns of the flat table.

    ``leading`` first, then the others in first-seen order; the mode fraction columns sorted and
    kept together where ``mode_fractions`` was.
    """
    columns: list[str] = list(leading)
    modes: set[str] = set()
    for row in rows:
        for key in flatten_row(row):
            if key.startswith(MODE_PREFIX):
                modes.add(key)
                if MODE_PREFIX not in columns:
                    columns.append(MODE_PREFIX)
            elif key not in columns:
                columns.append(key)
    if MODE_PREFIX in columns:
        index = columns.index(MODE_PREFIX)
        columns[index : index + 1] = sorted(modes)
    return columns


def _flat_rows(rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> list[dict[str, Any]]:
    flat_rows = []
    for row in rows:
        flat = flatten_row(row)
        if "mode_fractions" in row:
            # A mode the episode never entered took 0 of its time.
            for column in columns:
                if column.startswith(MODE_PREFIX):
                    flat.setdefault(column, 0.0)
        flat_rows.append({c: flat.get(c) for c in columns})
    return flat_rows


def _csv_cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return _TRUE if value else _FALSE
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def write_tables(
    out_dir: str | os.PathLike[str],
    rows: Sequence[Mapping[str, Any]],
    *,
    leading: Sequence[str] = (),
) -> tuple[Path, Path]:
    """Write ``results.csv`` and ``results.parquet`` atomically (temp file + ``os.replace``).

    Args:
        out_dir: The sweep directory.
        rows: Result rows (as in the log), in the order the tables should have.
        leading: Columns to put first (task key, world, seed, swept keys).

    Returns:
        The paths of the CSV and Parquet files.
    """
    # pyarrow has no type information; importlib keeps mypy strict without an override.
    pa = importlib.import_module("pyarrow")
    pq = importlib.import_module("pyarrow.parquet")

    folder = Path(out_dir)
    columns = table_columns(rows, leading=leading)
    flat_rows = _flat_rows(rows, columns)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for flat in flat_rows:
        writer.writerow([_csv_cell(flat[c]) for c in columns])
    csv_path = folder / RESULTS_CSV
    write_text_atomic(csv_path, buffer.getvalue())
    table = pa.Table.from_pylist(flat_rows, schema=_arrow_schema(pa, flat_rows, columns))
    parquet_path = folder / RESULTS_PARQUET
    with atomic_path(parquet_path) as tmp:
        pq.write_table(table, tmp)
    return csv_path, parquet_path


def _arrow_schema(pa: Any, rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> Any:
    """A schema that does not depend on which rows happen to be first or None."""
    fields = []
    for column in columns:
        values = [r[column] for r in rows if r[column] is not None]
        if values and all(isinstance(v, bool) for v in values):
            kind = pa.bool_()
        elif values and all(isinstance(v, int) and not isinstance(v, bool) for v in values):
            kind = pa.int64()
        elif values and all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
            kind = pa.float64()
        elif values:
            kind = pa.string()
        else:
            kind = pa.float64()  # every value missing: so far only optional metrics are
        fields.append(pa.field(column, kind))
    return pa.schema(fields)


def _parse_cell(text: str) -> Any:
    if text == "":
        return None
    if text == _TRUE:
        return True
    if text == _FALSE:
        return False
    for parse in (int, float):
        try:
            return parse(text)
        except ValueError:
            continue
    return text


def read_results(path: str | os.PathLike[str]) -> list[dict[str, Any]]:
    """Rows of a sweep, flat (mode fractions as columns), from a directory or a results file.

    Args:
        path: A sweep directory (its ``results.jsonl``, else ``results.parquet``, else
            ``results.csv``), or one of those files.

    Raises:
        InputError: If nothing readable is there, or the file is not a results table.
    """
    target = Path(path)
    if target.is_dir():
        for name in (RESULTS_JSONL, RESULTS_PARQUET, RESULTS_CSV):
            if (target / name).is_file():
                target = target / name
                break
        else:
            msg = f"{path}: no {RESULTS_JSONL}, {RESULTS_PARQUET} or {RESULTS_CSV} in this folder"
            raise InputError(msg)
    if not target.is_file():
        msg = f"{path}: no such results file"
        raise InputError(msg)
    suffix = target.suffix.lower()
    if suffix == ".jsonl":
        rows = ResultsLog(target).read()
        columns = table_columns(rows)
        return _flat_rows(rows, columns)
    if suffix == ".parquet":
        pq = importlib.import_module("pyarrow.parquet")
        try:
            table = pq.read_table(target)
        except Exception as exc:  # noqa: BLE001  (pyarrow raises several unrelated types)
            msg = f"{target}: not a readable Parquet file ({exc})"
            raise InputError(msg) from None
        return [dict(r) for r in table.to_pylist()]
    if suffix == ".csv":
        with target.open(encoding="utf-8", newline="") as file:
            reader = csv.DictReader(file)
            return [{k: _parse_cell(v) for k, v in row.items()} for row in reader]
    msg = f"{target}: expected a .jsonl, .parquet or .csv results file"
    raise InputError(msg)


# ---------------------------------------------------------------------------------- statistics


def wilson_interval(successes: int, runs: int, *, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval of a success rate (well behaved at 0 and 1 and for few runs).

    Args:
        successes: Successful episodes, 0 <= successes <= runs.
        runs: Episodes, >= 1.
        confidence: Two-sided level in (0, 1).

    Returns:
        (low, high), fractions in [0, 1].
    """
    from scipy import stats  # noqa: PLC0415

    if runs < 1 or not 0 <= successes <= runs:
        msg = f"wilson_interval: expected 0 <= successes <= runs >= 1, got {successes}/{runs}"
        raise InputError(msg)
    z = float(stats.norm.ppf(0.5 + confidence / 2.0))
    rate = successes / runs
    denominator = 1.0 + z * z / runs
    centre = (rate + z * z / (2.0 * runs)) / denominator
    half = z * math.sqrt(rate * (1.0 - rate) / runs + z * z / (4.0 * runs * runs)) / denominator
    # At 0 or all successes the interval ends exactly at 0 or 1 (rounding leaves ~1e-17).
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == runs else min(1.0, centre + half)
    return (low, high)


def mean_interval(
    values: Iterable[float | None], *, confidence: float = 0.95
) -> tuple[float, float, float] | None:
    """Mean and Student-t confidence interval of the finite values (None if there are none).

    With one value the interval is that value (nothing to estimate a spread from).
    """
    from scipy import stats  # noqa: PLC0415

    finite = np.array(
        [float(v) for v in values if v is not None and math.isfinite(float(v))], dtype=np.float64
    )
    if finite.size == 0:
        return None
    mean = float(finite.mean())
    if finite.size == 1:
        return (mean, mean, mean)
    sem = float(finite.std(ddof=1)) / math.sqrt(finite.size)
    half = float(stats.t.ppf(0.5 + confidence / 2.0, finite.size - 1)) * sem
    return (mean, mean - half, mean + half)


@dataclass(frozen=True)
class GroupSummary:
    """Aggregates over the seeds of one world and parameter point.

    Attributes:
        values: The group's values of the grouping columns, in their order.
        runs: Episodes.
        successes: Successful episodes.
        success_interval: 95 % Wilson interval of the success rate.
        collisions: Episodes ending in a collision.
        centreline_rms_m: Mean centreline RMS and its 95 % t interval (None without centreline).
        time_s: Mean simulated duration.
        wall_s: Mean wall time per episode.
    """

    values: tuple[Any, ...]
    runs: int
    successes: int
    success_interval: tuple[float, float]
    collisions: int
    centreline_rms_m: tuple[float, float, float] | None
    time_s: float
    wall_s: float

    @property
    def success_rate(self) -> float:
        """Fraction of successful episodes."""
        return self.successes / self.runs


def summarise_groups(rows: Sequence[Mapping[str, Any]], *, by: Sequence[str]) -> list[GroupSummary]:
    """Aggregate rows over everything not in ``by`` (typically: over seeds).

    Groups come in the order their first row appears.
    """
    groups: dict[tuple[Any, ...], list[Mapping[str, Any]]] = {}
    for row in rows:
        groups.setdefault(tuple(row.get(k) for k in by), []).append(row)
    summaries = []
    for values, members in groups.items():
        successes = sum(bool(r.get("success")) for r in members)
        times = mean_interval(r.get("time_s") for r in members)
        walls = mean_interval(r.get("task_wall_s", r.get("wall_time_s")) for r in members)
        summaries.append(
            GroupSummary(
                values=values,
                runs=len(members),
                successes=successes,
                success_interval=wilson_interval(successes, len(members)),
                collisions=sum(bool(r.get("collided")) for r in members),
                centreline_rms_m=mean_interval(r.get("centreline_rms_m") for r in members),
                time_s=0.0 if times is None else times[0],
                wall_s=0.0 if walls is None else walls[0],
            )
        )
    return summaries


def _fmt_value(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def format_summary(
    summaries: Sequence[GroupSummary], *, by: Sequence[str], max_rows: int = 60
) -> str:
    """A plain-text table of group summaries.

    Columns: the grouping columns, runs, success rate [95 % CI], collisions, centreline RMS mean
    [95 % CI], mean simulated time and mean wall time per episode.
    """
    header = (*by, "runs", "success [95% CI]", "coll", "centre RMS m [95% CI]", "time s", "wall s")
    body = []
    for s in summaries[:max_rows]:
        lo, hi = s.success_interval
        rms = (
            "-"
            if s.centreline_rms_m is None
            else f"{s.centreline_rms_m[0]:.3f} [{s.centreline_rms_m[1]:.3f}, "
            f"{s.centreline_rms_m[2]:.3f}]"
        )
        body.append(
            (*(_fmt_value(v) for v in s.values), str(s.runs),
             f"{100 * s.success_rate:.0f}% [{100 * lo:.0f}, {100 * hi:.0f}]", str(s.collisions),
             rms, f"{s.time_s:.1f}", f"{s.wall_s:.1f}")
        )  # fmt: skip
    widths = [max(len(r[i]) for r in (header, *body)) for i in range(len(header))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip()
             for row in (header, *body)]  # fmt: skip
    lines.insert(1, "  ".join("-" * w for w in widths))
    if len(summaries) > max_rows:
        lines.append(f"... {len(summaries) - max_rows} more groups in {RESULTS_CSV}")
    return "\n".join(lines)
