"""Fault matrix: damaged bags (issue 8, SPEC section 8).

Truncated and corrupt bags given to ``g500 analyse`` / ``g500 identify`` exit with status 2
and a one-line ``g500 <cmd>: error: ...`` message, never a traceback. (The bad-parameter
matrix lives in ``test/unit/params/test_bad_parameters.py``.)
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from g500_onshore.cli import main
from g500_onshore.records import Command, NavSample
from g500_onshore.trials.bagio import BagWriter

# --------------------------------------------------------------------------- bags

@pytest.fixture(scope="module")
def good_bag(tmp_path_factory) -> bytes:
    p = tmp_path_factory.mktemp("bags") / "ok.bag"
    with BagWriter(p) as w:
        w.path(1000.0, [(0.0, 0.0, 4.0), (100.0, 0.0, 4.0)])
        for i in range(1200):
            t = 1000.0 + 0.05 * i
            w.nav(t, NavSample(t, 0.025 * i, 0.1 * math.sin(i / 20), 4.0, 0.0, u=0.5, latitude=41.7, longitude=3.0))
            if i % 2 == 0:
                w.setpoints(t, Command(t, (-0.3, -0.3, 0.0, 0.0, 0.0), "girona500/base_link", "autonomy"))
    return p.read_bytes()


def _damaged(raw: bytes, kind: str, seed: int = 0) -> bytes:
    rng = np.random.default_rng(seed)
    n = len(raw)
    if kind.startswith("truncated-"):
        return raw[: int(n * float(kind.split("-")[1]) / 100)]
    if kind == "empty":
        return b""
    if kind == "header-only":
        return raw[:13]
    if kind == "garbage":
        return rng.integers(0, 256, 20000, dtype=np.uint8).tobytes()
    if kind == "text":
        return b"this is not a bag\n" * 100
    if kind.startswith("corrupt-"):
        # a record header near that fraction of the file overwritten (from the length of
        # its "op=" field on): a structural corruption a reader must detect
        b = bytearray(raw)
        pos = raw.find(b"op=", int(n * float(kind.split("-")[1]) / 100)) - 4
        b[pos:pos + 64] = b"\xff" * 64
        return bytes(b)
    raise AssertionError(kind)


DAMAGE = ["truncated-0.1", "truncated-1", "truncated-10", "truncated-50", "truncated-90", "truncated-99.9", "empty",
          "header-only", "garbage", "text", "corrupt-0", "corrupt-30", "corrupt-70", "corrupt-99.5"]


@pytest.mark.parametrize("command", ["analyse", "identify"])
@pytest.mark.parametrize("kind", DAMAGE)
def test_damaged_bag_exit_2_clear_message(tmp_path, capsys, good_bag, command, kind):
    p = tmp_path / f"{kind}.bag"
    p.write_bytes(_damaged(good_bag, kind))
    rc = main([command, str(p)])
    out, err = capsys.readouterr()
    print(f"\n[bag {command} {kind}] rc={rc}: {err.strip()[:160]}")
    assert rc == 2
    assert err.startswith(f"g500 {command}: error: ") and "Traceback" not in err + out
    assert len(err.strip().splitlines()) <= 3


@pytest.mark.parametrize("command", ["analyse", "identify"])
def test_missing_or_directory_bag(tmp_path, capsys, command):
    for arg in (tmp_path / "nope.bag", tmp_path):
        rc = main([command, str(arg)])
        out, err = capsys.readouterr()
        assert rc == 2 and err.startswith(f"g500 {command}: error: ") and "Traceback" not in err, err


def test_truncated_bag_recovers_on_request(tmp_path, capsys, good_bag):
    p = tmp_path / "t.bag"
    p.write_bytes(_damaged(good_bag, "truncated-50"))
    rc = main(["analyse", str(p), "--recover", "--json"])
    out, err = capsys.readouterr()
    import json
    d = json.loads(out)
    print(f"\n[bag analyse truncated-50 --recover] rc={rc}, {d['samples']} navigation samples recovered")
    assert rc == 0 and 0 < d["samples"] < 1200


@pytest.mark.parametrize("seed", range(6))
def test_payload_corruption_never_crashes(tmp_path, capsys, good_bag, seed):
    """Bytes flipped anywhere (ROS 1 bags carry no checksum, so damage inside a message's
    payload cannot always be detected): analyse exits 0 or 2, never with a traceback."""
    rng = np.random.default_rng(seed)
    b = bytearray(good_bag)
    for pos in rng.integers(4200, len(b), 20):
        b[pos] ^= 0xFF
    p = tmp_path / "flip.bag"
    p.write_bytes(bytes(b))
    rc = main(["analyse", str(p), "--json"])
    out, err = capsys.readouterr()
    print(f"\n[bag analyse 20 flipped bytes, seed {seed}] rc={rc} {err.strip()[:120]}")
    assert rc in (0, 2) and "Traceback" not in err
    assert (rc == 0) == bool(out.strip())
