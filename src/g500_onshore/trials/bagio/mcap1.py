"""MCAP files of ROS 1 messages (profile ``ros1``: ``ros1msg`` schemas, ``ros1`` message
encoding), as the ``mcap`` tool converts ROS 1 bags, through the ``mcap`` library.

``rosbags`` 0.11.9 refuses this profile. The messages are ROS 1 bytes already, so they go
into a :class:`~.rawbag.RawBag` unchanged and the bulk decoders read them as from a ``.bag``;
each schema's text is the full ROS 1 definition, from which the md5 is computed (the fast
decoders apply when it equals the shipped one).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Callable, Iterator

from ... import interfaces
from .errors import BagError
from .rawbag import Conn, RawBag
from .viarosbags import collect

__all__ = ["open_mcap_ros1"]


def _conn(channel: Any, schema: Any, what: str) -> Conn:
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    if schema is None or schema.encoding != "ros1msg":
        enc = "none" if schema is None else schema.encoding
        raise BagError(f"{what}: topic {channel.topic} has schema encoding {enc!r}; a ros1 MCAP needs 'ros1msg'")
    if channel.message_encoding != "ros1":
        raise BagError(f"{what}: topic {channel.topic} has message encoding {channel.message_encoding!r}, not 'ros1'")
    msgtype = interfaces.bag_typename(schema.name)
    text = schema.data.decode("utf-8", "replace")
    try:
        store = get_typestore(Stores.ROS1_NOETIC)
        store.register(get_types_from_msg(text, msgtype))
        md5 = store.generate_msgdef(msgtype, ros_version=1)[1]
    except Exception as exc:  # noqa: BLE001 - a definition rosbags cannot parse
        raise BagError(f"{what}: topic {channel.topic}: cannot use the file's definition of {msgtype}: {exc}") from None
    return Conn(channel.id, channel.topic, msgtype, md5, text)


def open_mcap_ros1(path: Path) -> RawBag:
    """An MCAP file with the ``ros1`` profile as a :class:`RawBag` (ROS 1 bytes as stored)."""
    from mcap.exceptions import McapError
    from mcap.reader import make_reader

    what = f"MCAP file {path} (ROS 1 messages)"
    conns: dict[int, Conn] = {}

    def messages(reader: Any) -> Iterator[tuple[int, int, bytes]]:
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            if channel.id not in conns:
                conns[channel.id] = _conn(channel, schema, what)
            yield channel.id, message.log_time, message.data

    class _Ident(dict):
        def __missing__(self, key: int) -> Callable[[Any], bytes]:
            return bytes

    try:
        with path.open("rb") as f:
            return collect(messages(make_reader(f)), _Ident(), conns)
    except (McapError, ValueError, EOFError, OSError, KeyError) as exc:
        if isinstance(exc, BagError):
            raise
        text = str(exc).strip() or type(exc).__name__
        raise BagError(f"{what}: cannot read it: {text} (truncated or damaged?)") from None
