"""What check_build.py and check_cross.py ask of a CMake build tree they configure: the
configure itself (with a query of CMake's file API), the targets it generated, a cache entry,
the compile command of a source, and the XCP symbols of an archive."""
from __future__ import annotations

import json
import os
import pathlib
import re
import shutil
import subprocess
import sys

# none of a user's environment reaches the trees configured here
ENV = {k: v for k, v in os.environ.items()
       if k not in ("CMAKE_BUILD_TYPE", "CMAKE_TOOLCHAIN_FILE", "CMAKE_GENERATOR", "CC", "CFLAGS",
                    "LDFLAGS", "CMAKE_PREFIX_PATH", "CMAKE_INSTALL_PREFIX")}
XCP_RE = re.compile(r"xcp", re.I)


class Failed(Exception):
    """A check that did not hold: its message says which."""


def fresh(path: pathlib.Path) -> pathlib.Path:
    if path.exists():
        shutil.rmtree(path)
    path.mkdir(parents=True)
    return path


def run(cmd: list, cwd: pathlib.Path | None = None, check: bool = True) -> subprocess.CompletedProcess:
    r = subprocess.run([str(c) for c in cmd], cwd=cwd, env=ENV, capture_output=True, text=True)
    if check and r.returncode != 0:
        raise Failed(f"{' '.join(map(str, cmd))} exited {r.returncode}:\n{r.stdout}{r.stderr}")
    return r


def configure(cmake: str, build: pathlib.Path, args: list, cwd: pathlib.Path | None = None,
              check: bool = True) -> subprocess.CompletedProcess:
    """cmake ARGS -B BUILD, with a query for the file API's code model written first."""
    query = build / ".cmake" / "api" / "v1" / "query"
    query.mkdir(parents=True, exist_ok=True)
    (query / "codemodel-v2").touch()
    return run([cmake, *args, "-B", build], cwd=cwd, check=check)


def targets(build: pathlib.Path) -> dict[str, str]:
    """name -> type (EXECUTABLE, STATIC_LIBRARY, OBJECT_LIBRARY, UTILITY, ...) of every target
    the configure generated."""
    reply = build / ".cmake" / "api" / "v1" / "reply"
    index = json.loads(max(reply.glob("index-*.json")).read_text())
    model = index["reply"]["codemodel-v2"]["jsonFile"]
    out = {}
    for config in json.loads((reply / model).read_text())["configurations"]:
        for t in config["targets"]:
            out[t["name"]] = json.loads((reply / t["jsonFile"]).read_text())["type"]
    return out


def cache(build: pathlib.Path, name: str) -> str | None:
    for line in (build / "CMakeCache.txt").read_text().splitlines():
        if line.startswith(name + ":"):
            return line.split("=", 1)[1]
    return None


def compile_command(build: pathlib.Path, source_suffix: str) -> str:
    """The command that compiles the source ending in source_suffix for the library (not a
    check's copy: those force a header in with -include)."""
    cmds = [e.get("command") or " ".join(e["arguments"])
            for e in json.loads((build / "compile_commands.json").read_text())
            if e["file"].endswith(source_suffix)]
    cmds = [c for c in cmds if "-include" not in c]
    if len(cmds) != 1:
        raise Failed(f"{build}: {len(cmds)} compile commands for {source_suffix}")
    return cmds[0]


def xcp_symbols(nm: str, archive: pathlib.Path) -> list[str]:
    """The members and symbols (defined or not) of an archive whose name says XCP."""
    members = run(["ar", "t", archive]).stdout.split()
    symbols = run([nm, "-A", archive]).stdout.splitlines()
    return [f"member {m}" for m in members if XCP_RE.search(m)] + \
        [s for s in symbols if XCP_RE.search(s.rsplit(" ", 1)[-1])]


def main(checks) -> int:
    """Runs checks() and turns a Failed into one message and exit 1."""
    try:
        checks()
    except Failed as e:
        print(f"{pathlib.Path(sys.argv[0]).name}: FAILED: {e}")
        return 1
    return 0
