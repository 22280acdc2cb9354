"""The repository's generated files (sat-gen's jobs that write into a checkout): where the
checkout is, the files each job writes and their text, and writing or checking one file."""
from __future__ import annotations

import importlib.resources
import pathlib
import sys

from .. import resources
from ..lut.build import TABLE_MAX_ERROR
from ..model import params
from . import builtins_c, tables_c

EXAMPLE_CSV_NAME = "measured_example.csv"  # of data/
EXAMPLE_NAME = "sat_lut_measured_example"
EXAMPLE_SOURCE = "host_tools/sat_tools/data/measured_example.csv"  # as the generated file names it

TABLES_REL = "lib/src/generated/sat_lut_tables.c"
EXAMPLE_REL = "lib/src/generated/sat_lut_measured_example.c"


def is_checkout(root: pathlib.Path) -> bool:
    return (root / "firmware" / "can" / "sat_ecu.dbc").is_file() and (root / "lib" / "src").is_dir()


def default_root() -> pathlib.Path | None:
    """The checkout holding this package (editable install), else the cwd if it is one."""
    package_dir = pathlib.Path(str(importlib.resources.files(resources.PACKAGE)))
    for root in (package_dir.parents[1], pathlib.Path.cwd()):
        if is_checkout(root):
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


def emit(path: pathlib.Path, text: str, check: bool, root: pathlib.Path | None) -> bool:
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


def load_dbc(root: pathlib.Path):
    import cantools  # only the protocol jobs need it

    path = root / "firmware" / "can" / "sat_ecu.dbc"
    try:
        return cantools.database.load_file(str(path), strict=True)
    except (OSError, cantools.database.UnsupportedDatabaseFormatError, ValueError) as exc:
        raise ValueError(f"{path}: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}") from None


def outputs(job: str, root: pathlib.Path) -> list[tuple[pathlib.Path, str]]:
    """The files one repository job writes: (path under root, text)."""
    from . import params_c, protocol_c, xcp_map_c

    if job == "protocol":
        db = load_dbc(root)
        return [(root / protocol_c.HEADER, protocol_c.render_header(db)),
                (root / protocol_c.SOURCE_C, protocol_c.render_source(db))]
    if job == "params":
        mismatches = params_c.dbc_mismatches(load_dbc(root))
        if mismatches:
            raise ValueError("; ".join(mismatches))
        md = root / params_c.PROTOCOL_MD
        if not md.is_file():
            raise ValueError(f"{md}: missing")
        return [(root / params_c.TYPES_H, params_c.render_types_h()),
                (root / params_c.RULES_H, params_c.render_rules_h()),
                (md, params_c.splice_md(md.read_text(encoding="utf-8")))]
    if job == "xcp":
        md = root / xcp_map_c.XCP_MD
        if not md.is_file():
            raise ValueError(f"{md}: missing")
        return [(root / xcp_map_c.XCP_LAYOUT_H, xcp_map_c.render_xcp_layout_h()),
                (root / xcp_map_c.XCP_LAYOUT_C, xcp_map_c.render_xcp_layout_c()),
                (md, xcp_map_c.splice_xcp_md(md.read_text(encoding="utf-8")))]
    if job == "xcp-commands":
        from . import xcp_commands_c

        return [(root / xcp_commands_c.HEADER, xcp_commands_c.render_header()),
                (root / xcp_commands_c.SOURCE_C, xcp_commands_c.render_source())]
    if job == "builtins":
        return [(root / builtins_c.SOURCE_C, builtins_c.render(params.builtin_tires()))]
    if job == "tables":
        return [(root / TABLES_REL, tables_c.render_tables()),
                (root / EXAMPLE_REL, tables_c.render_measured_csv(
                    example_csv(), EXAMPLE_NAME, TABLE_MAX_ERROR, None, "sat-gen tables",
                    EXAMPLE_SOURCE))]
    raise AssertionError(job)


JOBS = ("protocol", "params", "xcp", "xcp-commands", "builtins", "tables")
