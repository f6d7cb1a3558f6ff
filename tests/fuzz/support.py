"""Shared settings and strategies of the fuzz tests.

Every fuzz test runs twice: in CI (``make test``) with a small, derandomized example budget, so
a run is deterministic and the whole fuzz set stays under about a minute on two cores; and
marked ``slow`` with a budget twenty times larger (``pytest -m slow tests/fuzz``). The property
is always the same: the code under test returns a valid result or raises one of taunav's typed
errors (:class:`~taunav.errors.TaunavError`), never a bare ValueError, KeyError, IndexError,
numpy or OpenCV error, and never NaN in what it returns. Every case a fuzzer found stays as a
plain regression test next to its fuzzer.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

if TYPE_CHECKING:
    from collections.abc import Callable

#: CI: fixed examples (derandomize) and no example database, so every run tries the same cases.
CI = settings(
    max_examples=60,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
#: The deeper profile of the ``slow`` twins.
DEEP = settings(CI, max_examples=1200, derandomize=False)


def fuzz(
    *strategies: st.SearchStrategy[Any], examples: int | None = None
) -> Callable[[Callable[..., None]], tuple[Callable[..., None], Callable[..., None]]]:
    """Make a CI test and its ``slow`` deep twin of one property: ``test_x, test_x_deep = ...``.

    Args:
        strategies: One strategy per argument of the property.
        examples: CI example budget instead of the default (for costly properties).
    """

    def make(prop: Callable[..., None]) -> tuple[Callable[..., None], Callable[..., None]]:
        ci = CI if examples is None else settings(CI, max_examples=examples)
        deep = DEEP if examples is None else settings(DEEP, max_examples=examples * 20)
        quick = ci(given(*strategies)(prop))
        thorough = pytest.mark.slow(deep(given(*strategies)(prop)))
        return quick, thorough

    return make


#: Scalars as YAML gives them (and a few it cannot): the values a field may receive.
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["nan", ".inf", "-.inf", "1e999", "0x10", "yes", "off", "~", "[", "{"]),
)

#: Nested YAML-like data.
yaml_values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=12,
)


def no_nan(value: Any, *, where: str = "result") -> None:
    """Assert that no float in a (nested) result is NaN."""
    if isinstance(value, float):
        assert not math.isnan(value), f"{where}: NaN"
    elif isinstance(value, np.ndarray):
        if value.dtype.kind in "fc":
            assert not np.isnan(value).any(), f"{where}: NaN in an array"
    elif isinstance(value, dict):
        for key, item in value.items():
            no_nan(item, where=f"{where}.{key}")
    elif isinstance(value, list | tuple):
        for index, item in enumerate(value):
            no_nan(item, where=f"{where}[{index}]")
