"""HIL support: eps-sim started on vcan0 and the host end of the protocol on it (imported by
conftest.py and the tests; its own module name so it does not clash with tests/python)."""
from __future__ import annotations

import os
import pathlib
import re
import subprocess
import time

import can

from sat_tools.host.ecu import Ecu, open_bus
from sat_tools.spec import can as proto

ROOT = pathlib.Path(__file__).resolve().parents[2]
EPS_SIM = pathlib.Path(os.environ.get("SAT_EPS_SIM", ROOT / "build" / "host" / "firmware" / "eps-sim"))
CHANNEL = os.environ.get("SAT_HIL_CHANNEL", "vcan0")

# eps-sim's last line on stderr (firmware/port/linux/main.c), e.g.
#   eps-sim: stopped after 812 ticks: 5 SAT_TORQUE, 0 SAT_PARAM_ACK, 9 SAT_STATUS sent;
#   e2e_errors 0, overload_drops 0, lost 0, ..., tx_full 0, tx_errors 0
STOP_PREFIX = "eps-sim: stopped after "
STOP_COUNTERS = ("ticks", "SAT_TORQUE", "SAT_PARAM_ACK", "SAT_STATUS", "e2e_errors",
                 "overload_drops", "lost", "overruns", "max_exec_us", "rx_errors", "bus_errors",
                 "rx_overflows", "bus_off_events", "bus_restarts", "bus_off", "tx_full",
                 "tx_errors", "clock_faults", "activations")
_STOP_HEAD = re.compile(r"eps-sim: stopped after (\d+) ticks: (.*)")
_SENT_ITEM = re.compile(r"(\d+) (SAT_[A-Z_]+)(?: sent)?")
_NAMED_ITEM = re.compile(r"([a-z][a-z0-9_]*) (\d+)")


def parse_stop_line(stderr: str) -> dict[str, int]:
    """eps-sim's counters from its stop line on stderr, as {name: value}: "ticks", the frames
    sent by name ("SAT_TORQUE", "SAT_PARAM_ACK", "SAT_STATUS") and every "name value" item
    after the ';' (e2e_errors, ..., tx_errors). Other lines are ignored (the last stop line
    counts); counters it does not know yet are kept. Raises ValueError, quoting the line (or
    all of stderr when there is none), when there is no stop line, an item does not parse, a
    name repeats or one of STOP_COUNTERS is missing, so that a changed format fails loudly
    instead of reading as zeros."""
    lines = [ln.strip() for ln in stderr.splitlines() if ln.strip().startswith(STOP_PREFIX)]
    if not lines:
        raise ValueError(f"no '{STOP_PREFIX}...' line in eps-sim's stderr:\n{stderr}")
    line = lines[-1]
    head = _STOP_HEAD.fullmatch(line)
    if head is None:
        raise ValueError(f"eps-sim's stop line does not parse: {line!r}")
    out = {"ticks": int(head.group(1))}
    sent, sep, named = head.group(2).partition(";")
    items = [(_SENT_ITEM, i) for i in sent.split(",")] + \
            ([(_NAMED_ITEM, i) for i in named.split(",")] if sep else [])
    for pattern, item in items:
        m = pattern.fullmatch(item.strip())
        if m is None:
            raise ValueError(f"item {item.strip()!r} of eps-sim's stop line does not parse: {line!r}")
        name, value = (m.group(2), m.group(1)) if pattern is _SENT_ITEM else m.groups()
        if name in out:
            raise ValueError(f"{name} twice in eps-sim's stop line: {line!r}")
        out[name] = int(value)
    missing = [k for k in STOP_COUNTERS if k not in out]
    if missing:
        raise ValueError(f"eps-sim's stop line lacks {', '.join(missing)}: {line!r}")
    return out


class Sim:
    """One eps-sim process and an Ecu (one set of E2E counters) talking to it."""

    def __init__(self, *options: str):
        self.proc = subprocess.Popen([str(EPS_SIM), "--can", CHANNEL, *options],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self._stopped: tuple[int, str] | None = None
        self.bus = open_bus("socketcan", CHANNEL)
        self.ecu = Ecu(self.bus)
        # ready when its first SAT_STATUS arrives (sent from start, every 100 ms)
        try:
            self.ecu.wait_for(proto.ID_STATUS, lambda s: True, 5.0, "first SAT_STATUS")
        except Exception:
            self.stop()
            raise

    def drain(self) -> None:
        """Discards what the socket has queued (old status frames, stray answers)."""
        while self.ecu.receive(timeout=0.0) is not None:
            pass

    def status(self, timeout: float = 1.0) -> dict:
        """The next SAT_STATUS sent from now on (not an old one from the socket's queue)."""
        self.drain()
        return self.ecu.wait_for(proto.ID_STATUS, lambda s: True, timeout, "SAT_STATUS")

    def clear_socket_error(self, tries: int = 5) -> None:
        """Takes the error a socket is left with when its interface went down: the kernel
        reports ENETDOWN once, to the socket's next read or write (python-can raises
        CanOperationError), even after the interface is up again."""
        for _ in range(tries):
            try:
                self.bus.recv(timeout=0.0)
                return
            except can.CanOperationError:
                continue

    def stop(self) -> tuple[int, str]:
        """Stops eps-sim (SIGTERM) once: (exit status, stderr); later calls return the same."""
        if self._stopped is None:
            self.bus.shutdown()
            if self.proc.poll() is None:
                self.proc.terminate()
            try:
                _, err = self.proc.communicate(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                _, err = self.proc.communicate()
            self._stopped = (self.proc.returncode, err)
        return self._stopped

    def stop_counters(self) -> dict[str, int]:
        """Stops eps-sim and returns the counters of its stop line (parse_stop_line)."""
        code, err = self.stop()
        if code != 0:
            raise AssertionError(f"eps-sim exited {code}: {err}")
        return parse_stop_line(err)


def sat_host(*args: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """The checkout's `sat-host` on CHANNEL (socketcan) as a user runs it, from the checkout;
    prints how long it took (each start imports python-can and cantools: ~12 s in the TCG VM)."""
    # the VM's root filesystem is read-only: matplotlib's cache goes to build/ (kept between runs)
    env = {**os.environ, "MPLCONFIGDIR": str(ROOT / "build" / "matplotlib")}
    t0 = time.monotonic()
    r = subprocess.run([str(ROOT / ".venv" / "bin" / "sat-host"), "--interface", "socketcan",
                        "--channel", CHANNEL, *map(str, args)], capture_output=True, text=True,
                       timeout=timeout, cwd=ROOT, env=env)
    print(f"sat-host {args[0]}: {time.monotonic() - t0:.1f} s")
    return r
