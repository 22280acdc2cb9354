"""The bench points sat-fit fits: a bench CSV read by bench_csv's rules (grouped by its
further columns, if any), the points with slip > 0, and the output names of each group."""
from __future__ import annotations

import dataclasses
import math
import pathlib
import re

import numpy as np

from ..model import bench_csv

MIN_POINTS = 5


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


def group_path(path: pathlib.Path, pts: Points) -> pathlib.Path:
    """-o / --png of one group: FILE.EXT -> FILE.<column>-<cell>_<column>-<cell>.EXT (characters
    other than letters, digits, '.', '-' and '+' become '_'); the path itself without groups."""
    if not pts.group:
        return path
    slug = "_".join(re.sub(r"[^A-Za-z0-9.+-]", "_", f"{c}-{v}") for c, v in pts.group)
    return path.with_name(f"{path.stem}.{slug}{path.suffix}")


