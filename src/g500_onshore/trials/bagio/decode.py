"""Bulk decoders: message bytes at (start, length) in one buffer -> the stream records.

Messages with the standard layout are gathered with NumPy at computed offsets (``NavSts`` is
a fixed 144-byte block after the header's ``frame_id``). Messages whose layout differs
(another definition, odd lengths) are deserialised one by one with a ``rosbags`` typestore
built from the bag's own connection definition, so a foreign-but-compatible bag still reads.
"""
from __future__ import annotations

import json
from typing import Any

import numpy as np

from ... import interfaces
from .errors import BagError
from .rawbag import Conn, gather, u32_at
from .series import NAV_COLUMNS, JoySeries, NavSeries, ProgressSeries, ScalarSeries, SetpointSeries
from .wire import NAVSTS, NAVSTS_BODY

__all__ = ["typestore_for", "decode_navsts", "decode_setpoints", "decode_strings", "decode_progress",
           "decode_float64", "decode_generic", "decode_joy"]


def typestore_for(conn: Conn) -> Any:
    """A typestore that knows ``conn``'s type: ours when the md5 agrees, else the bag's own."""
    if conn.md5sum.startswith("("):     # a reader's note: why this topic cannot be decoded
        raise BagError(f"topic {conn.topic}: type {conn.msgtype} {conn.md5sum[1:-1]}")
    store = interfaces.typestore()
    try:
        if conn.msgtype in store.types and store.generate_msgdef(conn.msgtype, ros_version=1)[1] == conn.md5sum:
            return store
    except Exception:  # noqa: BLE001 - fall through to the bag's definition
        pass
    if not conn.msgdef:
        raise BagError(f"topic {conn.topic}: type {conn.msgtype} has no definition in the bag and "
                       f"differs from the shipped one")
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    own = get_typestore(Stores.ROS1_NOETIC)
    try:
        own.register(get_types_from_msg(conn.msgdef, conn.msgtype))
    except Exception as exc:  # noqa: BLE001
        raise BagError(f"topic {conn.topic}: cannot use the bag's definition of {conn.msgtype}: {exc}") from exc
    return own


def _stamps(buf: np.ndarray, start: np.ndarray) -> np.ndarray:
    hdr = gather(buf, start + 4, 8).view("<u4")
    return hdr[:, 0].astype(np.float64) + hdr[:, 1].astype(np.float64) * 1e-9


def _strings_at(buf: np.ndarray, start: np.ndarray, length: np.ndarray) -> np.ndarray:
    """Decode byte strings buf[start:start+length] in bulk (by distinct length)."""
    out = np.empty(start.shape[0], dtype=object)
    for L in np.unique(length):
        sel = np.flatnonzero(length == L)
        if L == 0:
            out[sel] = ""
            continue
        rows = gather(buf, start[sel], int(L)).view(f"S{int(L)}").ravel()
        uniq, inv = np.unique(rows, return_inverse=True)
        dec = np.array([u.decode("utf-8", "replace") for u in uniq], dtype=object)
        out[sel] = dec[inv.ravel()]
    return out


def _attr(msg: Any, path: str, default: float = np.nan) -> float:
    for part in path.split("."):
        msg = getattr(msg, part, None)
        if msg is None:
            return default
    try:
        return float(msg)
    except (TypeError, ValueError):
        return default


_NAV_PATHS = {
    "north": "position.north", "east": "position.east", "depth": "position.depth", "yaw": "orientation.yaw",
    "u": "body_velocity.x", "v": "body_velocity.y", "w": "body_velocity.z", "r": "orientation_rate.yaw",
    "altitude": "altitude", "latitude": "global_position.latitude", "longitude": "global_position.longitude",
    "roll": "orientation.roll", "pitch": "orientation.pitch", "var_north": "position_variance.north",
    "var_east": "position_variance.east", "var_depth": "position_variance.depth",
    "origin_latitude": "origin.latitude", "origin_longitude": "origin.longitude",
}


def decode_navsts(buf: np.ndarray, start: np.ndarray, length: np.ndarray, t: np.ndarray,
                  conn: Conn | None = None, raw: bytes | None = None) -> NavSeries:
    """NavSts messages at ``start``/``length`` in ``buf`` -> :class:`NavSeries` (bulk).

    Messages with the standard layout (``16 + len(frame_id) + 144`` bytes, and a definition
    whose md5 equals the shipped ``cola2_msgs/NavSts``) are gathered with NumPy; any other is
    deserialised with a typestore (the bag's own definition) and its fields looked up by name.
    """
    n = start.shape[0]
    cols = {k: np.full(n, np.nan) for k in NAV_COLUMNS[2:] + ("var_north", "var_east", "var_depth", "origin_latitude", "origin_longitude")}
    stamp = np.full(n, np.nan)
    std_md5 = interfaces.msg_definition("NavSts")[1]
    fast_ok = conn is None or conn.md5sum in ("", std_md5)
    fast = np.zeros(n, dtype=bool)
    if n and fast_ok:
        okh = length >= 16
        fid = np.zeros(n, dtype=np.int64)
        fid[okh] = u32_at(buf, start[okh] + 12)
        fast = okh & (length == 16 + fid + 144)
        idx = np.flatnonzero(fast)
        if idx.size:
            body = gather(buf, start[idx] + 16 + fid[idx], 144).view(NAVSTS_BODY).ravel()
            for k in cols:
                cols[k][idx] = body[k]
            stamp[idx] = _stamps(buf, start[idx])
    slow = np.flatnonzero(~fast)
    if slow.size:
        store = typestore_for(conn) if conn is not None else interfaces.typestore()
        typ = conn.msgtype if conn is not None else NAVSTS
        rawb = raw if raw is not None else buf.tobytes()
        for j in slow:
            s, L = int(start[j]), int(length[j])
            try:
                m = store.deserialize_ros1(rawb[s:s + L], typ)
            except Exception as exc:  # noqa: BLE001
                where = f"topic {conn.topic}, " if conn is not None else ""
                raise BagError(f"{where}message {j} (bag time {t[j]:.3f} s) cannot be decoded as {typ}: {exc}") from None
            for k, pth in _NAV_PATHS.items():
                cols[k][j] = _attr(m, pth, 0.0 if k.startswith("var_") else np.nan)
            hs = getattr(getattr(m, "header", None), "stamp", None)
            stamp[j] = (hs.sec + hs.nanosec * 1e-9) if hs is not None else t[j]
    return NavSeries(t, stamp, cols["north"], cols["east"], cols["depth"], cols["yaw"], cols["u"], cols["v"],
                     cols["w"], cols["r"], cols["altitude"], cols["latitude"], cols["longitude"], cols["roll"],
                     cols["pitch"], cols["var_north"], cols["var_east"], cols["var_depth"],
                     cols["origin_latitude"], cols["origin_longitude"])


def decode_setpoints(buf: np.ndarray, raw: bytes, start: np.ndarray, length: np.ndarray, t: np.ndarray,
                      conn: Conn) -> SetpointSeries:
    n = start.shape[0]
    std_md5 = interfaces.msg_definition("Setpoints")[1]
    fid = np.zeros(n, dtype=np.int64)
    cnt = np.full(n, -1, dtype=np.int64)
    fast = np.zeros(n, dtype=bool)
    if n and conn.md5sum in ("", std_md5):
        okh = length >= 20
        fid[okh] = u32_at(buf, start[okh] + 12)
        ok2 = okh & (length >= 20 + fid)
        cnt[ok2] = u32_at(buf, start[ok2] + 16 + fid[ok2])
        fast = ok2 & (length == 20 + fid + 8 * cnt)
    width = int(cnt[fast].max()) if fast.any() else 0
    vals_list: dict[int, np.ndarray] = {}
    frames = np.empty(n, dtype=object)
    stamp = np.full(n, np.nan)
    idx = np.flatnonzero(fast)
    if idx.size:
        stamp[idx] = _stamps(buf, start[idx])
        frames[idx] = _strings_at(buf, start[idx] + 16, fid[idx])
        for c in np.unique(cnt[idx]):
            sel = idx[cnt[idx] == c]
            if c:
                vals_list[int(c)] = sel
    slow = np.flatnonzero(~fast)
    slow_vals: dict[int, np.ndarray] = {}
    if slow.size:
        store = typestore_for(conn)
        for j in slow:
            s, L = int(start[j]), int(length[j])
            try:
                m = store.deserialize_ros1(raw[s:s + L], conn.msgtype)
            except Exception as exc:  # noqa: BLE001
                raise BagError(f"topic {conn.topic}: message {j} (bag time {t[j]:.3f} s) cannot be decoded as "
                               f"{conn.msgtype}: {exc}") from None
            v = np.asarray(getattr(m, "setpoints", []), dtype=float).ravel()
            slow_vals[int(j)] = v
            width = max(width, v.size)
            hdr = getattr(m, "header", None)
            stamp[j] = hdr.stamp.sec + hdr.stamp.nanosec * 1e-9 if hdr is not None else t[j]
            frames[j] = hdr.frame_id if hdr is not None else ""
    values = np.full((n, width), np.nan)
    for c, sel in vals_list.items():
        base = start[sel] + 20 + fid[sel]
        values[sel, :c] = gather(buf, base, 8 * c).view("<f8").reshape(-1, c)
    for j, v in slow_vals.items():
        values[j, :v.size] = v
    return SetpointSeries(t, stamp, values, frames)


def decode_strings(buf: np.ndarray, raw: bytes, start: np.ndarray, length: np.ndarray, conn: Conn) -> list[str | None]:
    n = start.shape[0]
    if n == 0:
        return []
    ok = length >= 4
    sl = np.full(n, -1, dtype=np.int64)
    sl[ok] = u32_at(buf, start[ok])
    out: list[str | None] = []
    for s, L, k in zip(start.tolist(), length.tolist(), sl.tolist()):
        if k < 0 or 4 + k != L:
            out.append(None)
        else:
            out.append(raw[s + 4:s + 4 + k].decode("utf-8", "replace"))
    return out


def decode_progress(texts: list[str | None], t: np.ndarray, warnings: list[str]) -> ProgressSeries:
    good = [i for i, x in enumerate(texts) if x]
    recs: list[Any] | None = None
    if good:
        try:  # one C call for all records; per-record only if some record is malformed
            recs = json.loads("[" + ",".join(texts[i] for i in good) + "]")  # type: ignore[misc]
            if len(recs) != len(good):
                recs = None
        except ValueError:
            recs = None
    if recs is None:
        recs = []
        for i in good:
            try:
                recs.append(json.loads(texts[i]))  # type: ignore[arg-type]
            except ValueError:
                recs.append(None)
    keep_t, keep = [], []
    bad = len(texts) - len(good)
    for i, r in zip(good, recs):
        if isinstance(r, dict):
            keep_t.append(t[i])
            keep.append(r)
        else:
            bad += 1
    if bad:
        warnings.append(f"mission_progress: {bad} of {len(texts)} messages are not JSON objects and were skipped")
    return ProgressSeries.from_records(np.asarray(keep_t, dtype=float), keep, copy=False)


def decode_float64(buf: np.ndarray, start: np.ndarray, length: np.ndarray, t: np.ndarray, topic: str,
                    warnings: list[str]) -> ScalarSeries:
    ok = length == 8
    if (~ok).any():
        warnings.append(f"{topic}: {int((~ok).sum())} messages are not 8-byte Float64 and were skipped")
    vals = gather(buf, start[ok], 8).view("<f8").ravel() if ok.any() else np.zeros(0)
    return ScalarSeries(t[ok], vals.astype(float))


def decode_generic(raw: bytes, start: np.ndarray, length: np.ndarray, conn: Conn) -> list[Any]:
    store = typestore_for(conn)
    out = []
    for j, (s, L) in enumerate(zip(start.tolist(), length.tolist())):
        try:
            out.append(store.deserialize_ros1(raw[s:s + L], conn.msgtype))
        except Exception as exc:  # noqa: BLE001
            raise BagError(f"topic {conn.topic}: message {j} cannot be decoded as {conn.msgtype}: {exc}") from None
    return out


def decode_joy(raw: bytes, start: np.ndarray, length: np.ndarray, t: np.ndarray, conn: Conn) -> JoySeries:
    msgs = decode_generic(raw, start, length, conn)
    na = max((len(m.axes) for m in msgs), default=0)
    nb = max((len(m.buttons) for m in msgs), default=0)
    axes = np.full((len(msgs), na), np.nan)
    buttons = np.full((len(msgs), nb), -1, dtype=np.int64)
    stamp = np.empty(len(msgs))
    for i, m in enumerate(msgs):
        axes[i, :len(m.axes)] = m.axes
        buttons[i, :len(m.buttons)] = m.buttons
        stamp[i] = m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
    return JoySeries(t, stamp, axes, buttons)
