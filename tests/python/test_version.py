"""One version for the repository: SAT_VERSION_MAJOR/_MINOR/_PATCH of lib/include/sat/sat.h.
CMake's project (configured here), the CMake package's version file, the Python package's
build and sat_tools.__version__ all say the same, and every console script's --version prints
it (eps-sim's: test_eps_sim.py; the installed package's: test_install.py)."""
from __future__ import annotations

import pathlib
import re
import shutil
import subprocess

import pytest

import sat_tools
from sat_tools import version
from sat_tools.gen import cli as gen_cli
from sat_tools.host import cli
from sat_tools.verify import cli as compare_cli

ROOT = pathlib.Path(__file__).resolve().parents[2]
HEADER = ROOT / "lib" / "include" / "sat" / "sat.h"


def header_version() -> str:
    text = HEADER.read_text(encoding="utf-8")
    numbers = [re.search(rf"^#define SAT_VERSION_{part} (\d+)$", text, re.M).group(1)
               for part in ("MAJOR", "MINOR", "PATCH")]
    return ".".join(numbers)


def cmake(*args: str, cwd: pathlib.Path = ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(["cmake", *args], cwd=cwd, capture_output=True, text=True, timeout=120)


def test_sat_h_spells_its_version():
    v = header_version()
    assert re.fullmatch(r"\d+\.\d+\.\d+", v)
    assert f'#define SAT_VERSION_STRING "{v}"\n' in HEADER.read_text(encoding="utf-8")
    assert version.read_header(HEADER) == v


def test_cmake_configures_the_version_of_sat_h(tmp_path):
    """The top-level project() and the package version file (satConfigVersion.cmake) of a
    configure without tests (no cmocka needed), and the script mode of cmake/sat_version.cmake."""
    v = header_version()
    gen = ["-G", "Ninja"] if shutil.which("ninja") else []
    r = cmake("-S", str(ROOT), "-B", str(tmp_path), *gen, "-DSAT_BUILD_TESTS=OFF")
    assert r.returncode == 0, r.stdout + r.stderr
    cache = (tmp_path / "CMakeCache.txt").read_text()
    assert re.search(r"^CMAKE_PROJECT_VERSION:STATIC=(.*)$", cache, re.M).group(1) == v
    config_version = (tmp_path / "satConfigVersion.cmake").read_text()
    assert f'set(PACKAGE_VERSION "{v}")' in config_version
    r = cmake("-P", str(ROOT / "cmake" / "sat_version.cmake"))
    assert (r.returncode, r.stderr.strip()) == (0, v), r.stderr


@pytest.mark.parametrize("lines, says", [
    (["#define SAT_VERSION_MAJOR 1", "#define SAT_VERSION_MINOR 2",
      '#define SAT_VERSION_STRING "1.2"'], "SAT_VERSION_PATCH"),
    (["#define SAT_VERSION_MAJOR 1", "#define SAT_VERSION_MINOR 2", "#define SAT_VERSION_PATCH 3",
      "#define SAT_VERSION_PATCH 4", '#define SAT_VERSION_STRING "1.2.3"'], "SAT_VERSION_PATCH"),
    (["#define SAT_VERSION_MAJOR 1", "#define SAT_VERSION_MINOR 2", "#define SAT_VERSION_PATCH 3",
      '#define SAT_VERSION_STRING "1.2.4"'], "SAT_VERSION_STRING"),
])
def test_a_header_without_one_version_is_refused(tmp_path, lines, says):
    """CMake (the configure fails) and the Python build refuse a missing, doubled or misspelled
    version, each naming the macro."""
    bad = tmp_path / "sat.h"
    bad.write_text("\n".join(lines) + "\n")
    r = cmake(f"-DSAT_VERSION_HEADER={bad}", "-P", str(ROOT / "cmake" / "sat_version.cmake"))
    assert r.returncode != 0 and says in r.stderr, r.stderr
    with pytest.raises(ValueError, match=says):
        version.read_header(bad)


def test_the_package_build_takes_the_version_of_sat_h():
    """pyproject.toml states no version of its own: setup.py writes build_version()'s into the
    metadata (the installed package's: test_install.py)."""
    pyproject = (ROOT / "host_tools" / "pyproject.toml").read_text()
    assert re.search(r'^dynamic = \["version"\]', pyproject, re.M)
    assert not re.search(r"^version\s*=", pyproject, re.M)
    assert "version=package_version()" in (ROOT / "host_tools" / "setup.py").read_text()
    assert version.build_version(ROOT / "host_tools") == header_version()


def test_a_build_from_an_sdist_takes_its_pkg_info(tmp_path):
    """Without lib/ around the project folder (an unpacked sdist) the version is PKG-INFO's,
    which the sdist's build wrote from sat.h; with neither there is no version."""
    project = tmp_path / "sat-tools-9.8.7"
    project.mkdir()
    with pytest.raises(ValueError, match="no version"):
        version.build_version(project)
    (project / "PKG-INFO").write_text("Metadata-Version: 2.1\nName: sat-tools\nVersion: 9.8.7\n")
    assert version.build_version(project) == "9.8.7"


def test_sat_tools_version():
    """In the checkout (editable install or not) __version__ is sat.h's; installed elsewhere it
    is the distribution's metadata."""
    assert sat_tools.__version__ == header_version()
    assert version.checkout_header() == HEADER


def test_outside_a_checkout_the_version_is_the_metadata(monkeypatch):
    from importlib import metadata

    monkeypatch.setattr(version, "checkout_header", lambda: None)
    monkeypatch.setattr(metadata, "version", lambda name: {"sat-tools": "7.6.5"}[name])
    assert version.package_version() == "7.6.5"

    def not_installed(name):
        raise metadata.PackageNotFoundError(name)

    monkeypatch.setattr(metadata, "version", not_installed)
    assert version.package_version() == "0+unknown"


@pytest.mark.parametrize("prog, main", [
    ("sat-gen", gen_cli.main), ("sat-compare", compare_cli.main), ("sat-host", cli.main)])
def test_console_script_version(capsys, prog, main):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    out, err = capsys.readouterr()
    assert (out, err) == (f"{prog} {header_version()}\n", "")
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "--version" in capsys.readouterr().out
