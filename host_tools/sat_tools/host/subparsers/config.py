"""`sat-host config`: stage, commit, discard and read the ECU's parameter sets
(SAT_PARAM_WRITE / SAT_PARAM_ACK)."""
from __future__ import annotations

from ...model.params import PARAM_BY_ID, PARAMS
from ...spec import can as proto
from ..ecu import Ecu, EcuError
from ..options import int_in, parse_assignments, tire_values

OPENS = "ecu"


def add_subparser(subparsers) -> None:
    c = subparsers.add_parser("config", help="stage, commit and read parameter sets")
    c.add_argument("action", choices=["read", "write", "discard"])
    c.add_argument("--set", type=int_in(0, 15, "param_set"), required=True)
    c.add_argument("--tire", help="a tire TOML file (the catalogue's format), or the name of a "
                   "catalogue tire: vi3, rhs")
    commit = c.add_mutually_exclusive_group()
    commit.add_argument("--no-commit", action="store_true", help="only stage")
    commit.add_argument("--commit-only", action="store_true", help="commit what is staged")
    c.add_argument("--param", dest="assign", action="append", default=[], metavar="NAME=VALUE",
                   help="a value in SI units with the catalogue's names (e.g. k_t=1.36, "
                        "theta_a_deg=5), or raw=ID:VALUE in protocol units; repeatable")
    c.set_defaults(subcommand=__name__)


def prepare(args) -> None:
    """Every input of `config` read and checked before a bus is opened: the tire file, the
    --param assignments, and options that only `write` takes."""
    write_only = [opt for opt, given in (("--tire", args.tire), ("--param", args.assign),
                                         ("--no-commit", args.no_commit),
                                         ("--commit-only", args.commit_only)) if given]
    if args.action != "write" and write_only:
        raise EcuError(f"config {args.action} takes no {', '.join(write_only)} (config write does)")
    if args.commit_only and (args.tire or args.assign):
        raise EcuError("config write --commit-only commits what is staged: no --tire or --param with it")
    values: dict[int, int] = {}
    if args.tire:
        values.update(tire_values(args.tire))
    values.update(parse_assignments(args.assign))
    if args.action == "write" and not values and not args.commit_only:
        raise EcuError("config write: nothing to write (give --tire FILE and/or --param NAME=VALUE)")
    args.values = values


def run(ecu: Ecu, args) -> int:
    if args.action == "read":
        params = ecu.read_set(args.set, timeout=args.timeout)
        if params is None:
            print(f"set {args.set}: empty")
            return 0
        for spec in PARAMS:
            v = getattr(params, spec.field)
            print(f"set {args.set} {spec.param_id} {spec.toml_key:<22} {v * spec.si_per_lsb:g}  "
                  f"(raw {v}, {spec.lsb})")
        return 0
    if args.action == "discard":
        ack = ecu.param(args.set, proto.Op.DISCARD, timeout=args.timeout)
        print(f"set {args.set}: discard: {proto.AckResult(ack['result']).name}")
        return 0 if ack["result"] == 0 else 1
    failed = 0
    for pid, value in sorted(args.values.items()):
        ack = ecu.param(args.set, proto.Op.STAGE, pid, value, timeout=args.timeout)
        name = PARAM_BY_ID[pid].toml_key if pid in PARAM_BY_ID else f"param {pid}"
        print(f"set {args.set}: stage {name} = {value}: {proto.AckResult(ack['result']).name} "
              f"(value {ack['value']})")
        failed += ack["result"] != 0
    if args.no_commit:
        return 1 if failed else 0
    ack = ecu.param(args.set, proto.Op.COMMIT, timeout=args.timeout)
    print(f"set {args.set}: commit: {proto.AckResult(ack['result']).name}")
    return 1 if failed or ack["result"] != 0 else 0
