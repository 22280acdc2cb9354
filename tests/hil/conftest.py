"""HIL fixtures: eps-sim started on vcan0 (run these tests through tests/hil/vcan-run), and
the host end of the protocol on the same interface."""
from __future__ import annotations

import os
import pathlib
import subprocess
import time

import pytest

from sat_tools import protocol as proto
from sat_tools.ecu import Ecu, open_bus

ROOT = pathlib.Path(__file__).resolve().parents[2]
EPS_SIM = pathlib.Path(os.environ.get("SAT_EPS_SIM", ROOT / "build" / "host" / "firmware" / "eps-sim"))
CHANNEL = os.environ.get("SAT_HIL_CHANNEL", "vcan0")


class Sim:
    """One eps-sim process and an Ecu (one set of E2E counters) talking to it."""

    def __init__(self, *options: str):
        self.proc = subprocess.Popen([str(EPS_SIM), "--can", CHANNEL, *options],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.bus = open_bus("socketcan", CHANNEL)
        self.ecu = Ecu(self.bus)
        # ready when its first SAT_STATUS arrives (sent from start, every 100 ms)
        try:
            self.ecu.wait_for(proto.ID_STATUS, lambda s: True, 5.0, "first SAT_STATUS")
        except Exception:
            self.stop()
            raise

    def status(self, timeout: float = 1.0) -> dict:
        return self.ecu.wait_for(proto.ID_STATUS, lambda s: True, timeout, "SAT_STATUS")

    def stop(self) -> tuple[int, str]:
        self.bus.shutdown()
        if self.proc.poll() is None:
            self.proc.terminate()
        try:
            _, err = self.proc.communicate(timeout=5)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            _, err = self.proc.communicate()
        return self.proc.returncode, err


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
