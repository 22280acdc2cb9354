"""`sat-host monitor`: the ECU's frames decoded live."""
from __future__ import annotations

import time

from ...spec import can as proto
from ..ecu import Ecu, NoAnswer
from ..options import seconds

OPENS = "ecu"


def add_subparser(subparsers) -> None:
    m = subparsers.add_parser("monitor", help="decode the ECU's frames live")
    m.add_argument("--duration", type=seconds("duration", zero_ok=True), default=0.0,
                   help="seconds (0 = until Ctrl-C)")
    m.set_defaults(subcommand=__name__)


def prepare(args) -> None:
    """Nothing to read before the bus."""


def run(ecu: Ecu, args) -> int:
    end = time.monotonic() + args.duration if args.duration else None
    seen = 0
    while end is None or time.monotonic() < end:
        got = ecu.receive(timeout=0.5 if end is None else max(0.0, min(0.5, end - time.monotonic())))
        if got is None:
            continue
        frame_id, s, _ = got
        seen += 1
        if frame_id == proto.ID_STATUS:
            print(f"STATUS  state={proto.State(s['state']).name} max_exec_us={s['max_exec_us']} "
                  f"overruns={s['overruns']} e2e_errors={s['e2e_errors']} "
                  f"overload_drops={s['overload_drops']} protocol=v{s['protocol_version']}", flush=True)
        elif frame_id == proto.ID_TORQUE:
            fl, fr = (s[k] * proto.TORQUE_LSB_NM for k in ("torque_fl", "torque_fr"))
            print(f"TORQUE  seq={s['seq']} result={s['result']} fl={fl:.1f} N·m"
                  f"{' (range)' if s['range_fl'] else ''} fr={fr:.1f} N·m"
                  f"{' (range)' if s['range_fr'] else ''}{' degraded' if s['degraded'] else ''}", flush=True)
        elif frame_id == proto.ID_PARAM_ACK:
            print(f"ACK     set={s['param_set']} param={s['param_id']} result={s['result']} "
                  f"value={s['value']}", flush=True)
    dropped = ecu.rx.dropped_total
    print(f"monitor: {seen} frames accepted, {dropped} dropped by the E2E rules"
          + (f" {({k.value: v for k, v in ecu.rx.dropped.items()})}" if dropped else ""))
    if seen == 0:
        raise NoAnswer(f"no frame from the ECU within {args.duration:g} s")
    return 0
