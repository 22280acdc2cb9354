"""The fixed-point C library against the double reference, exhaustively (sat-compare: cli.py).

Every slip code of the protocol (int16, 0.001 deg: -32768..32767) is evaluated by the C
library (through libsat_py.so) and by `reference`, for both built-in sets and for N random
valid parameter sets (seeded). Contract checked: |C - reference| <= max(1 mN·m,
1e-6 * M_tmax), the reference clipped to int32 where the C code saturates, and the
out-of-range / saturated flags equal to the reference's.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from ..model import reference
from ..model.params import PARAMS, TireParams
from .clib import SatLib

SLIP_CODES = np.arange(-32768, 32768, dtype=np.int64)
INT32_MIN, INT32_MAX = -(2**31), 2**31 - 1
FLAG_OUT_OF_RANGE, FLAG_SATURATED = 0x01, 0x02


def bound_mNm(p: TireParams) -> float:
    """The accuracy contract of the analytical model: max(1 mN·m, 1e-6 M_tmax)."""
    return max(1.0, 1e-6 * reference.mtmax(p) * 1e3)


def documented_bound_mNm(p: TireParams) -> float:
    """The tighter bound sat.h documents for sat_analytic_eval, 0.5 + 2^-63 max(M_tmax, 1)
    mN·m (plus 1e-6 for the double)."""
    return 0.5 + 2.0**-63 * max(reference.mtmax(p) * 1e3, 1.0) + 1e-6


@dataclasses.dataclass
class SetResult:
    params: TireParams
    count: int
    max_err_mNm: float
    at_code: int
    rms_err_mNm: float
    bound_mNm: float
    documented_bound_mNm: float
    flag_mismatches: int

    @property
    def ok(self) -> bool:
        return self.max_err_mNm <= self.bound_mNm and self.flag_mismatches == 0


def compare_analytic(lib: SatLib, p: TireParams, codes=SLIP_CODES) -> SetResult:
    codes = np.asarray(codes, dtype=np.int64)
    torque, flags = lib.analytic_sweep(p, int(codes[0]), len(codes))
    assert np.array_equal(codes, np.arange(codes[0], codes[0] + len(codes))), "contiguous codes"
    ref_nm, ref_oor = reference.model0_analytic(p, codes / 1000.0)
    ref_mNm = ref_nm * 1000.0
    saturated = np.abs(ref_mNm) > INT32_MAX + 0.5
    expected = np.clip(ref_mNm, INT32_MIN, INT32_MAX)
    err = np.abs(torque.astype(np.float64) - expected)
    worst = int(np.argmax(err))
    ref_flags = np.where(ref_oor, FLAG_OUT_OF_RANGE, 0) | np.where(saturated, FLAG_SATURATED, 0)
    # At a torque within the C code's error of the int32 limit, either flag value is right.
    near_limit = np.abs(np.abs(ref_mNm) - INT32_MAX) <= documented_bound_mNm(p)
    mismatch = (flags != ref_flags) & ~near_limit
    return SetResult(p, len(codes), float(err[worst]), int(codes[worst]),
                     float(np.sqrt(np.mean(err * err))), bound_mNm(p), documented_bound_mNm(p),
                     int(np.count_nonzero(mismatch)))


def random_valid_sets(n: int, seed: int) -> list[TireParams]:
    """n valid sets: each field log-uniform over its whole range, ends included now and then."""
    rng = np.random.default_rng(seed)
    out: list[TireParams] = []
    while len(out) < n:
        values = {}
        for s in PARAMS:
            lo = max(s.minimum, 1)
            r = rng.random()
            if r < 0.05:
                v = lo
            elif r < 0.10:
                v = s.maximum
            elif s.minimum == 0 and r < 0.15:
                v = 0
            else:
                v = int(round(np.exp(rng.uniform(np.log(lo), np.log(s.maximum)))))
            values[s.field] = v
        if values["theta_a_mdeg"] >= values["theta_b_mdeg"]:
            a, b = sorted((values["theta_a_mdeg"], values["theta_b_mdeg"]))
            values["theta_a_mdeg"], values["theta_b_mdeg"] = ((a, b) if a < b
                                                              else (a - 1 if a > 1 else 1, max(b, 2)))
        p = TireParams(**values)
        if p.validate() == 0:
            out.append(p)
    return out


def run(lib: SatLib, n_random: int, seed: int) -> tuple[list[SetResult], list[SetResult]]:
    builtin = [compare_analytic(lib, p) for p in lib.builtin]
    rand = [compare_analytic(lib, p) for p in random_valid_sets(n_random, seed)]
    return builtin, rand


def report(builtin: list[SetResult], rand: list[SetResult], seed: int) -> str:
    lines = ["C library (fixed point) vs double reference, model 0 (13)-(14), "
             f"every slip code -32768..32767 mdeg ({len(SLIP_CODES)} per set)", ""]
    lines.append("| set | M_tmax N·m | max |error| mN·m | at slip mdeg | RMS mN·m | bound mN·m | flags |")
    lines.append("|---|---|---|---|---|---|---|")
    for name, r in zip(("0 VI-3", "1 RHS"), builtin, strict=False):
        lines.append(f"| {name} | {reference.mtmax(r.params):.1f} | {r.max_err_mNm:.4f} | "
                     f"{r.at_code} | {r.rms_err_mNm:.4f} | {r.bound_mNm:g} | "
                     f"{'ok' if r.flag_mismatches == 0 else r.flag_mismatches} |")
    if rand:
        worst = max(rand, key=lambda r: r.max_err_mNm / r.bound_mNm)
        worst_abs = max(rand, key=lambda r: r.max_err_mNm)
        failed = [r for r in rand if not r.ok]
        lines += ["", f"{len(rand)} random valid sets (seed {seed}), {sum(r.count for r in rand)} points:",
                  f"- largest error / bound: {worst.max_err_mNm:.4f} mN·m of {worst.bound_mNm:g} "
                  f"({worst.max_err_mNm / worst.bound_mNm:.3f}) at slip {worst.at_code} mdeg, "
                  f"set {worst.params}",
                  f"- largest absolute error: {worst_abs.max_err_mNm:.4f} mN·m at slip "
                  f"{worst_abs.at_code} mdeg, M_tmax {reference.mtmax(worst_abs.params):.6g} N·m",
                  f"- sets outside the bound or with a flag mismatch: {len(failed)}"]
    return "\n".join(lines)
