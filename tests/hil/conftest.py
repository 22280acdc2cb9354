"""HIL fixtures (run these tests through tests/hil/vcan-run)."""
import pathlib

import pytest

from hilsim import CHANNEL, EPS_SIM, Sim


@pytest.fixture(scope="session", autouse=True)
def _hil_environment():
    if not EPS_SIM.exists():
        pytest.fail(f"{EPS_SIM} not built (cmake --build --preset host)")
    if not pathlib.Path(f"/sys/class/net/{CHANNEL}").exists():
        pytest.fail(f"no {CHANNEL}: run the HIL tests through tests/hil/vcan-run")


@pytest.fixture(scope="module")
def sim():
    """The default eps-sim, shared by the tests of a module."""
    s = Sim()
    yield s
    code, err = s.stop()
    assert code == 0, f"eps-sim exited {code}: {err}"


@pytest.fixture
def start_sim():
    """Starts an eps-sim of the test's own (with options); stopped after the test."""
    started = []

    def start(*options: str) -> Sim:
        s = Sim(*options)
        started.append(s)
        return s

    yield start
    for s in started:
        code, err = s.stop()
        assert code == 0, f"eps-sim exited {code}: {err}"
