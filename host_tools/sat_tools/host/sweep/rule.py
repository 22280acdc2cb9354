"""The acceptance rule of a sweep: what the ECU must answer for a (set, model) by the protocol
and the double reference (Expectation, expectation()), and whether one answered point passes
(Point.mismatch). sweep_report states the rule in words (ACCEPTANCE_RULE).

A point is a mismatch when the ECU's answer differs from what the protocol and the reference
say: another result code or degraded flag, another range flag, or a torque code that breaks
the acceptance rule. Torques are compared in 0.1 N·m codes, the reference (model/reference.py) being
the exact torque:
- model 0 (analytical; exact rational arithmetic in the ECU): the code must be the nearest
  code of the reference, rounded half away from zero and saturated to ±32767, as the
  protocol quantises the exact torque once. Only where the reference lies within
  TIE_MARGIN_CODES (1e-9 code) of a half code, where the double reference cannot tell the
  side of the tie, is either neighbour accepted. Anything else is a mismatch.
- lookup-table models 1, 2, 3: |code - reference| <= 0.5 code (the bus's rounding) + the
  table's full bound documented in lib/include/sat/sat_lut.h (and stated by the generator,
  lut_render, in the header of every generated table): model 1 E1 M_tmax + 1 mN·m, model 2
  E2 0.12 a phi R_N (6) + 1 mN·m, model 3 E3 + 1 mN·m, with E1, E2 <= 1e-4
  (lut.build.TABLE_MAX_ERROR) and E3 from the measured table's header (MeasuredReference); the
  reference saturated to ±32767.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable

import numpy as np

from ...lut.build import TABLE_MAX_ERROR
from ...model import reference as ref
from ...model.params import TireParams
from ...spec import can as proto

# model 0: where the reference is this close to a half code (in codes), both neighbours pass
TIE_MARGIN_CODES = 1e-9
# the "+ 1 mN·m" of every table bound (sat_lut.h): the rounding to mN·m and of the slip mapping
TABLE_ROUNDING_MNM = 1.0

MODEL_NAMES = {0: "analytical (13)-(14)", 1: "empirical (2)", 2: "Smiley-Horne (3)-(5)",
               3: "measured table"}


@dataclasses.dataclass
class Expectation:
    """What the ECU must answer for (set, model): a result code, and for OK the reference."""

    result: proto.TorqueResult
    curve: Callable | None = None  # slip_deg array -> (torque N·m array, out_of_range array)
    tolerance_mNm: float = 0.0  # table models: the table's bound; model 0: 0 (nearest code)


@dataclasses.dataclass(eq=False)
class MeasuredReference:
    """Model 3's reference: the bench points the table was made from (slip mdeg from 0,
    torque mN·m, as bench_csv.read_measured_csv reads them), linear between them, odd, clamped;
    and E3, the bound the table's generated header states against them
    (`bound NAME: |error| <= E3 mN·m`). Called like a model curve."""

    slip_mdeg: np.ndarray
    torque_mNm: np.ndarray
    e3_mNm: float

    def __call__(self, slip_deg):
        return ref.model3_measured(self.slip_mdeg, self.torque_mNm, slip_deg)


def measured_reference(m, e3_mNm: float | None = None) -> MeasuredReference:
    """A MeasuredReference of bench data m (bench_csv.Measured). Without e3_mNm: the target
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
        eq6_mNm = float(ref.eq6_mtmax_smiley_horne(p.a, p.phi, p.r_n)) * 1e3
        return TABLE_MAX_ERROR * eq6_mNm + TABLE_ROUNDING_MNM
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
        return Expectation(proto.TorqueResult.OK, lambda d: ref.model2_smiley_horne(p, d),
                           tolerance_mNm(p, 2))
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
