"""The version of sat-tools: the repository's, whose one source is lib/include/sat/sat.h
(SAT_VERSION_MAJOR, _MINOR, _PATCH; the top-level CMakeLists.txt reads the same lines).

The package build (host_tools/setup.py) reads the header and writes the version into the
package's metadata, so an installed package knows it without the checkout:
`sat_tools.__version__` is that metadata (importlib.metadata). Run from a checkout (the
editable install of .venv/, or host_tools/ on PYTHONPATH) it is the checkout's sat.h instead:
an editable install's metadata is the one of its install and lags behind a version change.
Only the standard library: setup.py loads this file on its own, before anything is installed.
"""
from __future__ import annotations

import pathlib
import re

DISTRIBUTION = "sat-tools"
HEADER = pathlib.Path("lib", "include", "sat", "sat.h")  # from the repository's root
PARTS = ("MAJOR", "MINOR", "PATCH")


def read_header(path: pathlib.Path) -> str:
    """MAJOR.MINOR.PATCH of a sat.h; ValueError unless each number is defined exactly once and
    SAT_VERSION_STRING spells the three."""
    text = pathlib.Path(path).read_text(encoding="utf-8")
    numbers = []
    for part in PARTS:
        found = re.findall(rf"^#define SAT_VERSION_{part} +([0-9]+)$", text, re.M)
        if len(found) != 1:
            raise ValueError(f"{path}: needs one line '#define SAT_VERSION_{part} <number>' "
                             f"(found {len(found)})")
        numbers.append(found[0])
    version = ".".join(numbers)
    spelled = re.findall(r'^#define SAT_VERSION_STRING +"([^"]*)"', text, re.M)
    if spelled != [version]:
        raise ValueError(f'{path}: SAT_VERSION_STRING must be "{version}"')
    return version


def checkout_header() -> pathlib.Path | None:
    """The sat.h of the checkout this package's folder lies in (host_tools/sat_tools), or None
    (an installed package)."""
    header = pathlib.Path(__file__).resolve().parents[2] / HEADER
    return header if header.is_file() else None


def build_version(project: pathlib.Path) -> str:
    """The version a build of the package writes into its metadata (host_tools/setup.py), project
    being the folder of pyproject.toml: the sat.h of the repository around it, else (a build
    from an sdist, which has no lib/) the version the sdist's PKG-INFO records. ValueError when
    neither gives one."""
    project = pathlib.Path(project)
    header = project.parent / HEADER
    if header.is_file():
        return read_header(header)
    pkg_info = project / "PKG-INFO"
    if pkg_info.is_file():
        for line in pkg_info.read_text(encoding="utf-8").splitlines():
            if line.startswith("Version: "):
                return line.split(":", 1)[1].strip()
    raise ValueError(f"no version: neither {header} nor a PKG-INFO with a Version line")


def package_version() -> str:
    """The version of the running package: in a checkout its sat.h, else the installed
    distribution's metadata; "0+unknown" when neither is there."""
    from importlib import metadata

    header = checkout_header()
    if header is not None:
        return read_header(header)
    try:
        return metadata.version(DISTRIBUTION)
    except metadata.PackageNotFoundError:
        return "0+unknown"
