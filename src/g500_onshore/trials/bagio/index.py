"""The ROS 1 bag index reader: every message's record offset from the index, checked in bulk.

The bag's index (one index-data record per connection per chunk) gives each message's
record offset; the records are validated with NumPy at computed offsets instead of being
walked one by one. A bag whose index is missing or damaged goes to the recovery scan
(:mod:`.recover`).

Why hand-written and not ``rosbags.rosbag1.Reader`` (issue 15: keep it only if at least
1.5x faster end to end). ``read_trial`` of the synthetic one-hour bag (144 001 messages;
``bench/bags.py``, best of 3 interleaved rounds in one run) through this reader and through
``rosbags``' reader feeding the same decoders, on the shared 2-core machine at load 7-15:
126 000 vs 47 900 msg/s (2.6x), 76 000 vs 35 300 (2.2x), 50 600 vs 23 600 (2.2x),
144 700 vs 73 300 (2.0x); in CPU time, best of 5: 350 000 vs 128 000 msg/s (2.7x), Debian's
``rosbag`` merely iterating the bag 108 000. This reader takes ~0.05 s of the ~0.4 s CPU;
through rosbags, which yields the messages one by one in Python, the same read takes ~1.1 s.
Kept; ``bench/bags.py`` re-checks the 1.5x bar (``bags.index_parser_vs_rosbags_reader``).
"""
from __future__ import annotations

import struct
from pathlib import Path
from typing import Any

import numpy as np

from .errors import BagError
from .rawbag import (MAGIC, OP_BAGHEADER, OP_CHUNK, OP_CHUNK_INFO, OP_CONNECTION, OP_IDXDATA, OP_MSGDATA, U32,
                     Conn, Corrupt, RawBag, decompress, hop, hu32, parse_conn, read_header, read_record, u32_at)
from .recover import scan

__all__ = ["open_raw", "parse_indexed"]

_IDX_DT = np.dtype([("sec", "<u4"), ("nsec", "<u4"), ("off", "<u4")])


def parse_indexed(raw: bytes, index_pos: int, conn_count: int, chunk_count: int, bar: Any) -> RawBag:
    """Read a bag through its index: connections, chunk infos, per-chunk index records."""
    end = len(raw)
    conns: dict[int, Conn] = {}
    pos = index_pos
    for _ in range(conn_count):
        c, pos = parse_conn(raw, pos, end)
        conns[c.cid] = c
    chunk_infos: list[tuple[int, int]] = []
    for _ in range(chunk_count):
        h, p = read_header(raw, pos, end)
        if hop(h, pos) != OP_CHUNK_INFO:
            raise Corrupt("expected a chunk-info record", pos)
        chunk_pos = struct.unpack("<Q", h["chunk_pos"])[0]
        ncon = hu32(h, "count", pos)
        (dl,) = U32.unpack_from(raw, p)
        chunk_infos.append((chunk_pos, ncon))
        pos = p + 4 + dl
        if pos > end:
            raise Corrupt("chunk-info record cut off", pos)
    extra: list[bytes] = []
    ext_len = end
    times: dict[int, list[np.ndarray]] = {c: [] for c in conns}
    starts: dict[int, list[np.ndarray]] = {c: [] for c in conns}
    lengths: dict[int, list[np.ndarray]] = {c: [] for c in conns}
    pending: list[tuple[int, np.ndarray, int, int]] = []  # (cid, idx rows, base, chunk end)
    for chunk_pos, ncon in chunk_infos:
        h, p = read_header(raw, chunk_pos, end)
        if hop(h, chunk_pos) != OP_CHUNK:
            raise Corrupt("expected a chunk record", chunk_pos)
        comp = h.get("compression", b"none").decode("latin-1")
        (dl,) = U32.unpack_from(raw, p)
        dpos = p + 4
        if dpos + dl > end:
            raise Corrupt("chunk runs past the end of the file", chunk_pos)
        if comp == "none":
            base, cend = dpos, dpos + dl
        else:
            data = decompress(comp, raw[dpos:dpos + dl], chunk_pos)
            base, cend = ext_len, ext_len + len(data)
            extra.append(data)
            ext_len += len(data)
        pos = dpos + dl
        for _ in range(ncon):
            ih, ip = read_header(raw, pos, end)
            if hop(ih, pos) != OP_IDXDATA:
                raise Corrupt("expected an index-data record", pos)
            cid = hu32(ih, "conn", pos)
            count = hu32(ih, "count", pos)
            (il,) = U32.unpack_from(raw, ip)
            if il != 12 * count or ip + 4 + il > end:
                raise Corrupt("index-data record has a wrong size", pos)
            rows = np.frombuffer(raw, dtype=_IDX_DT, count=count, offset=ip + 4)
            pending.append((cid, rows, base, cend))
            pos = ip + 4 + il
        if bar is not None:
            bar.update(sum(len(x[1]) for x in pending[-ncon:]) if ncon else 0)
    if extra:
        raw = raw + b"".join(extra)
    buf = np.frombuffer(raw, dtype=np.uint8)
    for cid, rows, base, cend in pending:
        if cid not in conns:
            raise Corrupt(f"index refers to unknown connection {cid}", index_pos)
        t = rows["sec"].astype(np.int64) * 1_000_000_000 + rows["nsec"].astype(np.int64)
        rec = base + rows["off"].astype(np.int64)
        s, ln, bad = _locate(raw, buf, rec, cend)
        if bad.any():
            # Slow path: a record the bulk check did not accept (e.g. a connection record at the
            # indexed offset, written by some recorders before a connection's first message).
            for j in np.flatnonzero(bad):
                s[j], ln[j] = _walk_to_msgdata(raw, int(rec[j]), cend, cid)
        times[cid].append(t)
        starts[cid].append(s)
        lengths[cid].append(ln)
    return RawBag(buf, raw, conns, times, starts, lengths, "", end)


def _locate(raw: bytes, buf: np.ndarray, rec: np.ndarray, cend: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Data start/length of message-data records at ``rec``; ``bad`` marks records to walk."""
    n = rec.shape[0]
    s = np.zeros(n, dtype=np.int64)
    ln = np.zeros(n, dtype=np.int64)
    bad = np.ones(n, dtype=bool)
    if n == 0:
        return s, ln, bad[:0]
    ok = rec + 4 <= cend
    hl = np.zeros(n, dtype=np.int64)
    hl[ok] = u32_at(buf, rec[ok])
    # Learn the op-field position from one record of the most common header length.
    vals, counts = np.unique(hl[ok], return_counts=True)
    if vals.size:
        common = int(vals[np.argmax(counts)])
        j = int(np.flatnonzero(ok & (hl == common))[0])
        try:
            h, _ = read_header(raw, int(rec[j]), cend)
            op_ok = hop(h, int(rec[j])) == OP_MSGDATA
        except Corrupt:
            op_ok = False
        if op_ok:
            hdr = raw[int(rec[j]) + 4:int(rec[j]) + 4 + common]
            op_off = hdr.find(b"op=\x02") + 3
            sel = ok & (hl == common) & (rec + 8 + common <= cend)
            sel_idx = np.flatnonzero(sel)
            good = buf[rec[sel_idx] + 4 + op_off] == OP_MSGDATA
            sel_idx = sel_idx[good]
            dl = u32_at(buf, rec[sel_idx] + 4 + common)
            st = rec[sel_idx] + 8 + common
            fit = st + dl <= cend
            sel_idx, dl, st = sel_idx[fit], dl[fit], st[fit]
            s[sel_idx], ln[sel_idx] = st, dl
            bad[sel_idx] = False
    return s, ln, bad


def _walk_to_msgdata(raw: bytes, pos: int, cend: int, cid: int) -> tuple[int, int]:
    """Skip connection records from ``pos`` to the message-data record of ``cid``."""
    for _ in range(64):
        h, op, dp, dl = read_record(raw, pos, cend)
        if dp + dl > cend:
            raise Corrupt("message data runs past its chunk", pos)
        if op == OP_MSGDATA:
            if hu32(h, "conn", pos) != cid:
                raise Corrupt("index points at a message of another connection", pos)
            return dp, dl
        if op != OP_CONNECTION:
            raise Corrupt(f"index points at a record of type {op}, not message data", pos)
        pos = p + 4 + dl
    raise Corrupt("no message data after connection records", pos)


def open_raw(path: Path, bar_factory: Any) -> RawBag:
    """A ROS 1 bag (format checked by :func:`~.formats.bag_format`) through its index, or by the
    recovery scan when the index is missing or damaged (``RawBag.problem`` says why)."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise BagError(f"cannot read bag {path}: {exc.strerror or exc}") from exc
    if not raw.startswith(MAGIC):
        raise BagError(f"{path} is not a ROS 1 bag: it starts with {raw[:16]!r}, expected {MAGIC!r}")
    try:
        h, _ = read_header(raw, len(MAGIC), len(raw))
        if hop(h, len(MAGIC)) != OP_BAGHEADER:
            raise Corrupt("first record is not the bag header", len(MAGIC))
        index_pos = struct.unpack("<Q", h["index_pos"])[0]
        conn_count = hu32(h, "conn_count", len(MAGIC))
        chunk_count = hu32(h, "chunk_count", len(MAGIC))
    except (Corrupt, KeyError, struct.error) as exc:
        raise BagError(f"{path} has a damaged bag header ({exc}); cannot read it") from None
    if index_pos == 0:
        problem = "bag is not indexed (the recording was not closed: recorder killed or still running)"
    elif index_pos >= len(raw):
        problem = (f"bag is truncated: its index should start at byte {index_pos} but the file "
                   f"has only {len(raw)} bytes")
    else:
        bar = bar_factory()
        try:
            return parse_indexed(raw, index_pos, conn_count, chunk_count, bar)
        except (Corrupt, struct.error, KeyError, OSError, ValueError) as exc:
            problem = f"bag index or chunks are damaged ({exc})"
        finally:
            if bar is not None:
                bar.close()
    return scan(raw, problem, None)
