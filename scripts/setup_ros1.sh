#!/usr/bin/env bash
# Install ROS 1 (rospy, rosmaster, genpy and the standard messages) from Debian's packages and
# make .venv-ros1: a virtual environment over the system Python, where rospy lives, with taunav
# and its dev tools installed in editable mode. The ROS 1 adapter's live tests run there.
#
# Idempotent: each step checks whether it is already done and says so; a second run takes
# about a second. Needs root (or sudo) for apt-get the first time.
#
# Usage: scripts/setup_ros1.sh            (from anywhere; acts on this checkout)
#        VENV_ROS1=/path scripts/setup_ros1.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${VENV_ROS1:-$ROOT/.venv-ros1}"
SYSTEM_PY=/usr/bin/python3
PACKAGES=(
    python3-rospy python3-rosmaster python3-rostopic python3-genpy
    python3-sensor-msgs python3-geometry-msgs python3-std-msgs python3-nav-msgs ros-core
)

say() { printf 'setup_ros1: %s\n' "$*"; }
fail() { printf 'setup_ros1: error: %s\n' "$*" >&2; exit 1; }

[ -x "$SYSTEM_PY" ] || fail "$SYSTEM_PY not found (Debian's python3 is where rospy installs)"
PY_VERSION="$("$SYSTEM_PY" -c 'import sys; print("%d.%d" % sys.version_info[:2])')"
[ "$PY_VERSION" = "3.11" ] || fail "$SYSTEM_PY is Python $PY_VERSION; taunav's ROS 1 venv needs 3.11"

ROS_MODULES="rospy, genpy, rosmaster, rostopic, roslaunch, std_msgs.msg, sensor_msgs.msg, \
geometry_msgs.msg, nav_msgs.msg, rosgraph_msgs.msg"
ros_ready() {
    command -v rosmaster >/dev/null 2>&1 && command -v roslaunch >/dev/null 2>&1 &&
        "$SYSTEM_PY" -c "import $ROS_MODULES" >/dev/null 2>&1
}

venv_ready() { "$SYSTEM_PY" -c 'import ensurepip, venv' >/dev/null 2>&1; }

WANTED=()
if ros_ready; then
    say "ROS 1 packages already installed (rospy, rosmaster, genpy, messages)"
else
    WANTED+=("${PACKAGES[@]}")
fi
venv_ready || WANTED+=(python3-venv)  # Debian splits venv/ensurepip out of python3
if [ "${#WANTED[@]}" -gt 0 ]; then
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null 2>&1 || fail "apt-get needs root; run as root or install sudo"
        SUDO=sudo
    fi
    say "apt-get update"
    $SUDO apt-get update -qq
    say "apt-get install ${WANTED[*]}"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
        "${WANTED[@]}" >/dev/null
    ros_ready || fail "rospy or rosmaster still missing after apt-get install"
    venv_ready || fail "$SYSTEM_PY -m venv still unavailable after installing python3-venv"
    say "ROS 1 packages installed"
fi

STAMP="$VENV/.installed"
if [ ! -x "$VENV/bin/python" ]; then
    say "creating $VENV (system site packages, so rospy is visible)"
    "$SYSTEM_PY" -m venv --system-site-packages "$VENV"
fi
if [ -f "$STAMP" ] && [ "$STAMP" -nt "$ROOT/pyproject.toml" ] &&
    "$VENV/bin/python" -c 'import rospy, taunav.config, pytest' >/dev/null 2>&1; then
    say "$VENV already has taunav and its dev tools"
else
    say "pip install -e '.[dev]' into $VENV"
    "$VENV/bin/python" -m pip install --quiet --upgrade pip
    "$VENV/bin/python" -m pip install --quiet -e "$ROOT[dev]"
    "$VENV/bin/python" -c 'import rospy, taunav.config, pytest' ||
        fail "$VENV cannot import rospy, taunav (with its pydantic configuration) and pytest"
    touch "$STAMP"
fi
say "ready: $VENV/bin/pytest -m ros1 tests/ros"
