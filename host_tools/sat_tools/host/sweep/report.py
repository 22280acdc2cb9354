"""The report of a sweep (or of a log re-checked by `sat-host check`): the comparison table per
(set, model) with the largest and RMS error against the reference, the counts of requests,
answers, losses and E2E drops, the latencies, the acceptance rule in words (ACCEPTANCE_RULE,
printed in every report: the rule itself is sweep_rule's) and the mismatches; and the CSV of
every point.
"""
from __future__ import annotations

import csv
import pathlib

import numpy as np

from ...spec import can as proto
from .engine import SweepResult
from .rule import MODEL_NAMES, TABLE_MAX_ERROR, TIE_MARGIN_CODES, Point


def _e(x: float) -> str:
    """1e-4, not 0.0001 or 1e-04."""
    return f"{x:.0e}".replace("e-0", "e-")


ACCEPTANCE_RULE = (
    "acceptance rule (torque in 0.1 N·m codes against the exact reference): model 0: the "
    "nearest code of the reference (half away from zero, saturated to ±32767), either "
    f"neighbour only within {_e(TIE_MARGIN_CODES)} code of a half code; table models 1, 2, 3: "
    f"|code - reference| <= 0.5 code + the table's bound (1: {_e(TABLE_MAX_ERROR)} M_tmax "
    f"+ 1 mN·m, 2: {_e(TABLE_MAX_ERROR)} 0.12 a phi R_N + 1 mN·m, 3: E3 + 1 mN·m)")


def report(res: SweepResult, max_listed: int = 20) -> str:
    lines = []
    groups: dict[tuple[int, int], list[Point]] = {}
    for p in res.points:
        groups.setdefault((p.param_set, p.model), []).append(p)
    lines.append("| set | model | points | result | max err codes | max err N·m | RMS err N·m "
                 "| out of range | mismatches |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for (st, model), pts in sorted(groups.items()):
        errs = np.array([p.err_codes for p in pts if p.err_codes is not None], dtype=float)
        results = sorted({p.result for p in pts if p.result is not None})
        mx = f"{errs.max():.3f}" if errs.size else "-"
        mxn = f"{errs.max() * proto.TORQUE_LSB_NM:.4f}" if errs.size else "-"
        rms = f"{np.sqrt(np.mean(errs ** 2)) * proto.TORQUE_LSB_NM:.4f}" if errs.size else "-"
        oor = sum(1 for p in pts if p.range_flag)
        mm = sum(1 for p in pts if p.mismatch)
        name = MODEL_NAMES.get(model, f"unknown ({model})")
        lines.append(f"| {st} | {model} {name} | {len(pts)} | {','.join(map(str, results)) or '-'} | "
                     f"{mx} | {mxn} | {rms} | {oor} | {mm} |")
    lat = np.array([p.latency_s for p in res.points if p.latency_s is not None], dtype=float)
    lines.append("")
    lines.append(f"requests {res.requests} ({len(res.points)} points, 2 wheels each), answers "
                 f"{res.answers}, missing {res.missing}, unexpected {res.unexpected_answers}, "
                 f"E2E-dropped {sum(res.e2e_dropped.values())}"
                 + (f" {({k.value: v for k, v in res.e2e_dropped.items()})}" if res.e2e_dropped else ""))
    if lat.size:
        lines.append(f"latency p50 {np.percentile(lat, 50) * 1e3:.3f} ms, p99 "
                     f"{np.percentile(lat, 99) * 1e3:.3f} ms, max {lat.max() * 1e3:.3f} ms; "
                     f"throughput {res.answers / res.elapsed_s:.0f} round trips/s "
                     f"({res.elapsed_s:.2f} s)")
    lines.append(ACCEPTANCE_RULE)
    mism = res.mismatches
    lines.append(f"mismatches: {len(mism)}")
    for p in mism[:max_listed]:
        lines.append(f"  set {p.param_set} model {p.model} {p.wheel} slip {p.slip_mdeg} mdeg: {p.mismatch}")
    if len(mism) > max_listed:
        lines.append(f"  ... and {len(mism) - max_listed} more (see the CSV)")
    return "\n".join(lines)


def write_csv(res: SweepResult, path: pathlib.Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["set", "model", "wheel", "slip_mdeg", "result", "expected_result", "torque_code",
                    "expected_code", "ref_torque_Nm", "err_codes", "range_flag", "expected_range",
                    "degraded", "latency_ms", "mismatch"])
        for p in res.points:
            w.writerow([p.param_set, p.model, p.wheel, p.slip_mdeg, p.result, p.expected_result,
                        p.torque_code, p.expected_code,
                        "" if p.ref_mNm is None else f"{p.ref_mNm / 1000:.6f}",
                        "" if p.err_codes is None else f"{p.err_codes:.4f}", p.range_flag,
                        p.expected_range, p.degraded,
                        "" if p.latency_s is None else f"{p.latency_s * 1e3:.3f}", p.mismatch or ""])


def bench_residuals(res: SweepResult, slip_mdeg, torque_mNm) -> dict[tuple[int, int], dict]:
    """The answers of result 0 at the bench points' slips against the bench torques (a bench
    CSV: slip_mdeg >= 0 and torque_mNm, as bench_csv.Measured holds them; a negative slip
    against minus the torque at its magnitude, as the model is odd), per (set, model):
    {"n", "rms_Nm", "max_Nm", "at_slip_deg"}. Answers at other slips are not counted."""
    bench = {int(s): float(t) for s, t in zip(slip_mdeg, torque_mNm, strict=True)}
    diffs: dict[tuple[int, int], list[tuple[float, int]]] = {}
    for p in res.points:
        if p.result != 0 or p.torque_code is None or abs(p.slip_mdeg) not in bench:
            continue
        want = bench[abs(p.slip_mdeg)] * (1 if p.slip_mdeg >= 0 else -1)
        diffs.setdefault((p.param_set, p.model), []).append(
            (p.torque_code * proto.TORQUE_LSB_MNM - want, p.slip_mdeg))
    out = {}
    for key, d in sorted(diffs.items()):
        r = np.array([x for x, _ in d]) / 1000.0
        i = int(np.argmax(np.abs(r)))
        out[key] = {"n": len(d), "rms_Nm": float(np.sqrt(np.mean(r ** 2))),
                    "max_Nm": float(abs(r[i])), "at_slip_deg": d[i][1] / 1000.0}
    return out


def bench_report(residuals: dict[tuple[int, int], dict], source: str) -> str:
    """bench_residuals() as a table (information: it does not judge the ECU)."""
    lines = [f"against the bench data of {source} (answer - bench torque, answers of result 0):",
             "| set | model | points | RMS N·m | max N·m | at slip deg |", "|---|---|---|---|---|---|"]
    for (st, model), r in residuals.items():
        name = MODEL_NAMES.get(model, f"unknown ({model})")
        lines.append(f"| {st} | {model} {name} | {r['n']} | {r['rms_Nm']:.4f} | {r['max_Nm']:.4f} "
                     f"| {r['at_slip_deg']:g} |")
    if not residuals:
        lines.append("(no answer of result 0 at a bench slip)")
    return "\n".join(lines)
