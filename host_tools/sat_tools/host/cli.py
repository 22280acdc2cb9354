"""`sat-host`: the host tool of the SAT ECU, on python-can and cantools (CAN protocol v1).

  sat-host [bus options] sweep   [--set N ...] [--model M ...]
                                 [--range A B STEP | --slips ... | --csv F | --bench-csv F]
  sat-host [bus options] config  read|write|discard --set N [--tire F.toml|NAME] [--param NAME=VALUE ...]
  sat-host [bus options] monitor [--duration S]
  sat-host [bus options] xcp [--a2l F] [--xcp-secret F]
                             read NAME ... | write --set N [--tire F] [--param K=V ...]
                             | daq NAME ... [--duration S] [--csv F] | table CURVE [-o F.csv]
  sat-host check LOG [--measured-csv F --measured-set N ...] [--out-csv F]

Bus options, as python-can's own tools (can.logger, can.viewer) take them: -i/--interface,
-c/--channel, -b/--bitrate, --fd, --data-bitrate, --timing, --bus-kwargs KEY=VALUE ...,
--context SECTION (of python-can's config file); what is not given comes from python-can's
CAN_* environment and config file, else socketcan on vcan0. The bus opened is printed on
stderr. --log FILE writes all traffic (.log = candump -L format, .asc = Vector ASC, .blf;
python-can reads them all, and so does `check`).
check: a recorded log re-checked offline with sweep's rules and report: E2E of every frame,
answers paired with requests by seq, judged against the reference (the parameter sets the
log shows committed, else the built-in ones).
Exit status: 0 ok; 1 a mismatch or a missing answer (sweep, check), a refused request
(config, xcp); 2 bad usage, no such CAN interface, an unreadable log (check); 3 the ECU did not
answer. Bad input (an option's value, a file that cannot be read or written, a slip outside
the protocol's range, a parameter value that does not fit SAT_PARAM_WRITE) is one line on
stderr and exit 2, found before a bus is opened wherever it can be (an output folder that
cannot be written to after a sweep is found late, and reported the same way).
Files of the package (the DBC, the catalogue, the data files) come through sat_tools.resources,
so every subcommand works from any directory, in the checkout or installed; none needs the C
library. --tire takes a catalogue name (vi3, rhs) and --measured-csv measured_example.csv
where no such file is in the current directory. The PNG plots of `sweep` need the extra
[plot] (pip install 'sat-tools[plot]'); without it sweep exits 2 before any traffic, unless
--no-plot.
"""
from __future__ import annotations

import argparse
import contextlib
import math
import pathlib
import sys
import time

import can
import can.cli

from .. import __version__, resources
from ..model.params import PARAM_BY_ID, PARAMS, load_tire
from ..spec import can as proto
from . import xcp_master
from .ecu import Ecu, EcuError, NoAnswer, bus_config, describe_bus, open_configured_bus, signal_range
from .sweep import engine as sweep_engine
from .sweep import plan as sweep_plan
from .sweep import report as sweep_report
from .sweep import rule as sweep_rule

SET_TITLES = {0: "Set 0: 1300x530-533 mod. VI-3, 27 kN (paper Fig. 1)",
              1: "Set 1: RHS 315/80 R22.5, 53.4 kN (paper Fig. 2)"}


def _slips(args) -> list[int]:
    """The slips of `sweep` as codes: --slips, --csv, --bench-csv or --range, by sweep_plan's
    rules."""
    if args.slips:
        return sweep_plan.slips_from_deg(args.slips)
    if args.csv:
        return sweep_plan.slips_from_csv(args.csv)
    if args.bench_csv:
        return [int(s) for s in args.bench.slip_mdeg]
    return sweep_plan.slip_range_mdeg(*args.range)


def _data_path(text: str) -> pathlib.Path:
    """A file given on the command line; a bare name that is no file here but one of the
    package's data files (resources.data_file: measured_example.csv) is that file."""
    path = pathlib.Path(text)
    if path.exists() or path.name != text:
        return path
    try:
        return resources.data_file(text)
    except FileNotFoundError:
        return path  # the reader names the missing file


def _tire_path(text: str) -> pathlib.Path:
    """--tire: a TOML file, or the name of a catalogue tire (vi3, rhs: the package's copy)."""
    path = pathlib.Path(text)
    if path.is_file():
        return path
    try:
        return resources.catalogue_file(text)
    except FileNotFoundError as exc:
        raise EcuError(f"--tire {text}: no such file, and {exc}") from None


def _measured_reference(args) -> sweep_rule.MeasuredReference | None:
    """Model 3's reference (--measured-csv): the bench CSV, linear between points, odd,
    clamped, with the table's bound E3 (--measured-e3-mNm, default: what `sat-gen measured`
    is held to by default)."""
    path, e3_mNm = args.measured_csv, args.measured_e3_mNm
    if path is None:
        if e3_mNm is not None:
            raise EcuError("--measured-e3-mNm needs --measured-csv")
        if args.measured_set:
            raise EcuError("--measured-set needs --measured-csv (model 3's reference on those sets)")
        return None
    m = _bench(path, "--measured-csv")
    try:
        return sweep_rule.measured_reference(m, e3_mNm)
    except ValueError as exc:  # E3
        raise EcuError(str(exc)) from None


@contextlib.contextmanager
def _reading_bench_csv(label: str):
    """Turns the errors of reading a bench CSV into one-line EcuErrors, the file's own named
    by label (its option and path)."""
    from ..model.bench_csv import CsvError
    try:
        yield
    except OSError as exc:
        raise EcuError(f"{label}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise EcuError(f"{label}: not a CSV text file ({exc})") from None
    except CsvError as exc:
        raise EcuError(exc.one_line()) from None


def _bench(path: str, option: str = "--bench-csv"):
    """The points of a bench CSV given by option (bench_csv.read_measured_csv's rules; any
    torque at slip 0); EcuError (one line) otherwise."""
    from ..model.bench_csv import read_measured_csv
    with _reading_bench_csv(f"{option} {path}"):
        return read_measured_csv(_data_path(path), zero_tol_Nm=float("inf"))


def _output_folder(path: pathlib.Path, what: str) -> pathlib.Path:
    """A folder to write into, made now (before any traffic) so that one that cannot be is
    refused in one line; `what` names the option and its value in the message."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise EcuError(f"{what}: {path} is not a folder") from None
    except OSError as exc:
        raise EcuError(f"{what}: cannot make the folder {path}: {exc.strerror or exc}") from None
    return path


def _write_csv(res: sweep_engine.SweepResult, path: pathlib.Path) -> None:
    try:
        sweep_report.write_csv(res, path)
    except OSError as exc:
        raise EcuError(f"cannot write {path}: {exc.strerror or exc}") from None


def prepare_sweep(args) -> None:
    """Every input of `sweep` read and checked before a bus is opened: the slips, model 3's
    reference, the output folder, matplotlib unless --no-plot (without the extra [plot]: one
    line and exit 2 before any traffic)."""
    args.bench = _bench(args.bench_csv) if args.bench_csv else None
    args.slips_mdeg = _slips(args)
    args.measured_ref = _measured_reference(args)
    sweep_plan.check_plan(args.set, args.model, args.slips_mdeg, args.measured_ref,
                          args.measured_set)
    args.out_dir = _output_folder(pathlib.Path(args.out), f"--out {args.out}")
    if not args.no_plot:
        from .sweep import plot as sweep_plot
        sweep_plot.pyplot()


def cmd_sweep(ecu: Ecu, args) -> int:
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
    _write_csv(res, out / "sweep.csv")
    pngs = []
    if not args.no_plot:
        from .sweep import plot as sweep_plot
        try:
            pngs = sweep_plot.plot(res, plan.expectations, out, SET_TITLES)
        except OSError as exc:
            raise EcuError(f"cannot write the plots into {out}: {exc.strerror or exc}") from None
    print(f"wrote {out / 'sweep.csv'}" + "".join(f", {p}" for p in pngs))
    if res.answers == 0:
        raise NoAnswer(f"no SAT_TORQUE answer from the ECU within {args.timeout:g} s")
    return 1 if res.mismatches else 0


def _count(n: int, what: str) -> str:
    return f"{n} {what}{'es' if what.endswith('h') else 's'}" if n != 1 else f"1 {what}"


def cmd_check(args) -> int:
    """A recorded log re-checked offline (host/check.py): exit 0 all match, 1 a mismatch or a
    missing answer."""
    from . import check
    msgs = check.read_log(args.file)
    measured = _measured_reference(args)
    out_csv = None
    if args.out_csv:  # before the work: a file that cannot be written is refused in one line
        out_csv = pathlib.Path(args.out_csv)
        _output_folder(out_csv.parent, f"--out-csv {args.out_csv}")
        if out_csv.is_dir():
            raise EcuError(f"--out-csv {args.out_csv}: is a folder")
    res = check.check_log(msgs, measured, set(args.measured_set))
    print(sweep_report.report(res))
    if out_csv is not None:
        _write_csv(res, out_csv)
        print(f"wrote {args.out_csv}")
    e2e = sum(res.e2e_dropped.values())
    wrong = sum(1 for p in res.mismatches if p.result is not None)  # the report lists both
    print(f"check {args.file}: {len(msgs)} frames, {res.requests} requests; answers: "
          f"{_count(wrong, 'mismatch')}, {_count(res.missing, 'missing answer')}, "
          f"{_count(e2e, 'E2E failure')}")
    return 1 if wrong or res.missing else 0


def _parse_assignments(items: list[str]) -> dict[int, int]:
    """name=value in SI units (the catalogue's keys, e.g. theta_a_deg=5) or raw=param_id:value.
    A value must fit SAT_PARAM_WRITE (param_id and value as the DBC gives them); whether it
    is in the parameter's range is the ECU's to say (its ack)."""
    by_key = {s.toml_key: s for s in PARAMS}
    id_lo, id_hi = signal_range("SAT_PARAM_WRITE", "param_id")
    v_lo, v_hi = signal_range("SAT_PARAM_WRITE", "value")
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        try:
            if key in by_key:
                spec = by_key[key]
                pid, raw = spec.param_id, round(float(value) / spec.si_per_lsb)
            elif key == "raw":
                text_id, _, text_value = value.partition(":")
                pid, raw = int(text_id), int(text_value)
            else:
                raise EcuError(f"unknown parameter {key!r}; one of {', '.join(by_key)} or raw=ID:VALUE")
        except (ValueError, OverflowError):
            raise EcuError(f"--param {item}: not a number") from None
        if not id_lo <= pid <= id_hi:
            raise EcuError(f"--param {item}: param_id must be {id_lo}..{id_hi}")
        if not v_lo <= raw <= v_hi:
            raise EcuError(f"--param {item}: {raw} (protocol units) does not fit SAT_PARAM_WRITE's "
                           f"value, {v_lo}..{v_hi}")
        out[pid] = raw
    return out


def _tire_values(text: str) -> dict[int, int]:
    """--tire: every parameter of a tire file or catalogue name, by param_id."""
    try:
        tire = load_tire(_tire_path(text))
    except (OSError, ValueError, TypeError) as exc:  # unreadable, bad TOML or values (tomllib's too)
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise EcuError(f"--tire {text}: {reason}") from None
    return {s.param_id: getattr(tire.params, s.field) for s in PARAMS}


def prepare_config(args) -> None:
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
        values.update(_tire_values(args.tire))
    values.update(_parse_assignments(args.assign))
    if args.action == "write" and not values and not args.commit_only:
        raise EcuError("config write: nothing to write (give --tire FILE and/or --param NAME=VALUE)")
    args.values = values


def cmd_config(ecu: Ecu, args) -> int:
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


def prepare_xcp(args) -> None:
    """Every input of `xcp` checked before a bus is opened: pyxcp, the A2L, the names, the
    values of write."""
    xcp_master._pyxcp()
    if args.log:
        raise EcuError("--log records the protocol's frames: not with xcp")
    if args.cmd_id == args.res_id:
        raise EcuError(f"--cmd-id and --res-id are both 0x{args.cmd_id:03X}")
    if args.xcp_action == "table" and not args.a2l:
        raise EcuError("xcp table needs --a2l: a table's length is the image's, the A2L's CURVE")
    args.secret = xcp_master.read_secret(args.xcp_secret) if args.xcp_secret else None
    args.symbols, args.curves = (xcp_master.load_a2l(args.a2l) if args.a2l
                                 else (xcp_master.symbols_from_layout(), {}))
    if args.xcp_action == "table":
        if args.name not in args.curves:
            raise EcuError(f"no CURVE {args.name!r} in {args.a2l} (one of {', '.join(args.curves)})")
        if args.output:
            _output_folder(pathlib.Path(args.output).parent, f"-o {args.output}")
    for name in getattr(args, "names", []):
        if name not in args.symbols:
            raise EcuError(f"no XCP object {name!r} (e.g. set0.theta_a_deg, active1.k_t, "
                           "set6.command, state, steer_fl_mNm)")
    if args.xcp_action == "daq":
        bad = [n for n in args.names if n.startswith(("set", "active"))]
        if bad:
            raise EcuError(f"{bad[0]}: DAQ takes measurements only (state, steer_fl_mNm, ...)")
        if args.csv:
            _output_folder(pathlib.Path(args.csv).parent, f"--csv {args.csv}")
    if args.xcp_action == "load-table":
        args.table = _table_of_csv(args)
    if args.xcp_action == "write":
        values: dict[int, int] = {}
        if args.tire:
            values.update(_tire_values(args.tire))
        values.update(_parse_assignments(args.assign))
        if not values:
            raise EcuError("xcp write: nothing to write (give --tire FILE and/or --param NAME=VALUE)")
        args.values = values


def _table_of_csv(args):
    """`sat-gen measured`'s table of the bench CSV of load-table (checked before any traffic):
    (Generated, the target's text); EcuError (one line) when there is none or it does not fit
    the ECU's table load area."""
    from ..lut.build import measured_generated

    try:
        with _reading_bench_csv(args.csv):
            g, _, _, target_text = measured_generated(_data_path(args.csv), "xcp_loaded",
                                                      args.max_error, args.max_error_Nm)
    except ValueError as exc:  # the table's error bound
        raise EcuError(f"{args.csv}: {exc}") from None
    xcp_master.table_area(g.table)  # EcuError when it does not fit
    return g, target_text


def cmd_xcp(bus, args) -> int:
    with xcp_master.XcpSession(bus, args.symbols, args.cmd_id, args.res_id, args.timeout,
                             secret=args.secret) as x:
        print(f"sat-host: XCP slave {x.identifier(0)!r} on 0x{args.cmd_id:03X}/0x{args.res_id:03X}",
              file=sys.stderr, flush=True)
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


def cmd_monitor(ecu: Ecu, args) -> int:
    end = time.monotonic() + args.duration if args.duration else None
    seen = 0
    while end is None or time.monotonic() < end:
        got = ecu.receive(timeout=0.5 if end is None else max(0.0, min(0.5, end - time.monotonic())))
        if got is None:
            continue
        frame_id, s, _ = got
        seen += 1
        if frame_id == proto.ID_STATUS:
            print(f"STATUS  state={proto.State(s['state']).name} max_exec_us={s['max_exec_us']} "
                  f"overruns={s['overruns']} e2e_errors={s['e2e_errors']} "
                  f"overload_drops={s['overload_drops']} protocol=v{s['protocol_version']}", flush=True)
        elif frame_id == proto.ID_TORQUE:
            fl, fr = (s[k] * proto.TORQUE_LSB_NM for k in ("torque_fl", "torque_fr"))
            print(f"TORQUE  seq={s['seq']} result={s['result']} fl={fl:.1f} N·m"
                  f"{' (range)' if s['range_fl'] else ''} fr={fr:.1f} N·m"
                  f"{' (range)' if s['range_fr'] else ''}{' degraded' if s['degraded'] else ''}", flush=True)
        elif frame_id == proto.ID_PARAM_ACK:
            print(f"ACK     set={s['param_set']} param={s['param_id']} result={s['result']} "
                  f"value={s['value']}", flush=True)
    dropped = ecu.rx.dropped_total
    print(f"monitor: {seen} frames accepted, {dropped} dropped by the E2E rules"
          + (f" {({k.value: v for k, v in ecu.rx.dropped.items()})}" if dropped else ""))
    if seen == 0:
        raise NoAnswer(f"no frame from the ECU within {args.duration:g} s")
    return 0


def _seconds(what: str, zero_ok: bool):
    """argparse type: a finite number of seconds, > 0 (or >= 0 when zero_ok)."""
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what}: not a number: {text!r}") from None
        if not math.isfinite(v) or v < 0 or (v == 0 and not zero_ok):
            raise argparse.ArgumentTypeError(
                f"{what} must be a finite number of seconds {'>=' if zero_ok else '>'} 0, got {text}")
        return v
    return parse


def _can_id(text: str) -> int:
    try:
        v = int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a CAN identifier: {text!r}") from None
    if not 0 <= v <= 0x7FF:
        raise argparse.ArgumentTypeError(f"{text}: an 11-bit identifier is 0..0x7FF")
    return v


def _int_in(lo: int, hi: int, what: str):
    """argparse type: an integer in lo..hi (the width of its protocol field)."""
    def parse(text: str) -> int:
        try:
            v = int(text, 0)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what}: not an integer: {text!r}") from None
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"{what} must be {lo}..{hi}, got {v}")
        return v
    return parse


class _Parser(argparse.ArgumentParser):
    """Usage errors in one line on stderr, exit status 2 (its subcommands' parsers too)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


# the bus options of python-can's own tools (can.logger, can.viewer: can.cli), their dest
# names; and the keyword each one is for can.Bus
BUS_OPTIONS = ("interface", "channel", "bitrate", "fd", "data_bitrate", "timing")


def bus_options(args: argparse.Namespace) -> dict:
    """The bus options given on the command line as keywords of ecu.bus_config (--bus-kwargs
    merged in, the named options winning)."""
    out = dict(getattr(args, "bus_kwargs", None) or {})
    out.update({k: getattr(args, k) for k in BUS_OPTIONS if getattr(args, k, None) is not None})
    for k in ("bitrate", "data_bitrate"):
        if k in out and not (isinstance(out[k], int) and out[k] > 0):
            raise EcuError(f"--{k.replace('_', '-')} must be a positive number of bit/s, got {out[k]}")
    if args.context is not None:
        out["context"] = args.context
    return out


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="sat-host", description=__doc__,
                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    title = ("bus options (python-can's; default: python-can's config file and CAN_* "
             "environment, else socketcan on vcan0)")
    can.cli.add_bus_arguments(ap, group_title=title)
    bus_group = next(g for g in ap._action_groups if g.title == title)
    bus_group.add_argument("--context", metavar="SECTION",
                    help="the section of python-can's config file to read (default: [default])")
    ap.add_argument("--log", help="write all traffic to FILE (.log candump, .asc Vector)")
    ap.add_argument("--timeout", type=_seconds("timeout", zero_ok=False), default=1.0,
                    help="seconds to wait for an answer, > 0 (1)")
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser("sweep", help="slip angles to the ECU, answers against the reference")
    s.add_argument("--set", type=_int_in(0, sweep_plan.SET_MAX, "param_set"), nargs="+",
                   default=list(sweep_plan.DEFAULT_SETS),
                   help="parameter sets 0..255 (default 0 1; 2..15 as committed, 16..255 never exist)")
    s.add_argument("--model", type=_int_in(0, sweep_plan.MODEL_MAX, "model"), nargs="+",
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
    s.add_argument("--measured-set", type=_int_in(0, 15, "param_set"), nargs="*", default=[],
                   help="sets that carry the measured table")
    s.add_argument("--measured-e3-mNm", type=float, metavar="E3",
                   help="the measured table's bound in mN·m, as its generated header states it "
                        "('|error| <= E3 mN·m'); model 3 passes within 0.5 code + E3 + 1 mN·m "
                        "(default: 1e-4 * max |torque| of --measured-csv, the generator's "
                        "default target)")
    s.add_argument("--window", type=_int_in(1, 128, "window"), default=16,
                   help="commands in flight, 1..128 (<= the ECU's per-tick limit, 16)")
    s.add_argument("--out", default="build/verify", help="folder for sweep.csv and the plots")
    s.add_argument("--progress", action="store_true", default=None, help="force the progress bar")
    s.add_argument("--no-plot", action="store_true", help="skip the PNG plots (CSV and report only)")
    c = sub.add_parser("config", help="stage, commit and read parameter sets")
    c.add_argument("action", choices=["read", "write", "discard"])
    c.add_argument("--set", type=_int_in(0, 15, "param_set"), required=True)
    c.add_argument("--tire", help="a tire TOML file (the catalogue's format), or the name of a "
                   "catalogue tire: vi3, rhs")
    commit = c.add_mutually_exclusive_group()
    commit.add_argument("--no-commit", action="store_true", help="only stage")
    commit.add_argument("--commit-only", action="store_true", help="commit what is staged")
    c.add_argument("--param", dest="assign", action="append", default=[], metavar="NAME=VALUE",
                   help="a value in SI units with the catalogue's names (e.g. k_t=1.36, "
                        "theta_a_deg=5), or raw=ID:VALUE in protocol units; repeatable")
    k = sub.add_parser("check", help="re-check a recorded log offline (.log, .asc, .blf): "
                       "E2E, answers against the reference, as sweep does")
    k.add_argument("file", metavar="LOG", help="the log (anything can.LogReader reads: "
                   "candump .log, Vector .asc, .blf, ...)")
    k.add_argument("--measured-csv", help="model 3's reference on --measured-set (as for sweep)")
    k.add_argument("--measured-set", type=_int_in(0, 15, "param_set"), nargs="*", default=[],
                   help="sets that carry the measured table")
    k.add_argument("--measured-e3-mNm", type=float, metavar="E3", help="as for sweep")
    k.add_argument("--out-csv", metavar="FILE", help="write every point as sweep.csv does")
    x = sub.add_parser("xcp", help="the ECU's XCP-on-CAN slave (pyxcp, the extra [xcp]): "
                       "read, write and commit parameters by name, DAQ, tables")
    x.add_argument("--a2l", metavar="FILE", help="the addresses from this A2L (pya2ldb), as a "
                   "calibration tool takes them (default: the package's copy of the address map)")
    x.add_argument("--cmd-id", type=_can_id, default=0x7F0, help="host -> ECU identifier (0x7F0)")
    x.add_argument("--res-id", type=_can_id, default=0x7F1, help="ECU -> host identifier (0x7F1)")
    x.add_argument("--xcp-secret", metavar="FILE", help="unlock the ECU's CAL/PAG and DAQ by seed "
                   "& key with the secret of FILE (its bytes, one trailing newline dropped; "
                   "key = HMAC-SHA-256(secret, resource || seed)[:16], as eps-sim --xcp-secret); "
                   "without it the ECU refuses reads, writes and DAQ (ERR_ACCESS_LOCKED)")
    xs = x.add_subparsers(dest="xcp_action", required=True)
    xr = xs.add_parser("read", help="values by name: set<S>.<key> (staged), active<S>.<key>, "
                       "set<S>.command|result|flags, a measurement (state, steer_fl_mNm, ...)")
    xr.add_argument("names", nargs="+", metavar="NAME")
    xw = xs.add_parser("write", help="stage parameters of a slot and commit them (as config write)")
    xw.add_argument("--set", type=_int_in(0, 15, "param_set"), required=True)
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
    xl.add_argument("--set", type=_int_in(0, 15, "param_set"), required=True)
    xlb = xl.add_mutually_exclusive_group()
    xlb.add_argument("--max-error", type=float, help="the table's bound as a fraction of max |torque| "
                     "(default 1e-4)")
    xlb.add_argument("--max-error-Nm", type=float, help="the table's bound in N·m")
    xu = xs.add_parser("unload-table", help="the slot's own model 3 table again")
    xu.add_argument("--set", type=_int_in(0, 15, "param_set"), required=True)
    xd = xs.add_parser("daq", help="measurements by DAQ on the 10 ms event channel")
    xd.add_argument("names", nargs="+", metavar="NAME")
    xd.add_argument("--duration", type=_seconds("duration", zero_ok=False), default=1.0,
                    help="seconds (1)")
    xd.add_argument("--csv", metavar="FILE", help="write the rows (host time s, values) to FILE")
    m = sub.add_parser("monitor", help="decode the ECU's frames live")
    m.add_argument("--duration", type=_seconds("duration", zero_ok=True), default=0.0,
                   help="seconds (0 = until Ctrl-C)")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    bus = logger = None
    try:
        if args.command == "check":
            return cmd_check(args)
        if args.command == "sweep":
            prepare_sweep(args)
        elif args.command == "config":
            prepare_config(args)
        elif args.command == "xcp":
            prepare_xcp(args)
        config = bus_config(**bus_options(args))
        if args.log:  # before the bus: a log that cannot be written is refused first
            try:
                logger = can.Logger(args.log)
            except (ValueError, OSError) as exc:
                raise EcuError(f"cannot write log {args.log}: {exc}") from None
        bus = open_configured_bus(config)
        print(f"sat-host: bus {describe_bus(config)}", file=sys.stderr, flush=True)
        if args.command == "xcp":
            return cmd_xcp(bus, args)
        ecu = Ecu(bus, logger)
        return {"sweep": cmd_sweep, "config": cmd_config, "monitor": cmd_monitor}[args.command](ecu, args)
    except NoAnswer as exc:
        print(f"sat-host: {exc}", file=sys.stderr)
        return 3
    except xcp_master.XcpRefused as exc:  # a request the ECU refused
        hint = ("; CAL/PAG and DAQ are locked: give --xcp-secret FILE"
                if exc.code == 0x25 and getattr(args, "secret", None) is None else "")
        print(f"sat-host: {exc}{hint}", file=sys.stderr)
        return 1
    except (EcuError, sweep_plan.PlanError) as exc:
        print(f"sat-host: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    finally:
        if logger is not None:
            logger.stop()
        if bus is not None:
            bus.shutdown()


if __name__ == "__main__":
    sys.exit(main())
