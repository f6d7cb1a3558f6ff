"""Reading and writing the outside world's formats: video, image folders, ROS bags.

The names below load their submodule on first use (PEP 562), so importing one submodule
(:mod:`taunav.io.atomic`, :mod:`taunav.io.images`) does not import PyAV, rosbags or the
simulator with it: :mod:`taunav.ros` decodes images with :mod:`taunav.io.images`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from taunav.io.bags import (
        BagFormat,
        BagSample,
        BagTopics,
        BagWriter,
        bag_image_topics,
        iter_bag_images,
        write_ros1_bag,
        write_ros2_bag,
    )
    from taunav.io.video import VideoWriter, iter_frames

__all__ = [
    "BagFormat",
    "BagSample",
    "BagTopics",
    "BagWriter",
    "VideoWriter",
    "bag_image_topics",
    "iter_bag_images",
    "iter_frames",
    "write_ros1_bag",
    "write_ros2_bag",
]

_SUBMODULE = {
    name: "video" if name in {"VideoWriter", "iter_frames"} else "bags" for name in __all__
}


def __getattr__(name: str) -> Any:
    if name not in _SUBMODULE:
        msg = f"module 'taunav.io' has no attribute {name!r}"
        raise AttributeError(msg)
    return getattr(importlib.import_module(f"taunav.io.{_SUBMODULE[name]}"), name)
