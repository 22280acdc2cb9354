"""A calibration engineer's workflow over XCP on CAN against eps-sim on vcan0, with pyxcp and
the A2L the build writes beside eps-sim: load the A2L, connect, read every parameter of set 0
(against the catalogue), change theta_A of a free set and commit it (a sweep of that set over
the protocol then matches the reference of the new value), load a table from a bench CSV
through the generator as a set's model 3 (a sweep then matches the CSV within the generator's
bound), measure by DAQ every 10 ms, and every refused request with the error code docs/xcp.md
gives it. eps-sim runs with --xcp-secret: the session unlocks CAL/PAG and DAQ by seed & key
(HMAC-SHA-256 of the secret, docs/xcp.md "Protection"); without the secret, or with another,
everything but the identification stays locked."""
from __future__ import annotations

import statistics
import time

import can
import pytest

from hilsim import CHANNEL, EPS_SIM, Sim, sat_host
from sat_tools.host import xcp_master
from sat_tools.host.ecu import open_bus
from sat_tools.host.sweep import plan as sweep_plan
from sat_tools.host.sweep import report as sweep_report
from sat_tools.lut import build as lut_build
from sat_tools.model.params import PARAMS, TireParams, builtin_tires
from test_hil import sweep

VI3, RHS = (t.params for t in builtin_tires())
A2L = EPS_SIM.with_suffix(".a2l")
FREE_SET = 9
ERR_CMD_UNKNOWN, ERR_OUT_OF_RANGE, ERR_WRITE_PROTECTED, ERR_ACCESS_DENIED = 0x20, 0x22, 0x23, 0x24
ERR_ACCESS_LOCKED = 0x25
SECRET = b"hil calibration secret"


@pytest.fixture(scope="module")
def secret_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("xcp") / "secret"
    path.write_bytes(SECRET + b"\n")  # eps-sim and sat-host drop the trailing newline
    return path


@pytest.fixture(scope="module")
def sim(secret_file):
    """eps-sim with the secret of seed & key, shared by the tests of this module."""
    s = Sim("--xcp-secret", str(secret_file))
    yield s
    code, err = s.stop()
    assert code == 0, f"eps-sim exited {code}: {err}"
    assert "XCP on 0x7F0/0x7F1 (seed & key: HMAC-SHA-256 of --xcp-secret)" in err, err


@pytest.fixture(scope="module")
def symbols():
    if not A2L.exists():
        pytest.fail(f"{A2L} not built (cmake --build --preset host writes it beside eps-sim)")
    return xcp_master.symbols_from_a2l(A2L)


@pytest.fixture
def xcp(sim, symbols):
    bus = open_bus("socketcan", CHANNEL)
    try:
        with xcp_master.XcpSession(bus, symbols, timeout=2.0, secret=SECRET) as x:
            yield x
    finally:
        bus.shutdown()


def _session(secret, cmd_id=0x7F0, res_id=0x7F1):
    bus = open_bus("socketcan", CHANNEL)
    return bus, xcp_master.XcpSession(bus, xcp_master.symbols_from_layout(), cmd_id, res_id,
                                    timeout=2.0, secret=secret)


def test_locked_without_the_secret_and_a_wrong_key_disconnects(sim):
    bus, session = _session(None)
    try:
        with session as x:
            assert x.protection() == {"calpag": True, "daq": True}
            assert x.identifier(0).startswith("SAT ECU ")  # identification stays readable
            for fn, args in ((x.read_raw, ("active0.k_t",)), (x.write_raw, ("set9.k_t", 10000)),
                             (x.daq, (["state"], 0.1))):
                with pytest.raises(xcp_master.XcpRefused) as exc:
                    fn(*args)
                assert exc.value.code == ERR_ACCESS_LOCKED, exc.value
    finally:
        bus.shutdown()
    bus, session = _session(b"another secret")
    try:
        with pytest.raises(xcp_master.XcpRefused) as exc:
            session.__enter__()
        assert exc.value.code == ERR_ACCESS_LOCKED and "UNLOCK CAL/PAG" in str(exc.value)
    finally:
        bus.shutdown()


def test_eps_sim_without_a_secret_stays_locked(sim, start_sim):
    s = start_sim("--xcp-ids", "0x7E0,0x7E1")  # beside the module's eps-sim on 0x7F0/0x7F1
    bus, session = _session(SECRET, 0x7E0, 0x7E1)
    try:
        with pytest.raises(xcp_master.XcpRefused) as exc:
            session.__enter__()
        assert exc.value.code == 0x31 and "GET_SEED CAL/PAG" in str(exc.value)  # ERR_GENERIC
    finally:
        bus.shutdown()
    code, err = s.stop()
    assert code == 0 and "XCP on 0x7E0/0x7E1 (locked: no --xcp-secret)" in err, err
    sim.drain()  # the other eps-sim's status frames, which the module's Ecu would decode


def test_a2l_addresses_are_the_map(symbols):
    assert symbols == xcp_master.symbols_from_layout()


def test_read_every_parameter_of_set_0(xcp):
    assert xcp.identifier(0).startswith("SAT ECU ")
    assert xcp.read_set(0) == VI3 and xcp.read_set(1) == RHS
    for p in PARAMS:  # by name, in SI, against the catalogue
        assert xcp.read_param(0, p.toml_key) == pytest.approx(getattr(VI3, p.field) * p.si_per_lsb)
    assert xcp.read_set(FREE_SET) is None


def test_write_theta_a_of_a_free_set_and_sweep_it(sim, xcp):
    for p in PARAMS:  # the free set starts as VI-3, then theta_A changes
        xcp.write_raw(f"set{FREE_SET}.{p.toml_key}", getattr(VI3, p.field))
    xcp.stage_param(FREE_SET, "theta_a_deg", 4.2)
    xcp.commit(FREE_SET)
    time.sleep(0.01)  # active from the end of the tick that committed it
    new = TireParams(**{**VI3.__dict__, "theta_a_mdeg": 4200})
    assert xcp.read_set(FREE_SET) == new
    assert sim.ecu.read_set(FREE_SET) == new  # the same set over SAT_PARAM_WRITE's read
    res, _ = sweep(sim, [FREE_SET], [0, 1, 2], sweep_plan.slip_range_mdeg(-15, 15, 0.1),
                   params_of={FREE_SET: new})
    assert res.missing == 0 and res.mismatches == [], sweep_report.report(res)


def test_load_a_table_from_a_bench_csv_and_sweep_it(sim, xcp, tmp_path):
    """A bench CSV (RHS's model 0 plus noise: a tire eps-sim holds no table of) through the
    generator (sat-gen measured's table) into eps-sim's table load area, loaded as set 0's
    model 3 table: a sweep of set 0's model 3 then matches the CSV's piecewise-linear data
    within the generator's bound E3 (sweep_rule's model 3 rule); a load into another set while
    set 0 holds it is refused (result 2); unloaded, set 0 has no model 3 table again."""
    from sat_tools.gen import cli as gen_cli
    from sat_tools.host.sweep import rule as sweep_rule
    from sat_tools.model.bench_csv import read_measured_csv
    csv = tmp_path / "rhs.csv"
    assert gen_cli.main(["synthetic-csv", "-o", str(csv), "--tire", "1", "--to-deg", "13",
                         "--step-deg", "0.5", "--noise-Nm", "2", "--seed", "7"]) == 0
    g, _, _, _ = lut_build.measured_generated(csv, "hil_loaded", None, None)
    measured = sweep_rule.measured_reference(read_measured_csv(csv, zero_tol_Nm=float("inf")),
                                             g.bound_rel)
    slips = sweep_plan.slip_range_mdeg(-16, 16, 0.1)  # beyond the data at both ends
    try:
        assert xcp.load_table(0, g.table) == ""
        time.sleep(0.01)  # active from the end of the tick that loaded it
        assert xcp.read_raw("set0.flags") == 3 and xcp.read_raw("set0.result") == 0
        res, _ = sweep(sim, [0], [3], slips, measured, [0], params_of={0: VI3})
        assert res.missing == 0 and res.mismatches == [], sweep_report.report(res)
        assert {p.result for p in res.points} == {0}
        with pytest.raises(xcp_master.XcpRefused) as exc:
            xcp.load_table(1, g.table)
        assert (exc.value.code, exc.value.result) == (ERR_OUT_OF_RANGE, 2)
    finally:
        xcp.unload_table(0)
    time.sleep(0.01)
    assert xcp.read_raw("set0.flags") == 1
    res, _ = sweep(sim, [0], [3], [1000, 5000], params_of={0: VI3})
    assert {p.result for p in res.points} == {3}  # model not available: no table


def test_daq_delivers_the_state_every_10_ms(sim, xcp):
    rows = xcp.daq(["state", "ticks", "steer_fl_mNm"], seconds=1.0)
    assert len(rows) >= 80, len(rows)  # 100 events; a few may come late under TCG
    gaps = [b[0] - a[0] for a, b in zip(rows, rows[1:], strict=False)]
    assert 0.008 <= statistics.median(gaps) <= 0.012, statistics.median(gaps)
    # every event samples a later tick (not 10 ticks apart: under TCG eps-sim runs fewer ticks
    # than periods, its overruns; the event follows the clock, not the tick count)
    ticks = [r[1]["ticks"] for r in rows]
    assert all(b > a for a, b in zip(ticks, ticks[1:], strict=False)), ticks
    assert {r[1]["state"] for r in rows} <= {0, 1, 2}


def test_refused_requests(sim, xcp):
    def refused(code, fn, *args):
        with pytest.raises(xcp_master.XcpRefused) as exc:
            fn(*args)
        assert exc.value.code == code, exc.value
        return exc.value

    # read-only objects: the active sets, the control bytes but the command, the measurements
    for name in ("active0.theta_a_deg", "set0.result", "state", "max_exec_us"):
        refused(ERR_WRITE_PROTECTED, xcp.write_raw, name, 1)
    assert xcp.read_set(0) == VI3
    # an address outside the map, and an upload longer than a frame
    refused(ERR_ACCESS_DENIED, xcp._call, "SHORT_UPLOAD", xcp.master.shortUpload, 4, 0x00090000)
    refused(ERR_OUT_OF_RANGE, xcp._call, "SHORT_UPLOAD", xcp.master.shortUpload, 8, 0x00010000)
    # a value out of its range: refused at the stage, the slot's result byte says so
    e = refused(ERR_OUT_OF_RANGE, xcp.stage_param, 10, "k_t", 0.4999)
    assert e.result == 2
    # an inconsistent set (theta_A >= theta_B): refused at commit, the old set stays
    before = xcp.read_set(1)
    for p in PARAMS:
        xcp.write_raw(f"set1.{p.toml_key}", getattr(RHS, p.field))
    xcp.stage_param(1, "theta_a_deg", 13.0)
    e = refused(ERR_OUT_OF_RANGE, xcp.commit, 1)
    assert e.result == 3 and xcp.read_set(1) == before == RHS
    # an unknown command, sent raw beside pyxcp's session: ERR_CMD_UNKNOWN (FE 20)
    bus = open_bus("socketcan", CHANNEL)
    try:
        bus.set_filters([{"can_id": 0x7F1, "can_mask": 0x7FF}])
        bus.send(can.Message(arbitration_id=0x7F0, data=bytes([0xC0, 0, 0, 0, 0, 0, 0, 0]),
                             is_extended_id=False))
        end = time.monotonic() + 2.0
        answer = None
        while answer is None and time.monotonic() < end:
            m = bus.recv(0.5)
            if m is not None and m.data[0] in (0xFE, 0xFF):
                answer = bytes(m.data)
        assert answer is not None and answer[:2] == bytes([0xFE, ERR_CMD_UNKNOWN]), answer
    finally:
        bus.shutdown()


# one sat-host process: its imports (python-can, pyxcp) take tens of seconds in the TCG VM; the
# command line's other cases run against the firmware core in tests/python/host/test_xcp_host.py
@pytest.mark.timeout(400)
def test_sat_host_xcp_command_line(sim, secret_file):
    """sat-host xcp write on eps-sim: unlocked with --xcp-secret, staged over XCP, committed by
    set<S>.command, read back over the protocol's SAT_PARAM_WRITE."""
    r = sat_host("xcp", "--xcp-secret", str(secret_file), "write", "--set", "11", "--tire", "rhs",
                 "--param", "theta_b_deg=12.5", timeout=360)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "set11.theta_b_deg = 12.5: staged (raw 12500)" in r.stdout
    assert "set 11: commit: OK" in r.stdout
    sim.drain()  # the status frames of the subprocess's run, which read_set would decode first
    assert sim.ecu.read_set(11) == TireParams(**{**RHS.__dict__, "theta_b_mdeg": 12500})
