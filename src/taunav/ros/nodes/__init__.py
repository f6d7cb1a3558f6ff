"""Middleware-neutral cores of the ROS nodes (thesis 4.2), and a combined node.

The three nodes of the thesis (Optical Flow, Tau Computation, Controller), a combined node
(image in, command out, in one process), and the maps node (OpticalFlow in, a keypoint map and
a flow histogram out as images: the thesis's extra nodes of section 4.2).

Each core is a plain class: a message in (the dataclasses of :mod:`taunav.ros.convert`), the
messages out, on the clock of the message stamps plus an explicit ``now_s`` for timers. It holds
no logic beyond calling taunav. The ROS 1 and ROS 2 adapters only move fields between their
middleware and these cores.

Bad input never raises: an ``on_*`` method logs one line through ``log`` (the adapter passes its
logger's warn) and returns None (or, for the controller, the command in force, or a stop). A
burst of the same problem (a camera with a wrong encoding at 30 Hz, a replayed stretch of old
stamps) is logged once, with a count when it ends, and each kind of problem logs at most one
new line every 5 s (a camera alternating good and bad frames makes a burst of each bad one).
Stamps must increase: a repeated or earlier stamp is ignored; a jump back by
``safety.clock_reset_s`` or more is a clock restart (a bag looping, a simulator reset) and the
core starts over. An image more than ``safety.lost_timeout_s`` after the previous one (a camera
driver that died and came back) starts new tracks: no flow is measured across the silence.

Threads: a core is not thread-safe. Call it from one thread at a time: rclpy's default
single-threaded executor does; rospy runs every subscriber and timer in a thread of its own, so
its adapter holds a lock around each call.

Safety: the controller and the combined node command zero speed while they have no valid
perception. Perception is valid while its stream flows: the controller receives TauValues with
usable stamps, the combined node makes flow fields from its frames. Before the first one the
command is zero; when ``on_tick`` is called from a timer, it is zero again once none has arrived
for ``safety.lost_timeout_s`` (measured on the tick clock, so an offset between the camera's and
the node's clocks does not matter), and when perception returns the cycle restarts with a fresh
sense phase. What the stream says is the controller's business: regions without a tau make the
scene ``lost``, and :class:`~taunav.control.spa.SpaController` stops the robot once perception
has been lost for ``safety.lost_timeout_s``. (A stricter rule, "no region tau = no perception",
would never start: a robot at rest sees no flow.)

The modules: :mod:`~taunav.ros.nodes.flow`, :mod:`~taunav.ros.nodes.tau`,
:mod:`~taunav.ros.nodes.controller`, :mod:`~taunav.ros.nodes.combined` and
:mod:`~taunav.ros.nodes.maps` hold one core each;
:mod:`~taunav.ros.nodes.common` what they share (problem logging, the stamp guard, the
intrinsics, the perception watchdog and its timer); :mod:`~taunav.ros.nodes.topics` the default
topics.
"""

from __future__ import annotations

from taunav.ros.nodes.combined import CombinedCore, CombinedOutput
from taunav.ros.nodes.controller import ControllerCore
from taunav.ros.nodes.flow import OpticalFlowCore
from taunav.ros.nodes.maps import MapsCore, MapsImages, MapsOptions
from taunav.ros.nodes.tau import TauCore
from taunav.ros.nodes.topics import TOPICS

__all__ = [
    "TOPICS",
    "CombinedCore",
    "CombinedOutput",
    "ControllerCore",
    "MapsCore",
    "MapsImages",
    "MapsOptions",
    "OpticalFlowCore",
    "TauCore",
]
