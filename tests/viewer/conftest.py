"""Keep Rerun away from the user's configuration: its analytics off, its files in tmp."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import pytest

if TYPE_CHECKING:
    from collections.abc import Iterator
    from pathlib import Path


@pytest.fixture(scope="module", autouse=True)
def rerun_home(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """An XDG home whose Rerun analytics config says disabled (``rerun analytics disable``).

    Rerun reads ``$XDG_CONFIG_HOME/rerun/analytics.json`` and keeps pending events under
    ``$XDG_DATA_HOME/rerun``; pointing both here means no test can send usage data or touch
    the real home, whatever the user's own setting.
    """
    home = tmp_path_factory.mktemp("rerun-home")
    config_file = home / "config" / "rerun" / "analytics.json"
    data_dir = home / "data" / "rerun" / "analytics"
    config_file.parent.mkdir(parents=True)
    data_dir.mkdir(parents=True)
    config_file.write_text(json.dumps({
        "analytics_enabled": False, "analytics_id": "taunav-tests", "metadata": {},
        "config_file_path": str(config_file), "data_dir_path": str(data_dir),
    }))  # fmt: skip
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("XDG_CONFIG_HOME", str(home / "config"))
        patch.setenv("XDG_DATA_HOME", str(home / "data"))
        yield home
