"""The sweep folder: ``sweep.json`` written or checked, the rows already finished read back.

``--resume`` skips tasks whose key is in the log, so nothing is run twice; it refuses a
directory whose ``sweep.json`` holds another spec hash.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from taunav.errors import InputError
from taunav.experiments.sweep.results import RESULTS_JSONL, SWEEP_JSON, ResultsLog
from taunav.io.atomic import write_text_atomic

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence

    from taunav.experiments.sweep.spec import SweepSpec, SweepTask

__all__ = ["leading_columns", "prepare_sweep_dir"]


def leading_columns(spec: SweepSpec) -> tuple[str, ...]:
    """The first columns of the results tables: task key, world, seed, every swept key."""
    return ("task_key", "world", "seed", *spec.swept_keys())


def _describe_difference(stored: Mapping[str, Any], spec: Mapping[str, Any]) -> str:
    keys = sorted(set(stored.get("spec", {})) | set(spec["spec"]))
    changed = [k for k in keys if stored.get("spec", {}).get(k) != spec["spec"].get(k)]
    if stored.get("world_digests") != spec["world_digests"] and "worlds" not in changed:
        changed.append("the content of a world file")
    return ", ".join(changed) if changed else "unknown fields"


def prepare_sweep_dir(
    out_dir: str | os.PathLike[str],
    spec: SweepSpec,
    tasks: Sequence[SweepTask],
    *,
    resume: bool,
) -> list[dict[str, Any]]:
    """Check or initialise a sweep folder; return the rows already finished there.

    A new folder gets ``sweep.json`` (spec hash, normalised spec, world digests). An existing
    one is refused unless ``resume``; with ``resume`` its spec hash must match.

    Raises:
        InputError: If the folder holds another sweep, or a sweep without ``--resume``, or
            results of tasks this spec does not have.
    """
    out = Path(out_dir)
    meta_path, log_path = out / SWEEP_JSON, out / RESULTS_JSONL
    digests = spec.world_digests()
    meta: dict[str, Any] = {
        "spec_hash": spec.spec_hash(),
        "spec": spec.to_dict(),
        "world_digests": digests,
        "world_refs": {entry.label: entry.ref for entry in spec.worlds},
        "tasks": len(tasks),
        "columns": list(leading_columns(spec)),
    }
    if meta_path.exists():
        try:
            stored = json.loads(meta_path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as exc:
            msg = f"{meta_path}: not a readable sweep description ({exc})"
            raise InputError(msg) from None
        done = len(ResultsLog(log_path).read())
        if not resume:
            msg = (
                f"{out}: already holds a sweep ({done} of {stored.get('tasks', '?')} episodes "
                "done); pass --resume to continue it, or choose another --out"
            )
            raise InputError(msg)
        if stored.get("spec_hash") != meta["spec_hash"]:
            msg = (
                f"{out}: --resume refused: its results are of a different spec (differs in "
                f"{_describe_difference(stored, meta)}; stored hash "
                f"{str(stored.get('spec_hash'))[:12]}, this spec {meta['spec_hash'][:12]}); "
                "choose another --out"
            )
            raise InputError(msg)
    elif log_path.exists() and log_path.stat().st_size > 0:
        msg = f"{out}: holds {RESULTS_JSONL} but no {SWEEP_JSON}; not a sweep folder to resume"
        raise InputError(msg)
    else:
        out.mkdir(parents=True, exist_ok=True)
        write_text_atomic(meta_path, json.dumps(meta, indent=2) + "\n")
    keys = {task.key for task in tasks}
    rows = _unique_rows(ResultsLog(log_path).read())
    for row in rows:
        if row["task_key"] not in keys:
            msg = f"{log_path}: row with task_key {row['task_key']!r} is not a task of this spec"
            raise InputError(msg)
    return rows


def _unique_rows(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows with the first of each task key (a duplicate only comes from a hand-edited log)."""
    seen: set[str] = set()
    unique = []
    for row in rows:
        if row["task_key"] not in seen:
            seen.add(row["task_key"])
            unique.append(row)
    return unique
