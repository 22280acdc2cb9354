#!/usr/bin/env python3
"""check_headers.py CC INCLUDE_DIR... [-- FLAG...]: every public header compiles alone.

Each header under the include directories (found by globbing, so a new header is covered
without a change here) is the only include of a C file compiled with CC -std=c99 -Wall -Wextra
-Werror -pedantic and the FLAGs (the project's warnings). An entry header, one that no other
header of the directories includes (sat/sat.h, eps/eps_xcp.h: what an application includes to
use the whole API), must also give the application NULL, which the API takes for "none": the
file then returns NULL from a function as well.
Exit 0 when every header passes; otherwise each failure is printed with the compiler's
message and the exit status is 1.
"""
import pathlib
import re
import sys
import tempfile

from tally import Tally, failure

INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-fsyntax-only"]


def headers(dirs: list[pathlib.Path]) -> dict[str, pathlib.Path]:
    """The headers by their include name (relative to their include directory)."""
    out = {}
    for d in dirs:
        for h in sorted(d.rglob("*.h")):
            out[h.relative_to(d).as_posix()] = h
    return out


def entries(found: dict[str, pathlib.Path]) -> set[str]:
    included = set()
    for path in found.values():
        included.update(INCLUDE_RE.findall(path.read_text(encoding="utf-8")))
    return {name for name in found if name not in included}


def main() -> int:
    args = sys.argv[1:]
    flags = []
    if "--" in args:
        flags = args[args.index("--") + 1:]
        args = args[:args.index("--")]
    if len(args) < 2:
        sys.exit(__doc__)
    cc, dirs = args[0], [pathlib.Path(d) for d in args[1:]]
    found = headers(dirs)
    if not found:
        print(f"check_headers: no header under {' '.join(map(str, dirs))}")
        return 1
    top = entries(found)
    tally = Tally("check_headers")
    with tempfile.TemporaryDirectory() as tmp:
        c = pathlib.Path(tmp) / "alone.c"
        for name, path in found.items():
            src = f'#include "{name}"\n'
            if name in top:
                src += "void *check_headers_null(void);\nvoid *check_headers_null(void) { return NULL; }\n"
            c.write_text(src, encoding="utf-8")
            what = "alone, and gives NULL" if name in top else "alone"
            error = failure([cc, *FLAGS, *flags, *(f"-I{d}" for d in dirs), c])
            tally.note(str(path), error, f"compiles {what}", f"does not compile {what}")
    return tally.status("headers")

if __name__ == "__main__":
    sys.exit(main())
