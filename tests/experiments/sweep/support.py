"""The spec of the issue, shared by the spec and parsing tests."""

from __future__ import annotations

#: The form of the issue that evaluation uses.
ISSUE_SPEC = {
    "worlds": ["corridor", "l-turn"],
    "seeds": 3,
    "grid": {"spa.alpha_s": [0.3, 0.4], "robot.speed_mps": [0.4, 0.6]},
}
