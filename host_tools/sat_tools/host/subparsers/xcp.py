"""`sat-host xcp`: the ECU's XCP-on-CAN slave through pyxcp (host/xcp_master.py): parameters
by name, tables, table loads, DAQ."""
from __future__ import annotations

import pathlib
import sys

from ...model.params import PARAM_BY_ID
from .. import xcp_master
from ..ecu import EcuError
from ..options import (
    can_id,
    data_path,
    int_in,
    output_file,
    parse_assignments,
    reading_bench_csv,
    seconds,
    tire_values,
)

OPENS = "bus"


def add_subparser(subparsers) -> None:
    x = subparsers.add_parser("xcp", help="the ECU's XCP-on-CAN slave (pyxcp, the extra [xcp]): "
                       "read, write and commit parameters by name, DAQ, tables")
    x.add_argument("--a2l", metavar="FILE", help="the addresses from this A2L (pya2ldb), as a "
                   "calibration tool takes them (default: the package's copy of the address map)")
    x.add_argument("--cmd-id", type=can_id, default=0x7F0, help="host -> ECU identifier (0x7F0)")
    x.add_argument("--res-id", type=can_id, default=0x7F1, help="ECU -> host identifier (0x7F1)")
    x.add_argument("--xcp-secret", metavar="FILE", help="unlock the ECU's CAL/PAG and DAQ by seed "
                   "& key with the secret of FILE (its bytes, one trailing newline dropped; "
                   "key = HMAC-SHA-256(secret, resource || seed)[:16], as eps-sim --xcp-secret); "
                   "without it the ECU refuses reads, writes and DAQ (ERR_ACCESS_LOCKED)")
    xs = x.add_subparsers(dest="xcp_action", required=True)
    xr = xs.add_parser("read", help="values by name: set<S>.<key> (staged), active<S>.<key>, "
                       "set<S>.command|result|flags, a measurement (state, steer_fl_mNm, ...)")
    xr.add_argument("names", nargs="+", metavar="NAME")
    xw = xs.add_parser("write", help="stage parameters of a slot and commit them (as config write)")
    xw.add_argument("--set", type=int_in(0, 15, "param_set"), required=True)
    xw.add_argument("--tire", help="a tire TOML file, or a catalogue name: vi3, rhs")
    xw.add_argument("--param", dest="assign", action="append", default=[], metavar="NAME=VALUE",
                    help="as for config write: SI with the catalogue's names, or raw=ID:VALUE")
    xw.add_argument("--no-commit", action="store_true", help="only stage")
    xt = xs.add_parser("table", help="a lookup table (a CURVE of the A2L: needs --a2l) to CSV")
    xt.add_argument("name", metavar="CURVE", help="e.g. sat_lut_parabola_norm")
    xt.add_argument("-o", "--output", metavar="FILE", help="the CSV (default: stdout)")
    xl = xs.add_parser("load-table", help="a bench CSV through the generator (sat-gen measured) "
                       "into the ECU's table load area, loaded as the slot's model 3 table")
    xl.add_argument("csv", metavar="CSV",
                    help="bench points: slip deg, torque N·m (sat-gen measured's format)")
    xl.add_argument("--set", type=int_in(0, 15, "param_set"), required=True)
    xlb = xl.add_mutually_exclusive_group()
    xlb.add_argument("--max-error", type=float, help="the table's bound as a fraction of max |torque| "
                     "(default 1e-4)")
    xlb.add_argument("--max-error-Nm", type=float, help="the table's bound in N·m")
    xu = xs.add_parser("unload-table", help="the slot's own model 3 table again")
    xu.add_argument("--set", type=int_in(0, 15, "param_set"), required=True)
    xd = xs.add_parser("daq", help="measurements by DAQ on the 10 ms event channel")
    xd.add_argument("names", nargs="+", metavar="NAME")
    xd.add_argument("--duration", type=seconds("duration", zero_ok=False), default=1.0,
                    help="seconds (1)")
    xd.add_argument("--csv", metavar="FILE", help="write the rows (host time s, values) to FILE")
    x.set_defaults(subcommand=__name__)


def prepare(args) -> None:
    """Every input of `xcp` checked before a bus is opened: pyxcp, the A2L, the names, the
    values of write."""
    xcp_master._pyxcp()
    if args.log:
        raise EcuError("--log records the protocol's frames: not with xcp")
    if args.cmd_id == args.res_id:
        raise EcuError(f"--cmd-id and --res-id are both 0x{args.cmd_id:03X}")
    if args.xcp_action == "table" and not args.a2l:
        raise EcuError("xcp table needs --a2l: a table's length is the image's, the A2L's CURVE")
    if args.xcp_action == "table" and args.output:
        output_file(args.output, "-o")
    args.secret = xcp_master.read_secret(args.xcp_secret) if args.xcp_secret else None
    args.symbols, args.curves, args.epk = (xcp_master.load_a2l(args.a2l) if args.a2l
                                           else (xcp_master.symbols_from_layout(), {}, None))
    if args.xcp_action == "table":
        if args.name not in args.curves:
            raise EcuError(f"no CURVE {args.name!r} in {args.a2l} (one of {', '.join(args.curves)})")
    for name in getattr(args, "names", []):
        if name not in args.symbols:
            raise EcuError(f"no XCP object {name!r} (e.g. set0.theta_a_deg, active1.k_t, "
                           "set6.command, state, steer_fl_mNm)")
    if args.xcp_action == "daq":
        bad = [n for n in args.names if n.startswith(("set", "active"))]
        if bad:
            raise EcuError(f"{bad[0]}: DAQ takes measurements only (state, steer_fl_mNm, ...)")
        if args.csv:
            output_file(args.csv, "--csv")
    if args.xcp_action == "load-table":
        args.table = _table_of_csv(args)
    if args.xcp_action == "write":
        values: dict[int, int] = {}
        if args.tire:
            values.update(tire_values(args.tire))
        values.update(parse_assignments(args.assign))
        if not values:
            raise EcuError("xcp write: nothing to write (give --tire FILE and/or --param NAME=VALUE)")
        args.values = values


def _table_of_csv(args):
    """`sat-gen measured`'s table of the bench CSV of load-table (checked before any traffic):
    (Generated, the target's text); EcuError (one line) when there is none or it does not fit
    the ECU's table load area."""
    from ...lut.build import measured_generated

    try:
        with reading_bench_csv(args.csv):
            g, _, _, target_text = measured_generated(data_path(args.csv), "xcp_loaded",
                                                      args.max_error, args.max_error_Nm)
    except ValueError as exc:  # the table's error bound
        raise EcuError(f"{args.csv}: {exc}") from None
    xcp_master.table_area(g.table)  # EcuError when it does not fit
    return g, target_text


def run(bus, args) -> int:
    with xcp_master.XcpSession(bus, args.symbols, args.cmd_id, args.res_id, args.timeout,
                             secret=args.secret) as x:
        epk = x.identifier(0)
        print(f"sat-host: XCP slave {epk!r} on 0x{args.cmd_id:03X}/0x{args.res_id:03X}",
              file=sys.stderr, flush=True)
        if args.epk is not None and epk != args.epk:  # the A2L's EPK is its image's
            raise EcuError(f"the ECU's EPK {epk!r} is not the A2L's {args.epk!r}: {args.a2l} is "
                           "of another build (make it from the ECU's image: sat-gen a2l --elf IMAGE)")
        if args.xcp_action == "read":
            for name in args.names:
                sym = args.symbols[name]
                raw = x.read_raw(name)
                if sym.si_per_lsb is None:
                    print(f"{name} = {raw}" + (f" {sym.unit}" if sym.unit else ""))
                else:
                    print(f"{name} = {raw * sym.si_per_lsb:g}" + (f" {sym.unit}" if sym.unit else "")
                          + f"  (raw {raw})")
            return 0
        if args.xcp_action == "table":
            curve = args.curves[args.name]
            xs, ys = x.read_curve(curve)
            lines = [f"# {curve.name}: {curve.doc}", "# read over XCP from the ECU; x = x_raw * "
                     f"{curve.x_per_lsb!r}, y = y_raw * {curve.y_per_lsb!r}", "i,x_raw,x,y_raw,y"]
            lines += [f"{i},{a},{a * curve.x_per_lsb:.12g},{b},{b * curve.y_per_lsb:.12g}"
                      for i, (a, b) in enumerate(zip(xs, ys, strict=True))]
            text = "\n".join(lines) + "\n"
            if args.output:
                pathlib.Path(args.output).write_text(text)
                print(f"{curve.name}: {curve.n} points, wrote {args.output}")
            else:
                sys.stdout.write(text)
            return 0
        if args.xcp_action in ("load-table", "unload-table"):
            try:
                if args.xcp_action == "unload-table":
                    x.unload_table(args.set)
                    print(f"set {args.set}: unloaded: model 3 has the slot's own table again")
                    return 0
                g, target_text = args.table
                note = x.load_table(args.set, g.table)
            except xcp_master.XcpRefused as exc:
                print(f"set {args.set}: {args.xcp_action}: {exc.name}"
                      + (f", slot result {exc.result_text}" if exc.result is not None else
                         f" ({exc})"))
                return 1
            t = g.table
            shape = (f"uniform, x_step {t.x_step} mdeg" if t.kind == "uniform" else
                     "non-uniform" + (", bucket index" if t.bucket is not None and not note else ""))
            print(f"set {args.set}: loaded {args.csv}: {t.n} points ({shape}), 0..{t.x_end} mdeg; "
                  f"error bound E3 = {g.bound_rel:.3f} mN·m against the CSV's piecewise-linear data "
                  f"({target_text})" + (f"; {note}" if note else ""))
            print(f"set {args.set}: model 3 uses it from the ECU's next tick (check with: sat-host sweep "
                  f"--set {args.set} --model 3 --measured-csv {args.csv} --measured-set {args.set} "
                  f"--measured-e3-mNm {g.bound_rel:.3f})")
            return 0
        if args.xcp_action == "daq":
            rows = x.daq(args.names, args.duration)
            t0 = rows[0][0] if rows else 0.0
            lines = [",".join(["t_s", *args.names])]
            lines += [",".join([f"{t - t0:.4f}", *(str(v[n]) for n in args.names)]) for t, v in rows]
            if args.csv:
                pathlib.Path(args.csv).write_text("\n".join(lines) + "\n")
            print("\n".join(lines[:1] + lines[1:11]) + ("\n..." if len(lines) > 11 else ""))
            period = (rows[-1][0] - rows[0][0]) / (len(rows) - 1) * 1e3 if len(rows) > 1 else float("nan")
            print(f"daq: {len(rows)} rows in {args.duration:g} s (every {period:.1f} ms)"
                  + (f", wrote {args.csv}" if args.csv else ""))
            return 0 if rows else 3
        failed = 0
        for pid, raw in sorted(args.values.items()):
            spec = PARAM_BY_ID.get(pid)
            name = f"set{args.set}.{spec.toml_key}" if spec else None
            if name is None:
                print(f"set {args.set}: param {pid}: no such parameter in the XCP map")
                failed += 1
                continue
            try:
                x.write_raw(name, raw)
                print(f"{name} = {raw * spec.si_per_lsb:g}: staged (raw {raw})")
            except xcp_master.XcpRefused as exc:
                print(f"{name} = {raw}: {exc.name}, slot result "
                      f"{xcp_master.RESULTS.get(x.read_raw(f'set{args.set}.result'), '?')}")
                failed += 1
        if args.no_commit:
            return 1 if failed else 0
        try:
            x.commit(args.set)
            print(f"set {args.set}: commit: OK")
        except xcp_master.XcpRefused as exc:
            result = xcp_master.RESULTS.get(exc.result, "?")
            print(f"set {args.set}: commit: {exc.name}, slot result {result}")
            failed += 1
        return 1 if failed else 0
