"""The message definitions: the exact fields of DESIGN.md section 6, parseable by rosbags."""

from __future__ import annotations

import re

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from taunav import InputError
from taunav.ros.msgdefs import MSG_NAMES, MSG_PACKAGE, msg_text, msg_type, rosbags_types

# DESIGN.md section 6 (contract), in order; TauValues then has taunav's additions (the samples
# the Controller pools: the one pooling rule, taunav.pipeline.stages).
FIELDS = {
    "OpticalFlow": [
        ("std_msgs/Header", "header"), ("uint32", "height"), ("uint32", "width"),
        ("float32", "dt"), ("float32[]", "x"), ("float32[]", "y"), ("float32[]", "vx"),
        ("float32[]", "vy"),
    ],
    "TauValues": [
        ("std_msgs/Header", "header"), ("uint32", "height"), ("uint32", "width"),
        ("float32", "tau_fl"), ("float32", "tau_fr"), ("float32", "tau_l"), ("float32", "tau_r"),
        ("float32", "tau_c"),
        ("float32", "dt"), ("string[]", "regions"), ("uint32[]", "counts"),
        ("float32[]", "samples"), ("uint32", "unmeasured"), ("uint32[]", "approaching"),
    ],
}  # fmt: skip


def fields(text: str) -> list[tuple[str, str]]:
    lines = (line.split("#", 1)[0].strip() for line in text.splitlines())
    return [tuple(line.split()) for line in lines if line]  # type: ignore[misc]


@pytest.mark.parametrize("name", MSG_NAMES)
def test_fields_are_the_contract(name: str) -> None:
    assert fields(msg_text(name)) == FIELDS[name]
    assert msg_text(f"{name}.msg") == msg_text(name)


def test_type_names() -> None:
    assert MSG_PACKAGE == "taunav_msgs"
    assert msg_type("OpticalFlow") == "taunav_msgs/msg/OpticalFlow"
    assert msg_type("TauValues", ros1=True) == "taunav_msgs/TauValues"


def test_unknown_names() -> None:
    with pytest.raises(InputError, match="OpticalFlow, TauValues"):
        msg_text("Flow")
    with pytest.raises(InputError, match="OpticalFlow, TauValues"):
        msg_type("Twist")


def test_rosbags_round_trip_of_both_messages() -> None:
    store = get_typestore(Stores.ROS2_KILTED)
    store.register(rosbags_types())
    time = store.types["builtin_interfaces/msg/Time"](sec=3, nanosec=5)
    header = store.types["std_msgs/msg/Header"](stamp=time, frame_id="cam")
    taus = store.types["taunav_msgs/msg/TauValues"](
        header=header, height=480, width=752, tau_fl=1.0, tau_fr=-1.0, tau_l=2.0, tau_r=3.0,
        tau_c=4.0, dt=0.0625, regions=["left", "right"],
        counts=np.array([2, 1], dtype=np.uint32), samples=np.array([1.5, 2.5, 0.5], np.float32),
        unmeasured=7, approaching=np.array([3, 0], dtype=np.uint32),
    )  # fmt: skip
    back = store.deserialize_cdr(
        store.serialize_cdr(taus, "taunav_msgs/msg/TauValues"), "taunav_msgs/msg/TauValues"
    )
    assert (back.tau_fl, back.tau_fr, back.header.frame_id) == (1.0, -1.0, "cam")
    assert (back.dt, back.regions, back.counts.tolist()) == (0.0625, ["left", "right"], [2, 1])
    assert back.samples.tolist() == [1.5, 2.5, 0.5]
    assert back.unmeasured == 7
    assert back.approaching.tolist() == [3, 0]


def test_comments_do_not_declare_fields() -> None:
    # rosidl, genpy and rosbags all read '#' as a comment: every non-comment line is a field.
    for name in MSG_NAMES:
        for line in msg_text(name).splitlines():
            assert not line.strip() or line.startswith("#") or re.fullmatch(r"\S+ \w+", line)
