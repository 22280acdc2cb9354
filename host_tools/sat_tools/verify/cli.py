"""`sat-compare`: the fixed-point C library against the double reference, exhaustively
(verify/compare.py).

Every slip code of the protocol (int16, 0.001 deg: -32768..32767) is evaluated by the C
library (through libsat_py.so) and by `reference`, for both built-in sets and for N random
valid parameter sets (seeded). Contract checked: |C - reference| <= max(1 mN·m,
1e-6 * M_tmax), the reference clipped to int32 where the C code saturates, and the
out-of-range / saturated flags equal to the reference's.

The C library is found as clib.find_library() says: --lib, else $SAT_PY_LIB, else the copy in
the installed package, else the checkout's build/host/host_tools/libsat_py.so; the one used is
printed on stderr. Without one: a one-line message saying how to get it, exit 2. Bad input (an
option's value, a file that is not a loadable libsat_py.so) is one line on stderr, exit 2.
"""
from __future__ import annotations

import argparse
import sys

from ..version import package_version
from .clib import SatLib
from .compare import report, run


class _Parser(argparse.ArgumentParser):
    """Usage errors in one line on stderr, exit status 2."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: {message} (see {self.prog} --help)\n")


def _count(what: str):
    """argparse type: an integer >= 0."""
    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what}: not an integer: {text!r}") from None
        if v < 0:
            raise argparse.ArgumentTypeError(f"{what} must be >= 0, got {v}")
        return v
    return parse


def main(argv: list[str] | None = None) -> int:
    ap = _Parser(prog="sat-compare", description=__doc__,
                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--version", action="version", version=f"%(prog)s {package_version()}")
    ap.add_argument("--random-sets", type=_count("random-sets"), default=1000,
                    help="random valid sets besides the built-in ones, >= 0 (1000)")
    ap.add_argument("--seed", type=_count("seed"), default=20261214,
                    help="the seed of the random sets, >= 0 (20261214)")
    ap.add_argument("--lib", help="path of libsat_py.so (default: $SAT_PY_LIB, else the "
                    "package's copy, else the checkout's build/host/host_tools/libsat_py.so)")
    args = ap.parse_args(argv)
    try:
        lib = SatLib(args.lib)
    except (OSError, RuntimeError) as exc:  # LibraryNotFound is an OSError
        print(f"sat-compare: {exc}", file=sys.stderr)
        return 2
    print(f"sat-compare: C library {lib.path}", file=sys.stderr, flush=True)
    builtin, rand = run(lib, args.random_sets, args.seed)
    print(report(builtin, rand, args.seed))
    ok = all(r.ok for r in builtin + rand)
    print("\nresult:", "PASS" if ok else "FAIL")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
