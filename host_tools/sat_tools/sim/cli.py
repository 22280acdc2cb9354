"""`sat-ecu-sim`: the SAT ECU's firmware core on any python-can bus, where eps-sim (SocketCAN
only) cannot run: the same C (libeps_py.so: the loop core, lib/ and the fake port of
firmware/port/fake) driven as eps-sim drives it (sim/ecu.py), on `virtual` (one process),
`udp_multicast` (processes of one machine, or of a network), `socketcan`, or any interface of
python-can.

    sat-ecu-sim [bus options] [--period-us N] [--timeout-ms N] [--max-per-tick N]
                [--ramp-nm-per-s N] [--track-nm-per-s N] [--torque-limit-mnm N]
                [--attach-measured SLOT ...] [--tire FILE --vehicle FILE]
                [--background-activation]
                [--xcp-ids CMD,RES] [--xcp-secret FILE] | [--no-xcp]
                [--duration S] [--lib PATH]

It answers SAT_SLIP_CMD (0x110) with SAT_TORQUE (0x111), SAT_PARAM_WRITE (0x120) with
SAT_PARAM_ACK (0x121), each pair of SAT_VEHICLE_DYN (0x140) and SAT_VEHICLE_STEER (0x142) with
SAT_GRIP (0x141), sends SAT_STATUS (0x112) every 100 ms and has the XCP-on-CAN slave
(docs/xcp.md). --tire and --vehicle are read by eps-sim's own reader (in libeps_py.so), with
its rules and messages. eps-sim's options mean what they mean there (firmware/README.md, "eps-sim"),
with its ranges; --can IFNAME is eps-sim's SocketCAN interface: here the bus is python-can's
(-i/--interface, -c/--channel, -b/--bitrate, --fd, --data-bitrate, --timing, --bus-kwargs
KEY=VALUE ..., --context SECTION; what is not given comes from python-can's CAN_* environment
and config file, else socketcan on vcan0), as sat-host takes it. --duration S stops after S
seconds; else SIGINT or SIGTERM stops it (exit 0). Its start and stop lines (the counters) are
on stderr.

The library is found as sim/eps_py.find_library() says: --lib, else $EPS_PY_LIB, else the copy
in the installed package, else the checkout's build/host/firmware/libeps_py.so.
Exit status: 0 stopped (a signal, --duration), --help, --version; 2 bad usage or input (a bad
value, an unknown option, --can, a missing library, a bus that cannot be opened, an unreadable
--xcp-secret file, a --tire or --vehicle file the reader refuses, one of the two without the
other), one line on stderr; 1 the bus failed while running.
"""
from __future__ import annotations

import argparse
import math
import signal
import sys
import threading

from ..bus import BusError, add_bus_options, bus_config, bus_options, describe_bus, open_configured_bus
from ..command_line import ToolParser
from ..spec import can as proto
from ..spec import xcp_key
from ..version import package_version
from . import eps_py
from .ecu import EcuSim

# eps-sim's options with a value: (dest, range, what), the ranges of eps_loop.h's
# eps_loop_init (EPS_MAX_PER_TICK_LIMIT: the default build's 32)
RANGES = {"period_us": (50, 100000), "timeout_ms": (1, 60000), "max_per_tick": (1, 32),
          "ramp_nm_per_s": (1, 10000000), "track_nm_per_s": (1, 10000000),
          "torque_limit_mnm": (1, 3276700), "attach_measured": (0, eps_py.PARAM_SLOTS - 1)}
PROTOCOL_IDS = tuple(sorted(proto.ECU_RX_IDS + proto.ECU_TX_IDS))  # every frame of the DBC


def _int_in(option: str, dest: str):
    lo, hi = RANGES[dest]

    def parse(text: str) -> int:
        if not text.isdigit() or not lo <= int(text) <= hi:
            raise argparse.ArgumentTypeError(f"bad value {text!r} (an integer {lo}..{hi})")
        return int(text)
    return parse


def _xcp_ids(text: str) -> tuple[int, int]:
    """--xcp-ids CMD,RES: two 11-bit identifiers (hex with 0x, or decimal), different, none of
    the protocol's (eps-sim's rule)."""
    parts = text.split(",")
    try:
        if len(parts) != 2 or not all(p.strip() == p and p for p in parts):
            raise ValueError
        ids = [int(p, 16) if p.lower().startswith("0x") else int(p, 10) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"bad value {text!r} (CMD,RES: two 11-bit identifiers "
                                         "0x000..0x7FF, hex with 0x or decimal)") from None
    if any(not 0 <= i <= 0x7FF for i in ids):
        raise argparse.ArgumentTypeError(f"bad value {text!r} (an identifier above 0x7FF: XCP's "
                                         "are 11-bit, 0x000..0x7FF)")
    if ids[0] == ids[1]:
        raise argparse.ArgumentTypeError(f"bad value {text!r} (CMD and RES must be different)")
    taken = [i for i in ids if i in PROTOCOL_IDS]
    if taken:
        raise argparse.ArgumentTypeError(
            f"bad value {text!r} (0x{taken[0]:03X} is an identifier of the protocol: "
            f"{' '.join(f'0x{i:03X}' for i in PROTOCOL_IDS)} are refused)")
    return ids[0], ids[1]


def _seconds(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        v = math.nan
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"bad value {text!r} (a finite number of seconds > 0)")
    return v


def parser() -> ToolParser:
    ap = ToolParser(prog="sat-ecu-sim", description=__doc__)
    ap.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    add_bus_options(ap, "bus options (python-can's; default: python-can's config file and CAN_* "
                        "environment, else socketcan on vcan0)")
    o = ap.add_argument_group("eps-sim's options (firmware/README.md, \"eps-sim\")")
    o.add_argument("--period-us", type=_int_in("--period-us", "period_us"), metavar="N",
                   help="loop period in us, 50..100000 (default 1000)")
    o.add_argument("--timeout-ms", type=_int_in("--timeout-ms", "timeout_ms"), metavar="N",
                   help="state TIMEOUT after no accepted SAT_SLIP_CMD for longer than N ms, "
                        "1..60000 (default 20)")
    o.add_argument("--max-per-tick", type=_int_in("--max-per-tick", "max_per_tick"), metavar="N",
                   help="answers per tick of each kind, 1..32 (default 16)")
    o.add_argument("--ramp-nm-per-s", type=_int_in("--ramp-nm-per-s", "ramp_nm_per_s"),
                   metavar="N", help="the steering torque's ramp, N*m/s, 1..10000000 (default 1000)")
    o.add_argument("--track-nm-per-s", type=_int_in("--track-nm-per-s", "track_nm_per_s"),
                   metavar="N", help="its slew while it tracks answers, N*m/s, 1..10000000 "
                                     "(default 10000)")
    o.add_argument("--torque-limit-mnm", type=_int_in("--torque-limit-mnm", "torque_limit_mnm"),
                   metavar="N", help="its largest magnitude, mN*m, 1..3276700 (default 3276700)")
    o.add_argument("--attach-measured", type=_int_in("--attach-measured", "attach_measured"),
                   action="append", default=[], metavar="SLOT",
                   help="attach the example measured-data table (sat_lut_measured_example) to "
                        "parameter slot SLOT, 0..15, as its model 3 (may be repeated)")
    o.add_argument("--tire", metavar="FILE",
                   help="the grip estimator's tire: a catalogue file in SI units (as sat-fit -o "
                        "writes it), every parameter key, r_n_N not 0")
    o.add_argument("--vehicle", metavar="FILE",
                   help="its vehicle (mass_kg, cog_to_front_m, cog_to_rear_m, yaw_inertia_kg_m2, "
                        "track_m, cog_height_m, rear_cornering_stiffness_N_per_rad; SI units); "
                        "the estimator needs both files, without them every SAT_GRIP says "
                        "no_estimate")
    o.add_argument("--background-activation", action="store_true",
                   help="build the models of a committed set between two ticks "
                        "(eps_loop_background), not at the end of the tick that activates it")
    o.add_argument("--xcp-ids", type=_xcp_ids, metavar="CMD,RES",
                   help="the XCP slave's identifiers (default 0x7F0,0x7F1)")
    o.add_argument("--xcp-secret", metavar="FILE",
                   help="the secret of XCP's seed & key (the bytes of FILE, one trailing newline "
                        "dropped); without it CAL/PAG and DAQ stay locked")
    o.add_argument("--no-xcp", action="store_true", help="no XCP slave")
    o.add_argument("--can", metavar="IFNAME", help=argparse.SUPPRESS)  # refused: see main()
    ap.add_argument("--duration", type=_seconds, metavar="S", help="stop after S seconds")
    ap.add_argument("--lib", metavar="PATH", help="libeps_py.so (default: $EPS_PY_LIB, else the "
                    "package's copy, else the checkout's build/host/firmware/libeps_py.so)")
    return ap


def configure(eps: eps_py.EpsLib, args) -> eps_py.SimConfig:
    """The loop's configuration of the options (eps-sim's main() and eps_sim_args.c)."""
    cfg = eps.default_config()
    for option, field, scale in (("period_us", "period_us", 1), ("timeout_ms", "timeout_us", 1000),
                                 ("max_per_tick", "max_per_tick", 1),
                                 ("ramp_nm_per_s", "ramp_Nm_per_s", 1),
                                 ("track_nm_per_s", "track_Nm_per_s", 1),
                                 ("torque_limit_mnm", "torque_limit_mNm", 1)):
        value = getattr(args, option)
        if value is not None:
            setattr(cfg, field, value * scale)
    for slot in args.attach_measured:
        cfg.measured_slots |= 1 << slot
    if args.background_activation:
        cfg.background_activation = 1
    if args.no_xcp:
        cfg.xcp = 0
    elif args.xcp_ids is not None:
        cfg.xcp_cmd_id, cfg.xcp_res_id = args.xcp_ids
    return cfg


def _grip_files(eps: eps_py.EpsLib, args) -> tuple:
    """(tire, vehicle) of --tire and --vehicle, None without them, read by eps-sim's reader;
    BusError (exit 2) with its one line when it refuses a file."""
    out = []
    for option, path, read in (("--tire", args.tire, eps.read_tire),
                               ("--vehicle", args.vehicle, eps.read_vehicle)):
        try:
            out.append(read(path) if path is not None else None)
        except ValueError as exc:
            raise BusError(f"{option} {exc}") from None
    return tuple(out)


def _start_line(where: str, cfg: eps_py.SimConfig, secret: bytes | None, lib,
                grip: bool = False) -> str:
    xcp = "no XCP slave"
    if cfg.xcp:
        xcp = (f"XCP on 0x{cfg.xcp_cmd_id:03X}/0x{cfg.xcp_res_id:03X} ("
               + ("seed & key: HMAC-SHA-256 of --xcp-secret" if secret else "locked: no --xcp-secret")
               + ")")
    slots = [s for s in range(eps_py.PARAM_SLOTS) if cfg.measured_slots >> s & 1]
    return (f"sat-ecu-sim: running on {where}, period {cfg.period_us} us, timeout "
            f"{cfg.timeout_us // 1000} ms, max {cfg.max_per_tick} per tick, torque limit "
            f"{cfg.torque_limit_mNm} mN*m, ramp {cfg.ramp_Nm_per_s} N*m/s, tracking "
            f"{cfg.track_Nm_per_s} N*m/s, "
            + ("activation in the background, " if cfg.background_activation
               else "activation at the tick's end, ")
            + ("grip estimator on (--tire, --vehicle)" if grip
               else "no grip estimator (SAT_GRIP: no_estimate)")
            + f", {xcp}"
            + (f", measured table on slot {', '.join(map(str, slots))}" if slots else "")
            + f"; the firmware core of {lib}")


def _stop_line(s: dict) -> str:
    return (f"sat-ecu-sim: stopped after {s['ticks']} ticks: {s['cmds_answered']} SAT_TORQUE, "
            f"{s['acks_answered']} SAT_PARAM_ACK, {s['status_sent']} SAT_STATUS, "
            f"{s['grips_answered']} SAT_GRIP sent; "
            f"e2e_errors {s['e2e_errors']}, overload_drops {s['overload_drops']}, lost "
            f"{s['lost_frames']}, overruns {s['overruns']}, max_exec_us {s['max_exec_us']}, "
            f"rx_errors {s['rx_errors']}, tx_full {s['tx_full']}, tx_errors {s['tx_errors']}, "
            f"clock_faults {s['clock_faults']}, grip_restarts {s['grip_restarts']}, "
            f"activations {s['activations']}")


def main(argv: list[str] | None = None) -> int:
    ap = parser()
    args = ap.parse_args(argv)
    if args.can is not None:
        ap.error(f"--can {args.can} is eps-sim's SocketCAN interface: sat-ecu-sim takes "
                 "python-can's bus options (e.g. -i socketcan -c vcan0, -i udp_multicast -c GROUP)")
    if args.no_xcp and (args.xcp_ids is not None or args.xcp_secret is not None):
        ap.error("--no-xcp excludes --xcp-ids and --xcp-secret")
    if (args.tire is None) != (args.vehicle is None):
        given, other = ("--tire", "--vehicle") if args.tire is not None else ("--vehicle", "--tire")
        ap.error(f"{given} needs {other} as well: the grip estimator needs the tire and the "
                 "vehicle (without both every SAT_GRIP says no_estimate)")
    bus = None
    try:
        secret = xcp_key.read_secret(args.xcp_secret) if args.xcp_secret else None
        eps = eps_py.EpsLib(args.lib)
        cfg = configure(eps, args)
        tire, vehicle = _grip_files(eps, args)
        try:
            core = eps.sim(cfg, key_check=xcp_key.key_check_of(secret) if secret else None)
        except ValueError as exc:
            raise BusError(f"{exc}: a value outside eps_loop.h's ranges") from None
        if tire is not None and core.set_grip(tire, vehicle) != 0:
            raise BusError("--tire and --vehicle: the grip estimator refused them")
        config = bus_config(**bus_options(args))
        bus = open_configured_bus(config)
    except (BusError, xcp_key.SecretError, eps_py.LibraryNotFound) as exc:
        print(f"sat-ecu-sim: {exc}", file=sys.stderr)
        if bus is not None:
            bus.shutdown()
        return 2
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    ecu = EcuSim(core, bus)
    print(_start_line(describe_bus(config), cfg, secret, eps.path, tire is not None),
          file=sys.stderr, flush=True)
    rc = 0
    try:
        ecu.run(stop, args.duration)
    except Exception as exc:  # the bus failed (python-can's errors): one line, exit 1
        print(f"sat-ecu-sim: the bus failed: {exc}", file=sys.stderr)
        rc = 1
    finally:
        bus.shutdown()
    print(_stop_line(core.stats()), file=sys.stderr, flush=True)
    return rc


if __name__ == "__main__":
    sys.exit(main())
