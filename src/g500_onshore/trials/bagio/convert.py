"""Bag conversion with ``rosbags``' converter: a ROS 1 bag to a single MCAP file or a rosbag2
folder (sqlite3 or MCAP storage), e.g. the demo's bag for Foxglove or PlotJuggler.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

from .errors import BagError

__all__ = ["convert_bag", "STORAGES"]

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
