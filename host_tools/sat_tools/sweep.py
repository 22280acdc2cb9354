"""The sweep: slip angles to the ECU, every answer E2E-checked and compared with the double
reference; the report, the CSV of every point and the plots in the style of the paper's
Fig. 1 and Fig. 2. The plots need matplotlib, the package's extra [plot] (pyplot() says so in
one line when it is missing); everything else works without it.

A point is a mismatch when the ECU's answer differs from what the protocol and the reference
say: another result code or degraded flag, another range flag, or a torque code that breaks
the acceptance rule (ACCEPTANCE_RULE, printed in every report). Torques are compared in
0.1 N·m codes, the reference (reference.py) being the exact torque:
- model 0 (analytical; exact rational arithmetic in the ECU): the code must be the nearest
  code of the reference, rounded half away from zero and saturated to ±32767, as the
  protocol quantises the exact torque once. Only where the reference lies within
  TIE_MARGIN_CODES (1e-9 code) of a half code, where the double reference cannot tell the
  side of the tie, is either neighbour accepted. Anything else is a mismatch.
- lookup-table models 1, 2, 3: |code - reference| <= 0.5 code (the bus's rounding) + the
  table's full bound documented in lib/include/sat/sat_lut.h (and stated by tables.py in the
  header of every generated table): model 1 E1 M_tmax + 1 mN·m, model 2 E2 0.12 a phi R_N (6)
  + 1 mN·m, model 3 E3 + 1 mN·m, with E1, E2 <= 1e-4 (codegen.TABLE_MAX_ERROR) and E3 from
  the measured table's header (MeasuredReference); the reference saturated to ±32767.
"""
from __future__ import annotations

import csv
import dataclasses
import math
import pathlib
import sys
import time
from collections.abc import Callable, Sequence

import numpy as np

from . import protocol as proto
from . import reference as ref
from .codegen import TABLE_MAX_ERROR
from .ecu import Ecu, EcuError
from .params import TireParams

# model 0: where the reference is this close to a half code (in codes), both neighbours pass
TIE_MARGIN_CODES = 1e-9
# the "+ 1 mN·m" of every table bound (sat_lut.h): the rounding to mN·m and of the slip mapping
TABLE_ROUNDING_MNM = 1.0
_E = lambda x: f"{x:.0e}".replace("e-0", "e-")  # 1e-4, not 0.0001 or 1e-04
ACCEPTANCE_RULE = (
    "acceptance rule (torque in 0.1 N·m codes against the exact reference): model 0: the "
    "nearest code of the reference (half away from zero, saturated to ±32767), either "
    f"neighbour only within {_E(TIE_MARGIN_CODES)} code of a half code; table models 1, 2, 3: "
    f"|code - reference| <= 0.5 code + the table's bound (1: {_E(TABLE_MAX_ERROR)} M_tmax "
    f"+ 1 mN·m, 2: {_E(TABLE_MAX_ERROR)} 0.12 a phi R_N + 1 mN·m, 3: E3 + 1 mN·m)")

MODEL_NAMES = {0: "analytical (13)-(14)", 1: "empirical (2)", 2: "Smiley-Horne (3)-(5)",
               3: "measured table"}


@dataclasses.dataclass
class Job:
    param_set: int
    model: int
    slips_mdeg: Sequence[int]


@dataclasses.dataclass
class Expectation:
    """What the ECU must answer for (set, model): a result code, and for OK the reference."""

    result: proto.TorqueResult
    curve: Callable | None = None  # slip_deg array -> (torque N·m array, out_of_range array)
    tolerance_mNm: float = 0.0  # table models: the table's bound; model 0: 0 (nearest code)


@dataclasses.dataclass(eq=False)
class MeasuredReference:
    """Model 3's reference: the bench points the table was made from (slip mdeg from 0,
    torque mN·m, as tables.read_measured_csv reads them), linear between them, odd, clamped;
    and E3, the bound the table's generated header states against them
    (`bound NAME: |error| <= E3 mN·m`). Called like a model curve."""

    slip_mdeg: np.ndarray
    torque_mNm: np.ndarray
    e3_mNm: float

    def __call__(self, slip_deg):
        return ref.model3_measured(self.slip_mdeg, self.torque_mNm, slip_deg)


def measured_reference(m, e3_mNm: float | None = None) -> MeasuredReference:
    """A MeasuredReference of bench data m (tables.Measured). Without e3_mNm: the target
    `sat-gen measured` holds a table to by default, TABLE_MAX_ERROR * max |torque| of the
    points, which the E3 it proves and states never exceeds."""
    if e3_mNm is None:
        e3_mNm = TABLE_MAX_ERROR * float(np.max(np.abs(m.torque_mNm)))
    if not (math.isfinite(e3_mNm) and e3_mNm >= 0):
        raise ValueError(f"E3 must be a finite bound >= 0 mN·m, got {e3_mNm}")
    return MeasuredReference(np.asarray(m.slip_mdeg), np.asarray(m.torque_mNm, dtype=float),
                             float(e3_mNm))


def tolerance_mNm(p: TireParams, model: int, measured: MeasuredReference | None = None) -> float:
    """The error bound a torque may have beyond the bus's 0.5 code, in mN·m: 0 for model 0
    (its code must be the nearest one); for the lookup-table models the full bound of
    sat_lut.h, + 1 mN·m included: model 1 E1 M_tmax + 1, model 2 E2 0.12 a phi R_N (6) + 1
    (E1, E2 <= TABLE_MAX_ERROR = 1e-4, what every committed table is held to), model 3
    E3 + 1 (E3 of the measured table's header, from `measured`)."""
    if model == 0:
        return 0.0
    if model == 1:
        return TABLE_MAX_ERROR * ref.mtmax(p) * 1e3 + TABLE_ROUNDING_MNM
    if model == 2:
        return TABLE_MAX_ERROR * float(ref.eq6_mtmax_smiley_horne(p.a, p.phi, p.r_n)) * 1e3 + TABLE_ROUNDING_MNM
    if model == 3:
        if not isinstance(measured, MeasuredReference):
            raise TypeError("model 3's bound needs a MeasuredReference (its E3)")
        return measured.e3_mNm + TABLE_ROUNDING_MNM
    raise ValueError(f"model {model} has no error bound")


def nearest_codes(ref_mNm: float) -> tuple[int, ...]:
    """The codes model 0 may answer for a reference torque (mN·m): its nearest code, half
    away from zero, saturated to ±32767; both neighbours (each saturated) where the
    reference lies within TIE_MARGIN_CODES of a half code."""
    q = abs(ref_mNm) / proto.TORQUE_LSB_MNM
    low = math.floor(q)
    frac = q - low
    if abs(frac - 0.5) <= TIE_MARGIN_CODES:
        mags = {low, low + 1}
    else:
        mags = {low + 1 if frac > 0.5 else low}
    sign = -1 if ref_mNm < 0 else 1
    return tuple(sorted({sign * min(proto.TORQUE_CODE_MAX, m) for m in mags}))


def expectation(p: TireParams | None, model: int,
                measured: MeasuredReference | None = None) -> Expectation:
    """The protocol's result precedence (unknown model, unknown set, not available), and for
    result 0 the reference and the tolerance of the acceptance rule."""
    if model not in MODEL_NAMES:
        return Expectation(proto.TorqueResult.UNKNOWN_MODEL)
    if p is None:
        return Expectation(proto.TorqueResult.UNKNOWN_PARAM_SET)
    if model == 0:
        return Expectation(proto.TorqueResult.OK, lambda d: ref.model0_analytic(p, d), tolerance_mNm(p, 0))
    if model == 1:
        return Expectation(proto.TorqueResult.OK, lambda d: ref.model1_parabola(p, d), tolerance_mNm(p, 1))
    if model == 2:
        try:
            ref.smiley_horne_kbo(p)
        except ref.NotAvailable:
            return Expectation(proto.TorqueResult.MODEL_NOT_AVAILABLE)
        return Expectation(proto.TorqueResult.OK, lambda d: ref.model2_smiley_horne(p, d), tolerance_mNm(p, 2))
    if measured is None:
        return Expectation(proto.TorqueResult.MODEL_NOT_AVAILABLE)
    return Expectation(proto.TorqueResult.OK, measured, tolerance_mNm(p, 3, measured))


@dataclasses.dataclass
class Point:
    param_set: int
    model: int
    wheel: str
    slip_mdeg: int
    result: int | None = None  # None: no answer
    torque_code: int | None = None
    range_flag: int | None = None
    degraded: int | None = None
    expected_result: int = 0
    ref_mNm: float | None = None
    expected_code: int | None = None
    expected_range: int | None = None
    tolerance_mNm: float = 0.0
    latency_s: float | None = None
    padding: bool = False  # the repeated last slip of an odd-sized job

    @property
    def err_codes(self) -> float | None:
        """|answer - exact reference| in 0.1 N·m codes, the reference saturated to ±32767 as
        the protocol saturates the torque."""
        if self.torque_code is None or self.ref_mNm is None:
            return None
        lim = float(proto.TORQUE_CODE_MAX)
        exact = min(lim, max(-lim, self.ref_mNm / proto.TORQUE_LSB_MNM))
        return abs(self.torque_code - exact)

    @property
    def mismatch(self) -> str | None:
        if self.result is None:
            return "no answer"
        if self.result != self.expected_result:
            return f"result {self.result}, expected {self.expected_result}"
        if self.result != 0:
            if self.torque_code != 0 or self.range_flag != 0 or self.degraded != 1:
                return "result != 0 but torque/range not 0 or degraded not set"
            return None
        if self.degraded != 0:
            return "degraded set with result 0"
        if self.range_flag != self.expected_range:
            return f"range flag {self.range_flag}, expected {self.expected_range}"
        if self.model == 0:  # exact arithmetic: the nearest code, either one only at a tie
            allowed = nearest_codes(self.ref_mNm)
            if self.torque_code not in allowed:
                return (f"torque code {self.torque_code}, reference "
                        f"{self.ref_mNm / proto.TORQUE_LSB_MNM:.6f} codes: nearest code "
                        f"{' or '.join(map(str, allowed))}")
            return None
        limit = 0.5 + self.tolerance_mNm / proto.TORQUE_LSB_MNM
        if self.err_codes > limit + 1e-9:
            return (f"torque code {self.torque_code}, reference "
                    f"{self.ref_mNm / proto.TORQUE_LSB_MNM:.3f} codes: off by "
                    f"{self.err_codes:.3f} > {limit:.4f}")
        return None


@dataclasses.dataclass
class SweepResult:
    points: list[Point]
    elapsed_s: float
    requests: int
    answers: int
    unexpected_answers: int
    e2e_dropped: dict

    @property
    def mismatches(self) -> list[Point]:
        return [p for p in self.points if p.mismatch is not None]

    @property
    def missing(self) -> int:
        return self.requests - self.answers


class Progress:
    """A one-line progress bar on stderr (only when it is a terminal, or forced)."""

    def __init__(self, total: int, enabled: bool | None = None):
        self.total, self.done, self.last = total, 0, 0.0
        self.enabled = sys.stderr.isatty() if enabled is None else enabled

    def step(self, n: int = 1) -> None:
        self.done += n
        now = time.monotonic()
        if self.enabled and (now - self.last > 0.1 or self.done == self.total):
            self.last = now
            frac = self.done / max(1, self.total)
            bar = "#" * int(30 * frac)
            sys.stderr.write(f"\rsweep [{bar:<30}] {100 * frac:5.1f} % {self.done}/{self.total}")
            if self.done == self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def build_requests(jobs: Sequence[Job], expectations: dict) -> list[tuple[Job, list[Point]]]:
    """Pairs the slips of each job onto the two wheels: one command carries two points."""
    out = []
    for job in jobs:
        exp = expectations[(job.param_set, job.model)]
        slips = [max(-32768, min(32767, int(s))) for s in job.slips_mdeg]
        padded = len(slips) % 2 == 1
        if padded:  # an odd count: the last command repeats its slip on fr, not reported
            slips.append(slips[-1])
        arr = np.asarray(slips, dtype=float) / 1000.0
        if exp.curve is not None:
            torque_nm, oor = exp.curve(arr)
        for i in range(0, len(slips), 2):
            pts = []
            for k, wheel in ((i, "fl"), (i + 1, "fr")):
                pt = Point(job.param_set, job.model, wheel, slips[k], expected_result=int(exp.result),
                           tolerance_mNm=exp.tolerance_mNm)
                if exp.curve is not None:
                    pt.ref_mNm = float(torque_nm[k]) * 1000.0
                    pt.expected_code = proto.torque_code(pt.ref_mNm)
                    pt.expected_range = int(bool(oor[k]))
                pt.padding = padded and k == len(slips) - 1
                pts.append(pt)
            out.append((job, pts))
    return out


def record_answer(pts: list[Point], s: dict, latency_s: float) -> None:
    """The SAT_TORQUE answer s (raw signals) into the two points of its command."""
    for pt, torque, flag in ((pts[0], s["torque_fl"], s["range_fl"]),
                             (pts[1], s["torque_fr"], s["range_fr"])):
        pt.result, pt.torque_code, pt.range_flag = s["result"], torque, flag
        pt.degraded, pt.latency_s = s["degraded"], latency_s


def run_sweep(ecu: Ecu, jobs: Sequence[Job], expectations: dict, window: int = 16,
              answer_timeout: float = 0.5, progress: bool | None = None) -> SweepResult:
    """Pipelined: up to `window` commands in flight, matched by seq (0..255). window must not
    exceed the ECU's per-tick limit (16 by default) or it drops the excess by design.
    The ECU answers in order: a request is lost when answers to later ones overtake it by
    answer_timeout, or when no SAT_TORQUE at all arrives for answer_timeout (other frames,
    such as the SAT_STATUS an ECU sends every 100 ms, do not count as answers)."""
    if not 1 <= window <= 128:
        raise ValueError("window must be 1..128")
    requests = build_requests(jobs, expectations)
    bar = Progress(len(requests), progress)
    inflight: dict[int, tuple[list[Point], float]] = {}
    next_req, seq, answers, unexpected = 0, 0, 0, 0
    t0 = time.perf_counter()
    quiet_since = t0  # the last command sent or SAT_TORQUE received
    while next_req < len(requests) or inflight:
        while next_req < len(requests) and len(inflight) < window:
            job, pts = requests[next_req]
            while seq in inflight:
                seq = (seq + 1) % 256
            ecu.send("SAT_SLIP_CMD", model=job.model, slip_fl=pts[0].slip_mdeg,
                     slip_fr=pts[1].slip_mdeg, param_set=job.param_set, seq=seq)
            inflight[seq] = (pts, time.perf_counter())
            quiet_since = time.perf_counter()
            seq = (seq + 1) % 256
            next_req += 1
        got = ecu.receive(timeout=answer_timeout)
        if (got is not None and got[0] != proto.ID_TORQUE
                and time.perf_counter() - quiet_since < answer_timeout):
            continue  # another frame (SAT_STATUS): keep waiting
        # no SAT_TORQUE for answer_timeout, unless one is queued already (this process may
        # have been descheduled): read what has arrived
        while got is not None and got[0] != proto.ID_TORQUE:
            got = ecu.receive(timeout=0.0)
        now = time.perf_counter()
        if got is None:  # everything still in flight has timed out
            bar.step(len(inflight))
            inflight.clear()
            continue
        quiet_since = now
        frame_id, s, t_rx = got
        entry = inflight.pop(s["seq"], None)
        if entry is None:
            unexpected += 1
            continue
        pts, t_tx = entry
        answers += 1
        record_answer(pts, s, t_rx - t_tx)
        bar.step()
        # answers overtaken by later ones were lost: free their slots now
        for old in [q for q, (_, t) in inflight.items() if now - t > answer_timeout]:
            del inflight[old]
            bar.step()
    elapsed = time.perf_counter() - t0
    points = [pt for _, pts in requests for pt in pts if not pt.padding]
    return SweepResult(points, elapsed, len(requests), answers, unexpected, dict(ecu.rx.dropped))


def report(res: SweepResult, max_listed: int = 20) -> str:
    lines = []
    groups: dict[tuple[int, int], list[Point]] = {}
    for p in res.points:
        groups.setdefault((p.param_set, p.model), []).append(p)
    lines.append("| set | model | points | result | max err codes | max err N·m | RMS err N·m | out of range | mismatches |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for (st, model), pts in sorted(groups.items()):
        errs = np.array([p.err_codes for p in pts if p.err_codes is not None], dtype=float)
        results = sorted({p.result for p in pts if p.result is not None})
        mx = f"{errs.max():.3f}" if errs.size else "-"
        mxn = f"{errs.max() * 0.1:.4f}" if errs.size else "-"
        rms = f"{np.sqrt(np.mean(errs ** 2)) * 0.1:.4f}" if errs.size else "-"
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


PLOT_EXTRA = "pip install 'sat-tools[plot]'"


def pyplot():
    """matplotlib.pyplot on the Agg backend (files only, no display). EcuError (one line:
    sat-host exits 2) when matplotlib, the extra [plot], is not installed."""
    try:
        import matplotlib
    except ImportError:
        raise EcuError(f"the plots need matplotlib, which is not installed: {PLOT_EXTRA} "
                       "(or --no-plot)") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot(res: SweepResult, expectations: dict, outdir: pathlib.Path, titles: dict[int, str]) -> list[pathlib.Path]:
    """One PNG per parameter set: reference curves of each model (lines) and the ECU's
    answers (markers; x = flagged out of the validity range, where the reference is dotted),
    torque vs slip angle from 0 to the sweep's largest slip, like the
    paper's Fig. 1 (VI-3) and Fig. 2 (RHS). Needs the extra [plot] (pyplot())."""
    plt = pyplot()

    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    by_set: dict[int, list[Point]] = {}
    for p in res.points:
        if p.result == 0:
            by_set.setdefault(p.param_set, []).append(p)
    for st, pts in sorted(by_set.items()):
        fig, ax = plt.subplots(figsize=(8, 5), dpi=110)
        dmax = max(abs(p.slip_mdeg) for p in pts) / 1000.0
        d = np.linspace(0, dmax, 1000)
        for model in sorted({p.model for p in pts}):
            exp = expectations[(st, model)]
            torque, oor = exp.curve(d)
            line, = ax.plot(np.where(oor, np.nan, d), torque,
                            label=f"({model}) {MODEL_NAMES[model]}: reference")
            ax.plot(np.where(oor, d, np.nan), torque, ":", color=line.get_color(), lw=1)
            mp = [p for p in pts if p.model == model and p.slip_mdeg >= 0]
            step = max(1, len(mp) // 80)
            mp = sorted(mp, key=lambda p: p.slip_mdeg)[::step]
            for flag, marker, what in ((0, "o", "ECU over CAN"), (1, "x", "ECU, out of range")):
                sel = [p for p in mp if p.range_flag == flag]
                if sel:
                    ax.plot([p.slip_mdeg / 1000 for p in sel], [p.torque_code / 10 for p in sel],
                            marker, ms=3.5, mfc="none", color=line.get_color(),
                            label=f"({model}) {what}")
        ax.set_xlabel("slip angle δ, deg")
        ax.set_ylabel("self-aligning torque M_t, N·m")
        ax.set_title(titles.get(st, f"parameter set {st}"))
        ax.grid(True, alpha=0.3)
        ax.axhline(0, color="k", lw=0.6)
        ax.legend(fontsize=8)
        path = outdir / f"sweep_set{st}.png"
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    return written
