"""One run of sat-fit: every group of the CSV fitted, and only then its files written."""
from __future__ import annotations

import pathlib
import sys

from ..model import params
from .catalogue import SLOT_MAX, catalogue_toml
from .fits import fit_model0, fit_model1, fit_model2, report, require_scipy
from .plot import render_png, require_pyplot
from .points import FitError, Points, group_path, read_groups


def fit_group(args, pts: Points, slot: int, argv) -> tuple[str, str | None, bytes | None]:
    """One group: (report, catalogue TOML or None, PNG or None)."""
    c_theta = None if args.fit_c_theta else args.c_theta
    k_t = args.k_t if args.fit_c_theta else None
    fits = [fit_model0(pts, c_theta, k_t), fit_model1(pts, c_theta, k_t),
            fit_model2(pts, c_theta, args.phi, args.r_n_N)]
    given = {"C_theta (N·m/deg)": c_theta} if c_theta is not None else {"K_t": k_t}
    given.update({k: v for k, v in (("phi", args.phi), ("R_N (N)", args.r_n_N)) if v is not None})
    text = report(fits, pts, given)
    if pts.group:
        text = f"== group {pts.label}\n" + text
    name = (args.name or f"fit of {args.csv.name}") + (f" ({pts.label})" if pts.group else "")
    toml = png = None
    if args.output is not None:
        f0 = fits[0]
        ct = c_theta if c_theta is not None else f0.value("c_theta_mNm_per_deg")
        kt = k_t if k_t is not None else f0.value("k_t_e4")
        command = "sat-fit " + " ".join(sys.argv[1:] if argv is None else argv)
        toml = catalogue_toml(f0, fits[2], ct, kt, args.phi, args.r_n_N, name, slot,
                              str(args.csv), command, pts.group)
    if args.png is not None:
        png = render_png(fits, pts, f"sat-fit: {args.csv.name}" + (f", {pts.label}" if pts.group else ""))
    return text, toml, png


def run(args, argv) -> tuple[list[str], list[pathlib.Path]]:
    """Fits every group of args.csv and writes -o / --png (nothing unless every group fits):
    (the reports, the files written). FitError, CsvError (ValueError) or OSError otherwise."""
    require_scipy()
    if args.png is not None:
        require_pyplot()
    groups = read_groups(args.csv)
    first = args.slot if args.slot is not None else len(params.builtin_tires())
    if args.output is not None and first + len(groups) - 1 > SLOT_MAX:
        raise FitError(f"{len(groups)} groups from slot {first}: slots end at {SLOT_MAX}")
    outputs: list[tuple[pathlib.Path, str | bytes]] = []
    texts = []
    for i, pts in enumerate(groups):  # everything fitted before anything is written
        text, toml, png = fit_group(args, pts, first + i, argv)
        texts.append(text)
        if toml is not None:
            outputs.append((group_path(args.output, pts), toml))
        if png is not None:
            outputs.append((group_path(args.png, pts), png))
    paths = [str(o[0]) for o in outputs]
    if len(set(paths)) != len(paths):
        raise FitError("two groups give the same output file name: "
                       + next(x for x in paths if paths.count(x) > 1))
    for path, data in outputs:
        if isinstance(data, bytes):
            path.write_bytes(data)
        else:
            path.write_text(data)
    return texts, [path for path, _ in outputs]
