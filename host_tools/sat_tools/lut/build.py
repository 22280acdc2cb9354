"""Building lookup tables: the breakpoints that meet a maximum error with the fewest bytes.

Normalized tables (models 1 and 2, one for every tire) come from the curves of the double
reference (`model/reference.py`, CURVES); a measured table (model 3) from bench points
(bench_csv.Measured), its source being the piecewise-linear interpolation of those points.
For each, the uniform and the non-uniform layout (table.py) are fitted, each candidate's
bound is proven (lut_proof), and the one with the fewest bytes that meets the target is
taken (for measured data a power-of-two step when it costs at most POW2_PREFERENCE more:
it makes the slip mapping exact). gen/tables_c.py writes the result as C.
"""
from __future__ import annotations

import dataclasses
import math
import pathlib
from collections.abc import Callable
from fractions import Fraction

import numpy as np

from ..model import reference
from ..model.bench_csv import Measured, read_measured_csv
from .proof import Proof, prove, prove_measured
from .table import N_MAX, Y_FRAC_BITS, Table, make_nonuniform, make_uniform

# the error bound every committed table is held to (sat-gen tables, sat-gen measured's default), of
# the model's scale: M_tmax, 0.12 a phi R_N, max |torque| of the data
TABLE_MAX_ERROR = 1e-4

POW2_PREFERENCE = 1.125  # a power-of-two step is taken when it costs at most 12.5 % more bytes


@dataclasses.dataclass(frozen=True)
class Curve:
    """A normalized curve y = f(x) on [0, x_max] for every tire, from the reference."""

    c_name: str
    title: str
    source: str
    f: Callable  # x (dimensionless) -> y (dimensionless)
    x_max: Fraction
    max_df: float  # bound of |f'| on [0, x_max]
    max_d2f: float  # bound of |f''| on [0, x_max] (both curves are C1, piecewise C2)
    scale: float  # the full scale the error bound is relative to
    scale_name: str


def _parabola(x):
    return reference.eq2_parabola(x, 1.0, 1.0)


def _smiley_horne(u):
    # (3)-(5) with k_bo = 1, phi R_N = 1, a = 1: y = M / (a phi R_N) as a function of u
    return reference.eq3_5_smiley_horne(u, 1.0, 1.0, 1.0, 1.0)


CURVES = (
    Curve("sat_lut_parabola_norm", "(2) M / M_tmax = 2x - x^2, x = delta / delta_Mtmax",
          "reference.eq2_parabola(x, 1, 1)", _parabola,
          Fraction(6, 5), 2.0, 2.0, 1.0, "M_tmax"),
    Curve("sat_lut_smiley_horne_norm",
          "(3)-(5) M / (a phi R_N) as a function of u = k_bo delta / (phi R_N)",
          "reference.eq3_5_smiley_horne(u, 1, 1, 1, 1)", _smiley_horne,
          Fraction(2925, 1000), 0.4, 1.0, 0.12, "0.12 a phi R_N (6)"),
)


def _q_for(x_max: Fraction) -> int:
    """x_frac_bits keeping the end below 2^31."""
    return 31 - math.ceil(x_max).bit_length()


def _round_half_up(fr: Fraction) -> int:
    return math.floor(fr + Fraction(1, 2))


@dataclasses.dataclass
class Generated:
    name: str
    table: Table
    proof: Proof
    bound_rel: float  # the claimed bound, relative to the scale (normalized) or mNm (measured)
    candidates: dict  # kind -> bytes, for the header


def _y_of(curve: Curve, xu, q: int) -> np.ndarray:
    return np.array([round(float(curve.f(v / 2**q)) * 2**Y_FRAC_BITS) for v in xu], dtype=np.int64)


def _claim(bound_y: float, scale_y: float) -> float:
    """The stated relative bound: the proof plus 1e-9 for the 32-bit output gain, rounded up to
    two significant digits."""
    rel = bound_y / scale_y + 1e-9
    e = math.floor(math.log10(rel))
    return math.ceil(rel / 10**(e - 1)) * 10**(e - 1)


def _normalized_uniform(curve: Curve, q: int, target: float) -> Generated:
    f_x = lambda xu: curve.f(np.asarray(xu) / 2**q) * 2**Y_FRAC_BITS
    max_df = curve.max_df * 2**Y_FRAC_BITS / 2**q
    max_d2f = curve.max_d2f * 2**Y_FRAC_BITS / 2**(2 * q)
    scale_y = curve.scale * 2**Y_FRAC_BITS
    end = _round_half_up(curve.x_max * 2**q)

    def candidate(n: int) -> tuple[Table, bool]:  # the table, and a quick test at 33 points a step
        step = -(-end // (n - 1))
        t = make_uniform("normalized", q, step, _y_of(curve, np.arange(n, dtype=np.int64) * step, q))
        c = np.arange(0, (n - 1) * 65536 + 1, 2048, dtype=np.int64)
        c = c[c <= int(t.coord_of_x(end))]
        return t, bool(np.max(np.abs(t.at(c) - f_x(t.x_of_coord(c)))) <= target * scale_y)

    lo, hi = 2, N_MAX  # the error falls with n: bisect the quick test, then prove upwards
    while hi - lo > 1:
        mid = (lo + hi) // 2
        lo, hi = (lo, mid) if candidate(mid)[1] else (mid, hi)
    for n in range(max(3, hi - 4), N_MAX + 1):
        t, quick_ok = candidate(n)
        step = t.x_step
        if not quick_ok:
            continue
        c_end = _round_half_up(curve.x_max * 2**(q + 16) / step)
        proof = prove(t, f_x, max_df, min(c_end, t.last_coord), exact_mapping=False,
                      max_d2f=max_d2f)
        claim = _claim(proof.bound, scale_y)
        if claim <= target:
            return Generated(curve.c_name, t, proof, claim, {})
    raise ValueError(f"{curve.c_name}: no uniform table within {N_MAX} entries")


def _normalized_nonuniform(curve: Curve, q: int, target: float) -> Generated:
    f_x = lambda xu: curve.f(np.asarray(xu, dtype=np.float64) / 2**q) * 2**Y_FRAC_BITS
    max_df = curve.max_df * 2**Y_FRAC_BITS / 2**q
    max_d2f = curve.max_d2f * 2**Y_FRAC_BITS / 2**(2 * q)
    scale_y = curve.scale * 2**Y_FRAC_BITS
    end = _round_half_up(curve.x_max * 2**q)
    budget = target * scale_y * 0.98
    for _attempt in range(20):
        xs = [0]
        while xs[-1] < end:
            a = xs[-1]
            ya = round(float(f_x(a)))

            def ok(b: int, a=a, ya=ya, budget=budget) -> bool:
                # the chord a..b (values rounded) within budget, 257 points; a, ya and budget
                # are bound as they are now (ok is called in this iteration only)
                yb = round(float(f_x(b)))
                s = np.linspace(a, b, 257)
                chord = ya + (yb - ya) * (s - a) / (b - a)
                return float(np.max(np.abs(chord - f_x(s)))) <= budget - 2.0
            if ok(end):
                xs.append(end)
                break
            lo, hi = a + 1, end  # ok(lo) assumed (a 1-unit segment), ok(hi) false
            while hi - lo > 1:
                mid = (lo + hi) // 2
                lo, hi = (mid, hi) if ok(mid) else (lo, mid)
            xs.append(lo)
        t = make_nonuniform("normalized", q, xs, [round(float(f_x(v))) for v in xs])
        if not t.slopes_within_points():  # sat_lut_check() would refuse it
            raise ValueError(f"{curve.c_name}: a slope leaves its points")
        proof = prove(t, f_x, max_df, end, exact_mapping=False, max_d2f=max_d2f)
        claim = _claim(proof.bound, scale_y)
        if claim <= target:
            return Generated(curve.c_name, t, proof, claim, {})
        budget *= 0.95
    raise ValueError(f"{curve.c_name}: no non-uniform table meets {target}")


def _pick(cands: list[Generated], pow2: Generated | None = None) -> Generated:
    best = min(cands, key=lambda g: g.table.nbytes)
    if pow2 is not None and pow2.table.nbytes <= POW2_PREFERENCE * best.table.nbytes:
        best = pow2
    best.candidates = {g.table.layout_label: g.table.nbytes for g in cands + ([pow2] if pow2 else [])}
    return best


def normalized_table(curve: Curve, target: float) -> Generated:
    """The smallest table of a normalized curve meeting target (relative to curve.scale).

    A power-of-two step is not a candidate here: the slip -> x mapping multiplies by a
    per-tire constant anyway, so such a step makes nothing cheaper or exact."""
    q = _q_for(curve.x_max)
    return _pick([_normalized_uniform(curve, q, target), _normalized_nonuniform(curve, q, target)])


# --- measured data ----------------------------------------------------------------------------

def _divisors(n: int) -> list[int]:
    small = [d for d in range(1, int(math.isqrt(n)) + 1) if n % d == 0]
    return sorted(set(small + [n // d for d in small]))


def _measured_nonuniform(m: Measured, target_mNm: float) -> Generated | None:
    """Fewest breakpoints among the data points (the kinks of the interpolant), by dynamic
    programming: a chord between points i and j is within target iff it is at every data
    point between them (both are linear in between)."""
    xs, ys = m.slip_mdeg.astype(np.float64), m.torque_mNm
    n = len(xs)
    budget = target_mNm - 1.0  # the rounding of y and of the slope
    if budget <= 0 or n > 2000:
        return None
    for _attempt in range(10):
        best = np.full(n, np.inf)
        prev = np.zeros(n, dtype=np.int64)
        best[0] = 0
        for i in range(n - 1):
            if not np.isfinite(best[i]):
                continue
            for jj in range(i + 1, n):  # every chord from i (a neighbour always fits)
                seg = slice(i, jj + 1)
                chord = ys[i] + (ys[jj] - ys[i]) * (xs[seg] - xs[i]) / (xs[jj] - xs[i])
                if np.max(np.abs(chord - ys[seg])) > budget and jj > i + 1:
                    continue
                if best[i] + 1 < best[jj]:
                    best[jj], prev[jj] = best[i] + 1, i
        path = [n - 1]
        while path[-1] != 0:
            path.append(int(prev[path[-1]]))
        idx = path[::-1]
        bx = m.slip_mdeg[idx]
        t = make_nonuniform("slip_torque", 0, bx, np.round(ys[idx]).astype(np.int64))
        if not t.slopes_within_points():  # sat_lut_check() would refuse it: uniform only
            return None
        proof = prove_measured(t, m)
        if proof.bound <= target_mNm:
            return Generated("", t, proof, _claim_abs(proof.bound), {})
        budget -= proof.bound - target_mNm + 0.5
        if budget <= 0:
            return None
    return None


def _claim_abs(bound_mNm: float) -> float:
    """A measured table's stated bound in mN·m: the proof rounded up to 0.001 mN·m."""
    return math.ceil(bound_mNm * 1000.0 + 1e-9) / 1000.0


def _measured_uniform(m: Measured, target_mNm: float, pow2: bool,
                      n_max: int = N_MAX) -> Generated | None:
    """The fewest entries (at most n_max) with a step that divides the slip range (so the
    table ends where the data ends); with pow2 only power-of-two steps."""
    xs, ys = m.slip_mdeg.astype(np.float64), m.torque_mNm
    f = lambda xu: np.interp(xu, xs, ys)
    end = int(m.slip_mdeg[-1])
    steps = [d for d in _divisors(end) if end // d + 1 <= n_max and (not pow2 or d & (d - 1) == 0)]
    for step in sorted(steps, reverse=True):  # largest step = fewest entries first
        grid = np.arange(0, end + 1, step)
        t = make_uniform("slip_torque", 0, step, np.round(f(grid)).astype(np.int64))
        quick = np.arange(0, end + 1, max(1, step // 16))
        quick_c = (quick * 65536) // step
        if np.max(np.abs(t.at(quick_c) - f(quick))) > target_mNm:
            continue
        proof = prove_measured(t, m)
        if proof.bound <= target_mNm:
            return Generated("", t, proof, _claim_abs(proof.bound), {})
    return None


def measured_table(m: Measured, name: str, target_mNm: float) -> Generated:
    """The smallest table of measured data within target_mNm of the data's interpolant."""
    cands = [g for g in (_measured_uniform(m, target_mNm, False),
                         _measured_nonuniform(m, target_mNm)) if g is not None]
    # a power-of-two step only when it could be chosen (bytes within POW2_PREFERENCE)
    limit = int(POW2_PREFERENCE * min(g.table.nbytes for g in cands)) // 4 if cands else N_MAX
    pow2 = _measured_uniform(m, target_mNm, True, min(limit, N_MAX))
    if not cands and pow2 is None:
        raise ValueError(f"{name}: no table within {target_mNm} mN·m and {N_MAX} entries")
    g = _pick(cands or [pow2], pow2 if cands else None)
    g.name = name
    return g


def measured_generated(csv_path: pathlib.Path, name: str, max_error: float | None,
                       max_error_Nm: float | None):
    """`sat-gen measured`'s table of a bench CSV: (Generated, the CSV's points, the
    target in N·m, the target's text). The target is max_error_Nm, else max_error (default
    TABLE_MAX_ERROR) * max |torque|. bench_csv.CsvError, ValueError (no table within it)."""
    probe = read_measured_csv(csv_path, zero_tol_Nm=float("inf"))
    full_scale_Nm = float(max(abs(probe.torque_mNm))) / 1000.0
    target_Nm = max_error_Nm if max_error_Nm is not None else (max_error or TABLE_MAX_ERROR) * full_scale_Nm
    m = read_measured_csv(csv_path, zero_tol_Nm=target_Nm)
    g = measured_table(m, name, target_Nm * 1000.0)
    target_text = f"target: {target_Nm:.6g} N·m" + (
        "" if max_error_Nm is not None else
        f" = {max_error or TABLE_MAX_ERROR:g} * max |torque| {full_scale_Nm:.6g} N·m")
    return g, m, target_Nm, target_text
