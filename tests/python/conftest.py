import pytest

from sat_tools.clib import SatLib
from sat_tools.params import builtin_tires


@pytest.fixture(scope="session")
def clib() -> SatLib:
    """lib/ as a shared library (build/host/host_tools/libsat_py.so, or $SAT_PY_LIB)."""
    return SatLib()


@pytest.fixture(scope="session")
def vi3():
    return builtin_tires()[0].params


@pytest.fixture(scope="session")
def rhs():
    return builtin_tires()[1].params
