"""The type-store policy of taunav's bags and the one bag writer, which writes atomically.

:func:`typestore_for` chooses the message definitions of every bag written or read;
:class:`MessageBagWriter` builds a bag under a temporary name and renames it into place when it
is complete. Containers and the atomicity rule are described in :mod:`taunav.io.bags`.
"""

from __future__ import annotations

import shutil
import tempfile
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any, Self

from taunav.errors import InputError

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping
    from types import TracebackType

__all__ = ["BagFormat", "MessageBagWriter", "typestore_for"]


class BagFormat(Enum):
    """Container of a written bag."""

    ROS2_MCAP = "ros2-mcap"  # rosbag2 directory with one MCAP file, or a bare .mcap file
    ROS1 = "ros1"  # ROS 1 .bag file

    @classmethod
    def from_path(cls, path: str | os.PathLike[str]) -> BagFormat:
        """ROS1 for a ``.bag`` path, ROS2_MCAP otherwise (a directory or ``.mcap`` file)."""
        return cls.ROS1 if Path(path).suffix.lower() == ".bag" else cls.ROS2_MCAP


def typestore_for(*, ros1: bool) -> Any:
    """The type store of taunav's bags: the one policy for every bag written or read.

    ROS 1 bags use Noetic's message definitions; ROS 2 bags Kilted's, the distribution the
    project's ROS 2 nodes run on (``scripts/setup_ros2.sh``). Written ROS 2 bags carry their
    definitions (MCAP schemas), so other distributions read them; reading, this store only
    serves bags that carry none (older rosbag2 ``.db3``), whose standard messages are laid out
    alike from Humble to Kilted.

    Args:
        ros1: ROS 1 (Noetic) rather than ROS 2 (Kilted).

    Returns:
        A new rosbags ``Typestore``: register extra types on it freely.
    """
    from rosbags.typesys import Stores, get_typestore  # noqa: PLC0415 -- heavy, optional

    return get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_KILTED)


class MessageBagWriter:
    """Streams ROS messages (rosbags message objects) into one bag, atomically.

    The one bag writer of taunav: :class:`BagWriter` (episodes) and ``taunav replay``'s output
    both write through it. Messages are built from :attr:`types` (the store of
    :func:`typestore_for`); the bag is built under a temporary name in ``staging_dir`` and
    renamed onto ``path`` by :meth:`close`, so an interrupted write leaves nothing behind. Use
    as a context manager (the bag is kept only if the block ends without an exception).

    Args:
        path: Destination: a directory (rosbag2), a ``.mcap`` file or a ``.bag`` file.
        bag_format: Container; default from the path (``.bag`` -> ROS 1, else ROS 2 MCAP).
        overwrite: Replace an existing bag at ``path`` (else that is an error).
        types: Extra message definitions to register (rosbags ``get_types_from_msg`` output,
            e.g. taunav_msgs).
        staging_dir: Folder the temporary bag is built in: ``path``'s folder (default) or one of
            its ancestors, whose missing sub-folders down to ``path`` then appear only with the
            finished bag.

    Raises:
        InputError: If ``path`` exists and ``overwrite`` is False, ``staging_dir`` cannot be
            created or is not an ancestor of ``path``, or a ROS 1 bag is asked for at a path not
            ending in ``.bag``.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        bag_format: BagFormat | None = None,
        overwrite: bool = False,
        types: Mapping[str, Any] | None = None,
        staging_dir: str | os.PathLike[str] | None = None,
    ) -> None:
        self.path = Path(path)
        chosen: object = BagFormat.from_path(self.path) if bag_format is None else bag_format
        if not isinstance(chosen, BagFormat):
            msg = f"bag_format: expected a BagFormat, got {bag_format!r}"
            raise InputError(msg)
        self.bag_format = chosen
        self.ros1 = self.bag_format is BagFormat.ROS1
        if self.ros1 and self.path.suffix.lower() != ".bag":
            msg = f"{self.path}: a ROS 1 bag must be a file ending in .bag"
            raise InputError(msg)
        self._overwrite = overwrite
        if self.path.exists() and not overwrite:
            msg = f"{self.path}: exists already; pass overwrite=True to replace it"
            raise InputError(msg)
        staging = self.path.parent if staging_dir is None else Path(staging_dir)
        if staging != self.path.parent and staging not in self.path.parents:
            msg = f"staging_dir {staging}: expected a folder that holds {self.path}"
            raise InputError(msg)
        # Named after the first new name below the staging folder, where the bag will appear.
        first = self.path.relative_to(staging).parts[0]
        try:
            staging.mkdir(parents=True, exist_ok=True)
            self._tmp_dir = Path(tempfile.mkdtemp(prefix=f".{first}.", dir=staging))
        except OSError as exc:
            msg = f"{self.path}: cannot create the bag ({exc.strerror or exc})"
            raise InputError(msg) from None
        self.store = typestore_for(ros1=self.ros1)
        if types:
            self.store.register(types)
        #: Message classes by type name (``sensor_msgs/msg/Image``, ...).
        self.types: Mapping[str, Any] = self.store.types
        self._connections: dict[str, Any] = {}
        self.closed = False
        try:
            self._writer: Any = self._open()
        except Exception:
            shutil.rmtree(self._tmp_dir, ignore_errors=True)
            raise

    def _open(self) -> Any:
        if self.ros1:
            from rosbags.rosbag1 import Writer as Writer1  # noqa: PLC0415

            writer1 = Writer1(self._tmp_dir / self.path.name)
            writer1.open()
            return writer1
        from rosbags.rosbag2 import StoragePlugin  # noqa: PLC0415
        from rosbags.rosbag2 import Writer as Writer2  # noqa: PLC0415

        # rosbag2 names its storage file after its directory: build it under the final name.
        stem = self.path.stem if self.path.suffix.lower() == ".mcap" else self.path.name
        writer2 = Writer2(self._tmp_dir / stem, version=9, storage_plugin=StoragePlugin.MCAP)
        writer2.open()
        return writer2

    def connect(self, topic: str, msgtype: str) -> None:
        """Declare ``topic`` (of ``msgtype``) now, so the bag lists it even without messages."""
        if topic not in self._connections:
            self._connections[topic] = self._writer.add_connection(
                topic, msgtype, typestore=self.store
            )

    def write(self, topic: str, msgtype: str, stamp_ns: int, message: object) -> None:
        """Append ``message`` (of ``msgtype``) on ``topic`` at bag time ``stamp_ns``.

        Raises:
            InputError: If the writer is closed.
        """
        if self.closed:
            msg = f"{self.path}: the bag writer is closed"
            raise InputError(msg)
        self.connect(topic, msgtype)
        if self.ros1:
            data = bytes(self.store.serialize_ros1(message, msgtype))
        else:
            data = bytes(self.store.serialize_cdr(message, msgtype))
        self._writer.write(self._connections[topic], stamp_ns, data)

    def close(self, *, keep: bool = True) -> None:
        """Finish the bag and move it to ``path`` (if ``keep``), or discard it."""
        if self.closed:
            return
        self.closed = True
        try:
            self._writer.close()
            if keep:
                self._publish()
        finally:
            shutil.rmtree(self._tmp_dir, ignore_errors=True)

    def _publish(self) -> None:
        built = self._tmp_dir / (self.path.name if self.ros1 else self._writer.path.name)
        if self.bag_format is BagFormat.ROS2_MCAP and self.path.suffix.lower() == ".mcap":
            built = next(built.glob("*.mcap"))
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            if not self._overwrite:  # appeared while we were writing
                msg = f"{self.path}: exists already; pass overwrite=True to replace it"
                raise InputError(msg)
            trash = self._tmp_dir / ".replaced"
            self.path.replace(trash)
        built.replace(self.path)

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close(keep=exc_type is None)
