"""Bench data for a measured table (model 3): the CSV reader (read_measured_csv, which
reports every bad row with its line number, CsvError), the points it returns (Measured), and
the synthetic example's writer (synthetic_csv: model 0 of a catalogue tire plus seeded noise,
in the format the reader takes).
"""
from __future__ import annotations

import csv
import dataclasses
import io
import math
import pathlib

import numpy as np

from . import reference


class CsvError(ValueError):
    """A CSV of bench points that cannot be used; the message lists every problem found (one a
    line when there are several; one_line(): all of them on one line)."""

    def __init__(self, path, problems: list[str]):
        self.path, self.problems = str(path), list(problems)
        super().__init__(f"{path}: " + "; ".join(problems) if len(problems) == 1
                         else f"{path}:\n  " + "\n  ".join(problems))

    def one_line(self) -> str:
        return f"{self.path}: " + "; ".join(self.problems)


@dataclasses.dataclass
class Measured:
    slip_mdeg: np.ndarray  # int64, strictly increasing, starting at 0
    torque_mNm: np.ndarray  # float64
    notes: list[str]


def read_measured_csv(path: pathlib.Path, zero_tol_Nm: float) -> Measured:
    """Reads (slip angle deg, torque N·m) rows. Blank lines and lines starting with '#' are
    ignored; the first other line is the header (two names). Every bad row is reported with
    its line number and the file is rejected; so is a slip that does not increase strictly,
    a slip that is negative or not a multiple of 0.001 deg, fewer than 3 points, and a torque
    at slip 0 farther than zero_tol_Nm from 0 (odd symmetry makes M(0) = 0)."""
    text = pathlib.Path(path).read_text()
    errors: list[str] = []
    header_seen = False
    rows: list[tuple[int, int, float]] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = [f.strip() for f in next(csv.reader(io.StringIO(stripped)))]
        if not header_seen:
            header_seen = True
            if len(fields) != 2 or _is_number(fields[0]):
                errors.append(f"line {lineno}: expected a header row of two column names "
                              f"(slip angle deg, torque N·m), got {stripped!r}")
            continue
        if len(fields) != 2:
            errors.append(f"line {lineno}: expected 2 fields, got {len(fields)}: {stripped!r}")
            continue
        try:
            slip, torque = float(fields[0]), float(fields[1])
        except ValueError:
            errors.append(f"line {lineno}: not a number: {stripped!r}")
            continue
        if not (math.isfinite(slip) and math.isfinite(torque)):
            errors.append(f"line {lineno}: not finite: {stripped!r}")
            continue
        mdeg = round(slip * 1000.0)
        if abs(mdeg - slip * 1000.0) > 1e-6:
            errors.append(f"line {lineno}: slip {slip} deg is not a multiple of 0.001 deg")
            continue
        if mdeg < 0:
            errors.append(f"line {lineno}: negative slip {slip} deg (the table is odd-symmetric: "
                          "give 0 .. max)")
            continue
        if abs(torque * 1000.0) > 2**30 - 1:
            errors.append(f"line {lineno}: |torque| {torque} N·m beyond the table's 1073741 N·m")
            continue
        rows.append((lineno, mdeg, torque))
    if not header_seen:
        errors.append("no header row")
    for (l0, s0, _), (l1, s1, _) in zip(rows, rows[1:], strict=False):
        if s1 <= s0:
            errors.append(f"line {l1}: slip {s1 / 1000} deg does not increase (line {l0}: "
                          f"{s0 / 1000} deg)")
    notes: list[str] = []
    if rows and rows[0][1] == 0:
        if abs(rows[0][2]) > zero_tol_Nm:
            errors.append(f"line {rows[0][0]}: torque {rows[0][2]} N·m at slip 0 is not 0 "
                          f"(odd symmetry; tolerance {zero_tol_Nm} N·m)")
        elif rows[0][2] != 0.0:
            notes.append(f"line {rows[0][0]}: torque {rows[0][2]} N·m at slip 0 taken as 0")
        rows[0] = (rows[0][0], 0, 0.0)
    elif rows:
        notes.append("point (0 deg, 0 N·m) added: odd symmetry makes M(0) = 0")
        rows.insert(0, (0, 0, 0.0))
    if len(rows) < 3:
        errors.append(f"{len(rows)} points: at least 3 are needed")
    if errors:
        raise CsvError(path, errors)
    return Measured(np.array([r[1] for r in rows], dtype=np.int64),
                    np.array([r[2] * 1000.0 for r in rows], dtype=np.float64), notes)


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def synthetic_csv(tire, to_deg: float, step_deg: float, noise_Nm: float, seed: int,
                  command: str) -> str:
    """Bench-like points from model 0 (13)-(14) of a catalogue tire plus Gaussian noise (none
    at slip 0)."""
    rng = np.random.default_rng(seed)
    n = int(round(to_deg / step_deg)) + 1
    slip = np.round(np.arange(n) * step_deg, 3)
    torque, _ = reference.model0_analytic(tire.params, slip)
    torque = torque + rng.normal(0.0, noise_Nm, n)
    torque[0] = 0.0
    lines = ["# SYNTHETIC DATA, NOT A BENCH MEASUREMENT.",
             f"# Made by: {command}",
             f"# = model 0 (13)-(14) of {tire.name} (built-in set {tire.slot}) from sat_tools.reference, "
             "plus",
             f"# Gaussian noise of sigma {noise_Nm} N·m (seed {seed}); torque 0 at slip 0 (odd symmetry).",
             "# Columns: slip angle in deg, self-aligning torque in N·m.",
             "slip_deg,torque_Nm"]
    lines += [f"{s:.3f},{t:.4f}" for s, t in zip(slip, torque, strict=True)]
    return "\n".join(lines) + "\n"
