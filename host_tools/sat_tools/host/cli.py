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

import sys

import can

from ..bus import BusError, add_bus_options, bus_config, bus_options, describe_bus, open_configured_bus
from ..command_line import InputError, ToolParser
from ..version import package_version
from . import xcp_master
from .ecu import Ecu, EcuError, NoAnswer
from .options import output_file, seconds
from .subparsers import SUBCOMMANDS
from .sweep import plan as sweep_plan

__all__ = ["bus_config", "bus_options", "main", "parser"]  # the bus's two for the tests


def parser() -> ToolParser:
    ap = ToolParser(prog="sat-host", description=__doc__)
    ap.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    add_bus_options(ap, "bus options (python-can's; default: python-can's config file and CAN_* "
                        "environment, else socketcan on vcan0)")
    ap.add_argument("--log", help="write all traffic to FILE (.log candump, .asc Vector)")
    ap.add_argument("--timeout", type=seconds("timeout", zero_ok=False), default=1.0,
                    help="seconds to wait for an answer, > 0 (1)")
    sub = ap.add_subparsers(dest="command", required=True)
    for module in SUBCOMMANDS.values():
        module.add_subparser(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    command = SUBCOMMANDS[args.subcommand]
    bus = logger = None
    try:
        command.prepare(args)
        if command.OPENS is None:
            return command.run(args)
        config = bus_config(**bus_options(args))
        if args.log:  # before the bus: a log that cannot be written is refused first
            output_file(args.log, "--log")
            try:
                logger = can.Logger(args.log)
            except (ValueError, OSError) as exc:
                raise EcuError(f"cannot write log {args.log}: {exc}") from None
        bus = open_configured_bus(config)
        print(f"sat-host: bus {describe_bus(config)}", file=sys.stderr, flush=True)
        if command.OPENS == "bus":
            return command.run(bus, args)
        return command.run(Ecu(bus, logger), args)
    except NoAnswer as exc:
        print(f"sat-host: {exc}", file=sys.stderr)
        return 3
    except xcp_master.XcpRefused as exc:  # a request the ECU refused
        hint = ("; CAL/PAG and DAQ are locked: give --xcp-secret FILE"
                if exc.code == 0x25 and getattr(args, "secret", None) is None else "")
        print(f"sat-host: {exc}{hint}", file=sys.stderr)
        return 1
    except (BusError, InputError, sweep_plan.PlanError) as exc:  # EcuError too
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
