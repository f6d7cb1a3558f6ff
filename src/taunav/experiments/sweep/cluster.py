"""Connecting to Ray for ``--ray [ADDRESS]``: an existing cluster, or a local instance for the run.

An address is probed first (a TCP connection, then ``ray.init`` in a child process with a
timeout), so an unreachable cluster fails fast with a clear message instead of hanging.
"""

from __future__ import annotations

import logging
import os
import socket
import subprocess
import sys
import time
from typing import Final

from taunav.errors import ConfigError

__all__ = ["DEFAULT_RAY_TIMEOUT_S", "RAY_INSTALL_HINT", "connect_ray"]


#: What ``--ray`` without Ray installed tells the user.
RAY_INSTALL_HINT: Final = "pip install 'taunav[ray]'"
#: Seconds to wait for a Ray cluster at an address to answer before giving up.
DEFAULT_RAY_TIMEOUT_S: Final = 20.0
_RAY_DEFAULT_PORT: Final = 6379
_TCP_TIMEOUT_S: Final = 5.0
_RAY_PROBE: Final = (
    "import logging, sys, ray\n"
    "ray.init(address=sys.argv[1], log_to_driver=False, logging_level=logging.ERROR)\n"
    "print(ray.cluster_resources().get('CPU', 0))\n"
)


def _ray_host_port(address: str) -> tuple[str, int]:
    rest = address.split("://", 1)[-1].rstrip("/")
    host, sep, port = rest.rpartition(":")
    if not sep:
        return rest, _RAY_DEFAULT_PORT
    if not port.isdigit() or not host:
        msg = f"--ray {address}: expected HOST:PORT (e.g. 10.0.0.5:6379) or ray://HOST:PORT"
        raise ConfigError(msg)
    return host.strip("[]"), int(port)


def _probe_ray(address: str, timeout_s: float) -> None:
    """Fail fast and clearly if no Ray cluster answers at ``address`` (ray.init would hang)."""
    deadline = time.monotonic() + timeout_s
    if address != "auto":
        host, port = _ray_host_port(address)
        try:
            with socket.create_connection((host, port), timeout=min(_TCP_TIMEOUT_S, timeout_s)):
                pass
        except OSError as exc:
            reason = exc.strerror or type(exc).__name__
            msg = (
                f"--ray {address}: cannot reach a Ray cluster at {host}:{port} ({reason}); start "
                "one with 'ray start --head', or give --ray without an address for a local one"
            )
            raise ConfigError(msg) from None
    remaining = max(1.0, deadline - time.monotonic())
    try:
        probe = subprocess.run(  # noqa: S603  (our own interpreter and fixed code)
            [sys.executable, "-c", _RAY_PROBE, address],
            capture_output=True,
            text=True,
            timeout=remaining,
            check=False,
        )
    except subprocess.TimeoutExpired:
        msg = f"--ray {address}: no Ray cluster answered within {timeout_s:g} s"
        raise ConfigError(msg) from None
    if probe.returncode != 0:
        lines = [line for line in probe.stderr.splitlines() if line.strip()]
        reason = lines[-1].strip() if lines else f"exit status {probe.returncode}"
        msg = f"--ray {address}: cannot connect to Ray: {reason}"
        raise ConfigError(msg)


def connect_ray(
    address: str | None,
    *,
    num_cpus: int | None = None,
    timeout_s: float = DEFAULT_RAY_TIMEOUT_S,
) -> bool:
    """Make sure this process is connected to Ray.

    Args:
        address: A cluster address (``HOST:PORT``, ``ray://HOST:PORT`` or ``auto``); None starts
            a local instance for the run. Ignored when Ray is already initialised here.
        num_cpus: CPUs of a local instance (None: all of this machine's).
        timeout_s: How long a cluster at ``address`` may take to answer.

    Returns:
        Whether this call connected (the caller then shuts Ray down when done).

    Raises:
        ConfigError: If Ray is not installed (naming the install line), or the address is
            malformed or unreachable within ``timeout_s``.
    """
    try:
        import ray  # noqa: PLC0415  (optional extra)
    except ImportError:
        msg = f"--ray needs Ray, which is not installed: {RAY_INSTALL_HINT}"
        raise ConfigError(msg) from None
    if ray.is_initialized():
        return False
    # No usage-stats prompt or upload from a batch job.
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    if address is None:
        ray.init(
            num_cpus=num_cpus,
            include_dashboard=False,
            log_to_driver=False,
            logging_level=logging.WARNING,
        )
        return True
    _probe_ray(address, timeout_s)
    ray.init(address=address, log_to_driver=False, logging_level=logging.WARNING)
    return True
