"""SDF materials (taunav.sim.sdf.materials): the Bernoulli material names."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pytest

from .support import box_link, quiet_import, sdf, write

if TYPE_CHECKING:
    from pathlib import Path


@pytest.mark.parametrize(
    ("material", "p"),
    [
        ("BernoulliMix/Five", 0.05),
        ("BernoulliMix/Three", 0.03),
        ("BernoulliMix/Ten", 0.10),
        ("Bernoulli_0.2", 0.2),
        ("Bernoulli/7", 0.07),
    ],
)
def test_bernoulli_material_names(tmp_path: Path, material: str, p: float) -> None:
    body = f"<model name='m'>{box_link('L', '0 0 0 0 0 0', '2 0.1 2.5', material)}</model>"
    data = quiet_import(write(tmp_path, sdf(body)))
    assert data["walls"][0]["texture"]["kind"] == "bernoulli"
    assert data["walls"][0]["texture"]["p"] == pytest.approx(p)
