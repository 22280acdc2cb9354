"""matplotlib for the package's PNGs (sweep plots, sat-fit --png, the paper's figures): the
extra [plot], imported only when a plot is drawn, on the Agg backend (files only)."""
from __future__ import annotations

PLOT_EXTRA = "pip install 'sat-tools[plot]'"


def pyplot(error: type[Exception], needs: str, hint: str = ""):
    """matplotlib.pyplot, or error(f"{needs} matplotlib, which is not installed: {PLOT_EXTRA}
    {hint}") when the extra [plot] is missing (one line: the commands exit 2)."""
    try:
        import matplotlib
    except ImportError:
        raise error(f"{needs} matplotlib, which is not installed: {PLOT_EXTRA}{hint}") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt
