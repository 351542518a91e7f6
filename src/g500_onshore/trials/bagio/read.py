"""The entry point: :func:`read_trial`, a trial bag into arrays."""
from __future__ import annotations

import os
import sys
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

from .decode import (decode_float64, decode_generic, decode_joy, decode_navsts, decode_progress,
                     decode_setpoints, decode_strings)
from .errors import BagError
from .formats import BagFormat, bag_format
from .index import open_raw
from .rawbag import Conn, RawBag
from .series import TopicInfo, TrialData
from ...params import Topics, load_topics
from .viarosbags import open_mcap, open_rosbag2

__all__ = ["read_trial", "open_bag", "trial_from_raw"]


def _bar_factory(total: int | None, enabled: bool, desc: str) -> Any:
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=total, desc=desc, unit="msg", file=sys.stderr, leave=False, mininterval=0.2)


def _topic_messages(rb: RawBag, topic: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[Conn]]:
    """All messages of ``topic`` over its connections, sorted by bag time (stable)."""
    cids = [c for c, k in rb.conns.items() if k.topic == topic and rb.times.get(c)]
    if not cids:
        z = np.zeros(0, dtype=np.int64)
        return z, z, z, []
    ts = [np.concatenate(rb.times[c]) for c in cids]
    ss = [np.concatenate(rb.starts[c]) for c in cids]
    ls = [np.concatenate(rb.lengths[c]) for c in cids]
    if len(cids) > 1:
        # Different definitions on one topic: decode per connection, merged by time below.
        md5s = {rb.conns[c].md5sum for c in cids}
        if len(md5s) > 1:
            raise BagError(f"topic {topic} has {len(cids)} connections with different message definitions "
                           f"({', '.join(sorted(rb.conns[c].msgtype for c in cids))}); cannot merge them")
    t = np.concatenate(ts)
    s = np.concatenate(ss)
    ln = np.concatenate(ls)
    order = np.argsort(t, kind="stable")
    return t[order], s[order], ln[order], [rb.conns[c] for c in cids]


def open_bag(path: str | os.PathLike[str], *, progress: bool = False) -> RawBag:
    """Any supported bag as a :class:`~.rawbag.RawBag` of ROS 1 message bytes, chosen by
    content (:func:`~.formats.bag_format`): ROS 1 bags through the hand-written index reader
    (or the recovery scan), rosbag2 folders and MCAP files through ``rosbags``' readers."""
    p = Path(path)
    kind = bag_format(p)
    if kind is BagFormat.ROSBAG2:
        return open_rosbag2(p)
    if kind is BagFormat.MCAP:
        return open_mcap(p)
    show = progress and sys.stderr.isatty() and p.stat().st_size > 8 << 20
    return open_raw(p, lambda: _bar_factory(None, show, "reading index"))


def read_trial(path: str | os.PathLike[str], topics: Topics | None = None, *, progress: bool = True,
               recover: bool = False, navigation_topic: str | None = None) -> TrialData:
    """Read a trial bag into arrays (see :class:`TrialData`).

    ``path``: a ROS 1 bag, a rosbag2 folder (sqlite3 or MCAP storage) or a single ``.mcap``
    file; the same trial in any of them reads the same.
    ``topics``: topic names (default ``config/topics.yaml``); ``navigation_topic`` overrides
    the navigation topic. If the configured navigation topic is absent but the bag has exactly
    one other NavSts topic (not ground truth), that one is used and a warning says so.
    ``progress``: show a tqdm bar on stderr for long bags (only when stderr is a terminal).
    A ROS 1 bag with no usable index is scanned record by record: with ``recover=False``
    (default) that raises :class:`BagError` naming the problem and what was recovered
    (``.partial``); with ``recover=True`` the recovered data is returned (``recovered=True``,
    ``warnings``). Raises :class:`BagError` for paths that are not bags (one line saying what
    they are), corrupt messages and bags without navigation (the message lists the topics the
    bag has).
    """
    p = Path(path)
    rb = open_bag(p, progress=progress)
    return trial_from_raw(rb, p, topics, progress=progress, recover=recover, navigation_topic=navigation_topic)


def trial_from_raw(rb: RawBag, path: str | os.PathLike[str], topics: Topics | None = None, *,
                   progress: bool = False, recover: bool = False,
                   navigation_topic: str | None = None) -> TrialData:
    """The :class:`TrialData` of an opened bag (the second half of :func:`read_trial`)."""
    p = Path(path)
    topics = topics or load_topics()
    if navigation_topic:
        topics = Topics(**{**{f.name: getattr(topics, f.name) for f in fields(Topics)},
                           "navigation": navigation_topic})
    show = progress and sys.stderr.isatty()
    warnings: list[str] = []
    infos: dict[str, TopicInfo] = {}
    for cid, c in rb.conns.items():
        cnt = sum(int(a.shape[0]) for a in rb.times.get(cid, []))
        prev = infos.get(c.topic)
        infos[c.topic] = TopicInfo(c.topic, c.msgtype, cnt + (prev.count if prev else 0), c.md5sum)
    total = sum(i.count for i in infos.values())

    nav_topic = topics.navigation
    if nav_topic not in infos or infos[nav_topic].count == 0:
        cands = [k for k, i in infos.items()
                 if i.msgtype.endswith("/NavSts") and i.count > 0 and k != topics.ground_truth]
        if len(cands) == 1 and not navigation_topic:
            warnings.append(f"navigation topic {nav_topic} not in the bag; using {cands[0]} (the only NavSts topic)")
            nav_topic = cands[0]
        else:
            listing = ", ".join(f"{k} ({i.msgtype or '?'}, {i.count})" for k, i in sorted(infos.items())) or "none"
            more = f"; NavSts topics: {', '.join(cands)} (choose one with --navigation-topic)" if cands else ""
            cut = f" ({rb.problem})" if rb.problem else ""
            raise BagError(f"bag {p} has no navigation messages on {nav_topic}{cut}; its topics: {listing}{more}")

    def bar_for(n: int, desc: str) -> Any:
        return _bar_factory(n, show and total > 200_000, desc)

    def get(topic: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[Conn]]:
        tn, s, ln, cs = _topic_messages(rb, topic)
        return tn.astype(np.float64) * 1e-9, s, ln, cs

    try:
        bar = bar_for(total, "decoding")
        t, s, ln, cs = get(nav_topic)
        nav = decode_navsts(rb.buf, s, ln, t, cs[0], rb.raw)
        if bar is not None:
            bar.update(len(t))
        gt = None
        if topics.ground_truth != nav_topic and topics.ground_truth in infos:
            t, s, ln, cs = get(topics.ground_truth)
            if cs:
                gt = decode_navsts(rb.buf, s, ln, t, cs[0], rb.raw)
        sp = None
        t, s, ln, cs = get(topics.thruster_setpoints)
        if cs:
            sp = decode_setpoints(rb.buf, rb.raw, s, ln, t, cs[0])
        prog = None
        t, s, ln, cs = get(topics.mission_progress)
        if cs:
            prog = decode_progress(decode_strings(rb.buf, rb.raw, s, ln, cs[0]), t, warnings)
        xte = yawd = None
        t, s, ln, cs = get(topics.cross_track_error)
        if cs:
            xte = decode_float64(rb.buf, s, ln, t, topics.cross_track_error, warnings)
        t, s, ln, cs = get(topics.desired_yaw)
        if cs:
            yawd = decode_float64(rb.buf, s, ln, t, topics.desired_yaw, warnings)
        joy = None
        t, s, ln, cs = get(topics.joy)
        if cs:
            joy = decode_joy(rb.raw, s, ln, t, cs[0])
        wps = None
        t, s, ln, cs = get(topics.path)
        if cs:
            msgs = decode_generic(rb.raw, s[-1:], ln[-1:], cs[0])
            wps = np.array([[q.pose.position.x, q.pose.position.y, q.pose.position.z] for q in msgs[0].poses],
                           dtype=float).reshape(-1, 3)
        mission_json = None
        t, s, ln, cs = get(topics.mission)
        if cs:
            texts = decode_strings(rb.buf, rb.raw, s[-1:], ln[-1:], cs[0])
            mission_json = texts[0] if texts else None
        if bar is not None:
            bar.update(total - len(nav))
            bar.close()
    except BagError as exc:
        if rb.problem:
            raise BagError(f"bag {p}: {rb.problem}; and then: {exc}") from None
        raise

    data = TrialData(nav, gt, sp, prog, xte, yawd, joy, wps, mission_json, str(p), nav_topic, infos, total,
                     bool(rb.problem), warnings)
    if rb.problem:
        tn = f"t={nav.t[-1]:.3f} s (bag time; {nav.t[-1] - nav.t[0]:.1f} s after its first)" if len(nav) else "nothing"
        msg = (f"bag {p}: {rb.problem}. Recovered by a sequential scan: {total:,} messages in "
               f"{rb.bytes_read:,} of {p.stat().st_size:,} bytes; "
               f"navigation read up to {tn} ({len(nav):,} messages)").replace(",", " ")
        if not recover:
            raise BagError(msg + ". Pass --recover (g500 analyse, g500 identify; recover=True) to use the part before the damage.",
                           partial=data)
        warnings.append(msg)
    return data
