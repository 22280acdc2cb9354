"""The error bound of a lookup table, proven by evaluation of the bit-exact model
(lut.table.Table.at) rather than estimated.

A normalized table (models 1, 2) is evaluated at every table coordinate against its curve of
the double reference, or, for segments wider than 2^16 coordinates, at 2^16 + 1 evenly
spaced ones plus a bound for the gaps from |f''| (or the slopes); a measured table (model 3)
at every integer slip of its range through the coordinate the C mapping computes, against
the piecewise-linear interpolation of its bench points: exhaustive over the inputs. The
bound a generated header states (gen.tables_c) is the one proven here.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from ..model.bench_csv import Measured
from .table import Table


@dataclasses.dataclass
class Proof:
    max_err: float  # over the evaluated coordinates, in y units of the source function
    at_x: float  # where (x units)
    gap_term: float  # bound of the error between evaluated coordinates (0 when exhaustive)
    mapping_term: float  # 2 coordinates of slip-mapping error times the steepest slope
    exhaustive: bool

    @property
    def bound(self) -> float:
        return self.max_err + self.gap_term + self.mapping_term


def prove(table: Table, f_of_x: Callable, max_df: float, c_end: int, exact_mapping: bool,
          max_d2f: float | None = None) -> Proof:
    """The table against f (f_of_x takes x units, returns y units) on coordinates [0, c_end].

    max_df: a bound of |f'| in y units per x unit; max_d2f: of |f''| (y per x unit^2) where f
    is smooth, None where it is not. Between two evaluated coordinates g apart the error can
    grow by at most K g^2 / 8 + 1 (K = |f''|: the table is linear there, up to its rounding),
    or without max_d2f by (|T'| + |f'|) g / 2. exact_mapping: the slip -> coordinate map is
    exact (measured tables with a power-of-two or unit step), else 2 coordinates of error.
    """
    bps = table.breakpoints()
    coords_bp = np.array([int(v) for v in table.coord_of_x(bps)], dtype=np.int64)
    worst, worst_x, gap = 0.0, 0.0, 0.0
    exhaustive = True
    # steepest slope of the table, y per coordinate
    dy = np.abs(np.diff(table.y.astype(np.float64)))
    dc = np.diff(coords_bp).astype(np.float64)
    table_slope_c = float(np.max(dy / dc))
    f_slope_c = max_df * float(table.x_of_coord(1.0))  # y per coordinate
    for i in range(len(bps) - 1):
        lo, hi = int(coords_bp[i]), min(int(coords_bp[i + 1]), c_end)
        if lo > c_end:
            break
        width = hi - lo
        if width <= 65536:
            c = np.arange(lo, hi + 1, dtype=np.int64)
        else:
            c = np.linspace(lo, hi, 65537).round().astype(np.int64)  # width > 2^16: distinct
            exhaustive = False
            g = float(np.max(np.diff(c)))
            if max_d2f is not None:
                k = max_d2f * float(table.x_of_coord(1.0)) ** 2  # y per coordinate^2
                gap = max(gap, k * g * g / 8.0 + 1.0)
            else:
                gap = max(gap, (table_slope_c + f_slope_c) * g / 2.0)
        err = np.abs(table.at(c).astype(np.float64) - f_of_x(table.x_of_coord(c)))
        k = int(np.argmax(err))
        if err[k] > worst:
            worst, worst_x = float(err[k]), float(table.x_of_coord(c[k]))
    mapping = 0.0 if exact_mapping else 2.0 * max(table_slope_c, f_slope_c)
    return Proof(worst, worst_x, gap, mapping, exhaustive)


def prove_measured(table: Table, m: Measured) -> Proof:
    """A measured table at every integer slip of its range, through the coordinate the C
    mapping computes (floor(d 2^16 / step) for uniform tables, d itself otherwise), against
    the data's interpolant: exhaustive over the inputs. A step that is not a power of two
    has a rounded 32-bit gain in C: one coordinate either way, counted as the mapping term."""
    d = np.arange(0, table.x_end + 1, dtype=np.int64)
    c = (d << 16) // table.x_step if table.kind == "uniform" else d
    want = np.interp(d.astype(np.float64), m.slip_mdeg.astype(np.float64), m.torque_mNm)
    err = np.abs(table.at(c) - want)
    k = int(np.argmax(err))
    exact = table.kind != "uniform" or table.x_step & (table.x_step - 1) == 0
    mapping = 0.0
    if not exact:
        mapping = 2.0 * float(np.max(np.abs(np.diff(table.y)))) / 65536.0
    return Proof(float(err[k]), float(d[k]), 0.0, mapping, True)
