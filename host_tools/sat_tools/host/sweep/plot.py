"""The plots of a sweep, in the style of the paper's Fig. 1 and Fig. 2: one PNG per parameter
set. They need matplotlib, the package's extra [plot], imported only when a plot is drawn
(pyplot() says in one line how to get it when it is missing); nothing else of the package
needs it.
"""
from __future__ import annotations

import pathlib

import numpy as np

from ... import plotting
from ...spec import can as proto
from ..ecu import EcuError
from .engine import SweepResult
from .rule import MODEL_NAMES, Point

PLOT_EXTRA = plotting.PLOT_EXTRA


def pyplot():
    """matplotlib.pyplot on the Agg backend (files only, no display). EcuError (one line:
    sat-host exits 2) when matplotlib, the extra [plot], is not installed."""
    return plotting.pyplot(EcuError, "the plots need", " (or --no-plot)")


def plot(res: SweepResult, expectations: dict, outdir: pathlib.Path,
         titles: dict[int, str]) -> list[pathlib.Path]:
    """One PNG per parameter set: reference curves of each model (lines) and the ECU's
    answers (markers; x = flagged out of the validity range, where the reference is dotted),
    torque vs slip angle from 0 to the sweep's largest slip, like the
    paper's Fig. 1 (VI-3) and Fig. 2 (RHS). Needs the extra [plot] (pyplot())."""
    plt = pyplot()

    outdir.mkdir(parents=True, exist_ok=True)
    written = []
    by_set: dict[int, list[Point]] = {}
    for p in res.points:
        if p.result == 0:
            by_set.setdefault(p.param_set, []).append(p)
    for st, pts in sorted(by_set.items()):
        fig, ax = plt.subplots(figsize=(8, 5), dpi=110)
        dmax = max(abs(p.slip_mdeg) for p in pts) / 1000.0
        d = np.linspace(0, dmax, 1000)
        for model in sorted({p.model for p in pts}):
            exp = expectations[(st, model)]
            torque, oor = exp.curve(d)
            line, = ax.plot(np.where(oor, np.nan, d), torque,
                            label=f"({model}) {MODEL_NAMES[model]}: reference")
            ax.plot(np.where(oor, d, np.nan), torque, ":", color=line.get_color(), lw=1)
            mp = [p for p in pts if p.model == model and p.slip_mdeg >= 0]
            step = max(1, len(mp) // 80)
            mp = sorted(mp, key=lambda p: p.slip_mdeg)[::step]
            for flag, marker, what in ((0, "o", "ECU over CAN"), (1, "x", "ECU, out of range")):
                sel = [p for p in mp if p.range_flag == flag]
                if sel:
                    ax.plot([p.slip_mdeg / 1000 for p in sel],
                            [p.torque_code * proto.TORQUE_LSB_NM for p in sel],
                            marker, ms=3.5, mfc="none", color=line.get_color(),
                            label=f"({model}) {what}")
        ax.set_xlabel("slip angle δ, deg")
        ax.set_ylabel("self-aligning torque M_t, N·m")
        ax.set_title(titles.get(st, f"parameter set {st}"))
        ax.grid(True, alpha=0.3)
        ax.axhline(0, color="k", lw=0.6)
        ax.legend(fontsize=8)
        path = outdir / f"sweep_set{st}.png"
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    return written
