#!/usr/bin/env python3
"""Issue 21's lockstep bar: the mission rostests N times in a row (default 10), with a CPU hog
beside them (``--hog 2``: two busy loops started by test/test_rostests.py's fixture).

A run fails on any stale or future-stamped navigation rejection (mission_test.py asserts it on
the bridge's /diagnostics counters), on a safety stop or on a missed bar. Prints one line per
run and a summary; exit status 1 when any run failed.

    python tools/mission_repeat.py --runs 10 --hog 2 -k "mission_harsh or mission_paper"
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--hog", type=int, default=2, help="busy processes beside each rostest")
    ap.add_argument("-k", default="mission_harsh or mission_paper", help="pytest -k expression")
    args = ap.parse_args(argv)
    env = dict(os.environ, G500_CPU_HOG=str(args.hog))
    failed = 0
    for i in range(1, args.runs + 1):
        t0 = time.monotonic()
        p = subprocess.run([sys.executable, "-m", "pytest", "-m", "rostest", "test", "--ignore=test/unit",
                            "-k", args.k, "-p", "no:xdist", "-q", "-s"], cwd=ROOT, env=env,
                           capture_output=True, text=True)
        results = re.findall(r"MISSION_RESULT [^\n]*", p.stdout)
        ok = p.returncode == 0
        failed += not ok
        print(f"run {i}: {'ok' if ok else 'FAILED'} in {time.monotonic() - t0:.0f} s wall; "
              + " | ".join(r.split(" ", 1)[1][:90] for r in results), flush=True)
        if not ok:
            print("\n".join(l for l in p.stdout.splitlines() if "rejected" in l or "Error" in l)[:3000])
    print(f"{args.runs - failed} of {args.runs} runs passed (CPU hog: {args.hog} busy processes)")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
