"""`sat-compare`'s entry point (pyproject.toml): the exhaustive C-versus-reference comparison
of verify/verify/compare.py."""
from __future__ import annotations

import sys

from .compare import main

__all__ = ["main"]

if __name__ == "__main__":
    sys.exit(main())
