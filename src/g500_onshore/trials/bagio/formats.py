"""What a path holds: a ROS 1 bag, a rosbag2 folder or an MCAP file (or one line saying why not).

Told by content, not by name: ROS 1 bags start with ``#ROSBAG V2.0``, MCAP files with the
MCAP magic, rosbag2 bags are folders with a ``metadata.yaml`` (sqlite3 or MCAP storage).
"""
from __future__ import annotations

from enum import Enum
from pathlib import Path

from .errors import BagError
from .rawbag import MAGIC

__all__ = ["BagFormat", "MCAP_MAGIC", "bag_format", "format_for_output"]

MCAP_MAGIC = b"\x89MCAP0\r\n"

_KINDS = "ROS 1 bags start with '#ROSBAG V2.0', rosbag2 bags are folders with metadata.yaml, " \
         "MCAP files start with its magic b'\\x89MCAP0\\r\\n'"


class BagFormat(str, Enum):
    ROS1 = "ros1"
    ROSBAG2 = "rosbag2"
    MCAP = "mcap"


def bag_format(path: Path) -> BagFormat:
    """The format of ``path``; :class:`BagError` (one line) when it is none of them,
    :class:`FileNotFoundError` when it does not exist."""
    if not path.exists():
        raise FileNotFoundError(f"bag {path} does not exist")
    if path.is_dir():
        if (path / "metadata.yaml").is_file():
            return BagFormat.ROSBAG2
        if any(path.glob("*.db3")) or any(path.glob("*.mcap")):
            raise BagError(f"{path}: a folder of rosbag2 storage files without its metadata.yaml; "
                           f"not a bag g500 can read ({_KINDS})")
        raise BagError(f"{path}: a directory, not a bag ({_KINDS})")
    try:
        with path.open("rb") as f:
            head = f.read(16)
    except OSError as exc:
        raise BagError(f"cannot read bag {path}: {exc.strerror or exc}") from None
    if not head:
        raise BagError(f"{path} is empty (0 bytes), not a bag")
    if head.startswith(MAGIC):
        return BagFormat.ROS1
    if head.startswith(MCAP_MAGIC):
        return BagFormat.MCAP
    if head.startswith(b"#ROSBAG"):
        raise BagError(f"{path}: ROS bag version {head[7:12].decode('latin-1', 'replace').strip()!r}; "
                       f"only V2.0 is supported")
    if head.startswith(b"SQLite format 3"):
        raise BagError(f"{path}: an SQLite file, not a ROS 1 bag: give the rosbag2 folder that holds it "
                       f"(with its metadata.yaml)")
    raise BagError(f"{path}: not a bag (not a ROS 1 bag, rosbag2 folder or MCAP file): it starts with "
                   f"{head!r}; {_KINDS}")


def format_for_output(path: Path) -> BagFormat:
    """The format :class:`~.writer.BagWriter` writes to ``path``: MCAP for ``.mcap``, else ROS 1."""
    return BagFormat.MCAP if path.suffix.lower() == ".mcap" else BagFormat.ROS1
