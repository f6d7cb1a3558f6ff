"""taunav_msgs for ROS 1, generated at run time with genpy (no master needed)."""

from __future__ import annotations

import hashlib
import io
import subprocess
import sys
import threading
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pytest

genpy = pytest.importorskip(
    "genpy",
    reason="ROS 1 (genpy) is not importable in this Python; run scripts/setup_ros1.sh and "
    "use .venv-ros1/bin/pytest",
)

from rospy.numpy_msg import numpy_msg  # noqa: E402  # only after the genpy check

from taunav.ros import msgdefs  # noqa: E402
from taunav.ros.ros1 import msgs  # noqa: E402

if TYPE_CHECKING:
    from collections.abc import Iterator

pytestmark = pytest.mark.ros1

HEADER_MD5 = "2176decaecbce78abc3b96ef049fabed"  # std_msgs/Header, fixed since ROS 1 began


def _md5(lines: list[str]) -> str:
    # genmsg's MD5 text: one line per field, "type name", an embedded message by its own MD5.
    return hashlib.md5("\n".join(lines).encode()).hexdigest()  # ROS's choice


EXPECTED_MD5 = {
    "OpticalFlow": _md5([
        f"{HEADER_MD5} header", "uint32 height", "uint32 width", "float32 dt",
        "float32[] x", "float32[] y", "float32[] vx", "float32[] vy",
    ]),
    "TauValues": _md5([
        f"{HEADER_MD5} header", "uint32 height", "uint32 width", "float32 tau_fl",
        "float32 tau_fr", "float32 tau_l", "float32 tau_r", "float32 tau_c",
        # taunav's additions: the per-feature samples the Controller pools
        "float32 dt", "string[] regions", "uint32[] counts", "float32[] samples",
        "uint32 unmeasured",  # the features without a sample: seen, not blind
        "uint32[] approaching",  # per region, features flowing towards the centre: movers
    ]),
}  # fmt: skip


def _forget_taunav_msgs() -> None:
    for name in [m for m in sys.modules if m == "taunav_msgs" or m.startswith("taunav_msgs.")]:
        del sys.modules[name]


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """An empty message cache, and no taunav_msgs imported (other tests may have loaded one)."""
    root = tmp_path / "cache"
    monkeypatch.setenv(msgs.CACHE_ENV, str(root))
    saved_path = list(sys.path)
    sys.path[:] = [p for p in sys.path if "taunav_msgs-" not in p]
    _forget_taunav_msgs()
    yield root
    sys.path[:] = saved_path
    _forget_taunav_msgs()


def test_md5_sums_are_the_ones_catkin_computes(cache: Path) -> None:
    assert msgs.expected_md5sums() == EXPECTED_MD5
    loaded = msgs.load_messages()
    assert loaded.optical_flow._md5sum == EXPECTED_MD5["OpticalFlow"]
    assert loaded.tau_values._md5sum == EXPECTED_MD5["TauValues"]
    assert loaded.optical_flow._type == "taunav_msgs/OpticalFlow"
    assert loaded.tau_values._type == "taunav_msgs/TauValues"
    assert loaded.python_path is not None
    assert loaded.python_path.parent == cache


def test_messages_round_trip_through_their_wire_bytes(cache: Path) -> None:
    loaded = msgs.load_messages()
    flow_class = numpy_msg(loaded.optical_flow)
    flow = flow_class()
    flow.header.stamp = genpy.Time(12, 500)
    flow.header.frame_id = "front_camera"
    flow.height, flow.width, flow.dt = 480, 752, 1 / 60
    rng = np.random.default_rng(0)
    flow.x, flow.y, flow.vx, flow.vy = (rng.normal(size=7).astype(np.float32) for _ in range(4))
    buffer = io.BytesIO()
    flow.serialize_numpy(buffer, np)  # genpy 0.6 wrote ndarray.tostring(): gone in numpy 2
    # Header (4 seq + 8 stamp + 4 + 12 frame_id) + 3 x 4 + 4 arrays x (4 length + 7 x 4).
    assert len(buffer.getvalue()) == 4 + 8 + 4 + 12 + 12 + 4 * (4 + 28)
    back = flow_class().deserialize_numpy(buffer.getvalue(), np)
    assert (back.header.stamp.secs, back.header.stamp.nsecs) == (12, 500)
    assert (back.height, back.width) == (480, 752)
    for name in ("x", "y", "vx", "vy"):
        np.testing.assert_array_equal(getattr(back, name), getattr(flow, name))

    taus = loaded.tau_values(tau_fl=1.5, tau_fr=-1.0, tau_l=2.0, tau_r=2.5, tau_c=-1.0,
                             unmeasured=42, approaching=[0, 5, 1])  # fmt: skip
    buffer = io.BytesIO()
    taus.serialize(buffer)
    back_taus = loaded.tau_values().deserialize(buffer.getvalue())
    assert (back_taus.tau_fl, back_taus.tau_fr, back_taus.tau_c) == (1.5, -1.0, -1.0)
    assert back_taus.unmeasured == 42
    assert list(back_taus.approaching) == [0, 5, 1]


def test_the_cache_is_reused_and_keyed_by_the_definitions(
    cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    first = msgs.generate_messages()
    module = first / "taunav_msgs" / "msg" / "_OpticalFlow.py"
    stamp = module.stat().st_mtime_ns
    assert msgs.generate_messages() == first
    assert module.stat().st_mtime_ns == stamp  # not written again

    original = msgdefs.msg_text

    def edited(name: str) -> str:
        return original(name) + ("float32 extra\n" if name == "TauValues" else "")

    monkeypatch.setattr(msgs, "msg_text", edited)
    second = msgs.generate_messages()
    assert second != first
    assert "extra" in (second / "taunav_msgs" / "msg" / "_TauValues.py").read_text()
    assert sorted(p.name for p in cache.iterdir()) == sorted([first.name, second.name])


def test_nodes_starting_together_share_one_generated_package(cache: Path) -> None:
    results: list[Path] = []
    errors: list[BaseException] = []

    def generate() -> None:
        try:
            results.append(msgs.generate_messages())
        except BaseException as exc:  # noqa: BLE001  # reported below
            errors.append(exc)

    threads = [threading.Thread(target=generate) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors
    assert len(set(results)) == 1
    assert [p.name for p in cache.iterdir()] == [results[0].name]  # no staging left behind


def test_an_installed_taunav_msgs_with_other_definitions_is_refused(
    cache: Path, tmp_path: Path
) -> None:
    fake = tmp_path / "ws" / "taunav_msgs"
    (fake / "msg").mkdir(parents=True)
    (fake / "__init__.py").write_text("")
    (fake / "msg" / "__init__.py").write_text(
        "class OpticalFlow:\n    _md5sum = 'old'\n\nclass TauValues:\n    _md5sum = 'old'\n"
    )
    sys.path.insert(0, str(tmp_path / "ws"))
    with pytest.raises(msgs.InputError, match="does not match taunav's definitions"):
        msgs.load_messages()


def test_module_prints_the_python_path(cache: Path) -> None:
    done = subprocess.run(
        [sys.executable, "-m", "taunav.ros.ros1.msgs"],
        capture_output=True, text=True, check=False, timeout=60,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    path = Path(done.stdout.strip())
    assert path.parent == cache
    assert (path / "taunav_msgs" / "msg" / "_TauValues.py").is_file()
