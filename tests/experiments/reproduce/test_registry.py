"""The study registry: ids, resolution of a selection, the ``--list`` lines."""

from __future__ import annotations

import pytest

from taunav.errors import ConfigError
from taunav.experiments.reproduce.catalogue import default_registry
from taunav.experiments.reproduce.registry import Registry, Study, listing


def test_registry_ids_and_resolution() -> None:
    registry = default_registry()
    ids = registry.ids()
    for expected in ("claims", "fig6.4", "fig6.5", "fig6.6", "fig7.4", "fig7.5", "fig8.6",
                     "figA.4", "figA.5", "figA.6"):  # fmt: skip
        assert expected in ids
    assert registry.resolve(["all"]) == registry.studies
    assert registry.resolve([]) == registry.studies
    assert [s.study_id for s in registry.resolve(["figA.5", "fig6.4"])] == ["fig6.4", "figA.5"]
    with pytest.raises(ConfigError, match=r"unknown figure id fig9\.9; valid ids: all, claims"):
        registry.resolve(["fig9.9"])


def test_listing_is_one_line_per_study_in_order() -> None:
    registry = Registry(
        (Study("fig1.1", "Thesis fig. 1.1", lambda out_dir, *, fast: []),
         Study("ttt-alpha-beta", "a long id", lambda out_dir, *, fast: []))
    )  # fmt: skip
    assert listing(registry) == ["fig1.1   Thesis fig. 1.1", "ttt-alpha-beta a long id"]
