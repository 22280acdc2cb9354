import pytest

from sat_tools.clib import SatLib
from sat_tools.params import builtin_tires


def pytest_configure(config):
    config.addinivalue_line("markers", "install: pip-installs host_tools into a new venv "
                            "(test_install.py; needs a package index or pip's cache)")


@pytest.fixture(scope="session")
def clib() -> SatLib:
    """lib/ as a shared library: $SAT_PY_LIB, else build/host/host_tools/libsat_py.so of the
    editable install (clib.find_library())."""
    return SatLib()


@pytest.fixture(scope="session")
def vi3():
    return builtin_tires()[0].params


@pytest.fixture(scope="session")
def rhs():
    return builtin_tires()[1].params
