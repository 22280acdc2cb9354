"""HIL fault injection on vcan0: CAN error frames, the interface going down and up, a host that
falls silent, and bursts at and beyond the per-tick limit. Every case checks three things:

- no accepted command is lost within the per-tick limit: every SAT_SLIP_CMD sent while the
  bus is up gets its SAT_TORQUE with the right seq, correct against the double reference
  (sat_tools.host.sweep.rule's acceptance rule, as test_hil.py's sweeps), and eps-sim's stop line
  agrees: SAT_TORQUE sent = answers the host accepted, commands = SAT_TORQUE + overload_drops;
- the fault is counted, in eps-sim's stop line on stderr (hilsim.parse_stop_line), and
  nothing else is;
- when the fault ends eps-sim is back to NORMAL (SAT_STATUS state 1) and answering.

What vcan can inject (probed in the VM, Debian kernel 6.1): an error frame a user socket
writes (can_id with CAN_ERR_FLAG, 8 data bytes; python-can's is_error_frame=True) is looped
back by the CAN core to every other socket on vcan0 whose CAN_RAW_ERR_FILTER has one of its
class bits, as a controller's would be. So eps-sim sees injected bus errors, BUSOFF,
RESTARTED and controller overflows; LOSTARB and TRX are not in its error filter and never
reach it. Nothing on vcan is really off the bus: frames still flow between BUSOFF and
RESTARTED. The error-frame cases check this delivery first (raw sockets, no eps-sim) and skip
with the reason where a kernel does not deliver them.

Taking vcan0 down: every write fails with ENETDOWN (eps-sim: tx_errors, one per frame due),
and each socket on it is left with one pending ENETDOWN, reported to its next read or write
only, even after the interface is up again. eps-sim's tick reads before it writes, so its next
tick's read takes it: rx_errors 1 per outage (a write would take it only if the kernel set it
in the microseconds between a tick's last read and a SAT_STATUS write). After `ip link set
up` the same sockets work again.

One eps-sim per test (fresh counters; two on one bus would interleave them). Under TCG
nothing here relies on a sleep being long enough: waits poll for the frame they need, with
generous limits."""
from __future__ import annotations

import select
import shutil
import socket
import struct
import subprocess
import time

import can
import numpy as np
import pytest

from hilsim import CHANNEL
from sat_tools.host.ecu import Ecu
from sat_tools.host.sweep import rule as sweep_rule
from sat_tools.spec import can as proto
from test_hil import VI3

# linux/can/error.h: error classes (can_id bits) and the detail bytes used here
ERR_TX_TIMEOUT, ERR_LOSTARB, ERR_CRTL, ERR_PROT, ERR_TRX = 0x001, 0x002, 0x004, 0x008, 0x010
ERR_ACK, ERR_BUSOFF, ERR_BUSERROR, ERR_RESTARTED = 0x020, 0x040, 0x080, 0x100
CRTL_RX_OVERFLOW, CRTL_TX_OVERFLOW, CRTL_TX_WARNING, CRTL_RX_PASSIVE = 0x01, 0x02, 0x08, 0x10
PROT_BIT, PROT_FORM, PROT_STUFF = 0x01, 0x02, 0x04
TRX_CANH_NO_WIRE = 0x04
CAN_ERR_FLAG = 0x20000000
CAN_RAW_ERR_FILTER = 2  # linux/can/raw.h (the socket module has no name for it)

# the fault counters of the stop line, all 0 unless a case expects otherwise
FAULTS = ("e2e_errors", "overload_drops", "lost", "rx_errors", "bus_errors", "rx_overflows",
          "bus_off_events", "bus_restarts", "bus_off", "tx_full", "tx_errors")

# error frames the port reports as bus errors (EPS_PORT_RX_BUS_ERROR): every subscribed class
# but bus-off, restart and a controller overflow
BUS_ERRORS = [
    (ERR_PROT | ERR_BUSERROR, bytes([0, 0, PROT_STUFF, 0x0E, 0, 0, 0, 0])),
    (ERR_PROT, bytes([0, 0, PROT_BIT, 0x08, 0, 0, 0, 0])),
    (ERR_ACK, bytes(8)),
    (ERR_BUSERROR, bytes(8)),
    (ERR_TX_TIMEOUT, bytes(8)),
    (ERR_CRTL, bytes([0, CRTL_RX_PASSIVE, 0, 0, 0, 0, 0, 0])),
    (ERR_CRTL, bytes([0, CRTL_TX_WARNING, 0, 0, 0, 0, 0, 0])),
    (ERR_PROT, bytes([0, 0, PROT_FORM, 0x18, 0, 0, 0, 0])),
]
LONG_PERIOD_S = 0.1  # --period-us 100000: a burst sent right after a tick lands in the next


def _error_frame(cls: int, data: bytes = bytes(8)) -> can.Message:
    return can.Message(is_error_frame=True, arbitration_id=cls, data=data, dlc=8,
                       is_extended_id=False)


@pytest.fixture(scope="module")
def error_frames_reach_other_sockets():
    """Skips the test unless vcan0 delivers an error frame a socket writes to another socket
    that subscribed its class (raw sockets; TRX, a class eps-sim does not subscribe)."""
    rx = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    tx = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    try:
        rx.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER, b"")  # no data frames
        rx.setsockopt(socket.SOL_CAN_RAW, CAN_RAW_ERR_FILTER, struct.pack("=I", ERR_TRX))
        rx.bind((CHANNEL,))
        tx.bind((CHANNEL,))
        frame = struct.pack("=IB3x8s", CAN_ERR_FLAG | ERR_TRX, 8,
                            bytes([0, 0, 0, 0, TRX_CANH_NO_WIRE, 0, 0, 0]))
        try:
            tx.send(frame)
        except OSError as exc:
            pytest.skip(f"{CHANNEL} refuses an error frame written by a socket: {exc}")
        if not select.select([rx], [], [], 5.0)[0]:
            pytest.skip(f"{CHANNEL} does not deliver error frames written by a socket to other "
                        "sockets (this kernel's vcan): error frames cannot be injected")
        can_id = struct.unpack("=I", rx.recv(16)[:4])[0]
        if can_id != CAN_ERR_FLAG | ERR_TRX:
            pytest.skip(f"{CHANNEL} delivered error frame id {can_id:#x}, not the one written")
    finally:
        rx.close()
        tx.close()


class Traffic:
    """The host's side of one case: commands sent and checked as their answers come, every
    frame received with the kernel's timestamp (time of sending on vcan), tallies for the
    stop line. Commands alternate models 0 and 1 on set 0 (VI-3) over -20..20 deg."""

    def __init__(self, sim):
        self.sim = sim
        self.seq = 0
        self.outstanding: dict[int, tuple[int, int, int]] = {}  # seq -> (model, fl, fr)
        self.answered: list[tuple[float, int]] = []  # (kernel timestamp, seq)
        self.mismatches: list[str] = []
        self.unexpected: list[dict] = []
        self.statuses: list[tuple[float, dict]] = []
        self.cmds_sent = 0   # every SAT_SLIP_CMD the Ecu sent, its synchronising one too
        self.torques_in = 0  # every SAT_TORQUE the host accepted, wherever it was read
        self.last_send = time.time()
        ecu_send = sim.ecu.send

        def counting_send(name, **signals):
            if name == "SAT_SLIP_CMD":
                self.cmds_sent += 1
            ecu_send(name, **signals)
            self.last_send = time.time()

        sim.ecu.send = counting_send  # Ecu.sync sends through it as well
        sim.ecu.listeners.append(self._count)

    def _count(self, frame_id, signals, t):
        if frame_id == proto.ID_TORQUE:
            self.torques_in += 1

    # --- sending --------------------------------------------------------------------------
    def command(self) -> int:
        seq = self.seq
        self.seq = (seq + 1) % 250  # 255 is the Ecu's synchronising seq
        assert seq not in self.outstanding, f"seq {seq} reused while its answer is due"
        model = seq % 2
        fl = (seq * 7919) % 40001 - 20000
        fr = -(fl // 3) + 1234
        self.sim.ecu.send("SAT_SLIP_CMD", model=model, slip_fl=fl, slip_fr=fr, param_set=0, seq=seq)
        self.outstanding[seq] = (model, fl, fr)
        return seq

    def error(self, cls: int, data: bytes = bytes(8)) -> None:
        self.sim.ecu.send_raw(_error_frame(cls, data))
        self.last_send = time.time()

    # --- receiving ------------------------------------------------------------------------
    def pump(self, timeout: float):
        got = self.sim.ecu.receive(timeout=max(0.0, timeout))
        if got is None:
            return None
        frame_id, s, _ = got
        stamp = self.sim.ecu.last_bus_timestamp
        if frame_id == proto.ID_TORQUE and s["seq"] != Ecu.SYNC_SEQ:
            self._answer(s, stamp)
        elif frame_id == proto.ID_STATUS:
            self.statuses.append((stamp, s))
        return frame_id, s, stamp

    def _answer(self, s, stamp):
        want = self.outstanding.pop(s["seq"], None)
        if want is None:
            self.unexpected.append(s)
            return
        self.answered.append((stamp, s["seq"]))
        model, fl, fr = want
        exp = sweep_rule.expectation(VI3, model)
        torque_nm, oor = exp.curve(np.array([fl, fr], dtype=float) / 1000.0)
        for i, (wheel, slip) in enumerate((("fl", fl), ("fr", fr))):
            pt = sweep_rule.Point(0, model, wheel, slip, result=s["result"],
                                  torque_code=s[f"torque_{wheel}"], range_flag=s[f"range_{wheel}"],
                                  degraded=s["degraded"], expected_result=int(exp.result),
                                  ref_mNm=float(torque_nm[i]) * 1000.0,
                                  expected_range=int(bool(oor[i])), tolerance_mNm=exp.tolerance_mNm)
            if pt.mismatch is not None:
                self.mismatches.append(f"seq {s['seq']} model {model} {wheel} {slip} mdeg: {pt.mismatch}")

    def collect(self, timeout: float = 10.0) -> None:
        """Waits for the answer of every command outstanding."""
        deadline = time.monotonic() + timeout
        while self.outstanding and (left := deadline - time.monotonic()) > 0:
            self.pump(left)
        assert not self.outstanding, f"no SAT_TORQUE for seq {sorted(self.outstanding)} in {timeout:g} s"
        assert not self.mismatches, self.mismatches

    def burst_answers(self, seqs: list[int], timeout: float = 10.0) -> list[tuple[float, int]]:
        """Waits until eps-sim has surely read a burst that ended at self.last_send (two
        SAT_STATUS stamped after it: the second one's tick started after the burst), then
        returns the answers of seqs that came, forgetting the rest."""
        after = self.last_send
        deadline = time.monotonic() + timeout
        while sum(ts > after for ts, _ in self.statuses) < 2:
            assert (left := deadline - time.monotonic()) > 0, "eps-sim sent no SAT_STATUS"
            self.pump(left)
        for q in seqs:
            self.outstanding.pop(q, None)
        assert not self.mismatches, self.mismatches
        return sorted(a for a in self.answered if a[1] in seqs)

    def status(self, after: float | None = None, timeout: float = 10.0) -> tuple[float, dict]:
        """The next SAT_STATUS stamped after `after` (default: from now on)."""
        after = time.time() if after is None else after
        deadline = time.monotonic() + timeout
        seen = len(self.statuses)
        while True:
            for ts, s in self.statuses[seen:]:
                if ts > after:
                    return ts, s
            seen = len(self.statuses)
            assert (left := deadline - time.monotonic()) > 0, f"no SAT_STATUS within {timeout:g} s"
            self.pump(left)

    def wait_state(self, state: proto.State, every: float | None = 0.02, timeout: float = 20.0) -> float:
        """Waits for a SAT_STATUS in `state`, sending a command every `every` s meanwhile (none
        if None); returns its timestamp. Each command's answer is checked."""
        deadline = time.monotonic() + timeout
        next_cmd, seen = 0.0, len(self.statuses)
        while True:
            for ts, s in self.statuses[seen:]:
                if s["state"] == state:
                    return ts
            seen = len(self.statuses)
            now = time.monotonic()
            assert now < deadline, (f"no SAT_STATUS in state {state.name} within {timeout:g} s: "
                                    f"{[s['state'] for _, s in self.statuses[-10:]]}")
            if every is not None and now >= next_cmd and len(self.outstanding) < 4:
                self.command()
                next_cmd = now + every
            self.pump(min(deadline - now, every or 0.5))

    def recovered(self, n: int = 8, every: float = 0.02) -> None:
        """Back to NORMAL and answering: a SAT_STATUS with state NORMAL while commands flow,
        then n commands at once (n at most the per-tick limit), each answered correctly."""
        self.wait_state(proto.State.NORMAL, every=every)
        self.collect()
        for _ in range(n):
            self.command()
        self.collect()

    def finish(self, **expected) -> dict:
        """Waits until eps-sim has answered everything sent, stops it and checks its stop line:
        nothing lost, the fault counters as `expected` (a value, or a predicate), all others 0.
        Returns the counters."""
        self.collect()
        self.burst_answers([])  # two more SAT_STATUS: every answer due is in
        assert not self.unexpected, self.unexpected
        stats = self.sim.stop_counters()
        print(f"\n{stats}")
        assert stats["SAT_TORQUE"] == self.torques_in, (stats, self.torques_in)
        assert self.cmds_sent == stats["SAT_TORQUE"] + stats["overload_drops"] + stats["e2e_errors"], \
            (stats, self.cmds_sent)
        for name in FAULTS:
            want = expected.get(name, 0)
            ok = want(stats[name]) if callable(want) else stats[name] == want
            assert ok, f"{name} {stats[name]}, expected {getattr(want, '__doc__', None) or want}: {stats}"
        return stats


def _ticks(answers: list[tuple[float, int]], period_s: float) -> list[list[int]]:
    """Answers (kernel timestamp, seq) split into eps-sim's ticks: a tick's answers leave
    within a few ms, ticks are period_s apart (long periods only)."""
    ticks, last = [], None
    for stamp, q in sorted(answers):
        if last is None or stamp - last > period_s / 2:
            ticks.append([])
        ticks[-1].append(q)
        last = stamp
    return ticks


def at_least(n):
    f = lambda v: v >= n
    f.__doc__ = f">= {n}"
    return f


# ------------------------------------------------------------------ CAN error frames --

def test_bus_error_bursts_do_not_stop_the_drain(start_sim, error_frames_reach_other_sockets):
    """Bus-error frames interleaved with commands, and a block of them ahead of commands, in
    one 100 ms tick: every command answered in that tick (a drain that stopped at an error
    would answer one command per tick, after as many ticks as errors), each error counted."""
    sim = start_sim("--period-us", "100000", "--timeout-ms", "1000")
    tr = Traffic(sim)
    n_errors = 0
    for layout in ("interleaved", "block"):
        tr.command()
        tr.collect()  # its answer went out just after a tick's start: the next is 100 ms away
        seqs = []
        if layout == "interleaved":
            for g in range(6):  # 6 x (5 error frames, 1 command)
                for i in range(5):
                    tr.error(*BUS_ERRORS[(5 * g + i) % len(BUS_ERRORS)])
                seqs.append(tr.command())
            n_errors += 30
        else:
            for i in range(40):
                tr.error(*BUS_ERRORS[i % len(BUS_ERRORS)])
            seqs += [tr.command() for _ in range(8)]
            n_errors += 40
        tr.collect()
        ticks = _ticks([a for a in tr.answered if a[1] in seqs], LONG_PERIOD_S)
        # one tick, or two where the host was slow enough for a tick to fall into the burst
        assert len(ticks) <= 2 and sum(ticks, []) == seqs, (layout, ticks)
    tr.recovered()
    tr.finish(bus_errors=n_errors)


def test_bus_off_then_restarted(start_sim, error_frames_reach_other_sockets):
    """BUSOFF sets bus_off (first eps-sim, stopped before RESTARTED); BUSOFF then RESTARTED:
    bus_off_events 1, bus_restarts 1, bus_off 0. vcan keeps carrying frames in between, and
    every command is answered throughout."""
    for restart in (False, True):
        sim = start_sim("--timeout-ms", "300")
        tr = Traffic(sim)
        for _ in range(4):
            tr.command()
        tr.error(ERR_BUSOFF)
        for _ in range(4):
            tr.command()
        if restart:
            tr.error(ERR_RESTARTED)
            for _ in range(4):
                tr.command()
        tr.collect()
        tr.recovered()
        tr.finish(bus_off_events=1, bus_restarts=int(restart), bus_off=int(not restart))


def test_controller_overflow_counted(start_sim, error_frames_reach_other_sockets):
    """CAN_ERR_CRTL with data[1] = CAN_ERR_CRTL_RX_OVERFLOW (and TX_OVERFLOW): rx_overflows;
    a CRTL frame without an overflow bit (error passive) is a bus error."""
    sim = start_sim("--timeout-ms", "300")
    tr = Traffic(sim)
    for data1 in (CRTL_RX_OVERFLOW, CRTL_TX_OVERFLOW, CRTL_RX_PASSIVE, CRTL_RX_OVERFLOW):
        tr.command()
        tr.error(ERR_CRTL, bytes([0, data1, 0, 0, 0, 0, 0, 0]))
        tr.command()
    tr.collect()
    tr.recovered()
    tr.finish(rx_overflows=3, bus_errors=1)


def test_unsubscribed_error_classes_not_counted(start_sim, error_frames_reach_other_sockets):
    """Arbitration lost (CAN_ERR_LOSTARB) and transceiver (CAN_ERR_TRX) frames are outside
    eps-sim's error filter: nothing counted, every command answered (1 ms ticks)."""
    sim = start_sim("--timeout-ms", "300")
    tr = Traffic(sim)
    for i in range(20):
        tr.error(ERR_LOSTARB, bytes([i % 32, 0, 0, 0, 0, 0, 0, 0]))
        tr.error(ERR_TRX, bytes([0, 0, 0, 0, TRX_CANH_NO_WIRE, 0, 0, 0]))
        if i % 2 == 0:
            tr.command()
    tr.collect()
    tr.recovered()
    tr.finish()


# --------------------------------------------------------------- interface down / up --

def _ip(*args):
    ip = shutil.which("ip") or shutil.which("ip", path="/usr/sbin:/sbin")
    assert ip, "no ip (iproute2)"
    subprocess.run([ip, "link", "set", CHANNEL, *args], check=True, timeout=60,
                   stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _ticks_run(pid: int) -> int:
    """eps-sim's ticks so far, as the kernel counts them: each tick ends in one sleep
    (clock_nanosleep on the next grid point), a voluntary context switch."""
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("voluntary_ctxt_switches:"):
                return int(line.split()[1])
    raise AssertionError("no voluntary_ctxt_switches in /proc/PID/status")


@pytest.mark.parametrize("timeout_ms,times_out", [(100, True), (30000, False)],
                         ids=["outage-beyond-timeout", "outage-within-timeout"])
def test_interface_down_and_up(start_sim, timeout_ms, times_out):
    """`ip link set vcan0 down`, >= 200 ms, `up`: eps-sim keeps running, every write while
    down fails (ENETDOWN: tx_errors, one per SAT_STATUS due), its socket's pending ENETDOWN
    is taken once (by a read: rx_errors 1, or by a write); TIMEOUT after up if the outage
    outlasted the timeout, NORMAL if not; answering again after up."""
    sim = start_sim("--timeout-ms", str(timeout_ms))
    tr = Traffic(sim)
    tr.recovered()  # NORMAL, commands answered
    tr.burst_answers([])  # nothing in flight when the link goes
    t_down = time.time()
    try:
        _ip("down")
        # at least 200 ms, and 150 ticks of eps-sim while down (under TCG it may tick far
        # slower than 1 kHz): a SAT_STATUS fell due while down
        ticks0, t0 = _ticks_run(sim.proc.pid), time.monotonic()
        while time.monotonic() - t0 < 0.2 or _ticks_run(sim.proc.pid) - ticks0 < 150:
            assert time.monotonic() - t0 < 20, "eps-sim does not tick while vcan0 is down"
            assert sim.proc.poll() is None, "eps-sim stopped while vcan0 was down"
            time.sleep(0.02)
    finally:
        _ip("up")
    t_up = time.time()
    assert sim.proc.poll() is None, "eps-sim stopped"
    sim.clear_socket_error()  # the host's socket got its ENETDOWN too
    _, st = tr.status(after=t_up)
    assert st["state"] == (proto.State.TIMEOUT if times_out else proto.State.NORMAL), st
    tr.recovered()
    outage_status = int((t_up - t_down) / 0.1) + 1  # the most SAT_STATUS that fell due
    f = lambda v: 1 <= v <= outage_status
    f.__doc__ = f"1..{outage_status} (one per SAT_STATUS due while down)"
    # the socket's one pending ENETDOWN goes to its next read (rx_errors 1) or, if the kernel
    # set it between a tick's last read and a write, to that write (then rx_errors 0)
    r = lambda v: v in (0, 1)
    r.__doc__ = "0 or 1 (the pending ENETDOWN taken by a read, or by a write)"
    tr.finish(rx_errors=r, tx_errors=f)


# ------------------------------------------------------------------- silent host --

def test_host_silent_beyond_timeout_then_resumes(start_sim):
    """Commands (NORMAL), none for longer than --timeout-ms 200 (TIMEOUT, and it stays),
    then commands again: NORMAL, answers correct, nothing counted."""
    sim = start_sim("--timeout-ms", "200")
    tr = Traffic(sim)
    tr.recovered()
    tr.collect()
    silent_from = tr.last_send
    ts = tr.wait_state(proto.State.TIMEOUT, every=None, timeout=10.0)
    # TIMEOUT is decided at a tick's start, > 200 ms after the last command's tick
    assert ts - silent_from > 0.2 - 0.002, ts - silent_from
    _, st = tr.status()
    assert st["state"] == proto.State.TIMEOUT  # and it stays while the host is silent
    tr.recovered()
    tr.finish()


# ------------------------------------------------------------- per-tick limit bursts --

LIMIT = 8


def _bursts(tr, size, attempts=4):
    """Bursts of `size` commands, each sent right after a tick (its answer just came): with
    100 ms ticks it lands in the next tick unless the host stalls. Returns the answers of
    each burst split into ticks, until one landed in one tick (at most `attempts`)."""
    results = []
    for _ in range(attempts):
        tr.command()
        tr.collect()
        seqs = [tr.command() for _ in range(size)]
        ticks = _ticks(tr.burst_answers(seqs), LONG_PERIOD_S)
        results.append((seqs, ticks))
        if len(ticks) == 1:
            break
    return results


def _check_ticks(seqs, ticks):
    for t in ticks:
        assert len(t) <= LIMIT, ticks                          # never more than the limit
        # a tick answers the first frames it holds, in arrival order
        assert t == seqs[seqs.index(t[0]):seqs.index(t[0]) + len(t)], (seqs, ticks)


def test_bursts_at_the_per_tick_limit(start_sim):
    """--max-per-tick 8, bursts of 8 in one 100 ms tick: all answered, overload_drops 0."""
    sim = start_sim("--max-per-tick", str(LIMIT), "--period-us", "100000", "--timeout-ms", "1000")
    tr = Traffic(sim)
    results = _bursts(tr, LIMIT) + _bursts(tr, LIMIT)
    for seqs, ticks in results:
        _check_ticks(seqs, ticks)
        assert sum(ticks, []) == seqs, ticks                  # every one answered
    assert any(len(t) == 1 for _, t in results), results      # and in one tick
    assert tr.status()[1]["overload_drops"] == 0
    tr.recovered(every=0.05)
    tr.finish()


def test_burst_beyond_the_per_tick_limit(start_sim):
    """--max-per-tick 8, 8 + 5 in one 100 ms tick: the first 8 answered, 5 in overload_drops."""
    k = 5
    sim = start_sim("--max-per-tick", str(LIMIT), "--period-us", "100000", "--timeout-ms", "1000")
    tr = Traffic(sim)
    results = _bursts(tr, LIMIT + k)
    dropped = 0
    for seqs, ticks in results:
        _check_ticks(seqs, ticks)
        dropped += len(seqs) - len(sum(ticks, []))
    seqs, ticks = results[-1]
    assert len(ticks) == 1, f"no burst of {len(results)} landed in one tick: {results}"
    assert ticks[0] == seqs[:LIMIT], ticks
    assert tr.status()[1]["overload_drops"] == dropped
    tr.recovered(every=0.05)
    tr.finish(overload_drops=dropped)
