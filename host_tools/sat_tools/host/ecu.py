"""Talking to the SAT ECU over python-can: one `Ecu` object per bus, with the protocol's E2E
rules applied to every frame both ways, the traffic optionally logged, and the request kinds
of CAN protocol v1 (slip commands, parameter writes) as methods.
"""
from __future__ import annotations

import time
from collections.abc import Callable

import can

from ..bus import BusError, bus_config, describe_bus, open_bus, open_configured_bus
from ..model.params import PARAMS, TireParams
from ..spec import can as proto

# the bus (sat_tools/bus.py), as the host's modules and tests have always named it here
__all__ = ["Ecu", "EcuError", "NoAnswer", "bus_config", "describe_bus", "open_bus",
           "open_configured_bus", "signal_range"]


def signal_range(frame: str, signal: str) -> tuple[int, int]:
    """The range of a signal in raw units (protocol units), from the DBC's [min|max] and scale."""
    sig = proto.database().get_message_by_name(frame).get_signal_by_name(signal)
    return round(sig.minimum / sig.scale), round(sig.maximum / sig.scale)


class EcuError(BusError):
    """An expected failure (no answer, refused request, a bus that cannot be opened): reported
    in one line, exit 2/3."""


class NoAnswer(EcuError):
    pass


class Ecu:
    """The host end of the protocol on one bus."""

    def __init__(self, bus: can.BusABC, log: can.Listener | None = None):
        self.bus = bus
        self.log = log
        self.tx = proto.Sender()
        self.rx = proto.Receiver()
        self.listeners: list[Callable[[int, dict, float], None]] = []
        self._synced: set[str] = set()
        self.last_bus_timestamp = 0.0
        try:
            bus.set_filters([{"can_id": i, "can_mask": 0x7FF, "extended": False}
                             for i in proto.ECU_TX_IDS])
        except (NotImplementedError, can.CanError):
            pass  # filtering is an optimisation; receive() ignores other ids anyway

    # E2E Profile 1 receivers resynchronise on a frame whose counter jumps (delta > 3) and
    # drop it, and drop a repeat (delta 0). A host tool starts its counters at 0, so against
    # an ECU that has heard an earlier host its first frame of each identifier would be lost.
    # One frame first (answered or dropped: either is fine) makes the next frame always
    # accepted. The ECU counts a dropped one in e2e_errors. The read has no effect; the slip
    # command (0 deg, set 0) acts like any command (leaves INIT, restarts the timeout, sets
    # the steering target to 0): there is no accepted SAT_SLIP_CMD without effect.
    SYNC_SEQ = 255
    _SYNC = {
        "SAT_PARAM_WRITE": (dict(param_set=0, param_id=1, op=int(proto.Op.READ)), proto.ID_PARAM_ACK,
                            lambda s: s["param_set"] == 0 and s["param_id"] == 1),
        "SAT_SLIP_CMD": (dict(model=0, param_set=0, slip_fl=0, slip_fr=0, seq=SYNC_SEQ), proto.ID_TORQUE,
                         lambda s: s["seq"] == Ecu.SYNC_SEQ),
    }

    def sync(self, name: str, timeout: float = 0.25) -> None:
        """Sends the synchronising frame of one identifier and consumes its answer."""
        self._synced.add(name)
        if name not in self._SYNC:
            return
        signals, answer_id, match = self._SYNC[name]
        self.send(name, **signals)
        try:
            self.wait_for(answer_id, match, timeout, "synchronising answer")
        except NoAnswer:
            pass  # dropped by the ECU's counter rule (it resynchronised), or no ECU yet

    def send(self, name: str, **signals) -> None:
        if name not in self._synced:
            self.sync(name)
        frame_id, data = self.tx.frame(name, **signals)
        msg = can.Message(arbitration_id=frame_id, data=data, is_extended_id=False)
        self.send_raw(msg)

    def send_raw(self, msg: can.Message) -> None:
        try:
            self.bus.send(msg, timeout=1.0)
        except can.CanError as exc:
            raise EcuError(f"cannot send on the CAN bus: {exc}") from None
        if self.log is not None:
            msg.timestamp = time.time()
            self.log(msg)

    def receive(self, timeout: float) -> tuple[int, dict, float] | None:
        """The next accepted ECU frame as (id, raw signals, host time), or None on timeout.
        Frames failing the E2E rules are counted in self.rx.dropped and skipped. The bus's own
        receive timestamp of the frame returned (on SocketCAN the kernel's, i.e. when the ECU
        sent it, free of host scheduling delays) is left in self.last_bus_timestamp."""
        deadline = time.monotonic() + timeout
        while True:
            # timeout 0 still reads what is queued: one recv at least
            msg = self.bus.recv(timeout=max(0.0, deadline - time.monotonic()))
            if msg is None:
                return None
            now = time.perf_counter()
            if self.log is not None:
                self.log(msg)
            verdict = self.rx.check(msg.arbitration_id, bytes(msg.data), extended=msg.is_extended_id,
                                    rtr=msg.is_remote_frame, fd=msg.is_fd)
            if verdict is not proto.Verdict.ACCEPTED:
                if time.monotonic() >= deadline:
                    return None
                continue
            signals = proto.decode(msg.arbitration_id, bytes(msg.data))
            self.last_bus_timestamp = msg.timestamp
            for fn in self.listeners:
                fn(msg.arbitration_id, signals, now)
            return msg.arbitration_id, signals, now

    def wait_for(self, frame_id: int, match: Callable[[dict], bool], timeout: float, what: str) -> dict:
        deadline = time.monotonic() + timeout
        while (left := deadline - time.monotonic()) > 0:
            got = self.receive(left)
            if got is not None and got[0] == frame_id and match(got[1]):
                return got[1]
        raise NoAnswer(f"no {what} from the ECU within {timeout:g} s "
                       f"(is eps-sim running on {self.bus.channel_info}?)")

    # --- parameter sets (SAT_PARAM_WRITE / SAT_PARAM_ACK) ---------------------------------
    def param(self, param_set: int, op: proto.Op, param_id: int = 0, value: int = 0,
              timeout: float = 1.0) -> dict:
        """One SAT_PARAM_WRITE and its SAT_PARAM_ACK (raw signals)."""
        self.send("SAT_PARAM_WRITE", param_set=param_set, param_id=param_id, op=int(op),
                  value=value)
        return self.wait_for(proto.ID_PARAM_ACK,
                             lambda s: s["param_set"] == param_set and s["param_id"] == param_id,
                             timeout, f"SAT_PARAM_ACK for set {param_set} param {param_id}")

    def read_set(self, param_set: int, timeout: float = 1.0) -> TireParams | None:
        """The active values of a set, or None when it is empty (result 4)."""
        values = {}
        for spec in PARAMS:
            ack = self.param(param_set, proto.Op.READ, spec.param_id, timeout=timeout)
            if ack["result"] == proto.AckResult.SET_EMPTY:
                return None
            if ack["result"] != proto.AckResult.OK:
                raise EcuError(f"reading set {param_set} param {spec.param_id}: result "
                               f"{proto.AckResult(ack['result']).name}")
            values[spec.field] = ack["value"]
        return TireParams(**values)

    def write_set(self, param_set: int, params: TireParams, commit: bool = True) -> list[dict]:
        """Stages every value and commits; returns the acks. Raises EcuError on a refusal."""
        acks = []
        for spec in PARAMS:
            ack = self.param(param_set, proto.Op.STAGE, spec.param_id, getattr(params, spec.field))
            acks.append(ack)
            if ack["result"] != proto.AckResult.OK:
                self.param(param_set, proto.Op.DISCARD)
                raise EcuError(f"set {param_set}: staging {spec.field} = "
                               f"{getattr(params, spec.field)} refused: "
                               f"{proto.AckResult(ack['result']).name}")
        if commit:
            ack = self.param(param_set, proto.Op.COMMIT)
            acks.append(ack)
            if ack["result"] != proto.AckResult.OK:
                raise EcuError(f"set {param_set}: commit refused: {proto.AckResult(ack['result']).name}")
        return acks
