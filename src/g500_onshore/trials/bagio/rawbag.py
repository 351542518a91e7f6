"""ROS 1 bag (format 2.0) records: the header fields, connection records, chunk decompression,
and :class:`RawBag`, the parsed form both the index reader and the recovery scan produce.

A :class:`RawBag` holds every message as (bag time in ns, data offset, data length) into one
byte buffer, per connection, so the decoders can gather fields in bulk with NumPy. Readers of
the other formats (rosbag2, MCAP) fill the same record with ROS 1 bytes.
"""
from __future__ import annotations

import bz2
import struct
from dataclasses import dataclass
from typing import Mapping

import numpy as np

__all__ = ["MAGIC", "OP_MSGDATA", "OP_BAGHEADER", "OP_IDXDATA", "OP_CHUNK", "OP_CHUNK_INFO", "OP_CONNECTION",
           "U32", "Corrupt", "Conn", "RawBag", "read_header", "read_record", "hu32", "hop", "parse_conn", "decompress",
           "u32_at", "gather"]

OP_MSGDATA, OP_BAGHEADER, OP_IDXDATA, OP_CHUNK, OP_CHUNK_INFO, OP_CONNECTION = 2, 3, 4, 5, 6, 7
MAGIC = b"#ROSBAG V2.0\n"
U32 = struct.Struct("<I")


class Corrupt(Exception):
    """A record cannot be parsed at ``pos`` (internal: readers turn it into a :class:`BagError`)."""

    def __init__(self, what: str, pos: int) -> None:
        super().__init__(f"{what} at byte {pos}")
        self.what, self.pos = what, pos


def read_header(raw: bytes, pos: int, end: int) -> tuple[dict[str, bytes], int]:
    """Parse a record header at ``pos``; return (fields, position after the header)."""
    if pos + 4 > end:
        raise Corrupt("record header cut off", pos)
    (hl,) = U32.unpack_from(raw, pos)
    p, hend = pos + 4, pos + 4 + hl
    if hend > end or hl > 1 << 26:
        raise Corrupt(f"record header of {hl} bytes runs past the end", pos)
    out: dict[str, bytes] = {}
    while p < hend:
        if p + 4 > hend:
            raise Corrupt("header field cut off", p)
        (fl,) = U32.unpack_from(raw, p)
        if p + 4 + fl > hend:
            raise Corrupt("header field runs past its header", p)
        name, eq, val = raw[p + 4:p + 4 + fl].partition(b"=")
        if not eq:
            raise Corrupt("header field without '='", p)
        out[name.decode("latin-1")] = val
        p += 4 + fl
    return out, hend


def hu32(h: Mapping[str, bytes], k: str, pos: int) -> int:
    v = h.get(k)
    if v is None or len(v) != 4:
        raise Corrupt(f"record lacks a 4-byte '{k}' field", pos)
    return U32.unpack(v)[0]


def hop(h: Mapping[str, bytes], pos: int) -> int:
    v = h.get("op")
    if v is None or len(v) != 1:
        raise Corrupt("record has no 'op' field", pos)
    return v[0]


@dataclass
class Conn:
    cid: int
    topic: str
    msgtype: str   # rosbags name pkg/msg/Type
    md5sum: str
    msgdef: str


@dataclass
class RawBag:
    """A parsed bag: connections and per-connection message arrays into ``buf``."""

    buf: np.ndarray                 # uint8 view of the (possibly extended) bytes
    raw: bytes
    conns: dict[int, Conn]
    times: dict[int, list[np.ndarray]]
    starts: dict[int, list[np.ndarray]]
    lengths: dict[int, list[np.ndarray]]
    problem: str = ""               # non-empty: truncated/damaged, what and where
    bytes_read: int = 0


def read_record(raw: bytes, pos: int, end: int) -> tuple[dict[str, bytes], int, int, int]:
    """The record at ``pos``: (header fields, op, data position, data length). Raises Corrupt
    when the header or the data-length field is cut off; whether the data fits is the
    caller's to judge (a chunk cut off at the end of a bag is still worth reading)."""
    h, hp = read_header(raw, pos, end)
    op = hop(h, pos)
    if hp + 4 > end:
        raise Corrupt("record cut off", pos)
    (dl,) = U32.unpack_from(raw, hp)
    return h, op, hp + 4, dl


def parse_conn(raw: bytes, pos: int, end: int) -> tuple[Conn, int]:
    h, p = read_header(raw, pos, end)
    if hop(h, pos) != OP_CONNECTION:
        raise Corrupt("expected a connection record", pos)
    cid = hu32(h, "conn", pos)
    topic = h.get("topic", b"").decode("utf-8", "replace")
    (dl,) = U32.unpack_from(raw, p) if p + 4 <= end else (None,)
    if dl is None or p + 4 + dl > end:
        raise Corrupt("connection record cut off", pos)
    d, _ = read_header(raw, p, end)
    typ = d.get("type", b"").decode("utf-8", "replace")
    pkg, _, name = typ.partition("/")
    msgtype = f"{pkg}/msg/{name}" if name and "/msg/" not in typ else typ
    return (Conn(cid, topic, msgtype, d.get("md5sum", b"").decode("latin-1"),
                  d.get("message_definition", b"").decode("utf-8", "replace")), p + 4 + dl)


def decompress(compression: str, data: bytes, pos: int) -> bytes:
    if compression == "bz2":
        return bz2.decompress(data)
    if compression == "lz4":
        import lz4.frame

        return lz4.frame.decompress(data)
    raise Corrupt(f"unsupported chunk compression {compression!r}", pos)


def u32_at(buf: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """Little-endian uint32 at each byte offset of ``idx`` (bounds checked by the caller)."""
    return np.ascontiguousarray(buf[idx[:, None] + np.arange(4)]).view("<u4").ravel().astype(np.int64)


def gather(buf: np.ndarray, idx: np.ndarray, nbytes: int) -> np.ndarray:
    """Rows ``buf[i:i + nbytes]`` for each ``i`` of ``idx`` as an ``(n, nbytes)`` uint8 array
    (bounds checked by the caller). Indexing a sliding-window view copies whole rows: ~6x
    faster than element-wise fancy indexing for the 144-byte NavSts bodies."""
    if idx.shape[0] == 0 or nbytes == 0:
        return np.zeros((idx.shape[0], nbytes), dtype=np.uint8)
    return np.lib.stride_tricks.sliding_window_view(buf, nbytes)[idx]
