import itertools

import pytest
from fake_ecu import FakeEcu

from sat_tools.model.params import builtin_tires
from sat_tools.sim.eps_py import EpsLib
from sat_tools.verify.clib import SatLib


def pytest_configure(config):
    config.addinivalue_line("markers", "install: pip-installs host_tools into a new venv "
                            "(test_install.py; needs a package index or pip's cache)")


@pytest.fixture(scope="session")
def clib() -> SatLib:
    """lib/ as a shared library: $SAT_PY_LIB, else build/host/host_tools/libsat_py.so of the
    editable install (clib.find_library())."""
    return SatLib()


@pytest.fixture(scope="session")
def comparison(clib):
    """sat-compare's run with its defaults (1000 random sets, seed 20261214): (built-in sets'
    results, random sets' results) of verify/compare.run, once per session."""
    from sat_tools.verify import compare
    return compare.run(clib, 1000, 20261214)


@pytest.fixture(scope="session")
def vi3():
    return builtin_tires()[0].params


@pytest.fixture(scope="session")
def rhs():
    return builtin_tires()[1].params


_channels = itertools.count()


@pytest.fixture(scope="module")
def eps():
    """The firmware core as a library (sat_tools.sim.eps_py.find_library(): $EPS_PY_LIB, the
    package's copy, else build/host/firmware/libeps_py.so)."""
    return EpsLib()


@pytest.fixture
def fake(request, eps):
    """make(**faults) -> the channel of a new FakeEcu (fake_ecu.py) on python-can's virtual
    bus; every one made is stopped after the test."""
    made = []

    def make(**kw):
        ch = f"sat-test-{next(_channels)}"
        f = FakeEcu(eps, ch, **kw)
        f.start()
        made.append(f)
        return ch

    yield make
    for f in made:
        f.close()
