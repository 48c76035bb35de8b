"""Two "hosts" on one machine: two network namespaces joined by a veth pair with their own
addresses (``ip netns``, root only). Everything made here is removed on exit.

:func:`two_hosts` yields a :class:`TwoHosts`; :func:`unavailable` says why namespaces cannot be
made here (for ``pytest.skip``), or None.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass


def _ip(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=20, check=check)


@dataclass(frozen=True)
class Host:
    """One namespace: its name, its end of the veth pair and its address."""

    netns: str
    link: str
    address: str

    def argv(self, *argv: str) -> list[str]:
        """``argv`` run inside this namespace."""
        return ["ip", "netns", "exec", self.netns, *argv]


@dataclass(frozen=True)
class TwoHosts:
    """The controller's host and the cell's host."""

    controller: Host
    cell: Host

    def link_down(self) -> None:
        """Cut the link (both ends down)."""
        for host in (self.controller, self.cell):
            _ip("-n", host.netns, "link", "set", host.link, "down")

    def link_up(self) -> None:
        """Restore the link."""
        for host in (self.controller, self.cell):
            _ip("-n", host.netns, "link", "set", host.link, "up")


def unavailable() -> str | None:
    """Why two namespaces cannot be made here, or None."""
    if shutil.which("ip") is None:
        return "no `ip` command (iproute2)"
    if os.geteuid() != 0:
        return "network namespaces need root"
    probe = f"oc-probe-{os.getpid()}"
    made = _ip("netns", "add", probe, check=False)
    if made.returncode != 0:
        return f"`ip netns add` failed: {made.stderr.strip()}"
    _ip("netns", "del", probe, check=False)
    return None


@contextmanager
def two_hosts(tag: str | None = None) -> Iterator[TwoHosts]:
    """Namespaces ``oc-ctl-<tag>`` and ``oc-cell-<tag>`` (tag: this pid) on 10.231.<n>.0/24,
    joined by a veth pair with multicast on (DDS discovery uses it on ``SUBNET``)."""
    tag = tag or str(os.getpid())
    n = int(tag) % 250 + 1 if tag.isdigit() else 7
    ctl = Host(f"oc-ctl-{tag}", f"vc{tag}"[:15], f"10.231.{n}.1")
    cell = Host(f"oc-cell-{tag}", f"vl{tag}"[:15], f"10.231.{n}.2")
    made: list[str] = []
    try:
        for host in (ctl, cell):
            _ip("netns", "add", host.netns)
            made.append(host.netns)
            _ip("-n", host.netns, "link", "set", "lo", "up")
        _ip("link", "add", ctl.link, "netns", ctl.netns, "type", "veth", "peer", "name",
            cell.link, "netns", cell.netns)  # fmt: skip
        for host in (ctl, cell):
            _ip("-n", host.netns, "addr", "add", f"{host.address}/24", "dev", host.link)
            _ip("-n", host.netns, "link", "set", host.link, "multicast", "on", "up")
        yield TwoHosts(ctl, cell)
    finally:
        for name in made:  # deleting a namespace deletes its end of the veth pair, and the pair
            _ip("netns", "del", name, check=False)
