"""`sat-host check`: a recorded log re-checked offline (host/check.py) with sweep's rules and
report; no bus."""
from __future__ import annotations

from .. import check
from ..options import int_in, measured_reference, output_file, write_csv
from ..sweep import report as sweep_report

OPENS = None


def add_subparser(subparsers) -> None:
    k = subparsers.add_parser("check", help="re-check a recorded log offline (.log, .asc, .blf): "
                       "E2E, answers against the reference, as sweep does")
    k.add_argument("file", metavar="LOG", help="the log (anything can.LogReader reads: "
                   "candump .log, Vector .asc, .blf, ...)")
    k.add_argument("--measured-csv", help="model 3's reference on --measured-set (as for sweep)")
    k.add_argument("--measured-set", type=int_in(0, 15, "param_set"), nargs="*", default=[],
                   help="sets that carry the measured table")
    k.add_argument("--measured-e3-mNm", type=float, metavar="E3", help="as for sweep")
    k.add_argument("--out-csv", metavar="FILE", help="write every point as sweep.csv does")
    k.set_defaults(subcommand=__name__)


def prepare(args) -> None:
    """Nothing to read before the log: check opens no bus."""


def count(n: int, what: str) -> str:
    return f"{n} {what}{'es' if what.endswith('h') else 's'}" if n != 1 else f"1 {what}"


def run(args) -> int:
    """A recorded log re-checked offline (host/check.py): exit 0 all match, 1 a mismatch or a
    missing answer."""
    out_csv = None
    if args.out_csv:  # before the work: a file that cannot be written is refused in one line
        out_csv = output_file(args.out_csv, "--out-csv")
    msgs = check.read_log(args.file)
    measured = measured_reference(args)
    res = check.check_log(msgs, measured, set(args.measured_set))
    print(sweep_report.report(res))
    if out_csv is not None:
        write_csv(res, out_csv)
        print(f"wrote {args.out_csv}")
    e2e = sum(res.e2e_dropped.values())
    wrong = sum(1 for p in res.mismatches if p.result is not None)  # the report lists both
    print(f"check {args.file}: {len(msgs)} frames, {res.requests} requests; answers: "
          f"{count(wrong, 'mismatch')}, {count(res.missing, 'missing answer')}, "
          f"{count(e2e, 'E2E failure')}")
    return 1 if wrong or res.missing else 0
