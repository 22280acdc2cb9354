"""The firmware core on python-can's virtual bus, for the host tool's tests (fixtures `eps`
and `fake` in conftest.py): sat-ecu-sim's ECU (sat_tools.sim.ecu.EcuSim, the core of
libeps_py.so ticking every period as eps-sim does) in a thread, with faults injected between
the core and the bus."""
from __future__ import annotations

import threading

import can

from sat_tools.sim.ecu import EcuSim
from sat_tools.spec import can as proto
from sat_tools.spec.xcp_key import key_check_of

# the secret of the fake's XCP key check (eps-sim's rule: HMAC-SHA-256 of resource || seed)
XCP_SECRET = b"fake ECU secret"

__all__ = ["XCP_SECRET", "FakeEcu", "key_check_of"]


class FakeEcu(EcuSim, threading.Thread):
    """sat-ecu-sim's ECU on a virtual bus, in a thread (start(), close()). The core does its
    own E2E checks, counters, codec, parameter sets, models and rounding.

    Faults, injected between the core and the bus:
      wrong_at (slip mdeg): the answer's torque of a wheel commanded with that slip gets
        wrong_by codes added (CRC recomputed: a well-formed wrong answer);
      drop_every=k: every k-th SAT_SLIP_CMD never reaches the core (no answer);
      corrupt_every=k: the answer to every k-th SAT_SLIP_CMD gets a broken CRC.
    SAT_SLIP_CMD frames are counted from 1 as they arrive, sat-host's synchronising one
    included.

    XCP: the slave's key check takes the keys of xcp_secret (XCP_SECRET; None: no key check,
    nothing unlocks); calibration_allowed False closes the calibration gate."""

    def __init__(self, eps, channel, wrong_at=None, wrong_by=2, drop_every=0, corrupt_every=0,
                 xcp_secret=XCP_SECRET, calibration_allowed=True):
        threading.Thread.__init__(self, daemon=True)
        core = eps.sim(key_check=key_check_of(xcp_secret) if xcp_secret is not None else None)
        core.set_calibration_allowed(calibration_allowed)
        EcuSim.__init__(self, core, can.Bus(interface="virtual", channel=channel))
        self.eps = eps
        self.wrong_at, self.wrong_by = wrong_at, wrong_by
        self.drop_every, self.corrupt_every = drop_every, corrupt_every
        self.stop = threading.Event()
        self.n = 0
        self.pending: dict[int, tuple[int, int, int]] = {}  # seq -> (n, slip_fl, slip_fr)
        self.error: BaseException | None = None

    def run(self):
        try:
            EcuSim.run(self, self.stop)
        except BaseException as exc:  # re-raised by close(): the test fails, not hangs
            self.error = exc

    def receive(self, msg: can.Message) -> None:
        data = bytes(msg.data)
        if msg.arbitration_id == proto.ID_SLIP_CMD and not msg.is_extended_id:
            self.n += 1
            if self.drop_every and self.n % self.drop_every == 0:
                return
            if len(data) == 8:
                c = self.eps.unpack(proto.ID_SLIP_CMD, data)
                self.pending[c["seq"]] = (self.n, c["slip_fl"], c["slip_fr"])
        super().receive(msg)

    def transmit(self, frame_id: int, data: bytes) -> None:
        if frame_id == proto.ID_TORQUE:
            a = self.eps.unpack(frame_id, data)
            n, fl, fr = self.pending.pop(a["seq"], (0, None, None))
            if self.wrong_at is not None and a["result"] == 0 and self.wrong_at in (fl, fr):
                for wheel, slip in (("fl", fl), ("fr", fr)):
                    if slip == self.wrong_at:
                        a[f"torque_{wheel}"] += self.wrong_by
                data = self.eps.protect(self.eps.pack(frame_id, a), frame_id)
            if self.corrupt_every and n and n % self.corrupt_every == 0:
                data = bytes([data[0] ^ 0xFF]) + data[1:]
        super().transmit(frame_id, data)

    def close(self):
        self.stop.set()
        self.join()
        self.bus.shutdown()
        if self.error is not None:
            raise self.error
