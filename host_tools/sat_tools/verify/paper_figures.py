"""The paper's Fig. 1 and Fig. 2 redrawn from the double reference, with eps-sim's answers laid
over them.

    python -m sat_tools.verify.paper_figures SWEEP_CSV [--out DIR]

Fig. 1: the 1300x530-533 mod. VI-3 tire (built-in set 0; 27 kN, 0.4 MPa), torque by (2), by
(3)-(5) and by (13)-(14); Fig. 2: the RHS 315/80 R22.5 (set 1; 53.4 kN, 0.4275 MPa) by (2) and
(13)-(14). As the paper draws them: slip 0..14 deg, (2) only from 0 to 1.2 delta_Mtmax (=
1.2 theta_A), the catalogue's parameters (phi 0.7, K_t 1.1, theta_A 5 deg, theta_B 13 deg).
Fig. 1's (3)-(5) uses the contact length a = 0.225 m of the catalogue (the paper gives no a:
it is the value that puts the zero of (5) at the paper's 23.29 deg, see paper_claims). Fig. 2
of the paper also shows finite-element results (0..6 deg) whose values its text does not
give: they are not redrawn. The RHS has no contact length in the paper, and its figure no
(3)-(5) curve.

SWEEP_CSV is the sweep.csv of `sat-host sweep` over eps-sim (./host_tools/verify writes one
with sets 0 and 1, models 0..3, -30..30 deg): its answers of result 0 on sets 0 and 1, models
0..2, at slips 0..14 deg (model 1 within its range) are drawn as markers, at most every
0.25 deg. Every drawn answer must be one the sweep accepted (its `mismatch` cell empty) and
within 0.05 N·m + the table's bound of the catalogue's reference (the sweep's rule: the
sweep judged against what eps-sim held, this against the catalogue): otherwise exit 1.
Writes DIR/fig1_vi3.png and DIR/fig2_rhs.png (default DIR: the CSV's folder) and prints, per
curve, how many answers were drawn and their largest distance from the reference.
Exit 0 ok; 1 an answer off its curve, or a curve without answers; 2 bad input (a file that
cannot be read, a CSV without the sweep's columns or with a bad cell, no matplotlib): one
line, nothing written.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import pathlib
import sys

import numpy as np

from .. import plotting
from ..lut.build import TABLE_MAX_ERROR
from ..model import params, reference
from ..spec import can as proto
from ..version import package_version

SLIP_MAX_MDEG = 14_000
MARKER_STEP_MDEG = 250
COLUMNS = ("set", "model", "slip_mdeg", "result", "torque_code", "mismatch")


class FigureError(ValueError):
    """Bad input: one line, exit 2."""


@dataclasses.dataclass(frozen=True)
class Curve:
    model: int
    label: str  # the paper's expression numbers
    range_deg: float  # drawn from 0 to here
    fn: object  # (TireParams, slip deg) -> (torque N·m, out of range)
    bound_Nm: float  # the table's bound of this model (0 for model 0)


@dataclasses.dataclass(frozen=True)
class Figure:
    number: int
    param_set: int
    file: str
    title: str
    curves: tuple[Curve, ...]
    note: str = ""


def _curves(p: params.TireParams, smiley_horne: bool) -> tuple[Curve, ...]:
    m = reference.mtmax(p)
    out = [Curve(1, "(2)", reference.model1_range_deg(p), reference.model1_parabola,
                 TABLE_MAX_ERROR * m + 1e-3)]
    if smiley_horne:
        bound = TABLE_MAX_ERROR * 0.12 * p.a * p.phi * p.r_n + 1e-3
        out.append(Curve(2, "(3)-(5)", SLIP_MAX_MDEG / 1000, reference.model2_smiley_horne, bound))
    out.append(Curve(0, "(13), (14)", SLIP_MAX_MDEG / 1000, reference.model0_analytic, 0.0))
    return tuple(out)


def figures() -> list[tuple[Figure, params.TireParams]]:
    vi3, rhs = (t.params for t in params.builtin_tires()[:2])
    return [
        (Figure(1, 0, "fig1_vi3.png",
                "Fig. 1: 1300x530-533 mod. VI-3, 27 kN at 0.4 MPa", _curves(vi3, True),
                "(3)-(5) with a = 0.225 m (the paper's zero at 23.29 deg)"), vi3),
        (Figure(2, 1, "fig2_rhs.png",
                "Fig. 2: RHS 315/80 R22.5, 53.4 kN at 0.4275 MPa", _curves(rhs, False),
                "the paper's finite-element points are not redrawn (no values in its text)"), rhs),
    ]


@dataclasses.dataclass
class Answer:
    slip_mdeg: int
    torque_Nm: float
    mismatch: str


def read_sweep_csv(path: pathlib.Path) -> dict[tuple[int, int], list[Answer]]:
    """The answers of result 0 at slips 0..14 deg, by (set, model), from a sweep.csv."""
    try:
        text = pathlib.Path(path).read_text()
    except OSError as exc:
        raise FigureError(f"{path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise FigureError(f"{path}: not a text file") from None
    rows = csv.reader(io.StringIO(text))
    header = next(rows, None)
    if header is None or not set(COLUMNS) <= set(header):
        missing = [c for c in COLUMNS if header is None or c not in header]
        raise FigureError(f"{path}: line 1: not a sweep.csv of sat-host (missing columns: "
                          f"{', '.join(missing)})")
    col = {c: header.index(c) for c in COLUMNS}
    out: dict[tuple[int, int], list[Answer]] = {}
    for lineno, row in enumerate(rows, start=2):
        if not row:
            continue
        try:
            cells = {c: row[i] for c, i in col.items()}
            st, model, slip = int(cells["set"]), int(cells["model"]), int(cells["slip_mdeg"])
            result = None if cells["result"] == "" else int(cells["result"])
            code = None if cells["torque_code"] == "" else int(cells["torque_code"])
        except (IndexError, ValueError):
            raise FigureError(f"{path}: line {lineno}: not a row of sweep.csv: {','.join(row)!r}") from None
        if result != 0 or code is None or not 0 <= slip <= SLIP_MAX_MDEG:
            continue
        out.setdefault((st, model), []).append(Answer(slip, code * proto.TORQUE_LSB_NM, cells["mismatch"]))
    return out


@dataclasses.dataclass
class Drawn:
    figure: int
    curve: str
    answers: int
    max_dev_Nm: float
    off: list[str]  # answers off their curve, described


def overlay(fig: Figure, p: params.TireParams, answers: dict) -> list[tuple[Curve, list[Answer], Drawn]]:
    out = []
    for c in fig.curves:
        got = sorted((a for a in answers.get((fig.param_set, c.model), [])
                      if a.slip_mdeg <= round(c.range_deg * 1000)
                      and a.slip_mdeg % MARKER_STEP_MDEG == 0), key=lambda a: a.slip_mdeg)
        ref = c.fn(p, np.array([a.slip_mdeg / 1000 for a in got], dtype=float))[0] if got else []
        dev = [abs(a.torque_Nm - r) for a, r in zip(got, ref, strict=True)]
        limit = proto.TORQUE_LSB_NM / 2 + c.bound_Nm + 1e-9
        off = [f"slip {a.slip_mdeg} mdeg: {a.torque_Nm:.1f} N·m, reference {r:.4f}"
               + (f" ({a.mismatch})" if a.mismatch else "")
               for a, r, d in zip(got, ref, dev, strict=True) if a.mismatch or d > limit]
        out.append((c, got, Drawn(fig.number, c.label, len(got), max(dev, default=float("nan")), off)))
    return out


def _pyplot():
    return plotting.pyplot(FigureError, "the figures need")


def render(fig: Figure, p: params.TireParams, drawn) -> bytes:
    plt = _pyplot()
    f, ax = plt.subplots(figsize=(7.5, 5), dpi=110)
    # (2) last and dashed: it coincides with (13) up to theta_A
    style = {0: ("-", "o", 2.0, "C2"), 1: ("--", "s", 1.6, "C0"), 2: ("-", "^", 2.0, "C1")}
    for c, got, _ in sorted(drawn, key=lambda x: x[0].model != 1):
        ls, marker, lw, color = style[c.model]
        d = np.linspace(0.0, c.range_deg, 600)
        line, = ax.plot(d, c.fn(p, d)[0], ls, lw=lw, color=color,
                        label=f"{c.label}: double reference", zorder=3 if c.model == 1 else 2)
        if got:
            ax.plot([a.slip_mdeg / 1000 for a in got], [a.torque_Nm for a in got], marker, ms=4.5,
                    mfc="none", color=line.get_color(), label=f"{c.label}: eps-sim over vcan",
                    zorder=4)
    ax.set_xlim(0, SLIP_MAX_MDEG / 1000)
    ax.set_xlabel("slip angle δ, deg")
    ax.set_ylabel("self-aligning torque M_t, N·m")
    ax.set_title(fig.title + (f"\n{fig.note}" if fig.note else ""), fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.axhline(0, color="k", lw=0.6)
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda i: labels[i])
    ax.legend([handles[i] for i in order], [labels[i] for i in order], fontsize=8, loc="upper right")
    f.tight_layout()
    buf = io.BytesIO()
    f.savefig(buf, format="png", metadata={"Software": None})
    plt.close(f)
    return buf.getvalue()


def report(all_drawn: list[Drawn]) -> str:
    lines = ["| figure | curve | eps-sim answers drawn | max deviation from the reference, N·m |",
             "|---|---|---|---|"]
    for d in all_drawn:
        dev = "-" if d.answers == 0 else f"{d.max_dev_Nm:.4f}"
        lines.append(f"| Fig. {d.figure} | {d.curve} | {d.answers} | {dev} |")
    return "\n".join(lines)


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.exit(2, f"{self.prog}: {message}\n")


def main(argv: list[str] | None = None) -> int:
    ap = _Parser(prog="python -m sat_tools.verify.paper_figures", description=__doc__,
                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    ap.add_argument("sweep_csv", type=pathlib.Path, help="sweep.csv of sat-host sweep on eps-sim")
    ap.add_argument("--out", type=pathlib.Path, help="folder for the PNGs (default: the CSV's)")
    args = ap.parse_args(argv)
    out = args.out if args.out is not None else args.sweep_csv.parent
    try:
        _pyplot()
        answers = read_sweep_csv(args.sweep_csv)
        pngs, all_drawn = [], []
        for fig, p in figures():
            drawn = overlay(fig, p, answers)
            all_drawn += [d for _, _, d in drawn]
            pngs.append((out / fig.file, render(fig, p, drawn)))
        out.mkdir(parents=True, exist_ok=True)
        for path, data in pngs:
            path.write_bytes(data)
    except OSError as exc:
        print(f"paper_figures: {exc.filename or out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except FigureError as exc:
        print(f"paper_figures: {exc}", file=sys.stderr)
        return 2
    print(report(all_drawn))
    print("wrote " + ", ".join(str(p) for p, _ in pngs))
    bad = [d for d in all_drawn if d.off or d.answers == 0]
    for d in bad:
        what = "no eps-sim answer in the CSV" if d.answers == 0 else "; ".join(d.off[:5])
        print(f"Fig. {d.figure} {d.curve}: {what}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
