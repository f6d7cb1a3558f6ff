"""The Gymnasium tests need the gym extra (in dev); without Gymnasium they are not collected."""

from __future__ import annotations

import importlib.util

collect_ignore_glob = [] if importlib.util.find_spec("gymnasium") else ["test_*.py"]
