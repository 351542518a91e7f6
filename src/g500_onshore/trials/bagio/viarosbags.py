"""Bags read through ``rosbags``' readers into a :class:`~.rawbag.RawBag` of ROS 1 bytes.

* rosbag2 folders (``metadata.yaml`` with sqlite3 or MCAP storage) and single ``.mcap`` files
  (profile ``ros2``, CDR messages, ``ros2msg``/``ros2idl`` schemas): the types come from the
  bag's own definitions; each CDR message is converted to ROS 1 bytes
  (``Typestore.cdr_to_ros1``, a byte-level conversion), so the same bulk decoders read every
  format and the same trial gives the same figures.
* ROS 1 bags through ``rosbags.rosbag1.Reader``: the alternative the hand-written index reader
  (:mod:`.index`) is measured against (``bench/bags.py``; the decision is in :mod:`.index`).

rosbags 0.11.9 reads MCAP only with the ``ros2`` profile (``McapReader``: "Profile is not
ros2"); MCAP files of ROS 1 messages (profile ``ros1``, e.g. a ROS 1 bag converted by the
``mcap`` tool) go through the ``mcap`` library instead (:mod:`.mcap1`).
"""
from __future__ import annotations

import functools
import struct
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

from ... import interfaces
from .errors import BagError
from .rawbag import Conn, RawBag
from .wire import FLOAT64, NAVSTS, SETPOINTS, STRING

__all__ = ["ros2_typestore", "fast_cdr_to_ros1", "collect", "mcap_profile", "open_rosbag2", "open_mcap", "open_ros1_with_rosbags"]


@functools.lru_cache(maxsize=1)
def ros2_typestore() -> Any:
    """The shipped types (ROS 1 Noetic + cola2_msgs) with ROS 2's ``std_msgs/msg/Header``
    (no ``seq``): the store that converts our ROS 1 bytes to CDR and back."""
    from rosbags.typesys import Stores, get_typestore

    fields = dict(interfaces.typestore().fielddefs)
    fields["std_msgs/msg/Header"] = get_typestore(Stores.ROS2_HUMBLE).fielddefs["std_msgs/msg/Header"]
    store = get_typestore(Stores.EMPTY)
    store.register(fields)
    return store


def _bag_types(connections: Iterable[Any], what: str) -> dict[str, Any]:
    """Field definitions from the bag's own connection definitions (as ``AnyReader`` does)."""
    from rosbags.interfaces import MessageDefinitionFormat
    from rosbags.typesys import get_types_from_idl, get_types_from_msg

    typs: dict[str, Any] = {}
    for c in connections:
        fmt, data = c.msgdef.format, c.msgdef.data
        try:
            if fmt == MessageDefinitionFormat.MSG:
                typs.update(get_types_from_msg(data, c.msgtype))
            elif fmt == MessageDefinitionFormat.IDL:
                sep = "=" * 80 + "\n"
                if data.startswith(f"{sep}IDL: "):
                    for part in data.split(sep)[1:]:
                        typs.update(get_types_from_idl(part.split("\n", 1)[1]))
                else:
                    typs.update(get_types_from_idl(data))
        except Exception as exc:  # noqa: BLE001 - a definition rosbags cannot parse
            raise BagError(f"{what}: topic {c.topic}: cannot use the bag's definition of {c.msgtype}: {exc}") from None
    return typs


def _closure(fielddefs: dict[str, Any], names: Iterable[str]) -> dict[str, Any]:
    """The definitions of ``names`` and of every type they use (registering only these keeps
    opening a bag fast: a whole store costs about a second of dataclass generation)."""
    from rosbags.interfaces import Nodetype

    out: dict[str, Any] = {}
    todo = [n for n in names if n in fielddefs]
    while todo:
        name = todo.pop()
        if name in out:
            continue
        out[name] = fielddefs[name]
        for _, desc in fielddefs[name][1]:
            node, detail = desc
            if node in (Nodetype.ARRAY, Nodetype.SEQUENCE):
                node, detail = detail[0]
            if node == Nodetype.NAME and detail in fielddefs and detail not in out:
                todo.append(detail)
    return out


def _stores(connections: list[Any], what: str) -> tuple[Any, Any]:
    """(CDR store with ROS 2 Header, ROS 1 view of the same types) of the bag's types, from its
    own definitions; types the bag does not define come from the shipped store."""
    from rosbags.typesys import Stores, get_typestore

    base = dict(ros2_typestore().fielddefs)
    base.update(_bag_types(connections, what))
    base["std_msgs/msg/Header"] = ros2_typestore().fielddefs["std_msgs/msg/Header"]
    needed = _closure(base, {c.msgtype for c in connections})
    cdr = get_typestore(Stores.EMPTY)
    cdr.register(needed)
    ros1 = get_typestore(Stores.EMPTY)
    ros1.register({**needed, "std_msgs/msg/Header": interfaces.typestore().fielddefs["std_msgs/msg/Header"]})
    return cdr, ros1


_U32 = struct.Struct("<I")
_LE = b"\x00\x01"            # little-endian CDR encapsulation


def _cdr_header(d: bytes) -> tuple[bytes, int]:
    """ROS 1 Header bytes (seq 0) of a CDR message starting with std_msgs/Header, and the
    CDR offset after its frame_id (relative to the data origin at byte 4)."""
    (n1,) = _U32.unpack_from(d, 12)      # string length with its terminating NUL
    if n1 < 1 or len(d) < 16 + n1 or d[15 + n1] != 0:
        raise ValueError("bad frame_id")
    return b"\x00\x00\x00\x00" + d[4:12] + _U32.pack(n1 - 1) + d[16:15 + n1], 12 + n1


def _navsts_cdr(d: bytes) -> bytes:
    # body: 7 float64, float32 altitude, 4 bytes of CDR padding, then 3 float64, 6 float32,
    # 3 float64, 3 float32 (148 bytes from an 8-aligned origin; ROS 1 packs it in 144).
    hdr, rel = _cdr_header(d)
    bo = 4 + (-(-rel // 8) * 8)
    if not bo + 148 <= len(d) <= bo + 151:
        raise ValueError("bad NavSts length")
    return hdr + d[bo:bo + 60] + d[bo + 64:bo + 148]


def _setpoints_cdr(d: bytes) -> bytes:
    hdr, rel = _cdr_header(d)
    crel = -(-rel // 4) * 4
    (count,) = _U32.unpack_from(d, 4 + crel)
    drel = -(-(crel + 4) // 8) * 8 if count else crel + 4
    end = 4 + drel + 8 * count
    if not end <= len(d) <= end + 7:
        raise ValueError("bad Setpoints length")
    return hdr + _U32.pack(count) + d[4 + drel:end]


def _string_cdr(d: bytes) -> bytes:
    (n1,) = _U32.unpack_from(d, 4)
    if n1 < 1 or not 8 + n1 <= len(d) <= 8 + n1 + 3 or d[7 + n1] != 0:
        raise ValueError("bad String length")
    return _U32.pack(n1 - 1) + d[8:7 + n1]


def _float64_cdr(d: bytes) -> bytes:
    if not 12 <= len(d) <= 15:
        raise ValueError("bad Float64 length")
    return d[4:12]


#: Byte-slicing CDR -> ROS 1 converters of the hot types (tested equal to
#: ``Typestore.cdr_to_ros1``, which they replace when the bag's definition is the shipped one:
#: ~20x faster; ``bench/bags.py``).
_FAST_CDR: dict[str, tuple[str, Callable[[bytes], bytes]]] = {
    NAVSTS: ("NavSts", _navsts_cdr), SETPOINTS: ("Setpoints", _setpoints_cdr),
    STRING: ("std_msgs/String", _string_cdr), FLOAT64: ("std_msgs/Float64", _float64_cdr),
}


def fast_cdr_to_ros1(msgtype: str, md5: str) -> Callable[[bytes], bytes] | None:
    """The byte-slicing converter of ``msgtype`` if the bag's definition (ROS 1 ``md5``) is the
    shipped one, else None."""
    entry = _FAST_CDR.get(msgtype)
    if entry is None or md5 != _shipped_md5(entry[0]):
        return None
    return entry[1]


@functools.lru_cache(maxsize=None)
def _shipped_md5(name: str) -> str:
    if "/" in name:
        return interfaces.typestore().generate_msgdef(interfaces.bag_typename(name), ros_version=1)[1]
    return interfaces.msg_definition(name)[1]


def collect(messages: Iterable[tuple[int, int, bytes]], convert: dict[int, Callable[[Any], Any]],
            conns: dict[int, Conn], problem: str = "") -> RawBag:
    """Concatenate the (converted) messages ``(connection id, time ns, data)`` into one
    buffer; arrays per connection."""
    parts: list[bytes] = []
    cids: list[int] = []
    times: list[int] = []
    for cid, t, data in messages:
        parts.append(convert[cid](data))
        cids.append(cid)
        times.append(t)
    lens = np.fromiter((len(p) for p in parts), dtype=np.int64, count=len(parts))
    raw = b"".join(parts)
    starts = np.zeros(len(parts), dtype=np.int64)
    if len(parts) > 1:
        np.cumsum(lens[:-1], out=starts[1:])
    cid = np.asarray(cids, dtype=np.int64)
    tns = np.asarray(times, dtype=np.int64)
    out_t: dict[int, list[np.ndarray]] = {}
    out_s: dict[int, list[np.ndarray]] = {}
    out_l: dict[int, list[np.ndarray]] = {}
    for k in conns:
        sel = np.flatnonzero(cid == k)
        out_t[k], out_s[k], out_l[k] = [tns[sel]], [starts[sel]], [lens[sel]]
    return RawBag(np.frombuffer(raw, dtype=np.uint8), raw, conns, out_t, out_s, out_l, problem, len(raw))


def read_ros2_messages(channels: list[Any], schemas: dict[int, Any], messages: list[tuple[int, int, bytes]],
                       what: str, problem: str = "") -> RawBag:
    """Channels, schemas and (channel id, log time, CDR data) messages of the ``mcap``
    library (a recovery scan, :func:`~.mcap1.scan_mcap`) as :func:`_read_ros2` reads them."""
    from rosbags.interfaces import Connection, ConnectionExtRosbag2, MessageDefinition, MessageDefinitionFormat

    fmts = {"ros2msg": MessageDefinitionFormat.MSG, "ros2idl": MessageDefinitionFormat.IDL,
            "omgidl": MessageDefinitionFormat.IDL}
    conns = {}
    for ch in channels:
        sch = schemas.get(ch.schema_id)
        fmt = fmts.get(getattr(sch, "encoding", ""), MessageDefinitionFormat.NONE)
        data = sch.data.decode("utf-8", "replace") if sch is not None and fmt != MessageDefinitionFormat.NONE else ""
        msgtype = sch.name if sch is not None else ""
        conns[ch.id] = Connection(ch.id, ch.topic, msgtype, MessageDefinition(fmt, data), "", 0,
                                  ConnectionExtRosbag2(ch.message_encoding, []), None)

    class _Scanned:
        connections = list(conns.values())

        @staticmethod
        def messages(_: Any) -> Iterable[tuple[Any, int, bytes]]:
            return ((conns[c], t, d) for c, t, d in messages if c in conns)

    rb = _read_ros2(_Scanned(), what)
    rb.problem = problem
    return rb


def _read_ros2(reader: Any, what: str) -> RawBag:
    from rosbags.serde import SerdeError

    connections = list(reader.connections)
    cdr, ros1 = _stores(connections, what)
    conns: dict[int, Conn] = {}
    convert: dict[int, Callable[[Any], Any]] = {}
    for c in connections:
        fmt = getattr(c.ext, "serialization_format", "cdr")
        if c.msgtype not in cdr.fielddefs or fmt != "cdr":
            # Kept as stored and listed; reading it as a trial stream says what is wrong.
            why = "serialised as " + repr(fmt) if fmt != "cdr" else "without a definition"
            conns[c.id] = Conn(c.id, c.topic, c.msgtype, f"({why})", "")
            convert[c.id] = bytes
            continue
        msgdef, md5 = ros1.generate_msgdef(c.msgtype, ros_version=1)
        conns[c.id] = Conn(c.id, c.topic, c.msgtype, md5, msgdef)

        fast = fast_cdr_to_ros1(c.msgtype, md5)

        def conv(data: Any, _t: str = c.msgtype, _conn: Conn = conns[c.id],
                 _fast: Callable[[bytes], bytes] | None = fast) -> bytes:
            if _fast is not None and data[:2] == _LE:
                try:
                    return _fast(data)
                except (ValueError, IndexError, struct.error):
                    pass          # not the standard layout: let rosbags convert (or say why not)
            try:
                return bytes(cdr.cdr_to_ros1(data, _t))
            except (SerdeError, ValueError, IndexError, struct.error) as exc:
                # Not fatal for topics the trial does not use; reading this one says why.
                if _conn.msgdef:
                    _conn.md5sum, _conn.msgdef = f"(a message cannot be decoded as {_t}: {exc})", ""
                return bytes(data)

        convert[c.id] = conv
    return collect(((c.id, t, d) for c, t, d in reader.messages(connections)), convert, conns)


def _reader_error(what: str, exc: Exception) -> BagError:
    text = str(exc).strip() or type(exc).__name__
    if "Profile is not ros2" in text:
        text = "its MCAP profile is neither 'ros2' nor 'ros1'"
    elif "end magic" in text or "seems to be empty" in text:
        text += " (the file is truncated, or its recording was not closed)"
    return BagError(f"{what}: cannot read it: {text}")


def open_rosbag2(path: Path) -> RawBag:
    """A rosbag2 folder (sqlite3 or MCAP storage) as a :class:`RawBag` of ROS 1 bytes."""
    from rosbags.rosbag2 import Reader, ReaderError

    what = f"rosbag2 folder {path}"
    try:
        with Reader(path) as r:
            return _read_ros2(r, what)
    except (ReaderError, KeyError, ValueError, OSError) as exc:
        if isinstance(exc, BagError):
            raise
        raise _reader_error(what, exc) from None


def mcap_profile(path: Path) -> str:
    """The profile string of an MCAP file's header record (``"ros2"``, ``"ros1"``, ...), or ""."""
    with path.open("rb") as f:
        head = f.read(8 + 1 + 8 + 4 + 64)
    if len(head) < 21 or head[8] != 0x01:
        return ""
    (n,) = _U32.unpack_from(head, 17)
    return head[21:21 + n].decode("utf-8", "replace") if 21 + n <= len(head) else ""


def open_mcap(path: Path) -> RawBag:
    """A single MCAP file (whatever its suffix) as a :class:`RawBag`: profile ``ros2`` through
    ``rosbags``, profile ``ros1`` through the ``mcap`` library (:mod:`.mcap1`)."""
    from rosbags.rosbag2 import ReaderError
    from rosbags.rosbag2.storage_mcap import McapReader

    what = f"MCAP file {path}"
    profile = mcap_profile(path)
    if profile == "ros1":
        from .mcap1 import open_mcap_ros1

        return open_mcap_ros1(path)
    r = McapReader(path)
    try:
        r.open()
    except (ReaderError, KeyError, ValueError, OSError, AssertionError) as exc:
        text = str(exc).strip() or type(exc).__name__
        if profile == "ros2":
            from .mcap1 import scan_mcap      # truncated or not closed: the records up to the damage

            return scan_mcap(path, f"{what} cannot be read through its index ({text}): truncated or damaged")
        raise _reader_error(what, exc) from None
    try:
        return _read_ros2(r, what)
    except (ReaderError, KeyError, ValueError, OSError) as exc:
        if isinstance(exc, BagError):
            raise
        raise _reader_error(what, exc) from None
    finally:
        r.close()


def open_ros1_with_rosbags(path: Path) -> RawBag:
    """A ROS 1 bag through ``rosbags.rosbag1.Reader`` (indexed bags only)."""
    from rosbags.rosbag1 import Reader, ReaderError

    try:
        with Reader(path) as r:
            connections = list(r.connections)
            conns = {c.id: Conn(c.id, c.topic, c.msgtype, c.digest, c.msgdef.data) for c in connections}
            ident: Callable[[Any], Any] = bytes
            return collect(((c.id, t, d) for c, t, d in r.messages(connections)),
                           {c.id: ident for c in connections}, conns)
    except ReaderError as exc:
        raise _reader_error(f"ROS 1 bag {path}", exc) from None
