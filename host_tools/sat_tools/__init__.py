"""Host tools of the SAT ECU library: the double reference, generators and checks."""
from __future__ import annotations


def __getattr__(name: str) -> str:
    """`__version__`, the repository's version (lib/include/sat/sat.h, version.py), read when it
    is first asked for: importing the package reads no file."""
    if name == "__version__":
        from .version import package_version
        globals()["__version__"] = package_version()  # read once
        return globals()["__version__"]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
