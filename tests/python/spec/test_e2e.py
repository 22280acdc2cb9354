"""The firmware's AUTOSAR E2E Profile 1 against PyPI autosar-e2e (e2e.p01): protect and check
on random frames, every counter, and every identifier of the protocol; the loop's own frames
pass autosar-e2e's check with the protocol's counter sequence."""
import random

import e2e.p01 as p01
import pytest

from sat_tools.sim.eps_py import EpsLib
from sat_tools.spec import can as proto

IDS = tuple(sorted(proto.ECU_RX_IDS + proto.ECU_TX_IDS))  # the five frames, from the DBC


@pytest.fixture(scope="module")
def eps():
    return EpsLib()


def ref_protect(data: bytes, data_id: int) -> bytes:
    b = bytearray(data)
    p01.e2e_p01_protect(b, data_id, data_id_mode=p01.E2E_P01_DATAID_BOTH, increment_counter=False)
    return bytes(b)


def test_spec_vector(eps):
    assert eps.protect(bytes(8), 0x123)[0] == 0xCC
    assert eps.protect(bytes([0, 1, 0, 0, 0, 0, 0, 0]), 0x123)[0] == 0x91
    assert ref_protect(bytes(8), 0x123)[0] == 0xCC  # the package agrees with the spec vector


@pytest.mark.parametrize("data_id", IDS + (0x000, 0x123, 0x7FF))
def test_protect_agrees_on_random_frames_every_counter(eps, data_id):
    rnd = random.Random(data_id)
    for counter in range(16):
        for _ in range(300):
            data = bytearray(rnd.randbytes(8))
            data[1] = (data[1] & 0xF0) | counter
            ours = eps.protect(bytes(data), data_id)
            theirs = ref_protect(bytes(data), data_id)
            assert ours == theirs, (data.hex(), counter)
            assert eps.crc_ok(ours, data_id)
            # the package's check also refuses counter 15, as the protocol's receiver does
            assert p01.e2e_p01_check(bytearray(ours), data_id,
                                     data_id_mode=p01.E2E_P01_DATAID_BOTH) == (counter != 15)


@pytest.mark.parametrize("data_id", IDS)
def test_check_agrees_on_random_frames(eps, data_id):
    """Random bytes (mostly bad CRCs) and single-bit corruptions: both checks give the same.
    The package's stateless check is CRC and counter != 15; ours is eps_e2e_p01_crc_check plus
    the counter-15 rule of eps_e2e_rx_check."""
    rnd = random.Random(1000 + data_id)
    for _ in range(5000):
        data = rnd.randbytes(8)
        if rnd.random() < 0.5:
            good = bytearray(ref_protect(data, data_id))
            bit = rnd.randrange(64 + 1)
            if bit < 64:
                good[bit // 8] ^= 1 << (bit % 8)
            data = bytes(good)
        theirs = p01.e2e_p01_check(bytearray(data), data_id, data_id_mode=p01.E2E_P01_DATAID_BOTH)
        ours = eps.crc_ok(data, data_id) and (data[1] & 0x0F) != 15
        assert ours == theirs, data.hex()


def test_increment_counter_sequence_matches_package(eps):
    """autosar-e2e's increment_counter wraps 14 -> 0 like the protocol's sender."""
    data = bytearray(8)
    data[1] = 14
    p01.e2e_p01_protect(data, proto.ID_TORQUE, data_id_mode=p01.E2E_P01_DATAID_BOTH, increment_counter=True)
    assert data[1] & 0x0F == 0


def test_loop_frames_pass_package_check(eps):
    """Every frame the loop sends passes autosar-e2e's check, with counters 0, 1, ... 14, 0."""
    sim = eps.sim()
    counters = {i: [] for i in IDS}
    cmd_counter = 0
    for k in range(400):
        data = bytearray(eps.pack(proto.ID_SLIP_CMD, dict(crc=0, counter=cmd_counter, model=0,
                                                          slip_fl=1000 + k, slip_fr=-k,
                                                          param_set=k % 3, seq=k & 0xFF)))
        sim.push(proto.ID_SLIP_CMD, eps.protect(bytes(data), proto.ID_SLIP_CMD))
        cmd_counter = (cmd_counter + 1) % 15
        for fid, d in sim.tick(k * 1000):
            assert p01.e2e_p01_check(bytearray(d), fid, data_id_mode=p01.E2E_P01_DATAID_BOTH)
            counters[fid].append(d[1] & 0x0F)
    assert len(counters[proto.ID_TORQUE]) == 400
    assert len(counters[proto.ID_STATUS]) == 4
    for fid in (proto.ID_TORQUE, proto.ID_STATUS):
        assert counters[fid] == [i % 15 for i in range(len(counters[fid]))]


def test_loop_never_answers_frames_the_package_rejects(eps):
    """Random SAT_SLIP_CMD payloads, half with a good CRC: an answer exactly for those that
    autosar-e2e accepts (and that pass the counter rule: here every good one is delta 1)."""
    rnd = random.Random(7)
    sim = eps.sim()  # one frame per tick
    counter = 0
    seq = 0
    for k in range(2000):
        data = bytearray(rnd.randbytes(8))
        data[1] = (data[1] & 0xF0) | counter
        data[7] = seq
        good = rnd.random() < 0.5
        if good:
            data = bytearray(ref_protect(bytes(data), proto.ID_SLIP_CMD))
        elif p01.e2e_p01_check(bytearray(data), proto.ID_SLIP_CMD, data_id_mode=p01.E2E_P01_DATAID_BOTH):
            good = True  # a random CRC that happens to be right
        sim.push(proto.ID_SLIP_CMD, bytes(data))
        answers = [d for fid, d in sim.tick(k * 1000) if fid == proto.ID_TORQUE]
        if good:
            assert len(answers) == 1 and answers[0][6] == seq
            counter = (counter + 1) % 15
            seq = (seq + 1) & 0xFF
        else:
            assert answers == []
