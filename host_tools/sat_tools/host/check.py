"""`sat-host check LOG`: a recorded log (candump .log, Vector .asc, .blf: whatever
can.LogReader reads) re-checked offline with the rules `sweep` applies live.

Every frame of the protocol's identifiers, both directions, goes through the protocol's
receiver rule (protocol.Receiver: CRC, counter 15, repeat, sequence per identifier); a frame
it drops is an E2E failure and takes no further part. The accepted SAT_SLIP_CMD requests are
paired with the SAT_TORQUE answers by seq, in order (the ECU answers in order: a request
overtaken by the answer to a later one is missing, as is one still unanswered at the end of
the log), and every answer is judged as a sweep's: the points planned by sweep_plan, judged
by sweep_rule's acceptance rule, reported by sweep_report.
The reference parameters of a set are the ones the log shows committed: active values read
(SAT_PARAM_WRITE read, SAT_PARAM_ACK result 0, or 4 for an empty set) and sets staged and
committed (acks result 0), else the built-in sets (0 VI-3, 1 RHS; 2..15 empty).

The first SAT_SLIP_CMD of a log is sat-host's synchronising command, which an ECU that heard
an earlier host drops by design (ecu.Ecu.sync): left unanswered, it is not counted.
"""
from __future__ import annotations

import dataclasses
import pathlib

import can

from ..model.params import PARAM_BY_ID, PARAMS, TireParams, builtin_tires
from ..spec import can as proto
from .ecu import EcuError
from .sweep import engine as sweep_engine
from .sweep import plan as sweep_plan
from .sweep import rule as sweep_rule

PROTOCOL_IDS = (proto.ID_SLIP_CMD, proto.ID_TORQUE, proto.ID_STATUS, proto.ID_PARAM_WRITE,
                proto.ID_PARAM_ACK)


def read_log(path: str) -> list[can.Message]:
    """All frames of a log file; EcuError (one line) when it cannot be read."""
    if not pathlib.Path(path).is_file():
        what = "a folder" if pathlib.Path(path).is_dir() else "no such file"
        raise EcuError(f"cannot read log {path}: {what}")
    try:
        with can.LogReader(path) as reader:
            msgs = list(reader)
    except UnicodeDecodeError as exc:  # a text log (.log, .asc) that is not UTF-8
        raise EcuError(f"cannot read log {path}: not a text log in UTF-8 (byte 0x"
                       f"{exc.object[exc.start]:02x} at offset {exc.start}: a binary file, or "
                       "another encoding)") from None
    except Exception as exc:  # every reader has its own parse errors
        text = str(exc).strip().splitlines()
        raise EcuError(f"cannot read log {path}: {text[0] if text else type(exc).__name__}") from None
    if not any(not m.is_extended_id and m.arbitration_id in PROTOCOL_IDS for m in msgs):
        raise EcuError(f"cannot read log {path}: no frame of the protocol in it")
    return msgs


class ParamSets:
    """The active and staged parameter sets as the log's SAT_PARAM_WRITE/ACK show them."""

    def __init__(self):
        builtin = {t.slot: t.params for t in builtin_tires()}
        self.active: dict[int, dict | None] = {
            st: (dataclasses.asdict(builtin[st]) if st in builtin else None) for st in range(16)}
        self.staged = {st: dict(v or {}) for st, v in self.active.items()}
        self._pending: list[dict] = []  # writes waiting for their ack

    def write(self, s: dict) -> None:
        self._pending.append(s)

    def ack(self, a: dict) -> None:
        st, pid = a["param_set"], a["param_id"]
        w = next((w for w in self._pending if w["param_set"] == st and w["param_id"] == pid), None)
        if w is None:
            return
        self._pending.remove(w)
        if st not in self.active:
            return  # sets 16..255 do not exist
        op, ok = w["op"], a["result"] == proto.AckResult.OK
        field = PARAM_BY_ID[pid].field if pid in PARAM_BY_ID else None
        if op == proto.Op.READ and ok and field:
            self.active[st] = {**(self.active[st] or {}), field: a["value"]}
        elif op == proto.Op.READ and a["result"] == proto.AckResult.SET_EMPTY:
            self.active[st] = None
        elif op == proto.Op.STAGE and ok and field:
            self.staged[st][field] = a["value"]
        elif op == proto.Op.COMMIT:
            if ok:
                self.active[st] = dict(self.staged[st])
            self.staged[st] = dict(self.active[st] or {})
        elif op == proto.Op.DISCARD:
            self.staged[st] = dict(self.active[st] or {})

    def params(self, param_set: int) -> TireParams | None:
        values = self.active.get(param_set)
        if not values or any(s.field not in values for s in PARAMS):
            return None
        return TireParams(**values)


@dataclasses.dataclass
class _Request:
    param_set: int
    model: int
    slips: tuple[int, int]
    seq: int
    t: float
    params: TireParams | None
    answer: dict | None = None
    t_answer: float | None = None
    points: list = dataclasses.field(default_factory=list)


def check_log(msgs: list[can.Message], measured: sweep_rule.MeasuredReference | None = None,
              measured_sets=()) -> sweep_engine.SweepResult:
    """The frames of a log judged as `sweep` judges live traffic: sweep_report.report() prints
    the result. Every command is two points (an odd sweep's repeated last slip included)."""
    rx = proto.Receiver(PROTOCOL_IDS)
    sets = ParamSets()
    requests: list[_Request] = []
    pending: list[_Request] = []
    unexpected = 0
    times = []
    for msg in msgs:
        verdict = rx.check(msg.arbitration_id, bytes(msg.data), extended=msg.is_extended_id,
                           rtr=msg.is_remote_frame, fd=msg.is_fd)
        if verdict is proto.Verdict.IGNORED:
            continue
        times.append(msg.timestamp)
        if verdict is not proto.Verdict.ACCEPTED:
            continue
        s = proto.decode(msg.arbitration_id, bytes(msg.data))
        if msg.arbitration_id == proto.ID_PARAM_WRITE:
            sets.write(s)
        elif msg.arbitration_id == proto.ID_PARAM_ACK:
            sets.ack(s)
        elif msg.arbitration_id == proto.ID_SLIP_CMD:
            st = s["param_set"]
            r = _Request(st, s["model"], (s["slip_fl"], s["slip_fr"]), s["seq"], msg.timestamp,
                         sets.params(st) if st < 16 else None)
            requests.append(r)
            pending.append(r)
        elif msg.arbitration_id == proto.ID_TORQUE:
            k = next((i for i, r in enumerate(pending) if r.seq == s["seq"]), None)
            if k is None:
                unexpected += 1
                continue
            r = pending[k]
            del pending[:k + 1]  # answered in order: the ones before it are lost
            r.answer, r.t_answer = s, msg.timestamp
    if requests and requests[0].answer is None:
        requests.pop(0)  # the synchronising command, dropped by the ECU's counter rule
    # one plan per (set, model, parameters); the points built as a sweep builds them
    groups = {}
    for r in requests:
        groups.setdefault((r.param_set, r.model, r.params), []).append(r)
    for (st, model, params), rs in groups.items():
        plan = sweep_plan.plan_sweep([st], [model], [x for r in rs for x in r.slips],
                                     {st: params}, measured,
                                     measured_sets if measured is not None else ())
        for r, (_, pts) in zip(rs, sweep_engine.build_requests(plan.jobs, plan.expectations),
                               strict=True):
            r.points = pts
            if r.answer is not None:
                sweep_engine.record_answer(pts, r.answer, r.t_answer - r.t)
    points = [pt for r in requests for pt in r.points]
    elapsed = max(times) - min(times) if times else 0.0
    answers = sum(r.answer is not None for r in requests)
    return sweep_engine.SweepResult(points, max(elapsed, 1e-9), len(requests), answers,
                                    unexpected, dict(rx.dropped))
