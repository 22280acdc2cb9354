"""Hardware-in-the-loop tests: eps-sim on vcan0, exercised end to end over python-can and
can-utils. Expected answers come from the protocol text and the double reference."""
from __future__ import annotations

import subprocess
import time

import can
import numpy as np
import pytest

from sat_tools import protocol as proto
from sat_tools import reference as ref
from sat_tools import sweep as sw
from sat_tools.ecu import Ecu, EcuError
from sat_tools.params import PARAMS, TireParams, builtin_tires

from conftest import CHANNEL

VI3, RHS = (t.params for t in builtin_tires())


def sweep(sim, sets, models, slips_mdeg, measured=None, measured_sets=()):
    """The host tool's sweep, against the reference of each set's read-back parameters."""
    exps, jobs = {}, []
    for st in sets:
        params = sim.ecu.read_set(st)
        for m in models:
            exps[(st, m)] = sw.expectation(params, m, measured if st in measured_sets else None)
            jobs.append(sw.Job(st, m, slips_mdeg))
    return sw.run_sweep(sim.ecu, jobs, exps, progress=False), exps


def test_sweep_every_model_both_builtin_sets(sim):
    slips = list(range(-30000, 30001, 50))  # -30..30 deg: every zone, both ends, beyond
    res, exps = sweep(sim, [0, 1], [0, 1, 2, 3], slips)
    print("\n" + sw.report(res))
    assert res.missing == 0 and res.unexpected_answers == 0
    assert res.mismatches == [], sw.report(res)
    # the protocol's results: model 2 needs a (RHS has none), model 3 has no table attached
    want = {(0, 0): 0, (0, 1): 0, (0, 2): 0, (0, 3): 3, (1, 0): 0, (1, 1): 0, (1, 2): 3, (1, 3): 3}
    got = {(p.param_set, p.model): p.result for p in res.points}
    assert got == want
    # the sweep saw the paper's peak: M_tmax 489.5 N·m at theta_A on VI-3 with model 0
    peak = max(p.torque_code for p in res.points if (p.param_set, p.model) == (0, 0))
    assert peak == proto.torque_code(489500)


def _slip_cmd(sim, **kw) -> dict:
    seq = kw.setdefault("seq", 77)
    kw.setdefault("slip_fl", 1000)
    kw.setdefault("slip_fr", -1000)
    sim.ecu.send("SAT_SLIP_CMD", **kw)
    return sim.ecu.wait_for(proto.ID_TORQUE, lambda s: s["seq"] == seq, 1.0, "SAT_TORQUE")


@pytest.mark.parametrize("model,param_set,result", [
    (0, 0, 0),   # OK
    (5, 0, 1),   # unknown model
    (15, 9, 1),  # unknown model is checked before unknown set
    (0, 9, 2),   # set 9 is empty
    (0, 255, 2), # no such set
    (2, 1, 3),   # Smiley-Horne needs a: RHS has none
    (3, 0, 3),   # no measured table attached
])
def test_every_torque_result_code(sim, model, param_set, result):
    s = _slip_cmd(sim, model=model, param_set=param_set, slip_fl=2500, slip_fr=-14000, seq=40 + model)
    assert s["result"] == result
    if result == 0:
        assert s["degraded"] == 0
        assert s["torque_fl"] == proto.torque_code(ref.model0_analytic(VI3, 2.5)[0] * 1000)
        assert (s["torque_fr"], s["range_fr"], s["range_fl"]) == (0, 1, 0)
    else:
        assert (s["torque_fl"], s["torque_fr"], s["range_fl"], s["range_fr"], s["degraded"]) == (0, 0, 0, 0, 1)


def test_every_ack_result_code(sim):
    e = sim.ecu
    assert e.param(4, 7)["result"] == proto.AckResult.UNKNOWN_OP
    assert e.param(4, proto.Op.STAGE, 9, 1)["result"] == proto.AckResult.UNKNOWN_PARAM
    assert e.param(4, proto.Op.READ, 0)["result"] == proto.AckResult.UNKNOWN_PARAM
    ack = e.param(4, proto.Op.STAGE, 4, 4999)  # K_t below 0.5
    assert (ack["result"], ack["value"]) == (proto.AckResult.OUT_OF_RANGE, 4999)
    ack = e.param(4, proto.Op.READ, 1)
    assert (ack["result"], ack["value"]) == (proto.AckResult.EMPTY_SET, 0)
    # a set with theta_A >= theta_B is refused at commit and stays empty
    bad = dict(zip((s.param_id for s in PARAMS), VI3.values()))
    bad[2], bad[3] = 13000, 5000
    for pid, v in bad.items():
        assert e.param(4, proto.Op.STAGE, pid, v)["result"] == proto.AckResult.OK
    assert e.param(4, proto.Op.COMMIT)["result"] == proto.AckResult.INCONSISTENT
    assert e.param(4, proto.Op.READ, 1)["result"] == proto.AckResult.EMPTY_SET
    # discard: staged values are dropped, so a commit of the (empty) staging copy fails
    assert e.param(4, proto.Op.STAGE, 1, 267000)["result"] == proto.AckResult.OK
    assert e.param(4, proto.Op.DISCARD)["result"] == proto.AckResult.OK
    assert e.param(4, proto.Op.COMMIT)["result"] == proto.AckResult.INCONSISTENT
    assert _slip_cmd(sim, model=0, param_set=4, seq=90)["result"] == 2


def test_parameter_configuration_and_sweep_of_the_new_set(sim):
    new = TireParams(**{**VI3.__dict__, "k_t_e4": 13600, "theta_b_mdeg": 15000})
    sim.ecu.write_set(5, new)
    assert sim.ecu.read_set(5) == new
    res, _ = sweep(sim, [5], [0, 1, 2], list(range(-20000, 20001, 100)))
    assert res.missing == 0 and res.mismatches == [], sw.report(res)
    # built-in sets may be overwritten in RAM
    sim.ecu.write_set(1, new)
    assert sim.ecu.read_set(1) == new
    sim.ecu.write_set(1, RHS)
    assert sim.ecu.read_set(1) == RHS


def _raw(sim, frame_id, data, dlc=None, **kw):
    sim.ecu.send_raw(can.Message(arbitration_id=frame_id, data=data[:dlc] if dlc else data,
                                 is_extended_id=False, **kw))


def _e2e_errors(sim) -> int:
    return sim.status()["e2e_errors"]


def _answered(sim, seq, timeout=0.3) -> bool:
    try:
        sim.ecu.wait_for(proto.ID_TORQUE, lambda s: s["seq"] == seq, timeout, "answer")
        return True
    except EcuError:
        return False


def test_e2e_drops(start_sim):
    sim = start_sim()
    db = proto.database().get_message_by_name("SAT_SLIP_CMD")

    def frame(counter, seq, crc_ok=True):
        data = bytearray(db.encode({"crc": 0, "counter": 0, "model": 0, "slip_fl": 1000,
                                    "slip_fr": 0, "param_set": 0, "seq": seq}, scaling=False))
        out = bytearray(proto.e2e_protect(proto.ID_SLIP_CMD, data, counter))
        if not crc_ok:
            out[0] ^= 0x5A
        return bytes(out)

    base = _e2e_errors(sim)
    _raw(sim, 0x110, frame(3, 1)); assert _answered(sim, 1)            # first frame: accepted
    _raw(sim, 0x110, frame(3, 2)); assert not _answered(sim, 2)        # repeat
    _raw(sim, 0x110, frame(6, 3)); assert _answered(sim, 3)            # delta 3: accepted
    _raw(sim, 0x110, frame(7, 4, crc_ok=False)); assert not _answered(sim, 4)  # bad CRC
    _raw(sim, 0x110, frame(12, 5)); assert not _answered(sim, 5)       # delta 6 (>3): dropped, resync
    _raw(sim, 0x110, frame(13, 6)); assert _answered(sim, 6)           # delta 1 from the resync
    _raw(sim, 0x110, bytes(frame(15, 7)))                              # counter 15: dropped
    assert not _answered(sim, 7)
    _raw(sim, 0x110, frame(14, 8), dlc=7); assert not _answered(sim, 8)  # DLC 7
    _raw(sim, 0x110, frame(14, 9), is_remote_frame=True)               # RTR
    sim.ecu.send_raw(can.Message(arbitration_id=0x110, data=frame(14, 10), is_extended_id=True))  # 29-bit: ignored, not counted
    _raw(sim, 0x111, frame(14, 11))                                    # its own tx id: ignored
    assert not _answered(sim, 9) and not _answered(sim, 10)
    _raw(sim, 0x110, frame(14, 12)); assert _answered(sim, 12)         # delta 1 from 13
    time.sleep(0.25)
    # repeat, bad CRC, sequence, counter 15, DLC 7, RTR: 6 E2E errors
    assert _e2e_errors(sim) - base == 6
    # the host side checks the ECU's frames by the same rules: nothing dropped
    assert sim.ecu.rx.dropped_total == 0


def test_timeout_and_recovery(start_sim):
    sim = start_sim("--timeout-ms", "100")
    assert sim.status()["state"] == proto.State.INIT
    assert _slip_cmd(sim, model=0, param_set=0, seq=1)["result"] == 0
    time.sleep(0.5)  # > 100 ms without an accepted command
    assert sim.status()["state"] == proto.State.TIMEOUT
    # the next command is answered as usual, and a stream of them (every 10 ms) is NORMAL
    assert _slip_cmd(sim, model=0, param_set=0, seq=2)["result"] == 0
    states = []
    end = time.monotonic() + 0.5
    while time.monotonic() < end:
        sim.ecu.send("SAT_SLIP_CMD", model=0, slip_fl=1000, slip_fr=0, param_set=0, seq=3)
        got = sim.ecu.receive(timeout=0.01)
        while got is not None:
            if got[0] == proto.ID_STATUS:
                states.append(got[1]["state"])
            got = sim.ecu.receive(timeout=0.0)
    assert states and states[-1] == proto.State.NORMAL, states


def test_burst_beyond_the_per_tick_limit(start_sim):
    sim = start_sim("--max-per-tick", "4", "--period-us", "50000")
    n = 24
    for i in range(n):
        sim.ecu.send("SAT_SLIP_CMD", model=0, slip_fl=i * 100, slip_fr=0, param_set=0, seq=i)
    answered = []
    while True:
        got = sim.ecu.receive(timeout=0.4)
        if got is None:
            break
        if got[0] == proto.ID_TORQUE:
            answered.append(got[1]["seq"])
    assert answered == sorted(answered)          # arrival order
    assert 4 <= len(answered) < n                 # the limit bites
    st = sim.status()
    assert st["overload_drops"] == n - len(answered)


def test_can_utils_interop(start_sim, tmp_path):
    sim = start_sim()
    db = proto.database().get_message_by_name("SAT_SLIP_CMD")
    data = bytearray(db.encode({"crc": 0, "counter": 0, "model": 0, "slip_fl": 2500,
                                "slip_fr": -6000, "param_set": 0, "seq": 200}, scaling=False))
    frame = proto.e2e_protect(proto.ID_SLIP_CMD, data, 0)
    dump = subprocess.Popen(["candump", "-L", "-n", "1", f"{CHANNEL},111:7FF"],
                            stdout=subprocess.PIPE, text=True)
    time.sleep(0.3)
    subprocess.run(["cansend", CHANNEL, f"110#{frame.hex().upper()}"], check=True)
    out, _ = dump.communicate(timeout=5)
    # candump -L: "(timestamp) vcan0 111#HEX"
    frame_id, _, hexdata = out.split()[2].partition("#")
    answer = bytes.fromhex(hexdata)
    assert int(frame_id, 16) == proto.ID_TORQUE and len(answer) == 8
    assert proto.e2e_crc_ok(proto.ID_TORQUE, answer)
    s = proto.decode(proto.ID_TORQUE, answer)
    assert (s["seq"], s["result"]) == (200, 0)
    assert s["torque_fl"] == proto.torque_code(float(ref.model0_analytic(VI3, 2.5)[0]) * 1000)
    assert s["torque_fr"] == proto.torque_code(float(ref.model0_analytic(VI3, -6.0)[0]) * 1000)
    phys = proto.database().decode_message(proto.ID_TORQUE, answer)
    assert phys["torque_fl"] == pytest.approx(float(ref.model0_analytic(VI3, 2.5)[0]), abs=0.05 + 1e-9)


def test_eps_sim_missing_interface_is_a_clean_error():
    from conftest import EPS_SIM
    r = subprocess.run([str(EPS_SIM), "--can", "nosuchcan0"], capture_output=True, text=True, timeout=10)
    assert r.returncode == 2
    assert "nosuchcan0" in r.stderr and len(r.stderr.strip().splitlines()) == 1
