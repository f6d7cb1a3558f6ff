"""Episode samples and the three writers the bag tests share."""

from __future__ import annotations

import numpy as np

from taunav import Command
from taunav.io.bags import BagSample, write_ros1_bag, write_ros2_bag
from taunav.sim.world import Pose2D

H, W = 24, 32


def samples(count: int = 5) -> list[BagSample]:
    rng = np.random.default_rng(7)
    # Stamps k * 0.05 s are whole nanoseconds, so they survive the bag's integer nanoseconds.
    return [
        BagSample(
            stamp_s=0.05 * k,
            image=rng.integers(0, 256, (H, W), dtype=np.uint8),
            pose=Pose2D(0.1 * k, -0.2 * k, 0.3 * k - 1.0),
            command=Command(0.5, 0.1 * k) if k < count - 1 else None,
        )
        for k in range(count)
    ]


WRITERS = {
    "ros2-dir": (write_ros2_bag, "episode"),
    "ros2-mcap": (write_ros2_bag, "episode.mcap"),
    "ros1": (write_ros1_bag, "episode.bag"),
}
