"""HIL tests that each need an eps-sim of their own (fresh E2E counters, own options). They
live in their own module so that no other eps-sim is on vcan0 while they run: two ECUs on
one bus would interleave their counters."""
from __future__ import annotations

import subprocess
import time

import can
import pytest

from hilsim import CHANNEL, sat_host
from sat_tools.host.ecu import Ecu, EcuError
from sat_tools.model import reference as ref
from sat_tools.model.params import TireParams
from sat_tools.spec import can as proto
from test_hil import VI3, _slip_cmd, sweep


def _raw(sim, frame_id, data, dlc=None, **kw):
    sim.ecu.send_raw(can.Message(arbitration_id=frame_id, data=data[:dlc] if dlc else data,
                                 is_extended_id=False, **kw))


def _e2e_errors(sim) -> int:
    return sim.status()["e2e_errors"]


def _answered(sim, seq, timeout=0.3) -> bool:
    """Whether the answer to seq comes within timeout. A dropped frame is given 0.3 s (a
    tick is 1 ms); where an answer is expected, use a long timeout: under emulation on a
    loaded host an answer can take a while, and waiting ends as soon as it comes."""
    try:
        sim.ecu.wait_for(proto.ID_TORQUE, lambda s: s["seq"] == seq, timeout, "answer")
        return True
    except EcuError:
        return False


def _accepted(sim, seq) -> bool:
    return _answered(sim, seq, timeout=3.0)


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
    _raw(sim, proto.ID_SLIP_CMD, frame(3, 1)); assert _accepted(sim, 1)            # first frame: accepted
    _raw(sim, proto.ID_SLIP_CMD, frame(3, 2)); assert not _answered(sim, 2)        # repeat
    _raw(sim, proto.ID_SLIP_CMD, frame(6, 3)); assert _accepted(sim, 3)            # delta 3: accepted
    _raw(sim, proto.ID_SLIP_CMD, frame(7, 4, crc_ok=False)); assert not _answered(sim, 4)  # bad CRC
    _raw(sim, proto.ID_SLIP_CMD, frame(12, 5)); assert not _answered(sim, 5)       # delta 6: dropped, resync
    _raw(sim, proto.ID_SLIP_CMD, frame(13, 6)); assert _accepted(sim, 6)           # delta 1 from the resync
    _raw(sim, proto.ID_SLIP_CMD, bytes(frame(15, 7)))                              # counter 15: dropped
    assert not _answered(sim, 7)
    _raw(sim, proto.ID_SLIP_CMD, frame(14, 8), dlc=7); assert not _answered(sim, 8)  # DLC 7
    _raw(sim, proto.ID_SLIP_CMD, frame(14, 9), is_remote_frame=True)               # RTR
    sim.ecu.send_raw(can.Message(arbitration_id=proto.ID_SLIP_CMD, data=frame(14, 10),
                                 is_extended_id=True))                          # 29-bit: ignored, not counted
    _raw(sim, proto.ID_TORQUE, frame(14, 11))                                    # its own tx id: ignored
    assert not _answered(sim, 9) and not _answered(sim, 10)
    _raw(sim, proto.ID_SLIP_CMD, frame(14, 12)); assert _accepted(sim, 12)         # delta 1 from 13
    time.sleep(0.25)
    # repeat, bad CRC, sequence, counter 15, DLC 7, RTR: 6 E2E errors
    assert _e2e_errors(sim) - base == 6
    # the host side checks the ECU's frames by the same rules: nothing dropped
    assert sim.ecu.rx.dropped_total == 0


def test_timeout_and_recovery(start_sim):
    # 300 ms: long enough that a host stall under emulation does not look like a timeout
    # while the stream below runs, short enough to wait out
    sim = start_sim("--timeout-ms", "300")
    assert sim.status()["state"] == proto.State.INIT
    assert _slip_cmd(sim, model=0, param_set=0, seq=1)["result"] == 0
    time.sleep(1.0)  # > 300 ms without an accepted command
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
    limit, period_s = 4, 0.1
    sim = start_sim("--max-per-tick", str(limit), "--period-us", str(int(period_s * 1e6)))
    n = 24
    for i in range(n):
        sim.ecu.send("SAT_SLIP_CMD", model=0, slip_fl=i * 100, slip_fr=0, param_set=0, seq=i)
    answered = []  # (kernel timestamp = when eps-sim sent it, seq)
    end = time.monotonic() + 1.0  # 10 ticks: every answer there is has come
    while (left := end - time.monotonic()) > 0:
        got = sim.ecu.receive(timeout=left)
        # (a late answer to the host's synchronising frame is not part of the burst)
        if got is not None and got[0] == proto.ID_TORQUE and got[1]["seq"] != Ecu.SYNC_SEQ:
            answered.append((sim.ecu.last_bus_timestamp, got[1]["seq"]))
    seqs = [q for _, q in answered]
    assert seqs == sorted(seqs) and seqs[0] == 0, seqs   # arrival order, the first one answered
    # The burst may fall into one tick or straddle several (where the tick boundary falls is
    # not ours to choose). Each tick's answers leave eps-sim within microseconds, ticks are
    # 100 ms apart: split the answers into ticks at gaps > period/2.
    ticks, last = [], None
    for stamp, q in answered:
        if last is None or stamp - last > period_s / 2:
            ticks.append([])
        ticks[-1].append(q)
        last = stamp
    for t in ticks:
        assert len(t) <= limit, ticks                     # never more than the limit per tick
        assert t == list(range(t[0], t[0] + len(t))), ticks  # a tick answers the first it holds
    # 24 frames in at most 5 ticks: some tick held more than the limit and dropped the rest
    assert len(seqs) < n, ticks
    assert sim.status()["overload_drops"] == n - len(seqs)


def test_can_utils_interop(start_sim, tmp_path):
    start_sim()
    db = proto.database().get_message_by_name("SAT_SLIP_CMD")
    data = bytearray(db.encode({"crc": 0, "counter": 0, "model": 0, "slip_fl": 2500,
                                "slip_fr": -6000, "param_set": 0, "seq": 200}, scaling=False))
    dump = subprocess.Popen(["candump", "-L", "-n", "1", f"{CHANNEL},111:7FF"],
                            stdout=subprocess.PIPE, text=True)
    # candump gives no sign that it is listening: send (E2E counter 0, 1, 2, ...: each one
    # accepted) until it has caught an answer
    out = None
    for counter in range(14):
        frame = proto.e2e_protect(proto.ID_SLIP_CMD, data, counter)
        subprocess.run(["cansend", CHANNEL, f"110#{frame.hex().upper()}"], check=True)
        try:
            out, _ = dump.communicate(timeout=0.5)
            break
        except subprocess.TimeoutExpired:
            continue
    if out is None:
        dump.kill()
        pytest.fail("candump caught no SAT_TORQUE answer to 14 cansend commands")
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




def test_measured_table_attached_by_option(start_sim):
    """eps-sim --attach-measured 0: model 3 on set 0 answers from the example table, which
    must match the bench points it was made from (linear between them)."""
    from hilsim import ROOT
    from sat_tools.host.sweep import engine as sweep_engine
    from sat_tools.host.sweep import plan as sweep_plan
    from sat_tools.host.sweep import report as sweep_report
    from sat_tools.host.sweep import rule as sweep_rule
    from sat_tools.model.bench_csv import read_measured_csv
    sim = start_sim("--attach-measured", "0")
    m = read_measured_csv(ROOT / "host_tools" / "sat_tools" / "data" / "measured_example.csv",
                          zero_tol_Nm=float("inf"))
    measured = sweep_rule.measured_reference(m)  # E3: the generator's default target
    params = {0: VI3, 1: VI3}
    plan = (sweep_plan.plan_sweep([0], [3], sweep_plan.slip_range_mdeg(-16, 16, 0.025), params,
                                  measured, measured_sets=[0])
            + sweep_plan.plan_sweep([1], [3], [1000, 2000], params))  # set 1: no table attached
    res = sweep_engine.run_sweep(sim.ecu, plan.jobs, plan.expectations, progress=False)
    assert res.missing == 0 and res.mismatches == [], sweep_report.report(res)
    assert {p.result for p in res.points if p.param_set == 0} == {0}
    assert {p.result for p in res.points if p.param_set == 1} == {3}  # set 1 has none attached
    assert any(p.range_flag for p in res.points if p.param_set == 0)  # beyond the data: flagged


# three sat-host processes: each start costs ~12 s of imports in the TCG VM, and under a
# loaded host up to ~50 s (measured): more than the suite's 120 s per test
@pytest.mark.timeout(600)
def test_sat_host_command_line_runs_back_to_back(start_sim, tmp_path):
    """Separate sat-host runs against one ECU (each starts its E2E counters at 0): config
    write, sweep with an .asc log, monitor; none loses a frame. (Plots: tests/python.)"""
    from hilsim import ROOT
    sim = start_sim()
    tire = ROOT / "host_tools" / "sat_tools" / "catalogue" / "vi3.toml"
    r = sat_host("config", "write", "--set", "6", "--tire", str(tire), "--param", "k_t=1.36")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "commit: OK" in r.stdout
    from sat_tools.model.params import load_tire
    want = load_tire(tire).params
    assert sim.ecu.read_set(6) == TireParams(**{**want.__dict__, "k_t_e4": 13600})
    log = tmp_path / "sweep.asc"
    r = sat_host("--log", str(log), "sweep", "--set", "6", "0", "--model", "0", "1", "2",
                  "--range", "-25", "25", "0.5", "--out", str(tmp_path), "--no-plot")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "mismatches: 0" in r.stdout and "missing 0" in r.stdout
    assert (tmp_path / "sweep.csv").exists()
    frames = list(can.LogReader(str(log)))
    assert sum(f.arbitration_id == proto.ID_TORQUE for f in frames) >= 3 * 2 * 51 // 2
    r = sat_host("monitor", "--duration", "0.6")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "STATUS  state=" in r.stdout and "dropped by the E2E rules" in r.stdout
    # each later run's synchronising frames may cost the ECU an E2E error; never an answer
    st = sim.status()
    assert st["overload_drops"] == 0


def test_background_activation_over_the_bus(start_sim):
    """eps-sim --background-activation (eps_loop_background in its main loop, between two
    ticks): a committed set reads back at once and every answer of a sweep of it is the
    reference's, as without the option."""
    from sat_tools.host.sweep import plan as sweep_plan
    from sat_tools.host.sweep import report as sweep_report

    s = start_sim("--background-activation")
    new = TireParams(**{**VI3.__dict__, "k_t_e4": 12500, "theta_a_mdeg": 4500})
    s.ecu.write_set(6, new)
    assert s.ecu.read_set(6) == new
    res, _ = sweep(s, [6], [0, 2], sweep_plan.slip_range_mdeg(-16, 16, 1))
    assert res.missing == 0 and res.mismatches == [], sweep_report.report(res)
    s.ecu.write_set(6, VI3)  # committed again: the new set replaces it just as well
    assert s.ecu.read_set(6) == VI3
