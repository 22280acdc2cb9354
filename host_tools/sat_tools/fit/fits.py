"""The fits of sat-fit: (13)-(14) (model 0), (2) (model 1) and (3)-(5) (model 2) to bench
points by bounded least squares (scipy), each parameter with its standard error and 95 %
interval, and their report."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..model import params, reference
from .points import FitError, Points

FIT_EXTRA = "pip install 'sat-tools[fit]'"
SPEC = {s.field: s for s in params.PARAMS}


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


def require_scipy():
    try:
        import scipy.optimize
        import scipy.stats
    except ImportError:
        raise FitError(f"the fit needs scipy, which is not installed: {FIT_EXTRA}") from None
    return scipy


def param_bounds(field: str) -> tuple[float, float]:
    s = SPEC[field]
    return max(s.minimum, 1) * s.si_per_lsb, s.maximum * s.si_per_lsb


def _set(**si) -> params.TireParams:
    """A TireParams of float LSB values from SI values (the reference reads only the SI views)."""
    lsb = {f: si.get(f, 0.0) / SPEC[f].si_per_lsb for f in SPEC}
    return params.TireParams(**lsb)


def _least_squares(fun, x0, lo, hi, pts: Points):
    scipy = require_scipy()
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
    (tlo, thi), (flo, fhi) = param_bounds("theta_a_mdeg"), param_bounds(free)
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
    (tlo, thi), (flo, fhi) = param_bounds("theta_a_mdeg"), param_bounds(free)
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
    (alo, ahi), (clo, chi) = param_bounds("contact_len_e4_m"), param_bounds("c_theta_mNm_per_deg")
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


