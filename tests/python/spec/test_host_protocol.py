"""The host side of protocol v1: E2E vector, receiver rules, torque quantisation."""
import pytest

from sat_tools.spec import can as proto


def frame(frame_id, counter, payload=b"\0" * 7):
    return proto.e2e_protect(frame_id, bytearray(b"\0" + payload), counter)


def test_e2e_test_vector_of_the_spec():
    # "eight zero bytes with Data ID 0x123 give CRC 0xCC at counter 0 and 0x91 at counter 1"
    assert frame(0x123, 0)[0] == 0xCC
    assert frame(0x123, 1)[0] == 0x91
    assert proto.e2e_crc_ok(0x123, frame(0x123, 1))
    bad = bytearray(frame(0x123, 1)); bad[5] ^= 1
    assert not proto.e2e_crc_ok(0x123, bytes(bad))


def test_receiver_rules():
    rx = proto.Receiver()
    V = proto.Verdict
    i = proto.ID_TORQUE
    assert rx.check(i, frame(i, 5)) is V.ACCEPTED       # first frame
    assert rx.check(i, frame(i, 5)) is V.REPEAT         # delta 0
    assert rx.check(i, frame(i, 6)) is V.ACCEPTED       # delta 1
    assert rx.check(i, frame(i, 9)) is V.ACCEPTED       # delta 3
    assert rx.lost == 2
    assert rx.check(i, frame(i, 13)) is V.SEQUENCE      # delta 4: dropped, resync on 13
    assert rx.check(i, frame(i, 1)) is V.ACCEPTED       # (1 - 13) mod 15 = 3
    assert rx.check(i, frame(i, 15)) is V.BAD_COUNTER
    bad = bytearray(frame(i, 2)); bad[0] ^= 0xFF
    assert rx.check(i, bytes(bad)) is V.BAD_CRC
    assert rx.check(i, frame(i, 2)[:7]) is V.BAD_FRAME
    assert rx.check(i, frame(i, 2), rtr=True) is V.BAD_FRAME
    assert rx.check(i, frame(i, 2), fd=True) is V.BAD_FRAME
    assert rx.check(i, frame(i, 2), extended=True) is V.IGNORED
    assert rx.check(proto.ID_SLIP_CMD, frame(proto.ID_SLIP_CMD, 0)) is V.IGNORED  # not an ECU frame
    assert rx.check(i, frame(i, 2)) is V.ACCEPTED        # none of the drops moved the counter
    assert rx.dropped_total == 7
    # identifiers have their own counters
    assert rx.check(proto.ID_STATUS, frame(proto.ID_STATUS, 0)) is V.ACCEPTED


@pytest.mark.parametrize("mNm,code", [(0, 0), (49.999, 0), (50, 1), (-50, -1), (-49.9, 0),
                                      (149.99, 1), (150, 2), (489500, 4895), (-250, -3),
                                      (3_276_750, 32767), (1e12, 32767),
                                      # saturated symmetrically: -32768 is never the code
                                      (-3_276_649.9, -32766), (-3_276_650, -32767),
                                      (-3_276_850, -32767), (-1e12, -32767)])
def test_torque_code_half_away_from_zero_saturated(mNm, code):
    assert proto.torque_code(mNm) == code
