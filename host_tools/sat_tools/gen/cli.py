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
import importlib.resources
import pathlib
import sys

from .. import resources
from ..command_line import input_file, output_file
from ..lut import build as lut_build
from ..lut.build import TABLE_MAX_ERROR, measured_generated
from ..model import bench_csv, params
from ..version import package_version
from . import tables_c

EXAMPLE_CSV_NAME = "measured_example.csv"  # of data/
EXAMPLE_NAME = "sat_lut_measured_example"
EXAMPLE_SOURCE = "host_tools/sat_tools/data/measured_example.csv"  # as the generated file names it

BUILTINS_REL = "lib/src/generated/sat_builtin_params.c"
TABLES_REL = "lib/src/generated/sat_lut_tables.c"
EXAMPLE_REL = "lib/src/generated/sat_lut_measured_example.c"


def _is_checkout(root: pathlib.Path) -> bool:
    return (root / "firmware" / "can" / "sat_ecu.dbc").is_file() and (root / "lib" / "src").is_dir()


def default_root() -> pathlib.Path | None:
    """The checkout holding this package (editable install), else the cwd if it is one."""
    package_dir = pathlib.Path(str(importlib.resources.files(resources.PACKAGE)))
    for root in (package_dir.parents[1], pathlib.Path.cwd()):
        if _is_checkout(root):
            return root.resolve()
    return None


def example_csv() -> pathlib.Path:
    """The package's data/measured_example.csv, the bench points of the committed example."""
    return resources.data_file(EXAMPLE_CSV_NAME)


def __getattr__(name: str):
    """The names that need the file system, found when first asked for (nothing is read at
    import): REPO_ROOT, default_root() (None when installed outside a checkout and run
    elsewhere); TABLES_C, the checkout's sat_lut_tables.c (for the tests); EXAMPLE_CSV, the
    package's data/measured_example.csv."""
    if name == "REPO_ROOT":
        return default_root()
    if name == "TABLES_C":
        return (default_root() or pathlib.Path(".")) / TABLES_REL
    if name == "EXAMPLE_CSV":
        return example_csv()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def render_builtins(tires: list[params.Tire]) -> str:
    rows = []
    for t in tires:
        fields = "\n".join(f"        .{s.field} = {getattr(t.params, s.field)}, /* {s.lsb} */"
                           for s in params.PARAMS)
        rel = f"host_tools/sat_tools/catalogue/{t.source.name}"
        rows.append(f"    /* slot {t.slot}: {t.name} ({rel}) */\n    [{t.slot}] = {{\n{fields}\n    }},")
    body = "\n".join(rows)
    return f"""/*
 * GENERATED by `sat-gen builtins` from the TOML files of host_tools/sat_tools/catalogue: do not edit.
 * The built-in parameter sets of CAN protocol v1, in the integer units of sat_params_t.
 */
#include "sat/sat.h"

#if SAT_BUILTIN_COUNT != {len(tires)}
#error "SAT_BUILTIN_COUNT in sat.h differs from the catalogue: regenerate with sat-gen"
#endif

const sat_params_t sat_builtin_params[SAT_BUILTIN_COUNT] = {{
{body}
}};
"""


def _emit(path: pathlib.Path, text: str, check: bool, root: pathlib.Path | None) -> bool:
    """Writes text to path, or with check compares; returns True when path is (now) fresh."""
    current = path.read_text(encoding="utf-8") if path.exists() else None
    shown = _rel(path, root)
    if check:
        if current != text:
            print(f"sat-gen: {shown} is stale: run `sat-gen` to regenerate", file=sys.stderr)
            return False
        return True
    if current != text:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        print(f"sat-gen: wrote {shown}")
    return True


def _rel(path: pathlib.Path, root: pathlib.Path | None) -> str:
    if root is not None:
        try:
            return str(path.resolve().relative_to(root.resolve()))
        except ValueError:
            pass
    return str(path)


def render_tables() -> str:
    gens = [lut_build.normalized_table(c, TABLE_MAX_ERROR) for c in lut_build.CURVES]
    return tables_c.render_normalized(gens, lut_build.CURVES, "sat-gen tables", TABLE_MAX_ERROR)


def render_measured(csv_path: pathlib.Path, name: str, max_error: float | None,
                    max_error_Nm: float | None, command: str, source: str | None = None) -> str:
    """A measured table (measured_generated()); source names the CSV in the file's header
    (default: csv_path as given)."""
    g, m, target_Nm, target_text = measured_generated(csv_path, name, max_error, max_error_Nm)
    return tables_c.render_measured(g, m, command, source or str(csv_path), target_Nm * 1000.0,
                                      [target_text])


def _load_dbc(root: pathlib.Path):
    import cantools  # only the protocol jobs need it

    path = root / "firmware" / "can" / "sat_ecu.dbc"
    try:
        return cantools.database.load_file(str(path), strict=True)
    except (OSError, cantools.database.UnsupportedDatabaseFormatError, ValueError) as exc:
        raise ValueError(f"{path}: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}") from None


def repo_outputs(job: str, root: pathlib.Path) -> list[tuple[pathlib.Path, str]]:
    """The files one repository job writes: (path under root, text)."""
    from . import params_c, protocol_c

    if job == "protocol":
        db = _load_dbc(root)
        return [(root / protocol_c.HEADER, protocol_c.render_header(db)),
                (root / protocol_c.SOURCE_C, protocol_c.render_source(db))]
    if job == "params":
        mismatches = params_c.dbc_mismatches(_load_dbc(root))
        if mismatches:
            raise ValueError("; ".join(mismatches))
        md = root / params_c.PROTOCOL_MD
        if not md.is_file():
            raise ValueError(f"{md}: missing")
        return [(root / params_c.TYPES_H, params_c.render_types_h()),
                (root / params_c.RULES_H, params_c.render_rules_h()),
                (md, params_c.splice_md(md.read_text(encoding="utf-8")))]
    if job == "xcp":
        md = root / params_c.XCP_MD
        if not md.is_file():
            raise ValueError(f"{md}: missing")
        return [(root / params_c.XCP_LAYOUT_H, params_c.render_xcp_layout_h()),
                (root / params_c.XCP_LAYOUT_C, params_c.render_xcp_layout_c()),
                (md, params_c.splice_xcp_md(md.read_text(encoding="utf-8")))]
    if job == "xcp-commands":
        from . import xcp_commands_c

        return [(root / xcp_commands_c.HEADER, xcp_commands_c.render_header()),
                (root / xcp_commands_c.SOURCE_C, xcp_commands_c.render_source())]
    if job == "builtins":
        return [(root / BUILTINS_REL, render_builtins(params.builtin_tires()))]
    if job == "tables":
        return [(root / TABLES_REL, render_tables()),
                (root / EXAMPLE_REL, render_measured(example_csv(), EXAMPLE_NAME, TABLE_MAX_ERROR,
                                                     None, "sat-gen tables", EXAMPLE_SOURCE))]
    raise AssertionError(job)


REPO_JOBS = ("protocol", "params", "xcp", "xcp-commands", "builtins", "tables")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's own status)
        self.exit(2, f"{self.prog}: {message}\n")


def _parser() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--check", action="store_true",
                        help="write nothing; exit 1 when a file differs from what would be written")
    repo = argparse.ArgumentParser(add_help=False)
    repo.add_argument("--root", type=pathlib.Path,
                      help="the repository to read the DBC from and write into (default: the "
                           "checkout of this package, else the current directory)")
    ap = _Parser(prog="sat-gen", description=__doc__, parents=[common, repo],
                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    sub = ap.add_subparsers(dest="job", parser_class=_Parser, metavar="JOB")
    helps = {"protocol": "the firmware's protocol header and codec from the DBC",
             "params": "lib/'s parameter table, result codes and the docs' table",
             "xcp": "the XCP slave's address map: its C layout and the docs' table",
             "xcp-commands": "the XCP slave's command table (codes, lengths, resources, handlers)",
             "builtins": "the built-in parameter sets from the tire catalogue",
             "tables": "the lookup tables of models 1, 2 and the measured example",
             "all": "every job above (the default)"}
    for job, text in helps.items():
        sub.add_parser(job, help=text, description=text, parents=[common, repo])
    m = sub.add_parser("measured", parents=[common], help="a model-3 table from a bench CSV",
                       description="A measured-data table (model 3) from a CSV of (slip deg, "
                                   "torque N·m) points, with its proven error bound.")
    m.add_argument("csv", type=pathlib.Path, help="header row, # comments, slip deg, torque N·m "
                   "(a file, or a data file of the package by name: measured_example.csv)")
    m.add_argument("--name", required=True, help="the C name of the table")
    m.add_argument("-o", "--output", required=True, type=pathlib.Path, help="the .c file")
    bound = m.add_mutually_exclusive_group()
    bound.add_argument("--max-error", type=float, help="bound as a fraction of max |torque|")
    bound.add_argument("--max-error-Nm", type=float, help="bound in N·m")
    c = sub.add_parser("synthetic-csv", parents=[common], help="synthetic bench points",
                       description="Synthetic bench points: model 0 of a built-in set plus "
                                   "seeded Gaussian noise, in the format `measured` reads.")
    c.add_argument("-o", "--output", required=True, type=pathlib.Path)
    c.add_argument("--tire", type=int, default=0, help="built-in slot (default 0)")
    c.add_argument("--to-deg", type=float, default=13.0)
    c.add_argument("--step-deg", type=float, default=0.25)
    c.add_argument("--noise-Nm", type=float, default=2.0)
    c.add_argument("--seed", type=int, default=20261214)
    from . import a2l as gen_a2l

    a = sub.add_parser("a2l", parents=[common], help="the A2L file of a linked firmware image",
                       description="The A2L file (ASAM MCD-2 MC 1.7) of the XCP-on-CAN slave of "
                                   "a linked firmware image (ELF), with the addresses of the map "
                                   "descriptor the image carries (eps_xcp_map), checked against "
                                   "this source's map (docs/xcp.md, \"The A2L\").")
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


def _a2l(args) -> int:
    from ..spec import xcp_map
    from . import a2l as gen_a2l

    lay = xcp_map.layout()
    image = gen_a2l.read_map(args.elf, tuple(tb.lut for tb in lay.tables))
    diff = gen_a2l.mismatch(image, lay, package_version())
    if diff:
        print(f"sat-gen: {args.elf}: not an image of this source: {diff}", file=sys.stderr)
        return 1
    text = gen_a2l.render(image, lay, args.cmd_id, args.res_id, args.baudrate,
                          args.seed_key_function)
    if args.output is None:
        if args.check:
            raise ValueError("a2l --check needs -o FILE.a2l")
        sys.stdout.write(text)
        return 0
    return 0 if _emit(args.output.resolve(), text, args.check, default_root()) else 1


def main(argv: list[str] | None = None) -> int:
    ap = _parser()
    args = ap.parse_args(argv)
    repo_root = default_root()
    job = args.job or "all"
    try:
        if job in ("measured", "synthetic-csv", "a2l") and args.output is not None:
            output_file(args.output, "-o")  # an output file's folder is never made
        if job == "measured":
            if not args.name.isidentifier():
                raise ValueError(f"--name {args.name!r} is not a C identifier")
            cmd = (f"sat-gen measured {args.csv} --name {args.name} -o {args.output}"
                   + (f" --max-error {args.max_error:g}" if args.max_error is not None else "")
                   + (f" --max-error-Nm {args.max_error_Nm:g}" if args.max_error_Nm is not None else ""))
            text = render_measured(input_file(str(args.csv)), args.name, args.max_error,
                                   args.max_error_Nm, cmd, str(args.csv))
            return 0 if _emit(args.output.resolve(), text, args.check, repo_root) else 1
        if job == "a2l":
            return _a2l(args)
        if job == "synthetic-csv":
            tires = params.builtin_tires()
            if not 0 <= args.tire < len(tires):
                raise ValueError(f"--tire {args.tire}: the catalogue has slots 0..{len(tires) - 1}")
            if not (args.to_deg > 0 and args.step_deg > 0 and args.noise_Nm >= 0):
                raise ValueError("--to-deg and --step-deg must be > 0, --noise-Nm >= 0")
            cmd = (f"sat-gen synthetic-csv -o {args.output} --tire {args.tire} --to-deg {args.to_deg:g} "
                   f"--step-deg {args.step_deg:g} --noise-Nm {args.noise_Nm:g} --seed {args.seed}")
            text = bench_csv.synthetic_csv(tires[args.tire], args.to_deg, args.step_deg,
                                        args.noise_Nm, args.seed, cmd)
            return 0 if _emit(args.output.resolve(), text, args.check, repo_root) else 1
        root = args.root.resolve() if args.root else repo_root
        if root is None or not _is_checkout(root):
            raise ValueError(f"{root or pathlib.Path.cwd()} is not a checkout of the repository "
                             "(no firmware/can/sat_ecu.dbc): pass --root DIR")
        ok = True
        for name in (REPO_JOBS if job == "all" else (job,)):
            for path, text in repo_outputs(name, root):
                ok &= _emit(path, text, args.check, root)
    except OSError as exc:
        print(f"sat-gen: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # a bad catalogue file, CSV (bench_csv.CsvError included) or DBC
        print(f"sat-gen: {exc}", file=sys.stderr)
        return 2
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
