"""bench_vcan: round trips per second and latency of the host tool's sweep against eps-sim on
vcan0, next to the same sweep against a minimal python-can echo responder (the ceiling of
the transport: python-can + vcan, no ECU), in the same environment.

Run through the vcan runner (a VM here):  tests/hil/vcan-run -- .venv/bin/python tests/bench/bench_vcan.py
or `cmake --build --preset host --target bench_vcan`.
"""
from __future__ import annotations

import argparse
import multiprocessing as mp
import pathlib
import subprocess
import sys

import numpy as np

from sat_tools.host.ecu import Ecu, open_bus
from sat_tools.host.sweep import engine as sweep_engine
from sat_tools.host.sweep import plan as sweep_plan
from sat_tools.host.sweep import rule as sweep_rule
from sat_tools.model.params import builtin_tires
from sat_tools.spec import can as proto

ROOT = pathlib.Path(__file__).resolve().parents[2]
EPS_SIM = ROOT / "build" / "host" / "firmware" / "eps-sim"


def echo_responder(channel: str, ready, stop) -> None:
    """Answers every SAT_SLIP_CMD with a SAT_TORQUE carrying its seq (E2E-protected)."""
    bus = open_bus("socketcan", channel)
    bus.set_filters([{"can_id": proto.ID_SLIP_CMD, "can_mask": 0x7FF, "extended": False}])
    tx = proto.Sender()
    import can
    ready.set()
    while not stop.is_set():
        msg = bus.recv(timeout=0.1)
        if msg is None:
            continue
        frame_id, data = tx.frame("SAT_TORQUE", seq=msg.data[7])
        bus.send(can.Message(arbitration_id=frame_id, data=data, is_extended_id=False))
    bus.shutdown()


def measure(ecu: Ecu, n_points: int, window: int, check: bool) -> dict:
    p = builtin_tires()[0].params
    slips = list(np.linspace(-14000, 14000, n_points).astype(int))
    plan = sweep_plan.plan_sweep([0], [0], slips, {0: p})
    if not check:  # the echo's answers are all 0: a reference that passes them
        plan.expectations[(0, 0)] = sweep_rule.Expectation(
            proto.TorqueResult.OK, lambda d: (np.zeros_like(d), d != d), 1e12)
    res = sweep_engine.run_sweep(ecu, plan.jobs, plan.expectations, window=window, progress=False)
    lat = np.array([q.latency_s for q in res.points if q.latency_s is not None])
    return {"rt_per_s": res.answers / res.elapsed_s, "p50_ms": np.percentile(lat, 50) * 1e3,
            "p99_ms": np.percentile(lat, 99) * 1e3, "missing": res.missing,
            "mismatches": len(res.mismatches) if check else None, "requests": res.requests}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--channel", default="vcan0")
    ap.add_argument("--points", type=int, default=20000)
    ap.add_argument("--window", type=int, default=16)
    args = ap.parse_args()
    rows = []
    sim = subprocess.Popen([str(EPS_SIM), "--can", args.channel])
    try:
        bus = open_bus("socketcan", args.channel)
        ecu = Ecu(bus)
        ecu.wait_for(proto.ID_STATUS, lambda s: True, 5.0, "SAT_STATUS")
        rows.append(("eps-sim", measure(ecu, args.points, args.window, True)))
        bus.shutdown()
    finally:
        sim.terminate()
        sim.wait()
    ready, stop = mp.Event(), mp.Event()
    echo = mp.Process(target=echo_responder, args=(args.channel, ready, stop))
    echo.start()
    ready.wait(30)
    try:
        bus = open_bus("socketcan", args.channel)
        rows.append(("python-can echo", measure(Ecu(bus), args.points, args.window, False)))
        bus.shutdown()
    finally:
        stop.set()
        echo.join()
    print(f"## bench_vcan: sweep of {args.points} points ({args.points // 2} round trips), "
          f"window {args.window}\n")
    print("| responder | round trips/s | latency p50 ms | p99 ms | missing | mismatches |")
    print("|---|---|---|---|---|---|")
    for name, r in rows:
        print(f"| {name} | {r['rt_per_s']:.0f} | {r['p50_ms']:.3f} | {r['p99_ms']:.3f} | {r['missing']} | "
              f"{'-' if r['mismatches'] is None else r['mismatches']} |")
    ratio = rows[0][1]["rt_per_s"] / rows[1][1]["rt_per_s"]
    print(f"\neps-sim reaches {100 * ratio:.0f} % of the echo ceiling (goal >= 50 %, no answer missing)")
    return 0 if rows[0][1]["missing"] == 0 and rows[0][1]["mismatches"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
