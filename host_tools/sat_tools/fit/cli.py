"""`sat-fit`: fits the parameters of (13)-(14) (model 0, M_tmax by (12)) to bench points, and,
for comparison, (2) (model 1) and (3)-(5) (model 2) to the same points.

    sat-fit CSV --c-theta C                fits theta_A, theta_B, K_t with C_theta given (N·m/deg)
    sat-fit CSV --fit-c-theta --k-t K      fits theta_A, theta_B, C_theta with K_t given
            [--phi PHI --r-n-N RN]         phi and R_N of (3)-(5): without both, (3)-(5) is skipped
            [-o FILE.toml [--name N] [--slot S]]   model 0's result as a catalogue file
            [--png FILE.png]               data, fits and residuals (matplotlib, the extra [plot])

The CSV is the one `sat-gen measured` reads (bench_csv.read_measured_csv: a header row, `#`
comments, slip angle deg, torque N·m, slips strictly increasing from 0), optionally with
further columns (load, surface, ...): then the rows are grouped by the text of those cells
(bench_csv.read_grouped_csv) and each group is fitted on its own, with its own report; -o and
--png then write one file per group, FILE.<column>-<cell>_....EXT, with consecutive slots
from --slot (nothing is written unless every group fits). (12)-(14) depend on
K_t and C_theta only through their product K_t C_theta, so one of the two is given and the
other fitted. Each model is fitted with the reference's own function (sat_tools.model.reference:
model0_analytic, model1_parabola, model2_smiley_horne, with their range rules: beyond the
range, the value at its end) by bounded least squares (scipy.optimize.least_squares, the extra
[fit]); the bounds are the ranges of the parameter table (params.PARAMS), and theta_A < theta_B
(theta_B is fitted as theta_A + its distance to theta_A). The points at slip 0 are not fitted
(every model is 0 there). Each parameter is printed with its standard error (cov = s^2 (J^T
J)^-1 at the solution, s^2 = sum of squared residuals / (n - p)) and its 95 % interval (value
± t(0.975, n - p) · SE), each fit with the RMS and maximum of its residuals; the fit with the
lowest RMS is named. (2) has the parameters the reference gives it: theta_A (= delta_Mtmax)
and K_t or C_theta (M_tmax by (12)); (3)-(5) the contact length a (k_bo = 2 C_theta / a) and,
with --fit-c-theta, C_theta, with phi and R_N given.

-o writes model 0's set as a catalogue TOML (the catalogue's keys, every value rounded to its
LSB, so that params.load_tire() accepts it; contact_len_m from the (3)-(5) fit, else 0 =
unknown; phi from --phi, needed with -o; r_n_N from --r-n-N, else 0 = unknown) and a [fit]
table (the source CSV, the residuals, each fitted value's SE and interval) that load_tire()
does not read. Bad input (fewer than 5 points with slip > 0, the torque maximum at the first or
the last point with slip > 0, a cell that is not a finite number, slips not increasing, any row that
bench_csv rejects) and bad options: one line on stderr naming the problem (and its line),
exit 2, no traceback, nothing written.
"""
from __future__ import annotations

import argparse
import dataclasses
import io
import json
import math
import pathlib
import re
import sys

import numpy as np

from .. import __version__, plotting
from ..model import bench_csv, params, reference

MIN_POINTS = 5
SLOT_MAX = 15  # parameter sets 0..15 hold a set (SAT_PARAM_WRITE)
FIT_EXTRA = "pip install 'sat-tools[fit]'"
PLOT_EXTRA = plotting.PLOT_EXTRA
SPEC = {s.field: s for s in params.PARAMS}


class FitError(ValueError):
    """Bad input or options: one line, exit 2."""


@dataclasses.dataclass
class Points:
    slip: np.ndarray  # deg, > 0, strictly increasing (the fitted points)
    torque: np.ndarray  # N·m
    lines: list[int]  # the CSV line of each point
    notes: list[str]
    group: tuple[tuple[str, str], ...] = ()  # ((column, cell), ...) of a grouped CSV, else ()

    @property
    def label(self) -> str:
        return ", ".join(f"{c}={v}" for c, v in self.group)


@dataclasses.dataclass
class Param:
    field: str  # a TireParams field (or "theta_b_mdeg")
    label: str
    unit: str
    value: float
    se: float = math.nan
    lo: float = math.nan
    hi: float = math.nan
    at_bound: bool = False


@dataclasses.dataclass
class Fit:
    model: str
    params: list[Param]
    residual: np.ndarray
    curve: object  # slip deg (array) -> torque N·m
    skipped: str | None = None

    @property
    def rms(self) -> float:
        return float(np.sqrt(np.mean(self.residual ** 2)))

    @property
    def max_abs(self) -> float:
        return float(np.max(np.abs(self.residual)))

    def value(self, field: str) -> float:
        return next(p.value for p in self.params if p.field == field)


def _scipy():
    try:
        import scipy.optimize
        import scipy.stats
    except ImportError:
        raise FitError(f"the fit needs scipy, which is not installed: {FIT_EXTRA}") from None
    return scipy


def _pyplot():
    return plotting.pyplot(FitError, "--png needs")


# --- the points --------------------------------------------------------------------------------

def read_groups(path: pathlib.Path) -> list[Points]:
    """The CSV's groups (bench_csv.read_grouped_csv: one for a two-column CSV, one per distinct
    set of extra cells otherwise), each by bench_csv's rules plus the fit's: >= 5 points with
    slip > 0 and the torque maximum neither at the first nor at the last point with slip > 0.
    FitError (one line, every problem with its line and group) otherwise."""
    try:
        groups = bench_csv.read_grouped_csv(path, zero_tol_Nm=math.inf, min_positive=MIN_POINTS)
    except bench_csv.CsvError as exc:
        raise FitError(exc.one_line()) from None
    out, problems = [], []
    for g in groups:
        m = g.measured
        slip = m.slip_mdeg.astype(float) / 1000.0
        keep = slip > 0
        pts = Points(slip[keep], m.torque_mNm[keep] / 1000.0,
                     [n for n, k in zip(m.lines, keep, strict=True) if k], list(m.notes), g.key)
        peak = int(np.argmax(pts.torque))
        if peak in (0, len(pts.torque) - 1):
            where = "first" if peak == 0 else "last"
            group = f"group {g.label}: " if g.key else ""
            problems.append(f"{group}line {pts.lines[peak]}: no peak inside the data: the torque "
                            f"maximum {pts.torque[peak]:g} N·m is at the {where} point with "
                            f"slip > 0 (slip {pts.slip[peak]:g} deg)")
        out.append(pts)
    if problems:
        raise FitError(f"{path}: " + "; ".join(problems))
    return out


def read_points(path: pathlib.Path) -> Points:
    """The points of a CSV without grouping columns (read_groups' rules)."""
    groups = read_groups(path)
    if groups[0].group:
        raise FitError(f"{path}: has grouping columns ({', '.join(c for c, _ in groups[0].group)}): "
                       "use read_groups")
    return groups[0]


# --- the fits ----------------------------------------------------------------------------------

def _bounds(field: str) -> tuple[float, float]:
    s = SPEC[field]
    return max(s.minimum, 1) * s.si_per_lsb, s.maximum * s.si_per_lsb


def _set(**si) -> params.TireParams:
    """A TireParams of float LSB values from SI values (the reference reads only the SI views)."""
    lsb = {f: si.get(f, 0.0) / SPEC[f].si_per_lsb for f in SPEC}
    return params.TireParams(**lsb)


def _least_squares(fun, x0, lo, hi, pts: Points):
    scipy = _scipy()
    x0 = np.clip(np.asarray(x0, dtype=float), lo + 1e-9 * (hi - lo), hi - 1e-9 * (hi - lo))
    res = scipy.optimize.least_squares(lambda x: fun(x, pts.slip) - pts.torque, x0,
                                       bounds=(lo, hi), jac="3-point", x_scale="jac",
                                       xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=2000)
    n, p = len(pts.slip), len(x0)
    dof = n - p
    s2 = float(res.fun @ res.fun) / dof
    jtj = res.jac.T @ res.jac
    try:
        cov = s2 * np.linalg.inv(jtj) if np.linalg.cond(jtj) < 1e14 else np.full((p, p), np.nan)
    except np.linalg.LinAlgError:
        cov = np.full((p, p), np.nan)
    t = float(scipy.stats.t.ppf(0.975, dof))
    at_bound = (np.isclose(res.x, lo, rtol=0, atol=1e-6 * (hi - lo))
                | np.isclose(res.x, hi, rtol=0, atol=1e-6 * (hi - lo)))
    return res.x, cov, t, at_bound, res.fun


def _params(names, x, cov, t, at_bound) -> list[Param]:
    out = []
    for i, (field, label, unit) in enumerate(names):
        se = float(math.sqrt(cov[i, i])) if np.isfinite(cov[i, i]) and cov[i, i] >= 0 else math.nan
        out.append(Param(field, label, unit, float(x[i]), se, float(x[i] - t * se),
                         float(x[i] + t * se), bool(at_bound[i])))
    return out


FIELD_TEXT = {"theta_a_mdeg": ("theta_A", "deg"), "theta_b_mdeg": ("theta_B", "deg"),
              "k_t_e4": ("K_t", ""), "c_theta_mNm_per_deg": ("C_theta", "N·m/deg"),
              "contact_len_e4_m": ("a", "m")}


def fit_model0(pts: Points, c_theta: float | None, k_t: float | None) -> Fit:
    """(13)-(14): x = [theta_A, theta_B - theta_A, K_t or C_theta]."""
    free = "k_t_e4" if c_theta is not None else "c_theta_mNm_per_deg"
    (tlo, thi), (flo, fhi) = _bounds("theta_a_mdeg"), _bounds(free)
    step = SPEC["theta_a_mdeg"].si_per_lsb
    peak = int(np.argmax(pts.torque))
    ta0, m0 = pts.slip[peak], pts.torque[peak]
    ratio = min(max(pts.torque[-1] / m0, 0.0), 0.99)
    d0 = max((pts.slip[-1] - ta0) / math.sqrt(1.0 - ratio), 2 * step)

    def tire(x):
        kt, ct = (x[2], c_theta) if c_theta is not None else (k_t, x[2])
        return _set(theta_a_mdeg=x[0], theta_b_mdeg=x[0] + x[1], k_t_e4=kt, c_theta_mNm_per_deg=ct)

    def fun(x, slip):
        return reference.model0_analytic(tire(x), slip)[0]

    f0 = 3.0 * m0 / (ta0 * (c_theta if c_theta is not None else k_t))
    lo, hi = np.array([tlo, step, flo]), np.array([thi - step, thi - tlo, fhi])
    x, cov, t, at_bound, r = _least_squares(fun, [ta0, d0, f0], lo, hi, pts)
    a = np.array([[1, 0, 0], [1, 1, 0], [0, 0, 1]], dtype=float)  # -> theta_A, theta_B, free
    xs, covs = a @ x, a @ cov @ a.T
    if xs[1] > thi:
        raise FitError(f"(13)-(14): theta_B {xs[1]:g} deg beyond the parameter table's "
                       f"{thi:g} deg")
    names = [("theta_a_mdeg", *FIELD_TEXT["theta_a_mdeg"]), ("theta_b_mdeg", *FIELD_TEXT["theta_b_mdeg"]),
             (free, *FIELD_TEXT[free])]
    best = tire(x)
    return Fit("model 0 (13)-(14)", _params(names, xs, covs, t, at_bound), r,
               lambda s: reference.model0_analytic(best, s)[0])


def fit_model1(pts: Points, c_theta: float | None, k_t: float | None) -> Fit:
    """(2) as reference.model1_parabola: x = [theta_A (= delta_Mtmax), K_t or C_theta]."""
    free = "k_t_e4" if c_theta is not None else "c_theta_mNm_per_deg"
    (tlo, thi), (flo, fhi) = _bounds("theta_a_mdeg"), _bounds(free)
    peak = int(np.argmax(pts.torque))
    ta0, m0 = pts.slip[peak], pts.torque[peak]

    def tire(x):
        kt, ct = (x[1], c_theta) if c_theta is not None else (k_t, x[1])
        return _set(theta_a_mdeg=x[0], theta_b_mdeg=thi, k_t_e4=kt, c_theta_mNm_per_deg=ct)

    def fun(x, slip):
        return reference.model1_parabola(tire(x), slip)[0]

    f0 = 3.0 * m0 / (ta0 * (c_theta if c_theta is not None else k_t))
    x, cov, t, at_bound, r = _least_squares(fun, [ta0, f0], np.array([tlo, flo]),
                                            np.array([thi, fhi]), pts)
    names = [("theta_a_mdeg", "theta_A = delta_Mtmax", "deg"), (free, *FIELD_TEXT[free])]
    best = tire(x)
    return Fit("model 1 (2)", _params(names, x, cov, t, at_bound), r,
               lambda s: reference.model1_parabola(best, s)[0])


def fit_model2(pts: Points, c_theta: float | None, phi: float | None, r_n: float | None) -> Fit:
    """(3)-(5) as reference.model2_smiley_horne: x = [a] (C_theta given) or [a, C_theta]."""
    if phi is None or r_n is None or r_n == 0:
        return Fit("model 2 (3)-(5)", [], np.zeros(0), None,
                   skipped="needs phi and R_N, which the bench data do not give (--phi, --r-n-N)")
    (alo, ahi), (clo, chi) = _bounds("contact_len_e4_m"), _bounds("c_theta_mNm_per_deg")
    peak = int(np.argmax(pts.torque))
    a0 = pts.torque[peak] / reference.eq6_mtmax_smiley_horne(1.0, phi, r_n)  # (6)
    c0 = 0.5 * phi * r_n / pts.slip[peak] * a0 / 2.0  # the maximum of (4): u = 0.5

    def tire(x):
        return _set(contact_len_e4_m=x[0], c_theta_mNm_per_deg=x[1] if c_theta is None else c_theta,
                    phi_e4=phi, r_n_N=r_n, theta_a_mdeg=1.0, theta_b_mdeg=2.0, k_t_e4=1.0)

    def fun(x, slip):
        return reference.model2_smiley_horne(tire(x), slip)[0]

    x0, lo, hi = ([a0], [alo], [ahi]) if c_theta is not None else ([a0, c0], [alo, clo], [ahi, chi])
    x, cov, t, at_bound, r = _least_squares(fun, x0, np.array(lo), np.array(hi), pts)
    names = [("contact_len_e4_m", *FIELD_TEXT["contact_len_e4_m"])]
    if c_theta is None:
        names.append(("c_theta_mNm_per_deg", *FIELD_TEXT["c_theta_mNm_per_deg"]))
    best = tire(x)
    return Fit("model 2 (3)-(5)", _params(names, x, cov, t, at_bound), r,
               lambda s: reference.model2_smiley_horne(best, s)[0])


# --- the outputs -------------------------------------------------------------------------------

def report(fits: list[Fit], pts: Points, given: dict[str, float]) -> str:
    out = [f"{len(pts.slip)} points with slip > 0 (lines {pts.lines[0]}..{pts.lines[-1]}), "
           f"slip {pts.slip[0]:g}..{pts.slip[-1]:g} deg"]
    out += [f"note: {n}" for n in pts.notes]
    out.append("given: " + ", ".join(f"{k} = {v:g}" for k, v in given.items()))
    for f in fits:
        if f.skipped:
            out.append(f"{f.model}: skipped: {f.skipped}")
            continue
        out.append(f"{f.model}: RMS {f.rms:.4g} N·m, max |residual| {f.max_abs:.4g} N·m")
        for p in f.params:
            unit = f" {p.unit}" if p.unit else ""
            out.append(f"  {p.label} = {p.value:.6g}{unit} ± {p.se:.3g} (SE), 95 % [{p.lo:.6g}, "
                       f"{p.hi:.6g}]" + ("  (at its bound)" if p.at_bound else ""))
    best = best_fit(fits)
    out.append(f"best: {best.model} (lowest RMS, {best.rms:.4g} N·m)")
    return "\n".join(out) + "\n"


def best_fit(fits: list[Fit]) -> Fit:
    return min((f for f in fits if not f.skipped), key=lambda f: f.rms)


def _lsb_text(field: str, value: float) -> tuple[str, int]:
    spec = SPEC[field]
    lsb = int(round(value / spec.si_per_lsb))
    digits = max(0, -math.floor(math.log10(spec.si_per_lsb) + 1e-9))
    return (f"{lsb * spec.si_per_lsb:.{digits}f}" if digits else str(lsb)), lsb


def catalogue_toml(fit0: Fit, fit2: Fit, c_theta, k_t, phi, r_n, name: str, slot: int,
                   source: str, command: str, group: tuple = ()) -> str:
    """Model 0's set as a catalogue file, and a [fit] table of its provenance."""
    si = {"c_theta_mNm_per_deg": c_theta, "k_t_e4": k_t, "phi_e4": phi, "r_n_N": r_n or 0.0,
          "contact_len_e4_m": 0.0 if fit2.skipped else fit2.value("contact_len_e4_m")}
    for p in fit0.params:
        si[p.field] = p.value
    values = {f: _lsb_text(f, si[f]) for f in SPEC}
    tp = params.TireParams(**{f: v[1] for f, v in values.items()})
    status = tp.validate()
    if status != params.Status.OK:
        raise FitError(f"-o: the fitted set rounded to its LSBs is invalid: {status.name}")
    q = json.dumps
    out = [f"# {name}: fitted by sat-fit to {source} (model 0 (13)-(14), M_tmax by (12)).",
           f"# Made by: {command}",
           f"name = {q(name)}", f"slot = {slot}"]
    out += [f"{SPEC[f].toml_key} = {values[f][0]}" for f in SPEC]
    out += ["", "[fit]  # not read by params.load_tire(): the fit's provenance and uncertainties",
            f"source = {q(source)}", f"model = {q(fit0.model)}",
            *([f"group = {{{', '.join(f'{q(c)} = {q(v)}' for c, v in group)}}}"] if group else []),
            f"points = {len(fit0.residual)}",
            f"rms_N_m = {fit0.rms:.6g}", f"max_abs_residual_N_m = {fit0.max_abs:.6g}",
            "fitted = [" + ", ".join(q(SPEC[p.field].toml_key) for p in fit0.params) + "]"]
    if not fit2.skipped:
        out.append(f"contact_len_m_from = {q(fit2.model)}")
    for p in fit0.params + ([] if fit2.skipped else fit2.params[:1]):
        key = SPEC[p.field].toml_key
        out += [f"{key}_fitted = {p.value!r}", f"{key}_se = {_toml_float(p.se)}",
                f"{key}_ci95 = [{_toml_float(p.lo)}, {_toml_float(p.hi)}]"]
    return "\n".join(out) + "\n"


def _toml_float(v: float) -> str:
    return "nan" if math.isnan(v) else repr(float(v))


def render_png(fits: list[Fit], pts: Points, title: str) -> bytes:
    plt = _pyplot()
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(8, 7), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.3]})
    grid = np.linspace(0.0, float(pts.slip[-1]), 600)
    ax.plot(pts.slip, pts.torque, "k.", label="bench points")
    for f in fits:
        if f.skipped:
            continue
        ax.plot(grid, f.curve(grid), label=f"{f.model}, RMS {f.rms:.3g} N·m")
        axr.plot(pts.slip, f.residual, ".-", lw=0.8, label=f.model)
    ax.set_ylabel("self-aligning torque, N·m")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    axr.axhline(0.0, color="k", lw=0.6)
    axr.set_xlabel("slip angle, deg")
    axr.set_ylabel("residual, N·m")
    axr.grid(True, alpha=0.3)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()


# --- the command -------------------------------------------------------------------------------

class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's own status)
        self.exit(2, f"{self.prog}: {message}\n")


def _parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="sat-fit", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    ap.add_argument("csv", type=pathlib.Path, help="header row, # comments, slip deg, torque N·m")
    which = ap.add_mutually_exclusive_group(required=True)
    which.add_argument("--c-theta", type=float, help="C_theta given, N·m/deg: K_t is fitted")
    which.add_argument("--fit-c-theta", action="store_true", help="fit C_theta (K_t given: --k-t)")
    ap.add_argument("--k-t", type=float, help="K_t given (with --fit-c-theta)")
    ap.add_argument("--phi", type=float, help="phi of (3)-(5) and of the catalogue file")
    ap.add_argument("--r-n-N", type=float, help="R_N of (3)-(5), N")
    ap.add_argument("-o", "--output", type=pathlib.Path, help="write model 0's set as a catalogue TOML")
    ap.add_argument("--name", help="the tire's name in the TOML (default: 'fit of CSV')")
    ap.add_argument("--slot", type=int, help="the slot in the TOML (default: the catalogue's next)")
    ap.add_argument("--png", type=pathlib.Path, help="a plot of data, fits and residuals")
    return ap


def _check_options(args) -> None:
    def in_range(value, field, option):
        lo, hi = _bounds(field)
        if not (math.isfinite(value) and lo <= value <= hi):
            raise FitError(f"{option} {value:g} outside the parameter table's {lo:g}..{hi:g}")

    if args.fit_c_theta:
        if args.k_t is None:
            raise FitError("--fit-c-theta needs --k-t: (12)-(14) depend on K_t and C_theta only "
                           "through their product")
        in_range(args.k_t, "k_t_e4", "--k-t")
    else:
        if args.k_t is not None:
            raise FitError("--k-t goes with --fit-c-theta (with --c-theta, K_t is fitted)")
        in_range(args.c_theta, "c_theta_mNm_per_deg", "--c-theta")
    if args.phi is not None:
        in_range(args.phi, "phi_e4", "--phi")
    if args.r_n_N is not None:
        if args.r_n_N != 0:
            in_range(args.r_n_N, "r_n_N", "--r-n-N")
    if args.output is not None and args.phi is None:
        raise FitError("-o needs --phi: the catalogue's phi has no 'unknown' value")
    if (args.name is not None or args.slot is not None) and args.output is None:
        raise FitError("--name and --slot go with -o")
    if args.slot is not None and not 0 <= args.slot <= SLOT_MAX:
        raise FitError(f"--slot {args.slot} outside the parameter sets 0..{SLOT_MAX}")


def group_path(path: pathlib.Path, pts: Points) -> pathlib.Path:
    """-o / --png of one group: FILE.EXT -> FILE.<column>-<cell>_<column>-<cell>.EXT (characters
    other than letters, digits, '.', '-' and '+' become '_'); the path itself without groups."""
    if not pts.group:
        return path
    slug = "_".join(re.sub(r"[^A-Za-z0-9.+-]", "_", f"{c}-{v}") for c, v in pts.group)
    return path.with_name(f"{path.stem}.{slug}{path.suffix}")


def _fit_group(args, pts: Points, slot: int, argv) -> tuple[str, str | None, bytes | None]:
    """One group: (report, catalogue TOML or None, PNG or None)."""
    c_theta = None if args.fit_c_theta else args.c_theta
    k_t = args.k_t if args.fit_c_theta else None
    fits = [fit_model0(pts, c_theta, k_t), fit_model1(pts, c_theta, k_t),
            fit_model2(pts, c_theta, args.phi, args.r_n_N)]
    given = {"C_theta (N·m/deg)": c_theta} if c_theta is not None else {"K_t": k_t}
    given.update({k: v for k, v in (("phi", args.phi), ("R_N (N)", args.r_n_N)) if v is not None})
    text = report(fits, pts, given)
    if pts.group:
        text = f"== group {pts.label}\n" + text
    name = (args.name or f"fit of {args.csv.name}") + (f" ({pts.label})" if pts.group else "")
    toml = png = None
    if args.output is not None:
        f0 = fits[0]
        ct = c_theta if c_theta is not None else f0.value("c_theta_mNm_per_deg")
        kt = k_t if k_t is not None else f0.value("k_t_e4")
        command = "sat-fit " + " ".join(sys.argv[1:] if argv is None else argv)
        toml = catalogue_toml(f0, fits[2], ct, kt, args.phi, args.r_n_N, name, slot,
                              str(args.csv), command, pts.group)
    if args.png is not None:
        png = render_png(fits, pts, f"sat-fit: {args.csv.name}" + (f", {pts.label}" if pts.group else ""))
    return text, toml, png


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        _check_options(args)
        _scipy()
        if args.png is not None:
            _pyplot()
        groups = read_groups(args.csv)
        first = args.slot if args.slot is not None else len(params.builtin_tires())
        if args.output is not None and first + len(groups) - 1 > SLOT_MAX:
            raise FitError(f"{len(groups)} groups from slot {first}: slots end at {SLOT_MAX}")
        outputs: list[tuple[pathlib.Path, str | bytes]] = []
        texts = []
        for i, pts in enumerate(groups):  # everything fitted before anything is written
            text, toml, png = _fit_group(args, pts, first + i, argv)
            texts.append(text)
            if toml is not None:
                outputs.append((group_path(args.output, pts), toml))
            if png is not None:
                outputs.append((group_path(args.png, pts), png))
        paths = [str(o[0]) for o in outputs]
        if len(set(paths)) != len(paths):
            raise FitError("two groups give the same output file name: "
                           + next(x for x in paths if paths.count(x) > 1))
        for path, data in outputs:
            if isinstance(data, bytes):
                path.write_bytes(data)
            else:
                path.write_text(data)
    except OSError as exc:
        print(f"sat-fit: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # FitError, a CsvError of the reader
        print(f"sat-fit: {exc}".replace("\n", " "), file=sys.stderr)
        return 2
    sys.stdout.write("\n".join(texts))
    for path, _ in outputs:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
