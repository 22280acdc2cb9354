"""The paper's stated numbers beside what the double reference (model/reference.py) gives for them.

    python -m sat_tools.verify.paper_claims        the Markdown table of docs/verification.md's "The
                                            paper's claims, checked"

Each claim is one row: where the paper says it, the paper's number, ours, the relative
difference, and a remark where they differ. Everything is computed from the built-in sets
(the paper's Table 1 and text) by the reference's equations; nothing here is typed in but the
paper's own numbers. "(3)-(5) and (13) differ by up to 8.5 % on 0..4 deg" does not say
relative to what: every reading a reader could take is computed and shown.
"""
from __future__ import annotations

import dataclasses
import sys

import numpy as np

from ..model import params
from ..model import reference as ref


@dataclasses.dataclass(frozen=True)
class Claim:
    where: str
    what: str
    paper: float
    ours: float
    unit: str
    remark: str = ""

    @property
    def rel_diff(self) -> float:
        """(ours - paper) / |paper|; for a paper value of 0, ours itself (in the claim's unit)."""
        return (self.ours - self.paper) / abs(self.paper) if self.paper else self.ours


def _grid(lo: float, hi: float, n: int = 40001) -> np.ndarray:
    return np.linspace(lo, hi, n)


def difference_readings(p: params.TireParams, lo: float = 0.0,
                        hi: float = 4.0) -> dict[str, tuple[float, float]]:
    """max over (lo, hi] of |(3)-(5) - (13)| under each reading of "differ by x %": name ->
    (largest difference as a fraction, at slip deg)."""
    d = _grid(lo, hi)[1:]
    m13 = np.asarray(ref.model0_analytic(p, d)[0])
    m35 = np.asarray(ref.model2_smiley_horne(p, d)[0])
    diff = np.abs(m35 - m13)
    peak35 = float(np.max(ref.model2_smiley_horne(p, _grid(0, 14))[0]))
    readings = {
        "of (13) at the same slip": diff / m13,
        "of (3)-(5) at the same slip": diff / m35,
        "of M_tmax by (12)": diff / ref.mtmax(p),
        "of the maximum of (3)-(5) on 0..14 deg": diff / peak35,
    }
    return {k: (float(np.max(v)), float(d[int(np.argmax(v))])) for k, v in readings.items()}


def claims() -> list[Claim]:
    vi3, rhs = (t.params for t in params.builtin_tires())  # slots 0 and 1: the paper's two tires
    out = [
        Claim("(12), VI-3", "M_tmax", 489.5, ref.mtmax(vi3), "N·m"),
        Claim("(12), RHS", "M_tmax", 979.0, ref.mtmax(rhs), "N·m"),
    ]
    for name, p in (("VI-3", vi3), ("RHS", rhs)):
        d = _grid(0, p.theta_a)
        gap = float(np.max(np.abs(ref.model0_analytic(p, d)[0] - ref.model1_parabola(p, d)[0])))
        out.append(Claim(f"text, {name}", "(13) and (2) coincide on 0..θA: largest difference / M_tmax",
                         0.0, gap / ref.mtmax(p), "1"))
        m0 = float(ref.model0_analytic(p, 6.0)[0])
        m1 = float(ref.model1_parabola(p, 6.0)[0])
        out.append(Claim(f"text, {name}", "difference of (14) and (2) at 6°, % of M_tmax", 2.4,
                         100.0 * (m0 - m1) / ref.mtmax(p), "%",
                         "the paper rounds 2.4375 % to one decimal"))
        out.append(Claim(f"text, {name}", "(14) reaches zero at θB = 13°: M(13°) / M_tmax", 0.0,
                         float(ref.model0_analytic(p, 13.0)[0]) / ref.mtmax(p), "1"))
    d = _grid(0, 14)
    m35 = np.asarray(ref.model2_smiley_horne(vi3, d)[0])
    out.append(Claim("text, VI-3", "(3)-(5): slip of the maximum", 4.0, float(d[int(np.argmax(m35))]), "deg",
                     "the paper's \"4 degree\" is the maximum rounded to whole degrees"))
    out.append(Claim("text, VI-3", "(3)-(5): zero at", 23.29, ref.model2_range_deg(vi3), "deg",
                     "a = 0.225 m is not in the paper: it is derived from this number"))
    for reading, (frac, at) in difference_readings(vi3).items():
        out.append(Claim("text, VI-3", f"(3)-(5) vs (13) on 0..4°, largest difference {reading}", 8.5,
                         100.0 * frac, "%", f"at {at:.3f}°"))
    for reading, (frac, _) in difference_readings(vi3, 4.0 - 1e-9, 4.0).items():
        out.append(Claim("text, VI-3", f"(3)-(5) vs (13) at 4° only, difference {reading}", 8.5,
                         100.0 * frac, "%"))
    eight = [k for k, c in enumerate(out) if c.paper == 8.5]
    best = min(eight, key=lambda k: abs(out[k].rel_diff))
    out[best] = dataclasses.replace(out[best], remark=(out[best].remark + "; " if out[best].remark else "")
                                    + "the reading closest to the paper's 8.5 %")
    return out


def render(rows: list[Claim]) -> str:
    lines = ["| where | claim | paper | ours | unit | relative difference | remark |",
             "|---|---|---|---|---|---|---|"]
    for c in rows:
        rel = f"{100.0 * c.rel_diff:+.2f} %" if c.paper else f"{c.rel_diff:.2e} (absolute)"
        lines.append(f"| {c.where} | {c.what} | {c.paper:g} | {c.ours:.6g} | {c.unit} | {rel} | {c.remark} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    if argv or (argv is None and len(sys.argv) > 1):
        print("usage: python -m sat_tools.verify.paper_claims (no arguments)", file=sys.stderr)
        return 2
    print(render(claims()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
