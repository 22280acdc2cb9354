"""The PNG of sat-fit --png: the points, the fits and their residuals (matplotlib, the extra
[plot])."""
from __future__ import annotations

import io

import numpy as np

from .. import plotting
from .fits import Fit
from .points import FitError, Points

PLOT_EXTRA = plotting.PLOT_EXTRA


def require_pyplot():
    return plotting.pyplot(FitError, "--png needs")


def render_png(fits: list[Fit], pts: Points, title: str) -> bytes:
    plt = require_pyplot()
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


