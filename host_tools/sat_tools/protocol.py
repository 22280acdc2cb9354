"""CAN protocol v1 of the SAT ECU, host side: the DBC (firmware/can/sat_ecu.dbc, the one
source of truth for frames and signals), AUTOSAR E2E Profile 1 (PyPI autosar-e2e) with the
protocol's sender and receiver rules, and the torque quantisation of SAT_TORQUE.
"""
from __future__ import annotations

import dataclasses
import enum
import math
import pathlib

import cantools
import e2e.p01

REPO_ROOT = pathlib.Path(__file__).resolve().parents[2]
DBC_PATH = REPO_ROOT / "firmware" / "can" / "sat_ecu.dbc"

ID_SLIP_CMD, ID_TORQUE, ID_STATUS = 0x110, 0x111, 0x112
ID_PARAM_WRITE, ID_PARAM_ACK = 0x120, 0x121
ECU_TX_IDS = (ID_TORQUE, ID_STATUS, ID_PARAM_ACK)
COUNTER_MODULO = 15  # counters 0..14; 15 is never sent


class TorqueResult(enum.IntEnum):
    OK = 0
    UNKNOWN_MODEL = 1
    UNKNOWN_SET = 2
    NOT_AVAILABLE = 3


class AckResult(enum.IntEnum):
    OK = 0
    UNKNOWN_PARAM = 1
    OUT_OF_RANGE = 2
    INCONSISTENT = 3
    EMPTY_SET = 4
    UNKNOWN_OP = 5


class Op(enum.IntEnum):
    STAGE = 0
    READ = 1
    COMMIT = 2
    DISCARD = 3


class State(enum.IntEnum):
    INIT = 0
    NORMAL = 1
    TIMEOUT = 2


_db = None


def database():
    """The protocol's DBC, loaded once."""
    global _db
    if _db is None:
        _db = cantools.database.load_file(str(DBC_PATH))
    return _db


def e2e_protect(frame_id: int, data: bytearray, counter: int) -> bytes:
    """Writes counter into the low nibble of byte 1 and the Profile 1 CRC into byte 0."""
    data[1] = (data[1] & 0xF0) | (counter & 0x0F)
    e2e.p01.e2e_p01_protect(data, frame_id, data_id_mode=e2e.p01.E2E_P01_DATAID_BOTH,
                            increment_counter=False)
    return bytes(data)


def e2e_crc_ok(frame_id: int, data: bytes) -> bool:
    """Byte 0 is the Profile 1 CRC of the frame (the CRC alone: autosar-e2e's own
    e2e_p01_check also refuses counter 15, which the receiver rule checks separately)."""
    expected = bytearray(data)
    e2e.p01.e2e_p01_protect(expected, frame_id, data_id_mode=e2e.p01.E2E_P01_DATAID_BOTH,
                            increment_counter=False)
    return expected[0] == data[0]


class Sender:
    """Per-identifier alive counters of a sender (0..14, +1 per frame, wrapping)."""

    def __init__(self):
        self._next: dict[int, int] = {}

    def frame(self, name: str, **signals) -> tuple[int, bytes]:
        """Encodes message `name` from raw signal values (crc/counter filled in) -> (id, data)."""
        msg = database().get_message_by_name(name)
        values = {s.name: 0 for s in msg.signals}
        values.update(signals)
        data = bytearray(msg.encode(values, scaling=False, strict=True))
        counter = self._next.get(msg.frame_id, 0)
        self._next[msg.frame_id] = (counter + 1) % COUNTER_MODULO
        return msg.frame_id, e2e_protect(msg.frame_id, data, counter)


class Verdict(enum.Enum):
    ACCEPTED = "accepted"
    REPEAT = "repeat"
    SEQUENCE = "sequence error"
    BAD_CRC = "bad CRC"
    BAD_COUNTER = "counter 15"
    BAD_FRAME = "DLC != 8 / RTR / FD"
    IGNORED = "not a frame of the protocol"


class Receiver:
    """The protocol's receiver rule per identifier, for frames from the ECU."""

    def __init__(self, ids=ECU_TX_IDS):
        self.ids = set(ids)
        self._last: dict[int, int] = {}
        self.dropped: dict[Verdict, int] = {}
        self.lost = 0  # frames missed (delta > 1 among accepted frames)

    def check(self, frame_id: int, data: bytes, *, extended=False, rtr=False, fd=False) -> Verdict:
        if extended or frame_id not in self.ids:
            return Verdict.IGNORED
        verdict = self._verdict(frame_id, data, rtr, fd)
        if verdict is not Verdict.ACCEPTED:
            self.dropped[verdict] = self.dropped.get(verdict, 0) + 1
        return verdict

    def _verdict(self, frame_id, data, rtr, fd) -> Verdict:
        if len(data) != 8 or rtr or fd:
            return Verdict.BAD_FRAME
        if not e2e_crc_ok(frame_id, data):  # the firmware's order: CRC, then counter 15
            return Verdict.BAD_CRC
        counter = data[1] & 0x0F
        if counter == 15:
            return Verdict.BAD_COUNTER
        last = self._last.get(frame_id)
        self._last[frame_id] = counter  # accepted, or resynchronise on a sequence error
        if last is None:
            return Verdict.ACCEPTED
        delta = (counter - last) % COUNTER_MODULO
        if delta == 0:
            return Verdict.REPEAT
        if delta > 3:
            return Verdict.SEQUENCE
        self.lost += delta - 1
        return Verdict.ACCEPTED

    @property
    def dropped_total(self) -> int:
        return sum(self.dropped.values())


def decode(frame_id: int, data: bytes) -> dict:
    """Raw signal values of a protocol frame (no scaling: codes as on the bus)."""
    return database().decode_message(frame_id, data, scaling=False, decode_choices=False)


# SAT_TORQUE: torque in 0.1 N·m/bit, the exact torque rounded once to the nearest code, half
# away from zero, saturated symmetrically to ±32767 (-32768 is never sent)
TORQUE_LSB_MNM = 100
TORQUE_CODE_MAX = 32767


def torque_code(torque_mNm: float) -> int:
    """The code the protocol puts on the bus for an exact torque (mN·m)."""
    q = min(TORQUE_CODE_MAX, math.floor(abs(torque_mNm) / TORQUE_LSB_MNM + 0.5))
    return q if torque_mNm >= 0 else -q


@dataclasses.dataclass(frozen=True)
class SlipCmd:
    model: int
    slip_fl_mdeg: int
    slip_fr_mdeg: int
    param_set: int
    seq: int
