"""The lookup table of lib/ (sat_lut_t, sat/sat_lut.h) in Python: its two layouts (uniform:
y at multiples of x_step; non-uniform: breakpoints x, values y, segment slopes, optionally a
bucket index), the arrays a non-uniform table derives from its breakpoints under the rules
sat_lut_check() applies, and a bit-exact model of sat_lut_at() (Table.at), which the proofs
(lut_proof) evaluate.

A non-uniform table of at most 256 entries also gets a bucket index when it is small (at most
2 buckets per entry): bucket[b] = the segment holding b << bucket_shift, with the widest
power-of-two bucket that holds at most one breakpoint past that segment's start, so the C
engine finds a segment with one load and one compare; the bit-exact model takes the same path.
"""
from __future__ import annotations

import dataclasses
from fractions import Fraction

import numpy as np

Y_FRAC_BITS = 30  # SAT_LUT_NORM_Y_FRAC_BITS
Y_ABS_MAX = 1 << 30  # SAT_LUT_Y_ABS_MAX
N_MAX = 4096  # SAT_LUT_N_MAX
BUCKET_N_MAX = 256  # SAT_LUT_BUCKET_N_MAX: segments fit a uint8_t
BUCKETS_PER_ENTRY_MAX = 2  # a bucket index is emitted when it has at most 2 buckets per entry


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

    @property
    def layout_label(self) -> str:
        """The layout as the generated headers name it."""
        if self.kind == "nonuniform":
            return "non-uniform"
        return "uniform, power-of-two step" if self.x_step & (self.x_step - 1) == 0 else "uniform"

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

    def slopes_within_points(self) -> bool:
        """sat_lut_check()'s rule for the slopes of a non-uniform table: on every segment the
        value within [min(y[i], y[i+1]) - 1, max(y[i], y[i+1]) + 1]; the value is monotonic on
        a segment, so its last coordinate before x[i+1] is the one to check. A uniform table
        interpolates between its points: always."""
        if self.kind == "uniform":
            return True
        x = self.x.astype(np.int64)
        y = self.y.astype(np.int64)
        v = self.at(x[1:] - 1)
        lo = np.minimum(y[:-1], y[1:]) - 1
        hi = np.maximum(y[:-1], y[1:]) + 1
        return bool(np.all((v >= lo) & (v <= hi)))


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
