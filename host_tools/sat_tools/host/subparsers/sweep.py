"""`sat-host sweep`: slip angles to the ECU, every answer judged against the reference
(host/sweep/), the report, sweep.csv and the plots."""
from __future__ import annotations

import pathlib

from ..ecu import Ecu, EcuError, NoAnswer
from ..options import bench, int_in, measured_reference, output_folder, write_csv
from ..sweep import engine as sweep_engine
from ..sweep import plan as sweep_plan
from ..sweep import report as sweep_report

OPENS = "ecu"
SET_TITLES = {0: "Set 0: 1300x530-533 mod. VI-3, 27 kN (paper Fig. 1)",
              1: "Set 1: RHS 315/80 R22.5, 53.4 kN (paper Fig. 2)"}


def add_subparser(subparsers) -> None:
    s = subparsers.add_parser("sweep", help="slip angles to the ECU, answers against the reference")
    s.add_argument("--set", type=int_in(0, sweep_plan.SET_MAX, "param_set"), nargs="+",
                   default=list(sweep_plan.DEFAULT_SETS),
                   help="parameter sets 0..255 (default 0 1; 2..15 as committed, 16..255 never exist)")
    s.add_argument("--model", type=int_in(0, sweep_plan.MODEL_MAX, "model"), nargs="+",
                   default=list(sweep_plan.DEFAULT_MODELS),
                   help="models 0..15 (default 0 1 2 3; 4..15 are unknown models: result 1)")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--range", type=float, nargs=3, metavar=("A", "B", "STEP"),
                   default=list(sweep_plan.DEFAULT_RANGE_DEG),
                   help="slip angles A..B deg in steps of STEP >= 0.001, within -32.768..32.767 "
                        "(default -30 30 0.01)")
    g.add_argument("--slips", nargs="+", help="a list of slip angles, deg")
    g.add_argument("--csv", help="slip angles (deg) from the first column of a CSV")
    g.add_argument("--bench-csv", metavar="F", help="bench data (slip deg, torque N·m, the "
                   "format sat-fit and sat-gen measured read): its slips, and the answers' "
                   "residuals against its torques printed after the report")
    s.add_argument("--measured-csv", help="bench data (CSV) of the measured table attached to "
                   "--measured-set: model 3's reference there; measured_example.csv (not a file here) is the "
                   "package's copy of the data of the table eps-sim --attach-measured attaches")
    s.add_argument("--measured-set", type=int_in(0, 15, "param_set"), nargs="*", default=[],
                   help="sets that carry the measured table")
    s.add_argument("--measured-e3-mNm", type=float, metavar="E3",
                   help="the measured table's bound in mN·m, as its generated header states it "
                        "('|error| <= E3 mN·m'); model 3 passes within 0.5 code + E3 + 1 mN·m "
                        "(default: 1e-4 * max |torque| of --measured-csv, the generator's "
                        "default target)")
    s.add_argument("--window", type=int_in(1, 128, "window"), default=16,
                   help="commands in flight, 1..128 (<= the ECU's per-tick limit, 16)")
    s.add_argument("--out", default="build/verify", help="folder for sweep.csv and the plots")
    s.add_argument("--progress", action="store_true", default=None, help="force the progress bar")
    s.add_argument("--no-plot", action="store_true", help="skip the PNG plots (CSV and report only)")
    s.set_defaults(subcommand=__name__)


def slips(args) -> list[int]:
    """The slips of `sweep` as codes: --slips, --csv, --bench-csv or --range, by sweep_plan's
    rules."""
    if args.slips:
        return sweep_plan.slips_from_deg(args.slips)
    if args.csv:
        return sweep_plan.slips_from_csv(args.csv)
    if args.bench_csv:
        return [int(s) for s in args.bench.slip_mdeg]
    return sweep_plan.slip_range_mdeg(*args.range)


def prepare(args) -> None:
    """Every input of `sweep` read and checked before a bus is opened: the slips, model 3's
    reference, the output folder, matplotlib unless --no-plot (without the extra [plot]: one
    line and exit 2 before any traffic)."""
    args.bench = bench(args.bench_csv) if args.bench_csv else None
    args.slips_mdeg = slips(args)
    args.measured_ref = measured_reference(args)
    sweep_plan.check_plan(args.set, args.model, args.slips_mdeg, args.measured_ref,
                          args.measured_set)
    args.out_dir = output_folder(pathlib.Path(args.out), "--out")
    if not args.no_plot:
        from ..sweep import plot as sweep_plot
        sweep_plot.pyplot()


def run(ecu: Ecu, args) -> int:
    # the reference of each set 0..15 is what the ECU holds (sets 16..255 hold nothing)
    plan = sweep_plan.plan_sweep(args.set, args.model, args.slips_mdeg,
                                 lambda st: ecu.read_set(st, timeout=args.timeout),
                                 args.measured_ref, args.measured_set)
    res = sweep_engine.run_sweep(ecu, plan.jobs, plan.expectations, window=args.window,
                                 answer_timeout=args.timeout, progress=args.progress)
    print(sweep_report.report(res))
    if args.bench is not None:
        residuals = sweep_report.bench_residuals(res, args.bench.slip_mdeg, args.bench.torque_mNm)
        print(sweep_report.bench_report(residuals, args.bench_csv))
    out = args.out_dir
    write_csv(res, out / "sweep.csv")
    pngs = []
    if not args.no_plot:
        from ..sweep import plot as sweep_plot
        try:
            pngs = sweep_plot.plot(res, plan.expectations, out, SET_TITLES)
        except OSError as exc:
            raise EcuError(f"cannot write the plots into {out}: {exc.strerror or exc}") from None
    print(f"wrote {out / 'sweep.csv'}" + "".join(f", {p}" for p in pngs))
    if res.answers == 0:
        raise NoAnswer(f"no SAT_TORQUE answer from the ECU within {args.timeout:g} s")
    return 1 if res.mismatches else 0
