"""What every ROS 1 node process of taunav shares: the nodes' names, rospy, throttled warnings.

- :class:`Node` and :data:`NODE_NAMES`: the six nodes and their rospy names (their private
  parameters live under ``/<name>/``); :data:`CORE_NAMES`: the core of each robot-side node,
  the key of :data:`taunav.ros.params.NODE_PARAMETERS`.
- :class:`Api` / :func:`load_api`: rospy and the message classes, imported when a node starts
  (so ``import taunav`` never needs rospy), with a clear error when ROS 1 is absent.
- :class:`Warner`: one warning per kind of problem every few seconds.
- :func:`topic`: the default topics of :data:`taunav.ros.core.TOPICS`, relative to the node's
  namespace.
"""

from __future__ import annotations

import enum
import importlib
import re
import threading
import time
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Final

from taunav.errors import InputError
from taunav.ros.core import TOPICS
from taunav.ros.ros1.msgs import load_messages

__all__ = ["CORE_NAMES", "NODE_NAMES", "Api", "Node", "Warner", "load_api", "topic"]


class Node(enum.Enum):
    """The ROS 1 nodes of taunav."""

    FLOW = "flow"
    TAU = "tau"
    CONTROLLER = "controller"
    COMBINED = "combined"
    SIM = "sim"
    MAPS = "maps"


#: rospy node name of each node; its private parameters live under ``/<name>/``.
NODE_NAMES: Final = MappingProxyType(
    {
        Node.FLOW: "taunav_flow",
        Node.TAU: "taunav_tau",
        Node.CONTROLLER: "taunav_controller",
        Node.COMBINED: "taunav_combined",
        Node.SIM: "taunav_sim",
        Node.MAPS: "taunav_maps",
    }
)

#: Robot-side node -> its core's name (the key of NODE_PARAMETERS and NODE_OPTIONS).
CORE_NAMES: Final = MappingProxyType(
    {
        Node.FLOW: "optical_flow",
        Node.TAU: "tau_computation",
        Node.CONTROLLER: "controller",
        Node.COMBINED: "combined",
    }
)

_WARN_PERIOD_S: Final = 5.0


def topic(key: str) -> str:
    """A default topic of :data:`taunav.ros.core.TOPICS`, relative to the node's namespace.

    ``/front/image_raw`` becomes ``front/image_raw``: the same topic in the root namespace, and
    the robot's own under ``__ns:=/robot1`` or a launch file's ``<group ns>``.
    """
    return TOPICS[key].lstrip("/")


@dataclass(frozen=True)
class Api:
    """rospy and the message classes a node uses (all untyped, from the system Python)."""

    rospy: Any
    image: Any
    compressed_image: Any
    camera_info: Any
    twist: Any
    twist_stamped: Any
    optical_flow: Any
    tau_values: Any


def load_api() -> Api:
    """Import rospy and every message class; InputError with a clear reason if absent."""
    try:
        rospy = importlib.import_module("rospy")
        numpy_msg = importlib.import_module("rospy.numpy_msg").numpy_msg
        sensor = importlib.import_module("sensor_msgs.msg")
        geometry = importlib.import_module("geometry_msgs.msg")
    except ImportError as exc:
        msg = (
            f"ROS 1 is not available in this Python ({exc}); run scripts/setup_ros1.sh and use "
            ".venv-ros1 (or source a ROS 1 installation)"
        )
        raise InputError(msg) from exc
    messages = load_messages()
    flow_class = messages.optical_flow
    if messages.python_path is not None:
        # Ours are generated with numpy 2's tobytes(); a catkin build's genpy may still call
        # tostring(), so its classes keep the (slower) plain serialisation.
        flow_class = numpy_msg(flow_class)
    return Api(
        rospy=rospy,
        image=sensor.Image,
        compressed_image=sensor.CompressedImage,
        camera_info=sensor.CameraInfo,
        twist=geometry.Twist,
        twist_stamped=geometry.TwistStamped,
        optical_flow=flow_class,
        tau_values=messages.tau_values,
    )


_NUMBERS = re.compile(r"-?\d+(\.\d+)?(e-?\d+)?")


class Warner:
    """Log warnings at most once per kind every few seconds (kind: the text without numbers).

    rospy.logwarn_throttle keys on the calling line, which is one line for every warning a core
    reports; keying on the text keeps unrelated problems visible.
    """

    def __init__(self, rospy: Any, *, period_s: float = _WARN_PERIOD_S) -> None:
        self._rospy = rospy
        self._period_s = period_s
        self._last: dict[str, float] = {}
        self._suppressed: dict[str, int] = {}
        self._lock = threading.Lock()

    def __call__(self, line: str) -> None:
        """Log ``line`` unless its kind was logged within the period (then count it)."""
        kind = _NUMBERS.sub("#", line)
        now = time.monotonic()  # wall clock: simulated time may stand still
        with self._lock:
            last = self._last.get(kind)
            if last is not None and now - last < self._period_s:
                self._suppressed[kind] = self._suppressed.get(kind, 0) + 1
                return
            self._last[kind] = now
            count = self._suppressed.pop(kind, 0)
        more = f" ({count} more like it in the last {self._period_s:g} s)" if count else ""
        self._rospy.logwarn(line + more)
