"""Connecting to Ray (taunav.experiments.sweep.cluster): an unreachable address fails fast."""

from __future__ import annotations

import pytest

from taunav.errors import ConfigError
from taunav.experiments.sweep import connect_ray


def test_an_unreachable_ray_address_fails_fast() -> None:
    import socket  # noqa: PLC0415

    ray = pytest.importorskip("ray", reason="Ray is an optional extra: pip install 'taunav[ray]'")
    # connect_ray leaves an initialised Ray alone, so no earlier test may leave one running
    # (run_sweep shuts down what it started): the probe below must really run.
    assert not ray.is_initialized(), "an earlier test left Ray initialised"
    with socket.socket() as probe:  # a port nobody listens on: bind, read it, close
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    with pytest.raises(ConfigError, match=rf"cannot reach a Ray cluster at 127\.0\.0\.1:{port}"):
        connect_ray(f"127.0.0.1:{port}", timeout_s=5.0)
    with pytest.raises(ConfigError, match="expected HOST:PORT"):
        connect_ray("127.0.0.1:http", timeout_s=5.0)
