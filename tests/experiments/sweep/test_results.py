"""Sweep results: the durable log, the CSV/Parquet tables and the summary statistics."""

from __future__ import annotations

import json
import math
from typing import TYPE_CHECKING

import pyarrow.parquet as pq
import pytest
from hypothesis import given
from hypothesis import strategies as st

from taunav.errors import InputError
from taunav.experiments.sweep.results import (
    RESULTS_CSV,
    RESULTS_JSONL,
    ResultsLog,
    flatten_row,
    format_summary,
    mean_interval,
    read_results,
    summarise_groups,
    table_columns,
    wilson_interval,
    write_tables,
)

if TYPE_CHECKING:
    from pathlib import Path


def _row(key: str, *, seed: int, p: float, success: bool, rms: float | None, modes: dict) -> dict:
    return {
        "task_key": key, "world": "corridor", "seed": seed, "world.p": p, "success": success,
        "collided": not success, "time_s": 10.0 + seed, "centreline_rms_m": rms,
        "mode_fractions": modes, "frames": 300, "task_wall_s": 1.5,
    }  # fmt: skip


ROWS = [
    _row("a", seed=0, p=0.01, success=True, rms=0.1, modes={"corridor": 1.0}),
    _row("b", seed=1, p=0.01, success=False, rms=None, modes={"corridor": 0.5, "lost": 0.5}),
    _row("c", seed=0, p=0.05, success=True, rms=0.3, modes={"turn": 0.25, "corridor": 0.75}),
]


def test_log_appends_and_reads_back_in_order(tmp_path: Path) -> None:
    with ResultsLog(tmp_path / RESULTS_JSONL) as log:
        for row in ROWS:
            log.append(row)
    assert ResultsLog(tmp_path / RESULTS_JSONL).read() == ROWS


def test_a_torn_last_line_is_cut_off_and_not_read(tmp_path: Path) -> None:
    path = tmp_path / RESULTS_JSONL
    with ResultsLog(path) as log:
        log.append(ROWS[0])
    with path.open("a", encoding="utf-8") as file:
        file.write(json.dumps(ROWS[1])[:25])  # a crash in the middle of a write
    assert [r["task_key"] for r in ResultsLog(path).read()] == ["a"]
    with ResultsLog(path) as log:  # reopening repairs, so the next row starts on its own line
        log.append(ROWS[2])
    assert [r["task_key"] for r in ResultsLog(path).read()] == ["a", "c"]
    assert path.read_text().count("\n") == 2


def test_a_corrupt_complete_line_is_an_input_error(tmp_path: Path) -> None:
    path = tmp_path / RESULTS_JSONL
    path.write_text('{"task_key": "a"}\nnot json\n')
    with pytest.raises(InputError, match=r"results\.jsonl: line 2: not a JSON row"):
        ResultsLog(path).read()


def test_mode_fractions_become_sorted_columns_with_zeros() -> None:
    assert flatten_row(ROWS[1])["mode_fractions.lost"] == 0.5
    columns = table_columns(ROWS, leading=("task_key", "world", "seed", "world.p"))
    assert columns[:4] == ["task_key", "world", "seed", "world.p"]
    modes = [c for c in columns if c.startswith("mode_fractions.")]
    assert modes == ["mode_fractions.corridor", "mode_fractions.lost", "mode_fractions.turn"]
    # the mode columns sit where mode_fractions was, between centreline_rms_m and frames
    assert columns.index("mode_fractions.corridor") == columns.index("centreline_rms_m") + 1


def test_tables_round_trip_through_csv_parquet_and_jsonl(tmp_path: Path) -> None:
    csv_path, parquet_path = write_tables(tmp_path, ROWS, leading=("task_key", "world", "seed"))
    with ResultsLog(tmp_path / RESULTS_JSONL) as log:
        for row in ROWS:
            log.append(row)
    from_csv = read_results(csv_path)
    from_parquet = read_results(parquet_path)
    from_jsonl = read_results(tmp_path / RESULTS_JSONL)
    assert from_csv == from_parquet == from_jsonl
    assert from_csv[1]["centreline_rms_m"] is None
    assert from_csv[1]["mode_fractions.turn"] == 0.0  # never in that mode
    assert from_csv[0]["success"] is True
    assert from_csv[2]["world.p"] == 0.05
    table = pq.read_table(parquet_path)
    assert table.schema.field("seed").type == "int64"
    assert table.schema.field("success").type == "bool"
    assert table.schema.field("centreline_rms_m").type == "double"
    # a folder reads its log first
    assert read_results(tmp_path) == from_jsonl
    assert "\n" in (tmp_path / RESULTS_CSV).read_text()
    assert not list(tmp_path.glob(".results*"))  # no temporary files left behind


def test_reading_nothing_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match=r"no results\.jsonl"):
        read_results(tmp_path)
    with pytest.raises(InputError, match="no such results file"):
        read_results(tmp_path / "results.csv")
    bad = tmp_path / "results.txt"
    bad.write_text("x")
    with pytest.raises(InputError, match=r"expected a \.jsonl, \.parquet or \.csv"):
        read_results(bad)


def test_wilson_interval_pins() -> None:
    # 0 of 5 and 5 of 5 end exactly at 0 and 1; the other ends are z^2 / (n + z^2) with
    # z = 1.95996: 3.8415 / 8.8415 = 0.4345.
    assert wilson_interval(0, 5) == (0.0, pytest.approx(0.43448, abs=1e-4))
    assert wilson_interval(5, 5) == (pytest.approx(0.56552, abs=1e-4), 1.0)
    # 5 of 10: centred on 1/2, half-width z sqrt(1/40 + z^2/400) / (1 + z^2/10)
    # = 1.95996 * 0.186022 / 1.384146 = 0.263411.
    low, high = wilson_interval(5, 10)
    assert (low + high) / 2 == pytest.approx(0.5)
    assert high - low == pytest.approx(2 * 0.263411, abs=1e-4)
    with pytest.raises(InputError):
        wilson_interval(3, 2)


@given(st.integers(1, 200), st.data())
def test_wilson_interval_contains_the_rate(runs: int, data) -> None:
    successes = data.draw(st.integers(0, runs))
    low, high = wilson_interval(successes, runs)
    assert 0.0 <= low <= successes / runs <= high <= 1.0


def test_mean_interval_pins() -> None:
    # values 1, 2, 3: mean 2, sd 1, sem 1/sqrt(3); t(0.975, 2) = 4.3027 -> half-width 2.4841
    mean, _, high = mean_interval([1.0, 2.0, None, 3.0, math.nan])
    assert mean == 2.0
    assert high - mean == pytest.approx(2.4841, abs=1e-4)
    assert mean_interval([0.5]) == (0.5, 0.5, 0.5)
    assert mean_interval([None]) is None


def test_summary_groups_over_seeds() -> None:
    groups = summarise_groups(ROWS, by=("world", "world.p"))
    assert [g.values for g in groups] == [("corridor", 0.01), ("corridor", 0.05)]
    first = groups[0]
    assert (first.runs, first.successes, first.collisions) == (2, 1, 1)
    assert first.centreline_rms_m == (0.1, 0.1, 0.1)  # one finite value
    assert first.time_s == 10.5
    text = format_summary(groups, by=("world", "world.p"))
    assert text.splitlines()[0].split()[:3] == ["world", "world.p", "runs"]
    assert "50% [" in text
    assert len(text.splitlines()) == 4
