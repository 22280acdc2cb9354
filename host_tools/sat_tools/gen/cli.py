"""`sat-gen`: writes the generated sources of the repository and checks that the committed
ones are fresh. One subcommand per job, each with its own --help:

    sat-gen [--check] [--root DIR]        every job below that writes into the repository
    sat-gen protocol [--check]            firmware/include/eps/eps_protocol.h and
                                          firmware/src/generated/eps_protocol.c from the DBC
                                          firmware/can/sat_ecu.dbc (frames, signals, value
                                          tables as enums, pack/unpack in integer arithmetic)
    sat-gen params [--check]              lib/include/sat/sat_types.h, lib/src/generated/
                                          sat_param_rules.h and the parameter table of
                                          docs/protocol.md from data/sat_params.toml; checks
                                          the DBC's param_id value tables against it
    sat-gen xcp [--check]                 firmware/include/eps/eps_xcp_layout.h, firmware/src/
                                          generated/eps_xcp_layout.c and the address map of
                                          docs/xcp.md from data/sat_params.toml ([xcp], the
                                          XCP slave's memory map, and the parameter rows)
    sat-gen xcp-commands [--check]        firmware/src/generated/eps_xcp_commands.h and .c, the
                                          XCP slave's command table, from the [[xcp.command]]
                                          rows of data/sat_params.toml
    sat-gen builtins [--check]            lib/src/generated/sat_builtin_params.c from the tire
                                          catalogue (catalogue/*.toml)
    sat-gen tables [--check]              lib/src/generated/sat_lut_tables.c (models 1, 2, from
                                          the reference) and sat_lut_measured_example.c (from
                                          data/measured_example.csv)
    sat-gen measured CSV --name C_NAME -o OUT.c [--max-error REL | --max-error-Nm ABS] [--check]
                                          a measured-data table (model 3) from bench points
    sat-gen synthetic-csv -o OUT.csv [--tire SLOT] [--to-deg D] [--step-deg S] [--noise-Nm N]
                                          [--seed K]: synthetic bench points (model 0 + noise)
    sat-gen a2l --elf IMAGE [-o FILE.a2l] [--check]
                                          the A2L file (ASAM MCD-2 MC 1.7) of the XCP slave of a
                                          linked firmware image, its addresses from the image's
                                          map descriptor eps_xcp_map (gen/a2l.py, docs/xcp.md);
                                          without -o on standard output

--root DIR is the repository the repository jobs read the DBC from and write into; by default
the checkout this package was installed from (an editable install), else the current
directory when it is a checkout. With --check nothing is written; exit status: 0 every file
is fresh (or was written), 1 a committed file differs from what would be generated now (the
test suite runs `sat-gen --check`), 2 bad usage or bad input (a CSV with bad rows: every one is
listed with its line number, or that cannot be read as UTF-8 text; -o into a folder that does
not exist, which is never made; an unreadable DBC; a slot that is not in the catalogue), with one
line and no traceback. `a2l`: exit 1 when the image's descriptor differs from this source's
map (one line naming the first difference: the image is not of this source), 2 when IMAGE is
missing, not an ELF image, or has no descriptor (symbol eps_xcp_map) or a wrong magic; nothing
is written then. measured's CSV may be a data file of the package by name
(measured_example.csv) where no such file is in the current directory, as for sat-host.
"""
from __future__ import annotations

import argparse
import pathlib
import sys

from ..command_line import ToolParser
from ..version import package_version
from . import jobs


def _check_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--check", action="store_true",
                   help="write nothing; exit 1 when a file differs from what would be written")


def _root_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--root", type=pathlib.Path,
                   help="the repository to read the DBC from and write into (default: the "
                        "checkout of this package, else the current directory)")


def _parser() -> argparse.ArgumentParser:
    ap = ToolParser(prog="sat-gen", description=__doc__)
    _check_option(ap)
    _root_option(ap)
    ap.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    sub = ap.add_subparsers(dest="job", parser_class=ToolParser, metavar="JOB")
    helps = {"protocol": "the firmware's protocol header and codec from the DBC",
             "params": "lib/'s parameter table, result codes and the docs' table",
             "xcp": "the XCP slave's address map: its C layout and the docs' table",
             "xcp-commands": "the XCP slave's command table (codes, lengths, resources, handlers)",
             "builtins": "the built-in parameter sets from the tire catalogue",
             "tables": "the lookup tables of models 1, 2 and the measured example",
             "all": "every job above (the default)"}
    for job, text in helps.items():
        p = sub.add_parser(job, help=text, description=text)
        _check_option(p)
        _root_option(p)
    m = sub.add_parser("measured", help="a model-3 table from a bench CSV",
                       description="A measured-data table (model 3) from a CSV of (slip deg, "
                                   "torque N·m) points, with its proven error bound.")
    _check_option(m)
    m.add_argument("csv", type=pathlib.Path, help="header row, # comments, slip deg, torque N·m "
                   "(a file, or a data file of the package by name: measured_example.csv)")
    m.add_argument("--name", required=True, help="the C name of the table")
    m.add_argument("-o", "--output", required=True, type=pathlib.Path, help="the .c file")
    bound = m.add_mutually_exclusive_group()
    bound.add_argument("--max-error", type=float, help="bound as a fraction of max |torque|")
    bound.add_argument("--max-error-Nm", type=float, help="bound in N·m")
    c = sub.add_parser("synthetic-csv", help="synthetic bench points",
                       description="Synthetic bench points: model 0 of a built-in set plus "
                                   "seeded Gaussian noise, in the format `measured` reads.")
    _check_option(c)
    c.add_argument("-o", "--output", required=True, type=pathlib.Path)
    c.add_argument("--tire", type=int, default=0, help="built-in slot (default 0)")
    c.add_argument("--to-deg", type=float, default=13.0)
    c.add_argument("--step-deg", type=float, default=0.25)
    c.add_argument("--noise-Nm", type=float, default=2.0)
    c.add_argument("--seed", type=int, default=20261214)
    from . import a2l as gen_a2l

    a = sub.add_parser("a2l", help="the A2L file of a linked firmware image",
                       description="The A2L file (ASAM MCD-2 MC 1.7) of the XCP-on-CAN slave of "
                                   "a linked firmware image (ELF), with the addresses of the map "
                                   "descriptor the image carries (eps_xcp_map), checked against "
                                   "this source's map (docs/xcp.md, \"The A2L\").")
    _check_option(a)
    a.add_argument("--elf", required=True, type=pathlib.Path, metavar="IMAGE",
                   help="the linked image: eps-sim, a Cortex-M image of the firmware core")
    a.add_argument("-o", "--output", type=pathlib.Path, metavar="FILE.a2l",
                   help="the A2L file (default: standard output)")
    a.add_argument("--cmd-id", type=_can_id, default=gen_a2l.CMD_ID,
                   help=f"CAN_ID_MASTER, host -> ECU (default 0x{gen_a2l.CMD_ID:X})")
    a.add_argument("--res-id", type=_can_id, default=gen_a2l.RES_ID,
                   help=f"CAN_ID_SLAVE, ECU -> host (default 0x{gen_a2l.RES_ID:X})")
    a.add_argument("--baudrate", type=int, default=gen_a2l.BAUDRATE,
                   help=f"the bus's bit rate for the tool, bit/s (default {gen_a2l.BAUDRATE})")
    a.add_argument("--seed-key-function", metavar="NAME",
                   help="SEED_AND_KEY_EXTERNAL_FUNCTION: the seed & key library the calibration "
                   "tool loads to compute UNLOCK's key (the integrator's; default: not named)")
    return ap


def _can_id(text: str) -> int:
    value = int(text, 0)
    if not 0 <= value <= 0x7FF:
        raise argparse.ArgumentTypeError(f"{text}: not an 11-bit identifier")
    return value


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return jobs.run(args)
    except OSError as exc:
        print(f"sat-gen: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # a bad catalogue file, CSV (bench_csv.CsvError included) or DBC
        print(f"sat-gen: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
