"""`sat-host xcp` (sat_tools.host.xcp_master on pyxcp) against the firmware core's XCP slave on
python-can's virtual bus (the FakeEcu of test_host_tool: libeps_py.so, the loop on its fake
port with an XCP slave on 0x7F0/0x7F1, as eps-sim has it). Expected values come from the
catalogue, the parameter table and docs/xcp.md; eps-sim itself is tested over vcan in
tests/hil/test_hil_xcp.py."""
from __future__ import annotations

import pathlib
import re

import can
import pytest
from fake_ecu import XCP_SECRET
from host_cli import run

from sat_tools.host import xcp_master
from sat_tools.host.sweep.rule import TABLE_MAX_ERROR
from sat_tools.model.params import PARAMS, TireParams, builtin_tires
from sat_tools.spec import can as proto
from sat_tools.spec import xcp_map

VI3, RHS = (t.params for t in builtin_tires())
ROOT = pathlib.Path(__file__).resolve().parents[3]


SECRET_FILE: pathlib.Path | None = None  # XCP_SECRET in a file, with a trailing newline


@pytest.fixture(autouse=True, scope="module")
def _secret_file(tmp_path_factory):
    global SECRET_FILE
    SECRET_FILE = tmp_path_factory.mktemp("xcp") / "secret"
    SECRET_FILE.write_bytes(XCP_SECRET + b"\n")
    yield


def _xcp(capsys, ch, *argv, secret=True):
    """sat-host xcp on the fake's channel, unlocked with the fake's secret (secret=False: no
    --xcp-secret; a path: that file)"""
    opts = [] if secret is False else ["--xcp-secret", str(SECRET_FILE if secret is True else secret)]
    return run(capsys, "--interface", "virtual", "--channel", ch, "xcp", *opts, *argv)


def test_read_every_parameter_of_the_builtin_sets(fake, capsys):
    ch = fake()
    names = [f"active{s}.{p.toml_key}" for s in (0, 1) for p in PARAMS]
    code, out, err = _xcp(capsys, ch, "read", *names, "set0.flags", "set2.flags", "state")
    assert code == 0, out + err
    got = dict(line.split(" = ", 1) for line in out.splitlines())
    for s, tire in ((0, VI3), (1, RHS)):
        for p in PARAMS:
            raw = getattr(tire, p.field)
            assert got[f"active{s}.{p.toml_key}"].endswith(f"(raw {raw})"), (s, p.toml_key)
    assert got["set0.flags"] == "1" and got["set2.flags"] == "0"  # bit 0: has an active set
    assert got["state"] == "0"  # INIT: no command yet
    assert "XCP slave 'SAT ECU " in err


def test_write_commit_and_read_back(fake, capsys):
    ch = fake()
    code, out, err = _xcp(capsys, ch, "write", "--set", "6", "--tire", "vi3", "--param", "theta_a_deg=4.5")
    assert code == 0, out + err
    assert "set 6: commit: OK" in out
    code, out, _ = _xcp(capsys, ch, "read", *[f"active6.{p.toml_key}" for p in PARAMS])
    want = TireParams(**{**VI3.__dict__, "theta_a_mdeg": 4500})
    for line, p in zip(out.splitlines(), PARAMS, strict=True):
        assert line.endswith(f"(raw {getattr(want, p.field)})"), line


def test_refusals(fake, capsys):
    ch = fake()
    # a value out of its range: refused at the stage (the result byte says so), nothing staged
    code, out, _ = _xcp(capsys, ch, "write", "--set", "7", "--tire", "vi3", "--param", "k_t=0.4999")
    assert code == 1
    assert "set7.k_t = 4999: ERR_OUT_OF_RANGE, slot result value out of range" in out
    # an inconsistent set (theta_A >= theta_B) is refused at commit, the slot stays empty
    code, out, _ = _xcp(capsys, ch, "write", "--set", "8", "--tire", "vi3", "--param", "theta_a_deg=13")
    assert code == 1 and "set 8: commit: ERR_OUT_OF_RANGE, slot result set inconsistent" in out
    code, out, _ = _xcp(capsys, ch, "read", "set8.flags")
    assert (code, out) == (0, "set8.flags = 0\n")
    # the active sets and the measurement area are read only
    bus = __import__("can").Bus(interface="virtual", channel=ch)
    try:
        with xcp_master.XcpSession(bus, xcp_master.symbols_from_layout(), secret=XCP_SECRET) as x:
            for name in ("active0.theta_a_deg", "state"):
                with pytest.raises(xcp_master.XcpRefused) as exc:
                    x.write_raw(name, 1)
                assert exc.value.code == 0x23  # ERR_WRITE_PROTECTED
            assert x.read_set(0) == VI3  # untouched
    finally:
        bus.shutdown()


def test_locked_without_the_secret(fake, capsys, tmp_path):
    """docs/xcp.md, "Protection": without --xcp-secret the ECU refuses reads, writes and DAQ
    (ERR_ACCESS_LOCKED) but identifies itself; a wrong secret's key ends the session."""
    ch = fake()
    code, out, err = _xcp(capsys, ch, "read", "active0.k_t", secret=False)
    assert code == 1 and out == ""
    assert "SHORT_UPLOAD active0.k_t: refused with ERR_ACCESS_LOCKED (0x25)" in err
    assert "--xcp-secret" in err  # the hint
    code, out, err = _xcp(capsys, ch, "daq", "state", "--duration", "0.1", secret=False)
    assert code == 1 and "ERR_ACCESS_LOCKED" in err
    wrong = tmp_path / "wrong"
    wrong.write_bytes(b"not the secret")
    code, out, err = _xcp(capsys, ch, "read", "state", secret=wrong)
    assert code == 1 and out == ""
    assert "UNLOCK CAL/PAG (the secret is not the ECU's" in err and "ERR_ACCESS_LOCKED" in err
    # the right one (here without its trailing newline) unlocks again
    exact = tmp_path / "exact"
    exact.write_bytes(XCP_SECRET)
    code, out, _ = _xcp(capsys, ch, "read", "state", secret=exact)
    assert (code, out) == (0, "state = 0\n")


def test_the_session_unlocks_both_resources(fake):
    ch = fake()
    bus = can.Bus(interface="virtual", channel=ch)
    try:
        with xcp_master.XcpSession(bus, xcp_master.symbols_from_layout()) as x:  # no secret
            assert x.protection() == {"calpag": True, "daq": True}
            assert x.identifier(0).startswith("SAT ECU ")  # the identification stays readable
            with pytest.raises(xcp_master.XcpRefused) as exc:
                x.read_raw("state")
            assert exc.value.code == 0x25
            seeds = {bytes(x.master.getSeed(0, 1).seed) for _ in range(3)}
            assert len(seeds) == 3  # a new seed for every GET_SEED
    finally:
        bus.shutdown()
    bus = can.Bus(interface="virtual", channel=ch)  # pyxcp's close() ends its bus's use
    try:
        with xcp_master.XcpSession(bus, xcp_master.symbols_from_layout(), secret=XCP_SECRET) as x:
            assert x.protection() == {"calpag": False, "daq": False}
            assert x.read_raw("state") == 0
    finally:
        bus.shutdown()


def test_no_key_check_never_unlocks(fake, capsys):
    ch = fake(xcp_secret=None)
    code, _, err = _xcp(capsys, ch, "read", "state")
    assert code == 1 and "GET_SEED CAL/PAG: refused with ERR_GENERIC (0x31)" in err


def test_secret_file_refused_before_traffic(capsys, tmp_path):
    empty = tmp_path / "empty"
    empty.write_bytes(b"\n")
    for path, why in ((tmp_path / "missing", "cannot read --xcp-secret file"),
                      (empty, "the secret must be 1..4096 bytes")):
        code, out, err = _xcp(capsys, "sat-test-none", "read", "state", secret=path)
        assert code == 2 and out == "" and why in err and err.count("\n") == 1, err


def test_the_calibration_gate(fake, capsys):
    """While the ECU's gate says no: CONNECT refused (ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE),
    SAT_PARAM_WRITE stage and commit answered result 6 (LOCKED), reads still answered."""
    ch = fake(calibration_allowed=False)
    code, out, err = _xcp(capsys, ch, "read", "state")
    assert code == 1 and "CONNECT: refused with ERR_RESOURCE_TEMPORARY_NOT_ACCESSIBLE (0x33)" in err
    code, out, err = run(capsys, "--interface", "virtual", "--channel", ch, "config", "write",
                         "--set", "6", "--tire", "vi3")
    assert code == 1, out + err
    assert f"set 6: commit: {proto.AckResult.LOCKED.name}" in out
    assert proto.AckResult.LOCKED == 6
    code, out, err = run(capsys, "--interface", "virtual", "--channel", ch, "config", "read",
                         "--set", "0")
    assert code == 0, out + err


def test_daq_every_10_ms(fake, capsys, tmp_path):
    ch = fake()
    csv = tmp_path / "daq.csv"
    code, out, err = _xcp(capsys, ch, "daq", "state", "ticks", "max_exec_us", "--duration", "0.5",
                          "--csv", str(csv))
    assert code == 0, out + err
    rows = [r.split(",") for r in csv.read_text().splitlines()[1:]]
    assert len(rows) >= 20  # 0.5 s at 10 ms: 50 events, the host thread's timing aside
    ticks = [int(r[2]) for r in rows]
    assert ticks == sorted(ticks) and ticks[-1] > ticks[0]
    assert {r[1] for r in rows} == {"0"}  # INIT throughout


@pytest.mark.parametrize("argv, expect", [
    (["read", "set16.k_t"], "no XCP object 'set16.k_t'"),
    (["read", "nonsense"], "no XCP object 'nonsense'"),
    (["daq", "set0.k_t"], "DAQ takes measurements only"),
    (["write", "--set", "6"], "nothing to write"),
    (["write", "--set", "6", "--param", "x=1"], "unknown parameter 'x'"),
    (["--cmd-id", "0x7F1", "read", "state"], "--cmd-id and --res-id are both 0x7F1"),
    (["--a2l", "/nonexistent.a2l", "read", "state"], "cannot read the A2L /nonexistent.a2l"),
])
def test_bad_usage_exit_2_before_traffic(capsys, argv, expect):
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", *argv)
    assert code == 2 and err.count("\n") == 1 and expect in err, err


def test_no_slave_is_no_answer(capsys):
    code, _, err = run(capsys, "--timeout", "0.3", "--interface", "virtual", "--channel", "nobody",
                       "xcp", "read", "state")
    assert code == 3 and "CONNECT: no XCP response within 0.3 s" in err, err


def test_layout_names_are_the_map():
    syms = xcp_master.symbols_from_layout()
    lay = xcp_map.layout()
    assert syms["set5.theta_a_deg"].address == lay.cal_address(5, 2)
    assert syms["active1.k_t"].address == lay.active_address(1, 4) and not syms["active1.k_t"].writable
    assert syms["set3.command"].address == lay.control_address(3, xcp_map.COMMAND)
    assert {f.name for f in lay.measurement} <= set(syms)


A2L = ROOT / "build" / "host" / "firmware" / "eps-sim.a2l"


def test_table_dump_is_the_paper_parabola(fake, capsys, tmp_path):
    """xcp table (the A2L's CURVE): model 1's normalised table, read over XCP, is (2) in its
    normalised form, M / M_tmax = 2x - x^2, at every breakpoint within the table's bound
    (sweep_rule.TABLE_MAX_ERROR of M_tmax), over 0..1.2 (the range of (2): 1.2 delta_Mtmax)."""
    if not A2L.exists():
        pytest.fail(f"{A2L} not built (cmake --build --preset host writes it)")
    ch = fake()
    out = tmp_path / "parabola.csv"
    code, text, err = _xcp(capsys, ch, "--a2l", str(A2L), "table", "sat_lut_parabola_norm", "-o", str(out))
    assert code == 0, text + err
    rows = [r.split(",") for r in out.read_text().splitlines() if r and not r.startswith(("#", "i,"))]
    x = [float(r[2]) for r in rows]
    y = [float(r[4]) for r in rows]
    assert len(rows) == xcp_master.load_a2l(A2L)[1]["sat_lut_parabola_norm"].n
    assert x[0] == 0 and x == sorted(x) and x[-1] == pytest.approx(1.2, abs=1e-6)
    for xi, yi in zip(x, y, strict=True):
        assert abs(yi - (2 * xi - xi * xi)) <= TABLE_MAX_ERROR, (xi, yi)


def test_table_needs_the_a2l(capsys):
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", "table", "x")
    assert code == 2 and "xcp table needs --a2l" in err
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", "--a2l",
                       str(A2L), "table", "nonsense")
    assert code == 2 and "no CURVE 'nonsense'" in err, err


def test_an_a2l_of_another_build_is_refused(fake, capsys, tmp_path):
    """The A2L's EPK is its image's (the version and the build's identity): the ECU's GET_ID
    type 0 must be that text, else the A2L's addresses may not be the ECU's: one line, exit 2,
    nothing read. The A2L of this build passes (the table test above)."""
    ch = fake()
    text = A2L.read_text()
    epk = re.search(r'EPK "(SAT ECU [^"+]+\+[0-9a-f]{8})"', text).group(1)
    other = epk[:-8] + ("0" * 8 if epk[-8:] != "0" * 8 else "1" * 8)
    a2l = tmp_path / "other.a2l"
    a2l.write_text(text.replace(f'EPK "{epk}"', f'EPK "{other}"'))
    code, out, err = _xcp(capsys, ch, "--a2l", str(a2l), "read", "state")
    assert code == 2, out + err
    line = err.strip().splitlines()[-1]
    assert line == (f"sat-host: the ECU's EPK {epk!r} is not the A2L's {other!r}: {a2l} is of "
                    "another build (make it from the ECU's image: sat-gen a2l --elf IMAGE)"), err
    assert out == ""


def _synthetic_csv(path: pathlib.Path, *args) -> pathlib.Path:
    """A bench CSV of the double reference plus seeded noise (sat-gen synthetic-csv)."""
    from sat_tools.gen import cli as gen_cli
    assert gen_cli.main(["synthetic-csv", "-o", str(path), *args]) == 0
    return path



def test_load_table_from_a_bench_csv(fake, capsys, tmp_path):
    """xcp load-table: a bench CSV (here RHS's model 0 plus noise, not the ECU's table) through
    the generator into set 0, which has no model 3 table of its own; a sweep of set 0's model 3
    then matches the CSV's piecewise-linear data within the bound load-table prints (the
    generator's E3 + the answer's rounding: sweep_rule's model 3 rule), and unload-table gives
    set 0 its own (none) back."""
    csv = _synthetic_csv(tmp_path / "rhs.csv", "--tire", "1", "--to-deg", "13", "--step-deg", "0.5",
                         "--noise-Nm", "2", "--seed", "7")
    ch = fake()
    capsys.readouterr()  # sat-gen's line
    code, out, err = _xcp(capsys, ch, "load-table", "--set", "0", str(csv))
    assert code == 0, out + err
    line = out.splitlines()[0]
    assert line.startswith(f"set 0: loaded {csv}: ") and "error bound E3 = " in line, out
    e3 = line.split("E3 = ", 1)[1].split(" ", 1)[0]
    code, out, err = _xcp(capsys, ch, "read", "set0.flags", "set0.result", "table_load.n")
    assert code == 0, out + err
    got = dict(line.split(" = ", 1) for line in out.splitlines())
    assert got["set0.flags"] == "3" and got["set0.result"] == "0"  # active set + loaded table
    code, out, err = run(capsys, "--interface", "virtual", "--channel", ch, "sweep", "--set", "0",
                         "--model", "3", "--range", "-15", "15", "0.05", "--measured-csv", str(csv),
                         "--measured-set", "0", "--measured-e3-mNm", e3, "--out", str(tmp_path))
    assert code == 0, out + err
    assert "mismatches: 0" in out and "missing 0" in out
    # another slot while set 0 holds the loaded table: refused, result 2
    code, out, _ = _xcp(capsys, ch, "load-table", "--set", "1", str(csv))
    assert code == 1 and "set 1: load-table: ERR_OUT_OF_RANGE, slot result another slot" in out, out
    code, out, err = _xcp(capsys, ch, "unload-table", "--set", "0")
    assert code == 0, out + err
    code, out, _ = _xcp(capsys, ch, "read", "set0.flags")
    assert out == "set0.flags = 1\n"
    # a sweep of model 3 now finds no table on set 0: result 3, model not available (what the
    # sweep expects of a set without --measured-set)
    code, out, _ = run(capsys, "--interface", "virtual", "--channel", ch, "sweep", "--set", "0",
                       "--model", "3", "--slips", "1", "--out", str(tmp_path))
    assert code == 0 and "| 0 | 3 measured table | 1 | 3 |" in out, out


def test_load_table_refusals_before_traffic(capsys, tmp_path):
    """A table the ECU's area cannot hold, or no table at all, exits 2 before any traffic."""
    fine = _synthetic_csv(tmp_path / "fine.csv", "--tire", "0", "--to-deg", "13", "--step-deg", "0.05",
                          "--noise-Nm", "3", "--seed", "1")
    capsys.readouterr()
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", "load-table",
                       "--set", "0", str(fine), "--max-error-Nm", "0.001")
    assert code == 2 and "the ECU's table load area holds 64" in err, err
    bad = tmp_path / "bad.csv"
    bad.write_text("slip,torque\n0,0\n1,x\n")
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", "load-table",
                       "--set", "0", str(bad))
    assert code == 2 and err.count("\n") == 1, err
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", "load-table",
                       "--set", "0", str(tmp_path / "missing.csv"))
    assert code == 2 and "No such file" in err, err
    binary = tmp_path / "binary.csv"
    binary.write_bytes(b"\xff\xfe\x00slip")
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", "load-table",
                       "--set", "0", str(binary))
    assert code == 2 and f"{binary}: not a CSV text file" in err and err.count("\n") == 1, err
    with pytest.raises(SystemExit) as exc:  # argparse's usage error
        run(capsys, "--interface", "virtual", "--channel", "nobody", "xcp", "load-table", "--set", "16",
            str(fine))
    assert exc.value.code == 2 and "param_set must be 0..15, got 16" in capsys.readouterr().err


def test_table_area_bytes_and_limits():
    """table_area(): the header's fields and the arrays at the offsets of docs/xcp.md (y +288,
    x +32, slope +544, bucket +800), a bucket index the area cannot hold left out, and the
    tables that cannot be loaded refused."""
    import numpy as np

    from sat_tools.host.ecu import EcuError
    from sat_tools.lut.table import Table
    x = np.array([0, 1000, 2500, 4000], dtype=np.int64)
    t = Table("nonuniform", "slip_torque", 0, np.array([0, 150000, 300000, -20], dtype=np.int64),
              x=x, slope=np.array([9830400, 6553600, -13108906], dtype=np.int64), slope_shift=16,
              bucket=np.array([0, 1, 1, 2, 2], dtype=np.int64), bucket_shift=10)
    writes, note = xcp_master.table_area(t)
    assert note == ""
    got = dict(writes)
    assert got[0] == bytes([1, 16, 10, 0, 4, 0, 5, 0, 0, 0, 0, 0]) + (4000).to_bytes(4, "little")
    assert got[288] == b"".join(v.to_bytes(4, "little", signed=True) for v in (0, 150000, 300000, -20))
    assert got[32] == b"".join(int(v).to_bytes(4, "little") for v in x)
    assert got[544][:12] == b"".join(v.to_bytes(4, "little", signed=True)
                                     for v in (9830400, 6553600, -13108906))
    assert got[800] == bytes([0, 1, 1, 2, 2, 0, 0, 0])  # padded to a multiple of 4
    assert all(len(d) % 4 == 0 for d in got.values())
    # a bucket index of 65 entries: left out, the same table otherwise
    long = Table(**{**t.__dict__, "bucket": np.zeros(65, dtype=np.int64)})
    writes, note = xcp_master.table_area(long)
    assert 800 not in dict(writes) and dict(writes)[0][2] == 0 and dict(writes)[0][6] == 0
    assert "without its bucket index (65 entries" in note
    for bad, says in ((Table("uniform", "slip_torque", 0, np.zeros(65, dtype=np.int64), x_step=10),
                       "65 breakpoints"),
                      (Table("uniform", "normalized", 16, np.zeros(3, dtype=np.int64), x_step=10),
                       "only a measured table")):
        with pytest.raises(EcuError, match=says):
            xcp_master.table_area(bad)
