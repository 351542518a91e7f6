"""MCAP files of ROS 1 messages (profile ``ros1``: ``ros1msg`` schemas, ``ros1`` message
encoding), as the ``mcap`` tool converts ROS 1 bags, through the ``mcap`` library.

``rosbags`` 0.11.9 refuses this profile. The messages are ROS 1 bytes already, so they go
into a :class:`~.rawbag.RawBag` unchanged and the bulk decoders read them as from a ``.bag``;
each schema's text is the full ROS 1 definition, from which the md5 is computed (the fast
decoders apply when it equals the shipped one).

:func:`scan_mcap` is the recovery of an MCAP file (either profile) that the indexed readers
refuse (truncated: "File end magic is invalid"; recording killed): every record from the
start, in order, through the ``mcap`` library's record readers, the records inside chunks
one by one, up to the first damaged or cut-off record (a cut chunk gives the messages it
holds in full when it is uncompressed; a compressed cut chunk is lost). It returns a
:class:`RawBag` whose ``problem`` says what and where, as the ROS 1 scan (:mod:`.recover`)
does; ``read_trial`` then refuses it unless ``recover``.
"""
from __future__ import annotations

import io
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterator

from ... import interfaces
from .errors import BagError
from .rawbag import Conn, RawBag
from .viarosbags import collect

__all__ = ["open_mcap_ros1", "scan_mcap", "McapScan"]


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
        return scan_mcap(path, f"{what} cannot be read through its index ({text}): truncated or damaged")


_MAGIC = b"\x89MCAP0\r\n"
_OP_HEADER, _OP_FOOTER, _OP_SCHEMA, _OP_CHANNEL, _OP_MESSAGE, _OP_CHUNK, _OP_DATA_END = 1, 2, 3, 4, 5, 6, 0x0F


@dataclass
class McapScan:
    """What :func:`scan_mcap` read: schemas and channels by id, the messages (channel id, log
    time [ns], data) in file order, the bytes read in full and what stopped the scan ("" : the end)."""

    profile: str = ""
    schemas: dict[int, Any] = field(default_factory=dict)
    channels: dict[int, Any] = field(default_factory=dict)
    messages: list[tuple[int, int, bytes]] = field(default_factory=list)
    bytes_read: int = 0
    stop: str = ""


def _records(buf: bytes, base: int, out: McapScan, inside: str) -> tuple[int, str]:
    """The records of ``buf`` (a file's data section or a chunk's records) one by one; returns
    (bytes parsed in full, what stopped the walk or ""). Chunks recurse."""
    from mcap.data_stream import ReadDataStream
    from mcap.records import Channel, Chunk, Header, Message, Schema
    from mcap.stream_reader import breakup_chunk

    p, n = 0, len(buf)
    while p < n:
        if p + 9 > n:
            return p, f"record header cut off at byte {base + p}{inside}"
        op = buf[p]
        (ln,) = struct.unpack_from("<Q", buf, p + 1)
        body = buf[p + 9:p + 9 + ln]
        cut = p + 9 + ln > n
        try:
            rd = ReadDataStream(io.BytesIO(body))
            if op == _OP_CHUNK:
                ch = Chunk.read(rd)
                if ch.compression == "":
                    start = len(body) - len(ch.data)
                    done, why = _records(ch.data, base + p + 9 + start, out, " (inside a chunk)")
                    if cut or why:
                        return p + 9 + start + done, why or (f"chunk at byte {base + p} cut off after {done} of "
                                                             f"its {ch.uncompressed_size} bytes")
                elif cut:
                    return p, f"{ch.compression}-compressed chunk at byte {base + p} cut off (its messages are lost)"
                else:
                    for r in breakup_chunk(ch):
                        _keep(r, out)
            elif cut:
                return p, f"record at byte {base + p} cut off ({ln} bytes announced; {n - p - 9} there){inside}"
            elif op == _OP_SCHEMA:
                _keep(Schema.read(rd), out)
            elif op == _OP_CHANNEL:
                _keep(Channel.read(rd), out)
            elif op == _OP_MESSAGE:
                _keep(Message.read(rd, ln), out)
            elif op == _OP_HEADER:
                out.profile = Header.read(rd).profile
            elif op in (_OP_FOOTER, _OP_DATA_END) and not inside:
                return p + 9 + ln, ""
        except Exception as exc:  # noqa: BLE001 - any damaged record ends the walk, saying where
            return p, f"record at byte {base + p} is damaged ({type(exc).__name__}: {exc}){inside}"
        p += 9 + ln
    return p, ""


def _keep(r: Any, out: McapScan) -> None:
    name = type(r).__name__
    if name == "Schema":
        out.schemas.setdefault(r.id, r)
    elif name == "Channel":
        out.channels.setdefault(r.id, r)
    elif name == "Message":
        out.messages.append((r.channel_id, r.log_time, r.data))


def scan_mcap(path: Path, problem: str) -> RawBag:
    """Recover an MCAP file the indexed readers refused (``problem``: why): see the module
    docstring. Messages of either profile come out as ROS 1 bytes, as :func:`open_mcap_ros1`
    and ``viarosbags.open_mcap`` give them."""
    raw = path.read_bytes()
    what = f"MCAP file {path}"
    if raw[:8] != _MAGIC:
        raise BagError(f"{what}: not an MCAP file (no magic at the start)")
    sc = McapScan()
    done, why = _records(raw[8:], 8, sc, "")
    sc.bytes_read, sc.stop = 8 + done, why or ("no footer" if 8 + done >= len(raw) else "")
    known = [m for m in sc.messages if m[0] in sc.channels]
    full = f"{problem}; {sc.stop}" if sc.stop else problem
    if sc.profile == "ros1":
        conns = {cid: _conn(c, sc.schemas.get(c.schema_id), what) for cid, c in sc.channels.items()}
        rb = collect(iter(known), {cid: bytes for cid in conns}, conns, full)
    else:
        from .viarosbags import read_ros2_messages

        rb = read_ros2_messages(list(sc.channels.values()), sc.schemas, known, what, full)
    rb.bytes_read = sc.bytes_read
    return rb
