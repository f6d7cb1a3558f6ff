"""The one "did you mean" of taunav."""

from __future__ import annotations

import pytest

from taunav.errors import SUGGEST_CUTOFF, did_you_mean


def test_suggests_the_closest_option() -> None:
    assert did_you_mean("alpah_s", ["alpha_s", "beta_s"]) == "; did you mean 'alpha_s'?"
    assert did_you_mean("corridr", ("corridor", "bend", "lab")) == "; did you mean 'corridor'?"


def test_nothing_close_is_no_hint() -> None:
    assert did_you_mean("zzz", ["alpha_s", "beta_s"]) == ""
    assert did_you_mean("alpha_s", []) == ""


@pytest.mark.parametrize(
    ("name", "options", "hint"),
    [
        ("y2", ["x0", "y0", "x1", "y1"], "; did you mean 'y1'?"),  # ratio 0.5: the cutoff
        (3, ["1", "2", "3x"], "; did you mean '3x'?"),  # non-string keys compare as str
        ("wals", {"walls": 1, "start": 2}, "; did you mean 'walls'?"),  # a mapping's keys
    ],
)
def test_cutoff_and_inputs(name: object, options: list[str], hint: str) -> None:
    assert SUGGEST_CUTOFF == 0.5
    assert did_you_mean(name, options) == hint
