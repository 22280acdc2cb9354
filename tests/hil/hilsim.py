"""HIL support: eps-sim started on vcan0 and the host end of the protocol on it (imported by
conftest.py and the tests; its own module name so it does not clash with tests/python)."""
from __future__ import annotations

import os
import pathlib
import subprocess
import time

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

    def drain(self) -> None:
        """Discards what the socket has queued (old status frames, stray answers)."""
        while self.ecu.receive(timeout=0.0) is not None:
            pass

    def status(self, timeout: float = 1.0) -> dict:
        """The next SAT_STATUS sent from now on (not an old one from the socket's queue)."""
        self.drain()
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
