"""The default topics of the node cores (taunav.ros.nodes.topics)."""

from __future__ import annotations

import pytest

from taunav.ros.core import TOPICS


def test_topics_are_the_contract() -> None:
    assert TOPICS["image"] == "/front/image_raw"
    assert TOPICS["flow"] == "/optical_flow"
    assert TOPICS["taus"] == "/tau_values"
    assert TOPICS["cmd_vel"] == "/jackal_velocity_controller/cmd_vel"
    with pytest.raises(TypeError):
        TOPICS["image"] = "/x"  # type: ignore[index]
