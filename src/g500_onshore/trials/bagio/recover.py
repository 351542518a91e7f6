"""Recovery of ROS 1 bags without a usable index (recording killed, file cut, chunk damaged).

``rosbags`` refuses such bags; this scan walks every record from the start, in order, and
stops at the first damaged one, saying what and where.
"""
from __future__ import annotations

import struct
from typing import Any

import numpy as np

from .rawbag import (MAGIC, OP_BAGHEADER, OP_CHUNK, OP_CHUNK_INFO, OP_CONNECTION, OP_IDXDATA, OP_MSGDATA, Conn,
                     Corrupt, RawBag, decompress, hu32, parse_conn, read_record)

__all__ = ["scan"]


def scan(raw: bytes, problem: str, bar: Any) -> RawBag:
    """Recover a bag without a usable index: walk every record from the start, in order."""
    end = len(raw)
    conns: dict[int, Conn] = {}
    msgs: dict[int, list[tuple[int, int, int]]] = {}
    extra: list[bytes] = []
    ext_len = end
    pos = len(MAGIC)
    stop = ""
    last_good = pos

    def walk(data_raw: bytes, p: int, dend: int, base_shift: int) -> tuple[int, str]:
        """Records inside a chunk; returns (last good position, problem or '')."""
        while p < dend:
            try:
                h, op, dp, dl = read_record(data_raw, p, dend)
                if dp + dl > dend:
                    raise Corrupt("record data cut off", p)
                if op == OP_CONNECTION:
                    c, _ = parse_conn(data_raw, p, dend)
                    conns.setdefault(c.cid, c)
                elif op == OP_MSGDATA:
                    cid = hu32(h, "conn", p)
                    tv = h.get("time", b"")
                    if len(tv) != 8:
                        raise Corrupt("message record without a time", p)
                    sec, nsec = struct.unpack("<II", tv)
                    msgs.setdefault(cid, []).append((sec * 1_000_000_000 + nsec, dp + base_shift, dl))
                p = dp + dl
            except Corrupt as exc:
                return p, exc.args[0]
        return p, ""

    while pos < end:
        try:
            h, op, dpos, dl = read_record(raw, pos, end)
            if op == OP_CHUNK:
                comp = h.get("compression", b"none").decode("latin-1")
                if dpos + dl > end:
                    if comp != "none":
                        raise Corrupt(f"{comp}-compressed chunk cut off", pos)
                    _, why = walk(raw, dpos, end, 0)
                    stop = f"last chunk cut off at byte {end} ({why or 'incomplete'})"
                    last_good = end
                    break
                if comp == "none":
                    _, why = walk(raw, dpos, dpos + dl, 0)
                else:
                    data = decompress(comp, raw[dpos:dpos + dl], pos)
                    _, why = walk(data, 0, len(data), ext_len)
                    extra.append(data)
                    ext_len += len(data)
                if why:
                    stop = f"chunk at byte {pos} is damaged ({why})"
                    break
            elif op == OP_CONNECTION:
                c, _ = parse_conn(raw, pos, end)
                conns.setdefault(c.cid, c)
            elif op not in (OP_BAGHEADER, OP_IDXDATA, OP_CHUNK_INFO, OP_MSGDATA):
                raise Corrupt(f"unknown record type {op}", pos)
            if dpos + dl > end:
                raise Corrupt("record data cut off", pos)
            pos = dpos + dl
            last_good = pos
            if bar is not None:
                bar.update(0)
        except Corrupt as exc:
            stop = f"{exc.args[0]}"
            break
    if extra:
        raw = raw + b"".join(extra)
    buf = np.frombuffer(raw, dtype=np.uint8)
    times = {c: [np.array([m[0] for m in v], dtype=np.int64)] for c, v in msgs.items()}
    starts = {c: [np.array([m[1] for m in v], dtype=np.int64)] for c, v in msgs.items()}
    lengths = {c: [np.array([m[2] for m in v], dtype=np.int64)] for c, v in msgs.items()}
    for c in list(msgs):
        if c not in conns:  # messages of a connection whose record was lost
            conns[c] = Conn(c, f"<unknown connection {c}>", "", "", "")
    full = f"{problem}; {stop}" if stop else problem
    return RawBag(buf, raw, conns, times, starts, lengths, full, last_good)
