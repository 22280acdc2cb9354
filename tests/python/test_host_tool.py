"""sat-host against a scripted fake ECU on python-can's in-process `virtual` bus: the tool's
matching, comparison, reports, logs and error paths (the real ECU is tested in tests/hil/).
The fake answers from the double reference, with faults injected where a test asks."""
from __future__ import annotations

import itertools
import threading

import can
import numpy as np
import pytest

from sat_tools import cli, protocol as proto, sweep as sw
from sat_tools.params import PARAMS, builtin_tires

TIRES = [t.params for t in builtin_tires()]
_channels = itertools.count()


class FakeEcu(threading.Thread):
    def __init__(self, channel, wrong_at=None, drop_every=0, corrupt_every=0):
        super().__init__(daemon=True)
        self.bus = can.Bus(interface="virtual", channel=channel)
        self.tx = proto.Sender()
        self.wrong_at, self.drop_every, self.corrupt_every = wrong_at, drop_every, corrupt_every
        self.stop = threading.Event()
        self.n = 0

    def send(self, name, corrupt=False, **sig):
        fid, data = self.tx.frame(name, **sig)
        if corrupt:
            data = bytes([data[0] ^ 0xFF]) + data[1:]
        self.bus.send(can.Message(arbitration_id=fid, data=data, is_extended_id=False))

    def run(self):
        while not self.stop.is_set():
            msg = self.bus.recv(0.05)
            if msg is None:
                continue
            s = proto.decode(msg.arbitration_id, bytes(msg.data))
            if msg.arbitration_id == proto.ID_PARAM_WRITE:
                p = TIRES[s["param_set"]] if s["param_set"] < 2 else None
                if p is None:
                    self.send("SAT_PARAM_ACK", param_set=s["param_set"], param_id=s["param_id"], result=4)
                else:
                    field = next(x.field for x in PARAMS if x.param_id == s["param_id"])
                    self.send("SAT_PARAM_ACK", param_set=s["param_set"], param_id=s["param_id"],
                              result=0, value=getattr(p, field))
            elif msg.arbitration_id == proto.ID_SLIP_CMD:
                self.n += 1
                if self.drop_every and self.n % self.drop_every == 0:
                    continue
                p = TIRES[s["param_set"]] if s["param_set"] < 2 else None
                exp = sw.expectation(p, s["model"])
                sig = dict(seq=s["seq"], result=int(exp.result), degraded=int(exp.result != 0))
                if exp.result == 0:
                    for w in ("fl", "fr"):
                        t, oor = exp.curve(np.array([s[f"slip_{w}"] / 1000.0]))
                        code = proto.torque_code(float(t[0]) * 1000)
                        if s[f"slip_{w}"] == self.wrong_at:
                            code += 2
                        sig[f"torque_{w}"], sig[f"range_{w}"] = code, int(oor[0])
                self.send("SAT_TORQUE", corrupt=bool(self.corrupt_every and self.n % self.corrupt_every == 0), **sig)

    def close(self):
        self.stop.set()
        self.join()
        self.bus.shutdown()


@pytest.fixture
def fake(request):
    made = []

    def make(**kw):
        ch = f"sat-test-{next(_channels)}"
        f = FakeEcu(ch, **kw)
        f.start()
        made.append(f)
        return ch

    yield make
    for f in made:
        f.close()


def run(capsys, *argv):
    code = cli.main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_sweep_all_models_both_sets_passes(fake, capsys, tmp_path):
    ch = fake()
    code, out, err = run(capsys, "--interface", "virtual", "--channel", ch, "sweep",
                         "--range", "-25", "25", "0.25", "--out", str(tmp_path))
    assert code == 0, out + err
    assert "mismatches: 0" in out and "missing 0" in out
    assert (tmp_path / "sweep.csv").exists()
    assert (tmp_path / "sweep_set0.png").stat().st_size > 10000
    assert (tmp_path / "sweep_set1.png").exists()
    rows = (tmp_path / "sweep.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 4 * 201   # header + 2 sets x 4 models x 201 slips


def test_a_wrong_torque_is_a_mismatch(fake, capsys, tmp_path):
    ch = fake(wrong_at=2500)
    code, out, _ = run(capsys, "--interface", "virtual", "--channel", ch, "sweep", "--set", "0",
                       "--model", "0", "--slips", "1", "2.5", "3", "--out", str(tmp_path))
    assert code == 1
    assert "mismatches: 1" in out and "slip 2500 mdeg: torque code" in out


def test_missing_answers_are_counted(fake, capsys, tmp_path):
    ch = fake(drop_every=5)
    code, out, _ = run(capsys, "--timeout", "1.0", "--interface", "virtual", "--channel", ch,
                       "sweep", "--set", "0", "--model", "0", "--range", "0", "9.9", "0.1",
                       "--out", str(tmp_path))
    assert code == 1
    assert "answers 40, missing 10" in out


def test_e2e_failures_are_counted_and_shown(fake, capsys, tmp_path):
    ch = fake(corrupt_every=4)
    code, out, _ = run(capsys, "--timeout", "1.0", "--interface", "virtual", "--channel", ch,
                       "sweep", "--set", "0", "--model", "0", "--range", "0", "7.9", "0.1",
                       "--out", str(tmp_path))
    assert code == 1
    assert "E2E-dropped 10" in out and "bad CRC" in out


def test_no_ecu_answering(capsys):
    code, _, err = run(capsys, "--timeout", "0.2", "--interface", "virtual", "--channel",
                       "sat-nobody", "sweep", "--slips", "1")
    assert code == 3
    assert "no SAT_PARAM_ACK" in err and "within 0.2 s" in err and "Traceback" not in err


def test_no_such_interface(capsys):
    code, _, err = run(capsys, "--interface", "socketcan", "--channel", "nosuchcan9", "monitor",
                       "--duration", "0.1")
    assert code == 2
    assert err.startswith("sat-host: cannot open CAN interface 'nosuchcan9'") and "Traceback" not in err


@pytest.mark.parametrize("suffix", [".log", ".asc"])
def test_log_file_is_readable_by_python_can(fake, capsys, tmp_path, suffix):
    ch = fake()
    log = tmp_path / f"traffic{suffix}"
    code, _, _ = run(capsys, "--log", str(log), "--interface", "virtual", "--channel", ch,
                     "sweep", "--set", "0", "--model", "0", "--slips", "1", "2", "--out", str(tmp_path))
    assert code == 0
    msgs = list(can.LogReader(str(log)))
    ids = [m.arbitration_id for m in msgs]
    # one synchronising frame per identifier, then 7 reads and 1 command
    assert ids.count(proto.ID_PARAM_WRITE) == 8 and ids.count(proto.ID_PARAM_ACK) == 8
    assert ids.count(proto.ID_SLIP_CMD) == 2 and ids.count(proto.ID_TORQUE) == 2
    for m in msgs:
        assert proto.e2e_crc_ok(m.arbitration_id, bytes(m.data))


def test_config_read(fake, capsys):
    ch = fake()
    code, out, _ = run(capsys, "--interface", "virtual", "--channel", ch, "config", "read", "--set", "0")
    assert code == 0
    assert "theta_a_deg" in out and "(raw 5000" in out and "(raw 267000" in out
    code, out, _ = run(capsys, "--interface", "virtual", "--channel", ch, "config", "read", "--set", "7")
    assert code == 0 and "set 7: empty" in out


def test_bad_usage_is_a_clean_error(capsys):
    code, _, err = run(capsys, "--interface", "virtual", "--channel", "x", "sweep", "--range", "5", "1", "0.1")
    assert code == 2 and "needs A <= B" in err


def test_config_write_rejects_unknown_names_and_empty_writes(fake, capsys):
    ch = fake()
    code, _, err = run(capsys, "--interface", "virtual", "--channel", ch, "config", "write",
                       "--set", "3", "--param", "stiffness=1")
    assert code == 2 and "unknown parameter 'stiffness'" in err
    code, _, err = run(capsys, "--interface", "virtual", "--channel", ch, "config", "write", "--set", "3")
    assert code == 2 and "nothing to write" in err


@pytest.mark.parametrize("argv,words", [
    (["sweep", "--set", "300", "--slips", "1"], "param_set must be 0..255"),
    (["sweep", "--model", "16", "--slips", "1"], "model must be 0..15"),
    (["sweep", "--window", "0", "--slips", "1"], "window must be 1..128"),
    (["sweep", "--slips", "abc"], "--slips"),
    (["config", "read", "--set", "16"], "param_set must be 0..15"),
    (["config", "write", "--set", "3", "--param", "k_t=abc"], "not a number"),
])
def test_bad_input_is_a_one_line_error_not_a_traceback(fake, capsys, argv, words):
    ch = fake()
    try:
        code = cli.main(["--interface", "virtual", "--channel", ch, *argv])
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and words in err and "Traceback" not in err


def test_sets_beyond_15_and_unknown_models_expect_the_protocol_results(fake, capsys, tmp_path):
    ch = fake()
    code, out, err = run(capsys, "--interface", "virtual", "--channel", ch, "sweep", "--set", "20",
                         "1", "--model", "0", "7", "--slips", "1", "--out", str(tmp_path), "--no-plot")
    assert code == 0, out + err
    assert "mismatches: 0" in out


def test_mismatch_uses_the_int16_saturated_reference():
    # a torque beyond int16 codes: the ECU saturates to 32767, which is no mismatch
    p = sw.Point(0, 0, "fl", 5000, result=0, torque_code=32767, range_flag=0, degraded=0,
                 expected_result=0, ref_mNm=3_667_000.0, expected_range=0, tolerance_mNm=3.7)
    assert p.mismatch is None and p.err_codes == 0
    p.torque_code = 32766
    assert p.mismatch is not None


@pytest.mark.parametrize("model,set_params,result", [
    # the protocol's order: unknown model, then unknown set, then not available
    (4, None, 1), (15, TIRES[0], 1), (0, None, 2), (3, None, 2),
    (0, TIRES[0], 0), (1, TIRES[0], 0), (2, TIRES[0], 0), (3, TIRES[0], 3),
    (0, TIRES[1], 0), (1, TIRES[1], 0), (2, TIRES[1], 3), (3, TIRES[1], 3),
])
def test_expectation_follows_the_protocol_results(model, set_params, result):
    assert sw.expectation(set_params, model).result == result


@pytest.mark.parametrize("model,inside_mdeg,outside_mdeg", [
    (0, 13000, 13001),   # theta_B
    (1, 6000, 6001),     # 1.2 theta_A
    (2, 23293, 23294),   # zero of (5): 2.925 phi R_N a / (2 C_theta) = 23.2931 deg
])
def test_expectation_range_flags_at_the_ends(model, inside_mdeg, outside_mdeg):
    exp = sw.expectation(TIRES[0], model)
    d = np.array([inside_mdeg, -inside_mdeg, outside_mdeg, -outside_mdeg]) / 1000.0
    _, oor = exp.curve(d)
    assert list(oor) == [False, False, True, True]


def test_expectation_measured_needs_a_reference():
    curve = lambda d: (np.zeros_like(d), np.zeros_like(d, dtype=bool))
    assert sw.expectation(TIRES[0], 3, curve).result == 0
    assert sw.expectation(None, 3, curve).result == 2
