"""Host tools of the SAT ECU library: the double reference, generators and checks."""
from .version import package_version as _package_version

__version__ = _package_version()  # the repository's version, lib/include/sat/sat.h (version.py)
