"""Bench data for a measured table (model 3) and for sat-fit: the CSV reader
(read_measured_csv, which reports every bad row with its line number, CsvError; and
read_grouped_csv for CSVs with grouping columns, one Group of points each), the points it
returns (Measured), and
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

from ..command_line import read_text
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
    lines: list[int] = dataclasses.field(default_factory=list)  # each point's line; 0 = added


@dataclasses.dataclass
class Group:
    """The points of one group of a CSV with extra columns: key = ((column, cell), ...) in the
    header's order (empty for a two-column CSV)."""
    key: tuple[tuple[str, str], ...]
    measured: Measured

    @property
    def label(self) -> str:
        return ", ".join(f"{c}={v}" for c, v in self.key)


def _data_rows(text: str) -> tuple[list[str] | None, int, list[tuple[int, list[str], str]]]:
    """(header fields or None, header line, [(line, fields, stripped line)]) of the CSV text:
    blank lines and lines starting with '#' skipped, the first other line the header."""
    header, header_line, rows = None, 0, []
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = [f.strip() for f in next(csv.reader(io.StringIO(stripped)))]
        if header is None:
            header, header_line = fields, lineno
        else:
            rows.append((lineno, fields, stripped))
    return header, header_line, rows


def read_measured_csv(path: pathlib.Path, zero_tol_Nm: float) -> Measured:
    """Reads (slip angle deg, torque N·m) rows. Blank lines and lines starting with '#' are
    ignored; the first other line is the header (two names). Every bad row is reported with
    its line number and the file is rejected; so is a slip that does not increase strictly,
    a slip that is negative or not a multiple of 0.001 deg, fewer than 3 points, and a torque
    at slip 0 farther than zero_tol_Nm from 0 (odd symmetry makes M(0) = 0). A file that
    cannot be read as UTF-8 text (missing, a folder, binary, another encoding) is an
    InputError (command_line.read_text: one line naming the file)."""
    header, header_line, rows = _data_rows(read_text(path, "a CSV text file"))
    errors: list[str] = []
    if header is None:
        errors.append("no header row")
    elif len(header) != 2 or _is_number(header[0]):
        errors.append(f"line {header_line}: expected a header row of two column names "
                      f"(slip angle deg, torque N·m), got {','.join(header)!r}")
    return _measured(path, rows, 2, zero_tol_Nm, errors)


def read_grouped_csv(path: pathlib.Path, zero_tol_Nm: float, min_positive: int = 0) -> list[Group]:
    """As read_measured_csv, with optional extra columns after slip and torque (load, surface,
    ...): the rows are grouped by the text of their extra cells (in the order each group first
    appears; its rows need not be adjacent) and each group is read by read_measured_csv's
    rules, its problems named with the group. A two-column CSV is one group with key ().
    min_positive: each group needs that many points with slip > 0 (else a problem naming the
    group's last line)."""
    header, header_line, rows = _data_rows(read_text(path, "a CSV text file"))
    if header is None:
        raise CsvError(path, ["no header row"])
    if len(header) < 2 or _is_number(header[0]) or any(not h for h in header):
        raise CsvError(path, [f"line {header_line}: expected a header row of column names "
                              "(slip angle deg, torque N·m, then any grouping columns), got "
                              f"{','.join(header)!r}"])
    extra = header[2:]
    if len(set(extra)) != len(extra) or set(extra) & set(header[:2]):
        raise CsvError(path, [f"line {header_line}: column names repeat: {','.join(header)!r}"])
    errors: list[str] = []
    groups: dict[tuple, list] = {}
    for lineno, fields, stripped in rows:
        if len(fields) != len(header):
            errors.append(f"line {lineno}: expected {len(header)} fields, got {len(fields)}: "
                          f"{stripped!r}")
            continue
        if any(not f for f in fields[2:]):
            errors.append(f"line {lineno}: empty grouping cell: {stripped!r}")
            continue
        key = tuple(zip(extra, fields[2:], strict=True))
        groups.setdefault(key, []).append((lineno, fields[:2], stripped))
    if errors:
        raise CsvError(path, errors)
    out: list[Group] = []
    for key, group_rows in groups.items():
        g = Group(key, Measured(np.zeros(0, np.int64), np.zeros(0), []))
        try:
            g.measured = _measured(path, group_rows, 2, zero_tol_Nm, [], min_positive)
        except CsvError as exc:
            errors += [f"group {g.label}: {p}" if key else p for p in exc.problems]
        out.append(g)
    if errors:
        raise CsvError(path, errors)
    return out


def _measured(path, rows, n_fields: int, zero_tol_Nm: float, errors: list[str],
              min_positive: int = 0) -> Measured:
    """The points of rows [(line, fields, stripped line)] of n_fields fields each (slip, torque
    first), or CsvError with errors and every problem found (min_positive: as read_grouped_csv)."""
    points: list[tuple[int, int, float]] = []
    for lineno, fields, stripped in rows:
        if len(fields) != n_fields:
            errors.append(f"line {lineno}: expected {n_fields} fields, got {len(fields)}: {stripped!r}")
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
        points.append((lineno, mdeg, torque))
    for (l0, s0, _), (l1, s1, _) in zip(points, points[1:], strict=False):
        if s1 <= s0:
            errors.append(f"line {l1}: slip {s1 / 1000} deg does not increase (line {l0}: "
                          f"{s0 / 1000} deg)")
    notes: list[str] = []
    if points and points[0][1] == 0:
        if abs(points[0][2]) > zero_tol_Nm:
            errors.append(f"line {points[0][0]}: torque {points[0][2]} N·m at slip 0 is not 0 "
                          f"(odd symmetry; tolerance {zero_tol_Nm} N·m)")
        elif points[0][2] != 0.0:
            notes.append(f"line {points[0][0]}: torque {points[0][2]} N·m at slip 0 taken as 0")
        points[0] = (points[0][0], 0, 0.0)
    elif points:
        notes.append("point (0 deg, 0 N·m) added: odd symmetry makes M(0) = 0")
        points.insert(0, (0, 0, 0.0))
    positive = sum(1 for p in points if p[1] > 0)
    if positive < min_positive:
        last = f"line {rows[-1][0]}" if rows else "end of file"
        errors.append(f"{last}: {positive} points with slip > 0: at least {min_positive} are needed")
    elif len(points) < 3:
        errors.append(f"{len(points)} points: at least 3 are needed")
    if errors:
        raise CsvError(path, errors)
    return Measured(np.array([r[1] for r in points], dtype=np.int64),
                    np.array([r[2] * 1000.0 for r in points], dtype=np.float64), notes,
                    [r[0] for r in points])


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
