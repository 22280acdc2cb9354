"""The sweep engine: the jobs of a plan (sweep_plan) sent to the ECU as SAT_SLIP_CMD, two slips
per command (one a wheel), pipelined up to a window of commands in flight; every answer
E2E-checked by the Ecu, paired with its command by seq and timed; what is not answered within
the answer timeout is lost. Each point is judged by sweep_rule (Point.mismatch); sweep_report
prints the result, sweep_plot draws it.
"""
from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Sequence

import numpy as np

from ...spec import can as proto
from ..ecu import Ecu
from .plan import Job
from .rule import Point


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
