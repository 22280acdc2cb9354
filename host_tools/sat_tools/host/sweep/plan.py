"""What a sweep covers: which slip angles, parameter sets and models, and for every (set, model)
what the ECU must answer (sweep_rule.expectation). plan_sweep() is the one place that turns
sets, models and slips into the jobs and expectations the engine (sweep_engine) runs; `sat-host
sweep` (and host_tools/verify through it), `sat-host check` and the HIL tests call it. The slip
lists come from slip_range_mdeg() (A..B in steps), slips_from_deg() or slips_from_csv().

Slips are in the protocol's unit and range, SAT_SLIP_CMD's int16 mdeg (-32.768..32.767 deg,
from the DBC): an angle given in degrees is rounded to the nearest 0.001 deg, and one outside
that range, or not a finite number, is refused (PlanError, one line), as are a set outside
SAT_SLIP_CMD's param_set and a model outside its model field. Sets 16..255 exist only in
SAT_SLIP_CMD and never hold parameters: the protocol answers result 2 there, which the plan
expects without asking for their parameters.
"""
from __future__ import annotations

import csv
import dataclasses
import io
import math
from collections.abc import Callable, Iterable, Mapping, Sequence

from ...command_line import InputError, read_text
from ...model.params import TireParams
from ..ecu import signal_range
from . import rule as sweep_rule

SLIP_MDEG_MIN, SLIP_MDEG_MAX = signal_range("SAT_SLIP_CMD", "slip_fl")  # -32768, 32767
SET_MAX = signal_range("SAT_SLIP_CMD", "param_set")[1]  # 255
MODEL_MAX = signal_range("SAT_SLIP_CMD", "model")[1]  # 15
PARAM_SETS = signal_range("SAT_PARAM_WRITE", "param_set")[1] + 1  # sets 0..15 hold parameters
SLIP_STEP_MIN_DEG = 0.001  # the protocol's slip resolution: a finer step only repeats slips

DEFAULT_SETS = (0, 1)  # the built-in sets
DEFAULT_MODELS = (0, 1, 2, 3)  # every model of the protocol
DEFAULT_RANGE_DEG = (-30.0, 30.0, 0.01)  # A, B, STEP: both zones of model 0 and beyond every range


class PlanError(ValueError):
    """A sweep that cannot be planned: bad slips, sets or models; the message is one line."""


@dataclasses.dataclass
class Job:
    param_set: int
    model: int
    slips_mdeg: Sequence[int]


@dataclasses.dataclass
class SweepPlan:
    """The jobs of a sweep, in the order they are sent, and what the ECU must answer for each
    (set, model). Two plans over different (set, model) pairs add up to one sweep."""

    jobs: list[Job]
    expectations: dict[tuple[int, int], sweep_rule.Expectation]

    def __add__(self, other: SweepPlan) -> SweepPlan:
        both = self.expectations.keys() & other.expectations.keys()
        if both:
            raise PlanError(f"(set, model) {sorted(both)[0]} is in both plans")
        return SweepPlan(self.jobs + other.jobs, {**self.expectations, **other.expectations})


def slip_mdeg(deg: float, what: str = "slip") -> int:
    """One slip angle in deg as the protocol's code (mdeg, nearest). PlanError when it is not a
    finite number or lies outside SAT_SLIP_CMD's range."""
    if not math.isfinite(deg):
        raise PlanError(f"{what}: {deg} is not a slip angle")
    mdeg = round(deg * 1000)
    if not SLIP_MDEG_MIN <= mdeg <= SLIP_MDEG_MAX:
        raise PlanError(f"{what}: {deg:g} deg is outside the protocol's slip range "
                        f"{SLIP_MDEG_MIN / 1000:g}..{SLIP_MDEG_MAX / 1000:g} deg")
    return mdeg


def slips_from_deg(values: Iterable[str | float], what: str = "--slips") -> list[int]:
    """Slip angles in deg (numbers or their text) as codes, in the order given."""
    out = []
    for v in values:
        try:
            deg = float(v)
        except ValueError:
            raise PlanError(f"{what}: not a slip angle (deg): {v!r}") from None
        out.append(slip_mdeg(deg, what))
    return out


def slip_range_mdeg(a_deg: float, b_deg: float, step_deg: float, what: str = "--range") -> list[int]:
    """A..B deg in steps of STEP as codes: round((B - A) / STEP) + 1 slips from A (B itself
    when STEP divides B - A). STEP must be at least the protocol's 0.001 deg, and every slip
    within the protocol's range."""
    if not all(math.isfinite(v) for v in (a_deg, b_deg, step_deg)):
        raise PlanError(f"{what} A B STEP needs finite numbers (deg)")
    if step_deg <= 0 or b_deg < a_deg:
        raise PlanError(f"{what} A B STEP needs A <= B and STEP > 0 (deg)")
    if step_deg < SLIP_STEP_MIN_DEG:
        raise PlanError(f"{what} A B STEP needs STEP >= {SLIP_STEP_MIN_DEG:g} deg, the protocol's "
                        "slip resolution")
    slip_mdeg(a_deg, what)
    slip_mdeg(b_deg, what)  # both ends first: no list of a range far beyond the protocol's
    n = int(round((b_deg - a_deg) / step_deg)) + 1
    return [slip_mdeg(a_deg + i * step_deg, what) for i in range(n)]


def slips_from_csv(path: str, what: str = "--csv") -> list[int]:
    """Slip angles (deg) from the first column of a CSV, as codes. Empty rows and rows whose
    first field starts with '#' are skipped, and a first row that is not a number (a header);
    any other field that is not a slip angle is refused with its line number."""
    out: list[int] = []
    try:
        text = read_text(path, "a CSV text file")
        for lineno, row in enumerate(csv.reader(io.StringIO(text, newline="")), 1):
            if not row or row[0].lstrip().startswith("#"):
                continue
            try:
                deg = float(row[0])
            except ValueError:
                if lineno == 1 or not out:
                    continue  # header row
                raise PlanError(f"{path}:{lineno}: not a slip angle: {row[0]!r}") from None
            out.append(slip_mdeg(deg, f"{path}:{lineno}"))
    except InputError as exc:  # unreadable: the message names the file
        raise PlanError(f"{what} {exc}") from None
    except csv.Error as exc:
        raise PlanError(f"{what} {path}: not a CSV text file ({exc})") from None
    return out


def check_plan(sets: Iterable[int], models: Iterable[int], slips_mdeg: Iterable[int],
               measured: sweep_rule.MeasuredReference | None = None,
               measured_sets: Iterable[int] = ()) -> None:
    """What plan_sweep() refuses, checked without asking for any parameters (sat-host: before
    a bus is opened). PlanError on an empty slip list, a slip, set or model outside the
    protocol's fields, or measured_sets without `measured`."""
    slips = [int(s) for s in slips_mdeg]
    if not slips:
        raise PlanError("no slip angles to sweep")
    bad = next((s for s in slips if not SLIP_MDEG_MIN <= s <= SLIP_MDEG_MAX), None)
    if bad is not None:
        raise PlanError(f"slip {bad} mdeg is outside the protocol's {SLIP_MDEG_MIN}..{SLIP_MDEG_MAX}")
    for what, values, hi in (("set", sets, SET_MAX), ("model", models, MODEL_MAX)):
        bad = next((v for v in values if not 0 <= v <= hi), None)
        if bad is not None:
            raise PlanError(f"{what} {bad} is outside the protocol's 0..{hi}")
    if set(measured_sets) and measured is None:
        raise PlanError("sets that carry a measured table need its reference")


def plan_sweep(sets: Iterable[int], models: Iterable[int], slips_mdeg: Iterable[int],
               params_of: Mapping[int, TireParams | None] | Callable[[int], TireParams | None],
               measured: sweep_rule.MeasuredReference | None = None,
               measured_sets: Iterable[int] = ()) -> SweepPlan:
    """A sweep of every slip (codes, in order) for every model of every set (sets outer, in the
    order given), and what the ECU must answer: sweep_rule.expectation() of the set's
    parameters, params_of[set] (a mapping) or params_of(set) (e.g. Ecu.read_set: what the ECU
    holds), asked once per set and never for sets 16..255; on measured_sets, model 3 against
    the measured table's reference `measured`. PlanError as check_plan() says."""
    sets, models, slips = list(sets), list(models), [int(s) for s in slips_mdeg]
    measured_sets = set(measured_sets)
    check_plan(sets, models, slips, measured, measured_sets)
    get = params_of.__getitem__ if isinstance(params_of, Mapping) else params_of
    jobs, expectations = [], {}
    for st in sets:
        params = get(st) if st < PARAM_SETS else None
        for model in models:
            expectations[(st, model)] = sweep_rule.expectation(
                params, model, measured if st in measured_sets else None)
            jobs.append(Job(st, model, slips))
    return SweepPlan(jobs, expectations)
