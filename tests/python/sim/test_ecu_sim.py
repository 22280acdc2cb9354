"""sat-ecu-sim: the firmware core (libeps_py.so) as an ECU on python-can buses. The main job
without SocketCAN (host_tools/verify's udp_multicast stage: sat-ecu-sim and sat-host in two
processes, the sweep of every model on both built-in sets) on a reduced range; the ECU on the
in-process virtual bus driven by sat-host; its options as eps-sim's (ranges, --attach-measured,
XCP, --tire and --vehicle read by eps-sim's own reader); and its bad input: one line on stderr,
exit 2."""
from __future__ import annotations

import os
import pathlib
import re
import signal
import subprocess
import sys
import threading

import can
import pytest

from sat_tools.host import cli as host_cli
from sat_tools.model.vehicle import catalogue_vehicle
from sat_tools.plant import run
from sat_tools.plant.brush import PASSENGER
from sat_tools.plant.manoeuvres import MANOEUVRES
from sat_tools.sim import cli, eps_py
from sat_tools.sim.ecu import EcuSim
from sat_tools.spec import can as proto

ROOT = pathlib.Path(__file__).resolve().parents[3]
VERIFY = ROOT / "host_tools" / "verify"
CATALOGUE = ROOT / "host_tools" / "sat_tools" / "catalogue"
# a vehicle file: the passenger car of the vehicle catalogue, SI units
CAR = ("mass_kg = 1500.0\ncog_to_front_m = 1.2\ncog_to_rear_m = 1.5\nyaw_inertia_kg_m2 = 2500.0\n"
       "track_m = 1.55\ncog_height_m = 0.55\nrear_cornering_stiffness_N_per_rad = 160000.0\n")


def _sim_main(capsys, *argv):
    """sat-ecu-sim argv in this process -> (exit status, stdout, stderr)."""
    try:
        code = cli.main(list(argv))
    except SystemExit as exc:  # argparse's refusals
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("sat-ecu-sim: "), err
    assert "Traceback" not in err
    return lines[0]


@pytest.mark.skipif(not (ROOT / ".venv" / "bin" / "sat-ecu-sim").exists(),
                    reason="host_tools/verify runs the checkout's .venv/ (host_tools/setup makes it)")
def test_the_main_job_on_udp_multicast_reduced_range(tmp_path):
    """verify's stage without SocketCAN: sat-ecu-sim on udp_multicast, sat-host's sweep of sets 0
    and 1, models 0..3 from another process, judged by the same acceptance rule; the report
    names the bus, sat-ecu-sim stops cleanly (exit 0) with its counters. Then its grip stage:
    a second sat-ecu-sim with the estimator, every manoeuvre of sat-plant through it, each
    sample answered, every goal met, the report and each run's CSV and PNG written."""
    r = subprocess.run([str(VERIFY), "--on-udp-multicast", "--out", str(tmp_path), "--range",
                        "-14", "14", "0.25"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    if r.returncode == 2 and "did not start on udp_multicast" in r.stderr:
        pytest.skip("no multicast route on this machine: " + r.stderr.strip().splitlines()[-2])
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.startswith("bus: python-can udp_multicast, group ff11::5a7 (interface-local)")
    slips = len(range(-14000, 14001, 250))  # 113 per set and model; two per command
    requests, points = 8 * ((slips + 1) // 2), 8 * slips
    assert (f"requests {requests} ({points} points, 2 wheels each), answers {requests}, missing 0"
            in r.stdout)
    assert "mismatches: 0" in r.stdout
    table = [line for line in r.stdout.splitlines() if re.match(r"^\| [01] \| \d ", line)]
    assert len(table) == 8 and all(line.endswith("| 0 |") for line in table), table
    assert "sat-host: bus interface udp_multicast, channel ff11::5a7" in r.stderr
    stop = [line for line in r.stderr.splitlines() if line.startswith("sat-ecu-sim: stopped after")]
    assert len(stop) == 2 and f"{requests + 1} SAT_TORQUE" in stop[0], r.stderr  # + the sync frame
    assert (tmp_path / "sweep.csv").is_file() and (tmp_path / "sweep.log").is_file()
    # the grip stage: one SAT_GRIP per sample of every manoeuvre, every goal met (exit 0 above)
    samples = sum(len(run.drive(m, catalogue_vehicle("passenger"), PASSENGER, _NoEstimate(), 1).samples)
                  for m in MANOEUVRES.values())
    assert "0 SAT_TORQUE, 0 SAT_PARAM_ACK" in stop[1] and f"{samples} SAT_GRIP" in stop[1], stop[1]
    grip = [line for line in r.stdout.splitlines() if line.split(":")[0] in MANOEUVRES]
    assert len(grip) == len(MANOEUVRES) and not any("MISSED" in line for line in grip), r.stdout
    assert (tmp_path / "grip" / "report.md").is_file()
    for name in MANOEUVRES:
        assert (tmp_path / "grip" / f"{name}.csv").is_file()
        assert (tmp_path / "grip" / f"{name}.png").is_file()


class _NoEstimate:
    """An estimator that answers nothing: the plant's samples only."""

    def update(self, sample):
        return None


def test_sat_host_sweeps_the_ecu_on_the_virtual_bus(eps, capsys, tmp_path):
    """EcuSim with eps-sim's options (--attach-measured 0): every model of set 0 with model 3's
    measured table, 0 mismatches; the counters say what was answered."""
    core = eps.sim(cli.configure(eps, cli.parser().parse_args(["--attach-measured", "0"])))
    bus = can.Bus(interface="virtual", channel="sat-sim-sweep")
    ecu, stop = EcuSim(core, bus), threading.Event()
    t = threading.Thread(target=ecu.run, args=(stop,), daemon=True)
    t.start()
    try:
        code = host_cli.main(["-i", "virtual", "-c", "sat-sim-sweep", "sweep", "--set", "0",
                              "--model", "0", "1", "2", "3", "--range", "0", "13", "0.5",
                              "--measured-csv", "measured_example.csv", "--measured-set", "0",
                              "--no-plot", "--out", str(tmp_path)])
    finally:
        stop.set()
        t.join()
        bus.shutdown()
    out = capsys.readouterr().out
    assert code == 0, out
    assert "mismatches: 0" in out and "| 0 | 3 measured table | 27 | 0 |" in out
    stats = core.stats()
    assert stats["cmds_answered"] == 4 * 14 + 1 and stats["e2e_errors"] == 0, stats


def test_background_activation_in_the_sim(eps, capsys, tmp_path):
    """--background-activation: eps_loop_background() after every tick, as eps-sim's main loop
    runs it; a set committed over the bus reads back at once and a sweep of it is the
    reference's, one activation counted."""
    from sat_tools.host.ecu import Ecu
    from sat_tools.model.params import TireParams, builtin_tires

    assert cli.configure(eps, cli.parser().parse_args([])).background_activation == 0
    cfg = cli.configure(eps, cli.parser().parse_args(["--background-activation"]))
    assert cfg.background_activation == 1
    core = eps.sim(cfg)
    bus = can.Bus(interface="virtual", channel="sat-sim-background")
    host_bus = can.Bus(interface="virtual", channel="sat-sim-background")
    ecu, stop = EcuSim(core, bus), threading.Event()
    t = threading.Thread(target=ecu.run, args=(stop,), daemon=True)
    t.start()
    try:
        vi3 = builtin_tires()[0].params
        new = TireParams(**{**vi3.__dict__, "k_t_e4": 12500, "theta_a_mdeg": 4500})
        host = Ecu(host_bus)
        host.write_set(6, new)
        assert host.read_set(6) == new
        code = host_cli.main(["-i", "virtual", "-c", "sat-sim-background", "sweep", "--set", "6",
                              "--model", "0", "1", "--range", "-16", "16", "1", "--no-plot",
                              "--out", str(tmp_path)])
    finally:
        stop.set()
        t.join()
        host_bus.shutdown()
        bus.shutdown()
    out = capsys.readouterr().out
    assert code == 0, out
    assert "mismatches: 0" in out
    assert core.stats()["activations"] == 1


def test_options_reach_the_core(eps):
    """eps-sim's options as eps_loop_init gets them (eps_py_sim_start); the kernel filter's
    identifiers follow --xcp-ids and --no-xcp."""
    args = cli.parser().parse_args(["--period-us", "500", "--timeout-ms", "50", "--max-per-tick",
                                    "8", "--ramp-nm-per-s", "200", "--track-nm-per-s", "300",
                                    "--torque-limit-mnm", "1000", "--attach-measured", "2",
                                    "--attach-measured", "5", "--xcp-ids", "0x700,0x701"])
    cfg = cli.configure(eps, args)
    assert (cfg.period_us, cfg.timeout_us, cfg.max_per_tick, cfg.ramp_Nm_per_s, cfg.track_Nm_per_s,
            cfg.torque_limit_mNm, cfg.measured_slots, cfg.xcp, cfg.xcp_cmd_id, cfg.xcp_res_id) == \
        (500, 50000, 8, 200, 300, 1000, (1 << 2) | (1 << 5), 1, 0x700, 0x701)
    bus = can.Bus(interface="virtual", channel="sat-sim-ids")
    try:
        ecu = EcuSim(eps.sim(cfg), bus)
        received = {proto.ID_SLIP_CMD, proto.ID_PARAM_WRITE, proto.ID_VEHICLE_DYN,
                    proto.ID_VEHICLE_STEER}  # 0x110, 0x120, 0x140, 0x142
        assert ecu.rx_ids == received | {0x700}
        cfg.xcp = 0
        assert EcuSim(eps.sim(cfg), bus).rx_ids == received
    finally:
        bus.shutdown()
    default = eps.default_config()  # eps_loop_config_default's
    assert (default.period_us, default.timeout_us, default.max_per_tick, default.xcp_cmd_id) == \
        (1000, 20000, 16, 0x7F0)


def test_it_stops_on_sigterm_with_its_counters(tmp_path):
    """As eps-sim: a start line, then SIGTERM stops it with exit 0 and its counters."""
    p = subprocess.Popen([sys.executable, "-m", "sat_tools.sim.cli", "-i", "virtual", "-c", "x"],
                         stderr=subprocess.PIPE, text=True)
    try:
        assert "sat-ecu-sim: running on interface virtual, channel x" in p.stderr.readline()
        p.send_signal(signal.SIGTERM)
        assert p.wait(timeout=20) == 0
        assert p.stderr.read().startswith("sat-ecu-sim: stopped after ")
    finally:
        p.kill()
        p.wait()


@pytest.mark.parametrize("argv, says", [
    (["--bogus"], "unrecognized arguments: --bogus"),
    (["-i", "virtual", "extra"], "unrecognized arguments: extra"),
    (["-i", "nosuch"], "argument -i/--interface: invalid choice: 'nosuch'"),
    (["-i", "socketcan", "-c", "nosuch0"], "cannot open CAN interface 'nosuch0' (socketcan)"),
    (["--context", "nosuch"], "no section [nosuch] in python-can's config"),
    (["--can", "vcan0"], "--can vcan0 is eps-sim's SocketCAN interface"),
    (["--period-us", "10"], "argument --period-us: bad value '10' (an integer 50..100000)"),
    (["--period-us", "abc"], "argument --period-us: bad value 'abc'"),
    (["--timeout-ms", "0"], "argument --timeout-ms: bad value '0' (an integer 1..60000)"),
    (["--max-per-tick", "33"], "argument --max-per-tick: bad value '33' (an integer 1..32)"),
    (["--ramp-nm-per-s", "-1"], "argument --ramp-nm-per-s: bad value '-1' (an integer 1..10000000)"),
    (["--torque-limit-mnm", "3276701"], "bad value '3276701' (an integer 1..3276700)"),
    (["--attach-measured", "16"], "argument --attach-measured: bad value '16' (an integer 0..15)"),
    (["--xcp-ids", "0x7F0"], "argument --xcp-ids: bad value '0x7F0' (CMD,RES: two 11-bit"),
    (["--xcp-ids", "0x800,0x7F1"], "an identifier above 0x7FF"),
    (["--xcp-ids", "0x7F0,0x7F0"], "CMD and RES must be different"),
    (["--xcp-ids", "0x110,0x7F1"], "0x110 is an identifier of the protocol"),
    (["--xcp-ids", "0x700,0x141"], "0x141 is an identifier of the protocol: 0x110 0x111 0x112 "
     "0x120 0x121 0x140 0x141 0x142 are refused"),
    (["-i", "virtual", "--tire", "vi3.toml"], "--tire needs --vehicle as well"),
    (["-i", "virtual", "--vehicle", "car.toml"], "--vehicle needs --tire as well"),
    (["-i", "virtual", "--tire", "car.toml", "--vehicle", "car.toml"],
     "--tire car.toml:1: mass_kg: unknown key"),
    (["-i", "virtual", "--tire", "vi3.toml", "--vehicle", "vi3.toml"],
     "--vehicle vi3.toml:"),
    (["-i", "virtual", "--tire", "none.toml", "--vehicle", "car.toml"],
     "--tire none.toml: cannot read: No such file"),
    (["--no-xcp", "--xcp-ids", "0x700,0x701"], "--no-xcp excludes --xcp-ids and --xcp-secret"),
    (["-i", "virtual", "--xcp-secret", "missing.txt"], "cannot read --xcp-secret file missing.txt"),
    (["-i", "virtual", "--xcp-secret", "empty.txt"], "bad --xcp-secret file empty.txt: the secret must be"),
    (["--duration", "0"], "argument --duration: bad value '0' (a finite number of seconds > 0)"),
    (["-i", "virtual", "--lib", "no/libeps_py.so"], "no/libeps_py.so: no such file (libeps_py.so: build it"),
    (["-i", "virtual", "--lib", "empty.txt"], "empty.txt: not a loadable libeps_py.so"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, tmp_path, monkeypatch, argv, says):
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("CAN_INTERFACE", raising=False)
    (tmp_path / "empty.txt").write_bytes(b"")
    (tmp_path / "vi3.toml").write_text((CATALOGUE / "vi3.toml").read_text())
    (tmp_path / "car.toml").write_text(CAR)
    code, out, err = _sim_main(capsys, *argv)
    assert code == 2 and out == ""
    assert says in _one_line(err), err


def test_a_missing_library_says_how_to_get_it(capsys, monkeypatch, tmp_path):
    """$EPS_PY_LIB at no file is an error (not a reason to look elsewhere); with no library
    anywhere the line names the build command; the console script says the same."""
    monkeypatch.setenv("EPS_PY_LIB", str(tmp_path / "libeps_py.so"))
    code, _, err = _sim_main(capsys, "-i", "virtual", "-c", "x")
    assert code == 2 and f"EPS_PY_LIB={tmp_path / 'libeps_py.so'}: no such file" in _one_line(err)
    monkeypatch.delenv("EPS_PY_LIB")
    monkeypatch.setattr(eps_py, "BUILD_REL", "build/nothing/libeps_py.so")
    monkeypatch.setattr(eps_py.resources, "native_library", lambda name: None)
    code, _, err = _sim_main(capsys, "-i", "virtual", "-c", "x")
    line = _one_line(err)
    assert code == 2 and "libeps_py.so (the firmware core) not found: build it with `cmake --preset" \
        " host && cmake --build --preset host`" in line and "or set EPS_PY_LIB=PATH" in line
    r = subprocess.run([sys.executable, "-m", "sat_tools.sim.cli", "-i", "virtual"],
                       capture_output=True, text=True, timeout=60,
                       env={**os.environ, "EPS_PY_LIB": str(tmp_path / "none.so")})
    assert r.returncode == 2 and r.stdout == ""
    assert "EPS_PY_LIB=" in _one_line(r.stderr)


def test_the_reader_gives_the_catalogue_s_sets(eps, tmp_path):
    """eps-sim's reader (through libeps_py.so) reads every tire of the catalogue to the integer
    set that params.load_tire() makes of it, and each key at the LSB of its row of the
    parameter table (data/sat_params.toml's si_per_lsb): one LSB is 1, half of one is refused."""
    from sat_tools.model import params
    for tire in params.builtin_tires():
        got = eps.read_tire(tire.source)
        assert tuple(getattr(got, s.field) for s in params.PARAMS) == tire.params.values()
    base = (CATALOGUE / "vi3.toml").read_text()
    for spec in params.PARAMS:
        if spec.minimum > 0 or spec.toml_key == "r_n_N":
            continue  # the value 1 LSB would break a required field: the ones 0 may take
        f = tmp_path / f"{spec.toml_key}.toml"
        lines = [ln for ln in base.splitlines() if not ln.startswith(spec.toml_key + " ")]
        f.write_text("\n".join(lines + [f"{spec.toml_key} = {spec.si_per_lsb!r}"]) + "\n")
        assert getattr(eps.read_tire(f), spec.field) == 1, spec.toml_key
        f.write_text("\n".join(lines + [f"{spec.toml_key} = {spec.si_per_lsb / 2!r}"]) + "\n")
        with pytest.raises(ValueError, match=f"{spec.toml_key}: .* is not a multiple of"):
            eps.read_tire(f)
    car = tmp_path / "car.toml"
    car.write_text(CAR)
    v = eps.read_vehicle(car)
    assert (v.mass_kg, v.cog_to_front_mm, v.cog_to_rear_mm, v.yaw_inertia_kg_m2, v.track_mm,
            v.cog_height_mm, v.rear_stiffness_N_per_rad) == (1500, 1200, 1500, 2500, 1550, 550,
                                                             160000)
    car.write_text("mass_kg = 1500\n")
    with pytest.raises(ValueError, match=r"car.toml: cog_to_front_m: missing"):
        eps.read_vehicle(car)


def test_tire_and_vehicle_give_the_core_its_estimator(eps, tmp_path):
    """With --tire and --vehicle the core estimates: after the pair that seeds it, SAT_GRIP has
    no_estimate 0; without them every SAT_GRIP has no_estimate 1 and confidence 0."""
    car = tmp_path / "car.toml"
    car.write_text(CAR)
    tx = proto.Sender()

    def grips(argv):
        args = cli.parser().parse_args(argv)
        core = eps.sim(cli.configure(eps, args))
        tire, vehicle = cli._grip_files(eps, args)
        if tire is not None:
            assert core.set_grip(tire, vehicle) == 0
        out = []
        for k in range(4):  # a steady left turn at 20 m/s, every 10 ms
            core.push(*tx.frame("SAT_VEHICLE_DYN", sample=k, speed=2000, yaw_rate=1146, ay=4000))
            core.push(*tx.frame("SAT_VEHICLE_STEER", sample=k, road_wheel_angle=2000,
                                aligning_torque=3000, ax=0))
            out += [proto.decode(fid, d) for fid, d in core.tick(10000 * k) if fid == proto.ID_GRIP]
        assert [g["sample"] for g in out] == [0, 1, 2, 3]
        return out

    with_files = grips(["--tire", str(CATALOGUE / "vi3.toml"), "--vehicle", str(car)])
    assert [g["no_estimate"] for g in with_files] == [1, 0, 0, 0]
    assert with_files[0]["mu_hat"] == 700  # the estimator starts at phi of the set, 0.7
    without = grips([])
    assert all(g["no_estimate"] == 1 and g["confidence"] == 0 and g["mu_hat"] == 0 for g in without)
