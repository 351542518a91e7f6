#!/usr/bin/env python3
"""Two network namespaces, "vehicle" and "shore", joined by a veth pair (test/test_netns.py).

Everything is made by this module and removed by it: the namespaces are named after the
creating process (``g500veh-<pid>``, ``g500shore-<pid>``), the veth ends ``g5v<pid>`` and
``g5s<pid>`` (Linux allows 15 characters), the addresses ``10.254.<pid % 250>.1/30``
(vehicle) and ``.2/30`` (shore) exist only inside those two namespaces. Deleting a namespace
deletes its veth end, and with it the pair.

``Link.impair("delay 75ms 25ms loss 2.5%")`` puts a ``tc netem`` qdisc on the egress of both
ends, so each direction gets the delay, jitter and loss. A step the machine does not permit
raises :class:`LinkUnavailable` with the reason (the test skips with it).

Also a small command line for trying the link by hand::

    netns_link.py up [--netem "delay 75ms 25ms loss 2.5%"]   # prints the names, keeps them
    netns_link.py down PID                                     # removes what `up` made for PID
"""
from __future__ import annotations

import argparse
import gzip
import os
import platform
import shutil
import subprocess
import sys
from dataclasses import dataclass, field

__all__ = ["Link", "LinkUnavailable", "netem_hint"]


class LinkUnavailable(RuntimeError):
    """A step of building the link is not permitted or not supported here (the reason)."""


def _run(argv: list[str], timeout: float = 10.0) -> subprocess.CompletedProcess:
    return subprocess.run(argv, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)


def netem_hint() -> str:
    """Why ``tc ... netem`` may fail: the kernel's configuration and module tree, when readable."""
    rel = platform.release()
    parts = []
    try:
        with gzip.open("/proc/config.gz", "rt") as f:
            cfg = f.read()
        if "CONFIG_NET_SCH_NETEM=y" in cfg:
            parts.append("kernel has CONFIG_NET_SCH_NETEM=y")
        elif "CONFIG_NET_SCH_NETEM=m" in cfg:
            parts.append("kernel builds netem as a module (CONFIG_NET_SCH_NETEM=m): "
                         "`modprobe sch_netem` would load it")
        else:
            parts.append("kernel built without netem (CONFIG_NET_SCH_NETEM is not set)")
    except OSError:
        parts.append("kernel configuration not readable (/proc/config.gz)")
    if not os.path.isdir(f"/lib/modules/{rel}"):
        parts.append(f"no module tree /lib/modules/{rel}, so sch_netem cannot be loaded")
    return f"kernel {rel}: " + "; ".join(parts)


@dataclass
class Link:
    """The two namespaces and the veth pair of one owner id (default: this process)."""

    owner: int = field(default_factory=os.getpid)
    created: list[str] = field(default_factory=list)
    impairment: str = ""

    @property
    def vehicle_ns(self) -> str:
        return f"g500veh-{self.owner}"

    @property
    def shore_ns(self) -> str:
        return f"g500shore-{self.owner}"

    @property
    def vehicle_if(self) -> str:
        return f"g5v{self.owner}"

    @property
    def shore_if(self) -> str:
        return f"g5s{self.owner}"

    @property
    def subnet(self) -> int:
        return self.owner % 250

    @property
    def vehicle_ip(self) -> str:
        return f"10.254.{self.subnet}.1"

    @property
    def shore_ip(self) -> str:
        return f"10.254.{self.subnet}.2"

    # ------------------------------------------------------------------ building
    def _step(self, what: str, argv: list[str]) -> None:
        p = _run(argv)
        if p.returncode != 0:
            raise LinkUnavailable(f"{what} failed (`{' '.join(argv)}` exit {p.returncode}: "
                                  f"{(p.stderr or p.stdout).strip()})")

    def up(self) -> "Link":
        """Create the namespaces, the veth pair, the addresses; bring lo and the pair up."""
        if sys.platform != "linux":
            raise LinkUnavailable(f"network namespaces are Linux only (this is {sys.platform})")
        if os.geteuid() != 0:
            raise LinkUnavailable("creating network namespaces needs root (CAP_NET_ADMIN and CAP_SYS_ADMIN); "
                                  f"running as uid {os.geteuid()}")
        for tool in ("ip", "tc"):
            if shutil.which(tool) is None:
                raise LinkUnavailable(f"`{tool}` not found (Debian package iproute2)")
        for ns in (self.vehicle_ns, self.shore_ns):
            self._step("`ip netns add` (creating a network namespace)", ["ip", "netns", "add", ns])
            self.created.append(ns)
        self._step("creating a veth pair", ["ip", "link", "add", self.vehicle_if, "type", "veth",
                                            "peer", "name", self.shore_if])
        try:
            self._step("moving the veth end into the vehicle namespace",
                       ["ip", "link", "set", self.vehicle_if, "netns", self.vehicle_ns])
            self._step("moving the veth end into the shore namespace",
                       ["ip", "link", "set", self.shore_if, "netns", self.shore_ns])
        except LinkUnavailable:
            _run(["ip", "link", "del", self.vehicle_if])   # still in the root namespace: ours, by name
            raise
        for ns, dev, ip in ((self.vehicle_ns, self.vehicle_if, self.vehicle_ip),
                            (self.shore_ns, self.shore_if, self.shore_ip)):
            self._step(f"address on {dev}", ["ip", "-n", ns, "addr", "add", f"{ip}/30", "dev", dev])
            self._step(f"bringing {dev} up", ["ip", "-n", ns, "link", "set", dev, "up"])
            self._step(f"bringing lo up in {ns}", ["ip", "-n", ns, "link", "set", "lo", "up"])
        return self

    def impair(self, netem: str) -> None:
        """``tc qdisc add dev <end> root netem <netem>`` on both ends (each direction)."""
        for ns, dev in ((self.vehicle_ns, self.vehicle_if), (self.shore_ns, self.shore_if)):
            argv = ["ip", "netns", "exec", ns, "tc", "qdisc", "add", "dev", dev, "root", "netem", *netem.split()]
            p = _run(argv)
            if p.returncode != 0:
                raise LinkUnavailable(f"tc netem unavailable: `{' '.join(argv[4:])}` failed "
                                      f"({(p.stderr or p.stdout).strip()}); {netem_hint()}")
        self.impairment = netem

    def qdiscs(self) -> str:
        out = []
        for ns, dev in ((self.vehicle_ns, self.vehicle_if), (self.shore_ns, self.shore_if)):
            p = _run(["ip", "netns", "exec", ns, "tc", "qdisc", "show", "dev", dev])
            out.append(f"{ns}/{dev}: {p.stdout.strip()}")
        return "; ".join(out)

    # ------------------------------------------------------------------ using
    def argv(self, ns: str, argv: list[str]) -> list[str]:
        """``argv`` run inside ``ns`` (``ip netns exec`` execs it: the PID is the command's)."""
        return ["ip", "netns", "exec", ns, *argv]

    def pids(self, ns: str) -> list[int]:
        p = _run(["ip", "netns", "pids", ns])
        return [int(x) for x in p.stdout.split() if x.isdigit()] if p.returncode == 0 else []

    # ------------------------------------------------------------------ teardown
    def down(self) -> list[str]:
        """Delete the namespaces this object created (and so the veth pair); returns problems."""
        problems = []
        for ns in reversed(self.created):
            p = _run(["ip", "netns", "del", ns])
            if p.returncode != 0:
                problems.append(f"ip netns del {ns}: {(p.stderr or p.stdout).strip()}")
        self.created.clear()
        return problems


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    u = sub.add_parser("up")
    u.add_argument("--netem", default="", help='e.g. "delay 75ms 25ms loss 2.5%%"')
    d = sub.add_parser("down")
    d.add_argument("owner", type=int)
    a = ap.parse_args(argv)
    if a.cmd == "up":
        link = Link()
        try:
            link.up()
            if a.netem:
                link.impair(a.netem)
        except LinkUnavailable as exc:
            link.down()
            print(f"unavailable: {exc}", file=sys.stderr)
            return 3
        print(f"owner {link.owner}: {link.vehicle_ns} {link.vehicle_if} {link.vehicle_ip} <-> "
              f"{link.shore_ns} {link.shore_if} {link.shore_ip}; {link.qdiscs()}")
        return 0
    link = Link(owner=a.owner, created=[Link(owner=a.owner).vehicle_ns, Link(owner=a.owner).shore_ns])
    problems = link.down()
    print("\n".join(problems) or "removed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
