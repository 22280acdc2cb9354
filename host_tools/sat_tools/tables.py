"""Lookup tables for lib/ (sat/sat_lut.h): breakpoints that meet a maximum error with the
fewest bytes, a bit-exact model of sat_lut_at(), the C source, and the CSV reader of
measured bench data (model 3).

Normalized tables (models 1 and 2) come from the double reference (`reference.py`); a
measured table comes from a CSV of (slip angle deg, torque N·m) points, its source being the
piecewise-linear interpolation of those points. Every table is proven by evaluating the
bit-exact model at every table coordinate (or, for segments wider than 2^16 coordinates, at
2^16 + 1 evenly spaced ones plus a slope bound for the gaps); the header of the emitted C
states that proven bound and the table's size in bytes.

A non-uniform table of at most 256 entries also gets a bucket index when it is small (at most
2 buckets per entry): bucket[b] = the segment holding b << bucket_shift, with the widest
power-of-two bucket that holds at most one breakpoint past that segment's start, so the C
engine finds a segment with one load and one compare; the bit-exact model takes the same path.
"""
from __future__ import annotations

import csv
import dataclasses
import io
import math
import pathlib
from fractions import Fraction
from typing import Callable

import numpy as np

from . import reference

Y_FRAC_BITS = 30  # SAT_LUT_NORM_Y_FRAC_BITS
Y_ABS_MAX = 1 << 30  # SAT_LUT_Y_ABS_MAX
N_MAX = 4096  # SAT_LUT_N_MAX
BUCKET_N_MAX = 256  # SAT_LUT_BUCKET_N_MAX: segments fit a uint8_t
BUCKETS_PER_ENTRY_MAX = 2  # a bucket index is emitted when it has at most 2 buckets per entry
POW2_PREFERENCE = 1.125  # a power-of-two step is taken when it costs at most 12.5 % more bytes


# --- the table and a bit-exact model of the C engine ------------------------------------------

@dataclasses.dataclass
class Table:
    """One sat_lut_t."""

    kind: str  # "uniform" | "nonuniform"
    quantity: str  # "normalized" | "slip_torque"
    x_frac_bits: int
    y: np.ndarray  # int64 values
    x_step: int = 0  # uniform
    x: np.ndarray | None = None  # non-uniform breakpoints (int64)
    slope: np.ndarray | None = None  # non-uniform slopes (int64)
    slope_shift: int = 0
    bucket: np.ndarray | None = None  # non-uniform: the bucket index (segments), or None
    bucket_shift: int = 0

    @property
    def n(self) -> int:
        return len(self.y)

    @property
    def x_end(self) -> int:
        return (self.n - 1) * self.x_step if self.kind == "uniform" else int(self.x[-1])

    @property
    def nbytes(self) -> int:
        """Bytes of the const arrays (y, and x, slope and the bucket index when non-uniform)."""
        if self.kind == "uniform":
            return 4 * self.n
        return 12 * self.n - 4 + (0 if self.bucket is None else len(self.bucket))

    def breakpoints(self) -> np.ndarray:
        """Breakpoints in x units."""
        if self.kind == "uniform":
            return np.arange(self.n, dtype=np.int64) * self.x_step
        return self.x.astype(np.int64)

    def coord_of_x(self, xu):
        """Table coordinate of an x (x units, may be fractional): Q16 steps or x itself."""
        xu = np.asarray(xu, dtype=np.float64)
        return xu * 65536.0 / self.x_step if self.kind == "uniform" else xu

    def x_of_coord(self, c):
        c = np.asarray(c, dtype=np.float64)
        return c * self.x_step / 65536.0 if self.kind == "uniform" else c

    @property
    def last_coord(self) -> int:
        return (self.n - 1) << 16 if self.kind == "uniform" else self.x_end

    def at(self, c) -> np.ndarray:
        """sat_lut_at(), bit-exact, on an array of uint32 coordinates."""
        c = np.asarray(c, dtype=np.int64)
        y = self.y.astype(np.int64)
        out = np.empty_like(c)
        end = c >= self.last_coord
        out[end] = y[-1]
        ci = c[~end]
        if self.kind == "uniform":
            i = ci >> 16
            out[~end] = y[i] + _round_shift((y[i + 1] - y[i]) * (ci & 0xFFFF), 16)
        else:
            x = self.x.astype(np.int64)
            if self.bucket is not None:  # as the C: the bucket's segment, then one compare
                b = np.minimum(ci >> self.bucket_shift, len(self.bucket) - 1)
                i = self.bucket.astype(np.int64)[b]
                i = i + (x[i + 1] <= ci)
            else:
                i = np.searchsorted(x, ci, side="right") - 1
            prod = self.slope.astype(np.int64)[i] * (ci - x[i])
            assert np.all(np.abs(prod) < 2**62), "slope * dx beyond the exact numpy range"
            out[~end] = np.clip(y[i] + _round_shift(prod, self.slope_shift), -2**31, 2**31 - 1)
        return out


def _round_shift(v: np.ndarray, s: int) -> np.ndarray:
    """round(v / 2^s), half away from zero, as sat_round_shift()."""
    v = np.asarray(v, dtype=np.int64)
    mag = (np.abs(v) + (1 << (s - 1))) >> s
    return np.where(v < 0, -mag, mag)


def _slopes(xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, int]:
    """Segment slopes in 2^-shift y per x unit, with the largest shift <= 62 keeping them
    below 2^31."""
    real = [Fraction(int(ys[i + 1] - ys[i]), int(xs[i + 1] - xs[i])) for i in range(len(xs) - 1)]
    biggest = max(abs(r) for r in real)
    shift = 62
    while shift > 1 and biggest * (1 << shift) >= 2**31 - 1:
        shift -= 1
    slope = np.array([round(r * (1 << shift)) for r in real], dtype=np.int64)
    return slope, shift


def make_uniform(quantity: str, q: int, step: int, ys) -> Table:
    return Table("uniform", quantity, q, np.asarray(ys, dtype=np.int64), x_step=int(step))


def buckets_ok(xs: np.ndarray, bucket: np.ndarray, shift: int) -> bool:
    """The rules sat_lut_check() applies to a bucket index: n_buckets = (x[n-2] >> shift) + 1,
    bucket[b] the segment holding b << shift, and no interior breakpoint past x[bucket[b] + 1]
    inside the bucket (the last one reaching to x_end), so one compare finds the segment."""
    xs = [int(v) for v in xs]
    n = len(xs)
    if n > BUCKET_N_MAX or len(bucket) != (xs[n - 2] >> shift) + 1:
        return False
    seg = 0
    for b in range(len(bucket)):
        lo = b << shift
        while seg + 2 < n and xs[seg + 1] <= lo:
            seg += 1
        hi = xs[-1] if b + 1 == len(bucket) else (b + 1) << shift
        if int(bucket[b]) != seg or (seg + 2 < n and xs[seg + 2] < hi):
            return False
    return True


def _bucket_index(xs: np.ndarray) -> tuple[np.ndarray, int] | None:
    """The widest power-of-two buckets (fewest bytes) for which one compare after the bucket's
    segment finds the segment of every coordinate; None when the table is too long for a uint8_t
    index or the index would have more than BUCKETS_PER_ENTRY_MAX buckets per entry."""
    n = len(xs)
    if n > BUCKET_N_MAX:
        return None
    for shift in range(31, -1, -1):  # the widest first; the narrower, the likelier it holds
        nb = (int(xs[n - 2]) >> shift) + 1
        if nb > BUCKETS_PER_ENTRY_MAX * n:
            return None
        lo = np.arange(nb, dtype=np.int64) << shift
        bucket = np.minimum(np.searchsorted(xs, lo, side="right") - 1, n - 2)
        if buckets_ok(xs, bucket, shift):
            return bucket.astype(np.int64), shift
    return None


def make_nonuniform(quantity: str, q: int, xs, ys) -> Table:
    xs = np.asarray(xs, dtype=np.int64)
    ys = np.asarray(ys, dtype=np.int64)
    slope, shift = _slopes(xs, ys)
    index = _bucket_index(xs)
    bucket, bshift = index if index is not None else (None, 0)
    return Table("nonuniform", quantity, q, ys, x=xs, slope=slope, slope_shift=shift,
                 bucket=bucket, bucket_shift=bshift)


# --- proving the error of a table -------------------------------------------------------------

@dataclasses.dataclass
class Proof:
    max_err: float  # over the evaluated coordinates, in y units of the source function
    at_x: float  # where (x units)
    gap_term: float  # bound of the error between evaluated coordinates (0 when exhaustive)
    mapping_term: float  # 2 coordinates of slip-mapping error times the steepest slope
    exhaustive: bool

    @property
    def bound(self) -> float:
        return self.max_err + self.gap_term + self.mapping_term


def prove(table: Table, f_of_x: Callable, max_df: float, c_end: int, exact_mapping: bool,
          max_d2f: float | None = None) -> Proof:
    """The table against f (f_of_x takes x units, returns y units) on coordinates [0, c_end].

    max_df: a bound of |f'| in y units per x unit; max_d2f: of |f''| (y per x unit^2) where f
    is smooth, None where it is not. Between two evaluated coordinates g apart the error can
    grow by at most K g^2 / 8 + 1 (K = |f''|: the table is linear there, up to its rounding),
    or without max_d2f by (|T'| + |f'|) g / 2. exact_mapping: the slip -> coordinate map is
    exact (measured tables with a power-of-two or unit step), else 2 coordinates of error.
    """
    bps = table.breakpoints()
    coords_bp = np.array([int(v) for v in table.coord_of_x(bps)], dtype=np.int64)
    worst, worst_x, gap = 0.0, 0.0, 0.0
    exhaustive = True
    # steepest slope of the table, y per coordinate
    dy = np.abs(np.diff(table.y.astype(np.float64)))
    dc = np.diff(coords_bp).astype(np.float64)
    table_slope_c = float(np.max(dy / dc))
    f_slope_c = max_df * float(table.x_of_coord(1.0))  # y per coordinate
    for i in range(len(bps) - 1):
        lo, hi = int(coords_bp[i]), min(int(coords_bp[i + 1]), c_end)
        if lo > c_end:
            break
        width = hi - lo
        if width <= 65536:
            c = np.arange(lo, hi + 1, dtype=np.int64)
        else:
            c = np.linspace(lo, hi, 65537).round().astype(np.int64)  # width > 2^16: distinct
            exhaustive = False
            g = float(np.max(np.diff(c)))
            if max_d2f is not None:
                k = max_d2f * float(table.x_of_coord(1.0)) ** 2  # y per coordinate^2
                gap = max(gap, k * g * g / 8.0 + 1.0)
            else:
                gap = max(gap, (table_slope_c + f_slope_c) * g / 2.0)
        err = np.abs(table.at(c).astype(np.float64) - f_of_x(table.x_of_coord(c)))
        k = int(np.argmax(err))
        if err[k] > worst:
            worst, worst_x = float(err[k]), float(table.x_of_coord(c[k]))
    mapping = 0.0 if exact_mapping else 2.0 * max(table_slope_c, f_slope_c)
    return Proof(worst, worst_x, gap, mapping, exhaustive)


# --- normalized tables from the reference -----------------------------------------------------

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

            def ok(b: int) -> bool:  # the chord a..b (values rounded) within budget, 257 points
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
    best.candidates = {_label(g): g.table.nbytes for g in cands + ([pow2] if pow2 else [])}
    return best


def _label(g: Generated) -> str:
    t = g.table
    if t.kind == "nonuniform":
        return "non-uniform"
    return "uniform, power-of-two step" if t.x_step & (t.x_step - 1) == 0 else "uniform"


def normalized_table(curve: Curve, target: float) -> Generated:
    """The smallest table of a normalized curve meeting target (relative to curve.scale).

    A power-of-two step is not a candidate here: the slip -> x mapping multiplies by a
    per-tire constant anyway, so such a step makes nothing cheaper or exact."""
    q = _q_for(curve.x_max)
    return _pick([_normalized_uniform(curve, q, target), _normalized_nonuniform(curve, q, target)])


# --- measured data ----------------------------------------------------------------------------

class CsvError(ValueError):
    """A CSV of bench points that cannot be used; the message lists every problem found."""


@dataclasses.dataclass
class Measured:
    slip_mdeg: np.ndarray  # int64, strictly increasing, starting at 0
    torque_mNm: np.ndarray  # float64
    notes: list[str]


def read_measured_csv(path: pathlib.Path, zero_tol_Nm: float) -> Measured:
    """Reads (slip angle deg, torque N·m) rows. Blank lines and lines starting with '#' are
    ignored; the first other line is the header (two names). Every bad row is reported with
    its line number and the file is rejected; so is a slip that does not increase strictly,
    a slip that is negative or not a multiple of 0.001 deg, fewer than 3 points, and a torque
    at slip 0 farther than zero_tol_Nm from 0 (odd symmetry makes M(0) = 0)."""
    text = pathlib.Path(path).read_text()
    errors: list[str] = []
    header_seen = False
    rows: list[tuple[int, int, float]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = [f.strip() for f in next(csv.reader(io.StringIO(stripped)))]
        if not header_seen:
            header_seen = True
            if len(fields) != 2 or _is_number(fields[0]):
                errors.append(f"line {lineno}: expected a header row of two column names "
                              f"(slip angle deg, torque N·m), got {stripped!r}")
            continue
        if len(fields) != 2:
            errors.append(f"line {lineno}: expected 2 fields, got {len(fields)}: {stripped!r}")
            continue
        try:
            slip, torque = float(fields[0]), float(fields[1])
        except ValueError:
            errors.append(f"line {lineno}: not a number: {stripped!r}")
            continue
        if not (math.isfinite(slip) and math.isfinite(torque)):
            errors.append(f"line {lineno}: not finite: {stripped!r}")
            continue
        mdeg = round(slip * 1000.0)
        if abs(mdeg - slip * 1000.0) > 1e-6:
            errors.append(f"line {lineno}: slip {slip} deg is not a multiple of 0.001 deg")
            continue
        if mdeg < 0:
            errors.append(f"line {lineno}: negative slip {slip} deg (the table is odd-symmetric: "
                          "give 0 .. max)")
            continue
        if abs(torque * 1000.0) > 2**30 - 1:
            errors.append(f"line {lineno}: |torque| {torque} N·m beyond the table's 1073741 N·m")
            continue
        rows.append((lineno, mdeg, torque))
    if not header_seen:
        errors.append("no header row")
    for (l0, s0, _), (l1, s1, _) in zip(rows, rows[1:]):
        if s1 <= s0:
            errors.append(f"line {l1}: slip {s1 / 1000} deg does not increase (line {l0}: "
                          f"{s0 / 1000} deg)")
    notes: list[str] = []
    if rows and rows[0][1] == 0:
        if abs(rows[0][2]) > zero_tol_Nm:
            errors.append(f"line {rows[0][0]}: torque {rows[0][2]} N·m at slip 0 is not 0 "
                          f"(odd symmetry; tolerance {zero_tol_Nm} N·m)")
        elif rows[0][2] != 0.0:
            notes.append(f"line {rows[0][0]}: torque {rows[0][2]} N·m at slip 0 taken as 0")
        rows[0] = (rows[0][0], 0, 0.0)
    elif rows:
        notes.append("point (0 deg, 0 N·m) added: odd symmetry makes M(0) = 0")
        rows.insert(0, (0, 0, 0.0))
    if len(rows) < 3:
        errors.append(f"{len(rows)} points: at least 3 are needed")
    if errors:
        raise CsvError(f"{path}: " + "; ".join(errors) if len(errors) == 1
                       else f"{path}:\n  " + "\n  ".join(errors))
    return Measured(np.array([r[1] for r in rows], dtype=np.int64),
                    np.array([r[2] * 1000.0 for r in rows], dtype=np.float64), notes)


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def _divisors(n: int) -> list[int]:
    small = [d for d in range(1, int(math.isqrt(n)) + 1) if n % d == 0]
    return sorted(set(small + [n // d for d in small]))


def _measured_nonuniform(m: Measured, target_mNm: float) -> Generated | None:
    """Fewest breakpoints among the data points (the kinks of the interpolant), by dynamic
    programming: a chord between points i and j is within target iff it is at every data
    point between them (both are linear in between)."""
    xs, ys = m.slip_mdeg.astype(np.float64), m.torque_mNm
    n = len(xs)
    f = lambda xu: np.interp(xu, xs, ys)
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
        proof = prove_measured(t, m)
        if proof.bound <= target_mNm:
            return Generated("", t, proof, _claim_abs(proof.bound), {})
        budget -= proof.bound - target_mNm + 0.5
        if budget <= 0:
            return None
    return None


def prove_measured(table: Table, m: Measured) -> Proof:
    """A measured table at every integer slip of its range, through the coordinate the C
    mapping computes (floor(d 2^16 / step) for uniform tables, d itself otherwise), against
    the data's interpolant: exhaustive over the inputs. A step that is not a power of two
    has a rounded 32-bit gain in C: one coordinate either way, counted as the mapping term."""
    d = np.arange(0, table.x_end + 1, dtype=np.int64)
    c = (d << 16) // table.x_step if table.kind == "uniform" else d
    want = np.interp(d.astype(np.float64), m.slip_mdeg.astype(np.float64), m.torque_mNm)
    err = np.abs(table.at(c) - want)
    k = int(np.argmax(err))
    exact = table.kind != "uniform" or table.x_step & (table.x_step - 1) == 0
    mapping = 0.0
    if not exact:
        mapping = 2.0 * float(np.max(np.abs(np.diff(table.y)))) / 65536.0
    return Proof(float(err[k]), float(d[k]), 0.0, mapping, True)


def _max_slope(m: Measured) -> float:
    return float(np.max(np.abs(np.diff(m.torque_mNm) / np.diff(m.slip_mdeg))))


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


# --- C source ---------------------------------------------------------------------------------

def _c_array(ctype: str, name: str, values, per_line: int = 8) -> str:
    vals = [str(int(v)) + ("u" if ctype == "uint32_t" else "") for v in values]
    lines = ["    " + ", ".join(vals[i:i + per_line]) + "," for i in range(0, len(vals), per_line)]
    return f"static const {ctype} {name}[{len(vals)}] = {{\n" + "\n".join(lines) + "\n};\n"


def render_table(g: Generated, doc: list[str]) -> str:
    """One table: its comment (doc lines), arrays and the sat_lut_t."""
    t = g.table
    comment = "\n".join(f" * {d}" if d else " *" for d in doc)
    parts = [f"/*\n{comment}\n */\n", _c_array("int32_t", f"{g.name}_y", t.y)]
    if t.kind == "nonuniform":
        parts.append(_c_array("uint32_t", f"{g.name}_x", t.x))
        parts.append(_c_array("int32_t", f"{g.name}_slope", t.slope, per_line=6))
    if t.bucket is not None:
        parts.append(_c_array("uint8_t", f"{g.name}_bucket", t.bucket, per_line=16))
    kind = "SAT_LUT_UNIFORM" if t.kind == "uniform" else "SAT_LUT_NONUNIFORM"
    qty = "SAT_LUT_QTY_NORMALIZED" if t.quantity == "normalized" else "SAT_LUT_QTY_SLIP_TORQUE"
    fields = [f".kind = {kind}", f".quantity = {qty}", f".x_frac_bits = {t.x_frac_bits}u",
              f".slope_shift = {t.slope_shift}u", f".n = {t.n}u", f".x_step = {t.x_step}u",
              f".x_end = {t.x_end}u", f".y = {g.name}_y",
              f".x = {g.name + '_x' if t.kind == 'nonuniform' else 'NULL'}",
              f".slope = {g.name + '_slope' if t.kind == 'nonuniform' else 'NULL'}",
              f".bucket = {g.name + '_bucket' if t.bucket is not None else 'NULL'}",
              f".n_buckets = {0 if t.bucket is None else len(t.bucket)}u",
              f".bucket_shift = {t.bucket_shift}u"]
    parts.append(f"const sat_lut_t {g.name} = {{\n" + "".join(f"    {f},\n" for f in fields) + "};\n")
    return "\n".join(parts)


def _describe(g: Generated) -> list[str]:
    t = g.table
    arrays = ("y" if t.kind == "uniform" else "y, x and slope" if t.bucket is None
              else "y, x, slope and bucket")
    desc = [f"layout: {_label(g)}, {t.n} entries, {t.nbytes} bytes of const arrays "
            f"({arrays}) + the sat_lut_t",
            "candidates (bytes): " + ", ".join(f"{k} {v}" for k, v in sorted(g.candidates.items(),
                                                                        key=lambda kv: kv[1]))]
    if t.kind == "uniform":
        desc.append(f"x_step = {t.x_step} x units (x unit = 2^-{t.x_frac_bits})")
    else:
        desc.append(f"slope unit = 2^-{t.slope_shift} y per x unit (x unit = 2^-{t.x_frac_bits})")
        if t.bucket is not None:
            desc.append(f"search: bucket index of {len(t.bucket)} buckets of 2^{t.bucket_shift} x units "
                        "(segment = bucket[min(c >> shift, n_buckets - 1)], then one compare)")
        else:
            desc.append(f"search: binary, {math.ceil(math.log2(max(t.n - 1, 2)))} steps")
    p = g.proof
    if t.quantity == "slip_torque":
        where = f"every slip 0..{t.x_end} mdeg through the C coordinate mapping"
    else:
        where = ("every table coordinate" if p.exhaustive
                 else "65537 evenly spaced table coordinates per segment")
    desc.append(f"proof: {where}; largest error {p.max_err:.4g} at x = {p.at_x:.6g} x units; "
                f"gap term {p.gap_term:.3g}, slip-mapping term {p.mapping_term:.3g} (y units)")
    return desc


def render_normalized(gens: list[Generated], curves: tuple[Curve, ...], command: str,
                      target: float) -> str:
    blocks = []
    for g, c in zip(gens, curves):
        doc = [f"{c.title}, x in [0, {float(c.x_max):g}], y Q30",
               f"source: host_tools/sat_tools/{c.source}",
               f"bound {g.name}: |error| <= {g.bound_rel:.2g} * {c.scale_name} + 1 mN·m "
               f"(requested {target:g})"] + _describe(g)
        blocks.append(render_table(g, doc))
    total = sum(g.table.nbytes for g in gens)
    return (f"/*\n * GENERATED by `{command}` (host_tools/sat_tools/tables.py): do not edit.\n"
            " * The normalized lookup tables of the empirical models (2) and (3)-(5), one for every\n"
            " * tire; sat_empirical.c scales them to a parameter set at init. Each bound is proven\n"
            " * against the double reference and tested exhaustively by\n"
            " * tests/python/test_lut_vs_reference.py.\n"
            f" * size: {total} bytes of const arrays in all\n */\n"
            "#include <stddef.h>\n\n#include \"sat/sat_lut.h\"\n\n" + "\n".join(blocks))


def render_measured(g: Generated, m: Measured, command: str, source: str, target_mNm: float,
                    extra: list[str]) -> str:
    doc = [f"measured data: slip mdeg -> torque mN·m, slip range [0, {g.table.x_end}] mdeg",
           f"source: {source} ({len(m.slip_mdeg)} points, piecewise-linear between them)",
           f"bound {g.name}: |error| <= {g.bound_rel:.3f} mN·m against the data's interpolant "
           f"(requested {target_mNm:.3f} mN·m)"] + _describe(g) + m.notes + extra
    return (f"/*\n * GENERATED by `{command}` (host_tools/sat_tools/tables.py): do not edit.\n"
            f" * size: {g.table.nbytes} bytes of const arrays\n */\n"
            "#include <stddef.h>\n\n#include \"sat/sat_lut.h\"\n\n" + render_table(g, doc))


# --- the synthetic example ----------------------------------------------------------------------

def synthetic_csv(tire, to_deg: float, step_deg: float, noise_Nm: float, seed: int,
                  command: str) -> str:
    """Bench-like points from model 0 (13)-(14) of a catalogue tire plus Gaussian noise (none
    at slip 0)."""
    rng = np.random.default_rng(seed)
    n = int(round(to_deg / step_deg)) + 1
    slip = np.round(np.arange(n) * step_deg, 3)
    torque, _ = reference.model0_analytic(tire.params, slip)
    torque = torque + rng.normal(0.0, noise_Nm, n)
    torque[0] = 0.0
    lines = ["# SYNTHETIC DATA, NOT A BENCH MEASUREMENT.",
             f"# Made by: {command}",
             f"# = model 0 (13)-(14) of {tire.name} (built-in set {tire.slot}) from sat_tools.reference, plus",
             f"# Gaussian noise of sigma {noise_Nm} N·m (seed {seed}); torque 0 at slip 0 (odd symmetry).",
             "# Columns: slip angle in deg, self-aligning torque in N·m.",
             "slip_deg,torque_Nm"]
    lines += [f"{s:.3f},{t:.4f}" for s, t in zip(slip, torque)]
    return "\n".join(lines) + "\n"
