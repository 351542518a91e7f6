"""Bag conversion with ``rosbags``' converter: a ROS 1 bag to a single MCAP file or a rosbag2
folder (sqlite3 or MCAP storage), e.g. the demo's bag for Foxglove or PlotJuggler.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

from .errors import BagError

__all__ = ["convert_bag", "bag_to_ros1_mcap", "STORAGES"]

STORAGES = ("sqlite3", "mcap")


def convert_bag(src: str | os.PathLike[str], dst: str | os.PathLike[str], *, storage: str = "mcap",
                overwrite: bool = False) -> Path:
    """Convert the bag ``src`` to ``dst`` and return ``dst``.

    ``dst`` ending in ``.mcap``: one MCAP file (ROS 2 profile, CDR). Otherwise a rosbag2
    folder with ``storage`` ``"sqlite3"`` or ``"mcap"``. Message types come from ``src``'s
    own definitions; ``std_msgs/Header`` loses its ROS 1 ``seq`` as rosbag2 has none.
    """
    from rosbags.convert.converter import ConverterError, convert

    s, d = Path(src), Path(dst)
    if storage not in STORAGES:
        raise ValueError(f"storage must be one of {', '.join(STORAGES)}, got {storage!r}")
    if not s.is_file():
        raise FileNotFoundError(f"bag {s} does not exist")
    single = d.suffix.lower() == ".mcap"
    if d.exists():
        if not overwrite:
            raise FileExistsError(f"{d} exists already; pass overwrite=True to replace it")
        if d.is_dir():
            shutil.rmtree(d)
        else:
            d.unlink()
    out = d.with_name(f".{d.name}.rosbag2") if single else d
    if out.exists():
        shutil.rmtree(out)
    try:
        convert([s], out, "mcap" if single else storage, 9, None, "file", None, None, [], [], [], [])
    except ConverterError as exc:
        shutil.rmtree(out, ignore_errors=True)
        raise BagError(f"cannot convert {s} to {d}: {exc}") from None
    if single:
        (mcap,) = out.glob("*.mcap")
        mcap.replace(d)
        shutil.rmtree(out)
    return d


def bag_to_ros1_mcap(src: str | os.PathLike[str], dst: str | os.PathLike[str]) -> Path:
    """A ROS 1 bag as an MCAP file of ROS 1 messages (profile ``ros1``, ``ros1msg`` schemas,
    the bytes unchanged), as the ``mcap`` tool converts one; ``dst`` must not exist."""
    from mcap.writer import CompressionType, Writer
    from rosbags.rosbag1 import Reader

    s, d = Path(src), Path(dst)
    if d.exists():
        raise FileExistsError(f"{d} exists already")
    with Reader(s) as r, d.open("wb") as f:
        w = Writer(f, compression=CompressionType.NONE)
        w.start(profile="ros1", library="g500_onshore")
        chans = {}
        for c in r.connections:
            sid = w.register_schema(c.msgtype.replace("/msg/", "/"), "ros1msg", c.msgdef.data.encode())
            chans[c.id] = w.register_channel(c.topic, "ros1", sid, {"md5sum": c.digest})
        for c, t, data in r.messages():
            w.add_message(chans[c.id], t, data, t)
        w.finish()
    return d
