"""firmware/can/sat_ecu.dbc against the spec (docs/protocol.md) and against the C codec:
cantools and the firmware encode and decode the five frames byte-equal."""
import pathlib
import random

import cantools
import pytest

from eps_ctypes import SIGNALS, EpsLib

DBC = pathlib.Path(__file__).resolve().parents[2] / "firmware" / "can" / "sat_ecu.dbc"

# name, id, sender, receiver, {signal: (start bit, length, signed, scale, unit)} - the spec
SPEC = {
    "SAT_SLIP_CMD": (0x110, "HOST", "SAT_ECU", {
        "crc": (0, 8, False, 1, None), "counter": (8, 4, False, 1, None),
        "model": (12, 4, False, 1, None), "slip_fl": (16, 16, True, 0.001, "deg"),
        "slip_fr": (32, 16, True, 0.001, "deg"), "param_set": (48, 8, False, 1, None),
        "seq": (56, 8, False, 1, None)}),
    "SAT_TORQUE": (0x111, "SAT_ECU", "HOST", {
        "crc": (0, 8, False, 1, None), "counter": (8, 4, False, 1, None),
        "range_fl": (12, 1, False, 1, None), "range_fr": (13, 1, False, 1, None),
        "degraded": (14, 1, False, 1, None), "reserved": (15, 1, False, 1, None),
        "torque_fl": (16, 16, True, 0.1, "Nm"), "torque_fr": (32, 16, True, 0.1, "Nm"),
        "seq": (48, 8, False, 1, None), "result": (56, 8, False, 1, None)}),
    "SAT_STATUS": (0x112, "SAT_ECU", "HOST", {
        "crc": (0, 8, False, 1, None), "counter": (8, 4, False, 1, None),
        "state": (12, 4, False, 1, None), "max_exec_us": (16, 16, False, 1, "us"),
        "overruns": (32, 8, False, 1, None), "e2e_errors": (40, 8, False, 1, None),
        "overload_drops": (48, 8, False, 1, None), "protocol_version": (56, 8, False, 1, None)}),
    "SAT_PARAM_WRITE": (0x120, "HOST", "SAT_ECU", {
        "crc": (0, 8, False, 1, None), "counter": (8, 4, False, 1, None),
        "param_set": (12, 4, False, 1, None), "param_id": (16, 8, False, 1, None),
        "op": (24, 8, False, 1, None), "value": (32, 32, True, 1, None)}),
    "SAT_PARAM_ACK": (0x121, "SAT_ECU", "HOST", {
        "crc": (0, 8, False, 1, None), "counter": (8, 4, False, 1, None),
        "param_set": (12, 4, False, 1, None), "param_id": (16, 8, False, 1, None),
        "result": (24, 8, False, 1, None), "value": (32, 32, True, 1, None)}),
}

CHOICES = {
    ("SAT_SLIP_CMD", "model"): {0: "ANALYTICAL", 1: "EMPIRICAL", 2: "SMILEY_HORNE", 3: "MEASURED"},
    ("SAT_TORQUE", "result"): {0: "OK", 1: "UNKNOWN_MODEL", 2: "UNKNOWN_PARAM_SET",
                               3: "MODEL_NOT_AVAILABLE"},
    ("SAT_STATUS", "state"): {0: "INIT", 1: "NORMAL", 2: "TIMEOUT"},
    ("SAT_PARAM_WRITE", "op"): {0: "STAGE", 1: "READ", 2: "COMMIT", 3: "DISCARD"},
    ("SAT_PARAM_ACK", "result"): {0: "OK", 1: "UNKNOWN_PARAM_ID", 2: "OUT_OF_RANGE",
                                  3: "SET_INCONSISTENT", 4: "SET_EMPTY", 5: "UNKNOWN_OP"},
}
PARAM_IDS = {1: "C_THETA", 2: "THETA_A", 3: "THETA_B", 4: "K_T", 5: "CONTACT_LEN", 6: "PHI",
             7: "R_N"}


@pytest.fixture(scope="module")
def db():
    return cantools.database.load_file(str(DBC), strict=True)


@pytest.fixture(scope="module")
def eps():
    return EpsLib()


def test_nodes_and_messages(db):
    assert sorted(n.name for n in db.nodes) == ["HOST", "SAT_ECU"]
    assert sorted(m.name for m in db.messages) == sorted(SPEC)
    for name, (fid, sender, receiver, sigs) in SPEC.items():
        m = db.get_message_by_name(name)
        assert m.frame_id == fid and not m.is_extended_frame and m.length == 8
        assert m.senders == [sender]
        assert [s.name for s in m.signals] == list(sigs)
        assert SIGNALS[fid] == list(sigs)  # the C binding's order is the DBC's
        assert m.comment
        for s in m.signals:
            start, length, signed, scale, unit = sigs[s.name]
            assert (s.start, s.length, s.is_signed, s.byte_order) == \
                (start, length, signed, "little_endian"), s.name
            assert s.scale == scale and s.offset == 0, s.name
            assert (s.unit or None) == unit, s.name
            assert s.receivers == [receiver], s.name
            assert s.comment, s.name
    assert db.get_message_by_name("SAT_STATUS").cycle_time == 100


def test_value_tables(db):
    for (msg, sig), table in CHOICES.items():
        s = db.get_message_by_name(msg).get_signal_by_name(sig)
        assert {int(k): str(v) for k, v in s.choices.items()} == table
    for msg in ("SAT_PARAM_WRITE", "SAT_PARAM_ACK"):
        s = db.get_message_by_name(msg).get_signal_by_name("param_id")
        assert {int(k): str(v) for k, v in s.choices.items()} == PARAM_IDS


def random_raw(rnd, msg):
    out = {}
    for s in msg.signals:
        if s.is_signed:
            out[s.name] = rnd.randrange(-(1 << (s.length - 1)), 1 << (s.length - 1))
        else:
            out[s.name] = rnd.randrange(0, 1 << s.length)
    return out


@pytest.mark.parametrize("name", list(SPEC))
def test_codec_byte_equal_with_cantools(db, eps, name):
    msg = db.get_message_by_name(name)
    rnd = random.Random(name)
    edge = [{s.name: v for s in msg.signals} for v in (0,)]
    for _ in range(3000):
        raw = random_raw(rnd, msg)
        edge.append(raw)
    for raw in edge:
        ours = eps.pack(msg.frame_id, raw)
        theirs = msg.encode(raw, scaling=False, strict=False)
        assert ours == theirs, raw
        assert eps.unpack(msg.frame_id, ours) == raw
        assert msg.decode(theirs, scaling=False, decode_choices=False) == raw


@pytest.mark.parametrize("name", list(SPEC))
def test_decode_random_bytes_equal(db, eps, name):
    msg = db.get_message_by_name(name)
    rnd = random.Random("bytes" + name)
    for _ in range(3000):
        data = rnd.randbytes(8)
        assert eps.unpack(msg.frame_id, data) == msg.decode(data, scaling=False,
                                                            decode_choices=False)


def test_physical_values(db, eps):
    """cantools' scaled values are the spec's units: a SAT_TORQUE built by the loop decodes
    to N·m, a command encoded in degrees is the C codec's mdeg."""
    cmd = db.get_message_by_name("SAT_SLIP_CMD")
    data = cmd.encode(dict(crc=0, counter=0, model=0, slip_fl=5.0, slip_fr=-2.5, param_set=0,
                           seq=9))
    assert eps.unpack(0x110, data)["slip_fl"] == 5000
    assert eps.unpack(0x110, data)["slip_fr"] == -2500
    sim = eps.sim()
    sim.push(0x110, eps.protect(data, 0x110))
    (answer,) = [d for fid, d in sim.tick(0) if fid == 0x111]
    dec = db.decode_message(0x111, answer)
    assert dec["torque_fl"] == pytest.approx(489.5)   # M_tmax of set 0, (12)
    assert dec["torque_fr"] == pytest.approx(-367.1)  # (13) at theta_A / 2, rounded to 0.1
    assert str(dec["result"]) == "OK" and dec["seq"] == 9


def test_torque_rounding_matches_spec(eps):
    """The code of a torque truncated toward zero to whole mN·m: the exact torque's nearest
    0.1 N·m code, half away from zero, saturated symmetrically to ±32767 (a truncated value
    v >= 0 stands for any torque in [v, v + 1) mN·m, v <= 0 for (v - 1, v], and every
    torque there has the nearest code of v)."""
    import math

    def spec(mNm):
        q = min(32767, math.floor(abs(mNm) / 100 + 0.5))
        return q if mNm >= 0 else -q

    rnd = random.Random(3)
    vals = [0, 49, 50, 51, -49, -50, -51, 149, 150, -150, 3276749, 3276750, -3276849,
            -3276850, 2**31 - 1, -2**31]
    vals += [rnd.randrange(-2**31, 2**31) for _ in range(20000)]
    vals += [rnd.randrange(-5000, 5000) for _ in range(5000)]
    for v in vals:
        assert eps.trunc_mNm_to_dNm(v) == spec(v), v
        assert eps.trunc_mNm_to_dNm(v) == spec(v + math.copysign(0.999, v)), v
