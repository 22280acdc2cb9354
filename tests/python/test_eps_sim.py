"""eps-sim's command line: --help, bad options, a missing interface or a kernel without
SocketCAN give exit 2 with a one-line message; with a vcan0 (e.g. under tests/hil/vcan-run)
it runs and stops cleanly on SIGTERM / SIGINT with exit 0."""
import os
import pathlib
import signal
import socket
import subprocess
import time

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
EPS_SIM = pathlib.Path(os.environ.get("EPS_SIM", ROOT / "build" / "host" / "firmware" / "eps-sim"))


def run(*args, timeout=10):
    if not EPS_SIM.exists():
        pytest.fail(f"{EPS_SIM} not built (cmake --build --preset host)")
    return subprocess.run([str(EPS_SIM), *args], capture_output=True, text=True, timeout=timeout)


def kernel_has_can() -> bool:
    try:
        socket.socket(socket.PF_CAN, socket.SOCK_RAW, socket.CAN_RAW).close()
        return True
    except OSError:
        return False


def has_interface(name: str) -> bool:
    return os.path.exists(f"/sys/class/net/{name}")


def one_line_error(r, *words):
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert r.stdout == ""
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("eps-sim: "), r.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_help_documents_every_option():
    r = run("--help")
    assert r.returncode == 0
    for opt in ("--can IFNAME", "--period-us", "--timeout-ms", "--max-per-tick",
                "--ramp-nm-per-s", "--xcp-ids CMD,RES", "--no-xcp", "SIGINT", "SIGTERM",
                "exit status"):
        assert opt in r.stdout, opt
    assert run("-h").returncode == 0


@pytest.mark.parametrize("args, words", [
    ((), ["--can IFNAME is required"]),
    (("--bogus",), ["unknown option '--bogus'"]),
    (("--can",), ["--can needs a value"]),
    (("--can", "vcan0", "--period-us", "abc"), ["--period-us", "'abc'"]),
    (("--can", "vcan0", "--period-us", "10"), ["--period-us", "'10'"]),
    (("--can", "vcan0", "--period-us=2000000"), ["--period-us", "'2000000'"]),
    # above the 100 ms of SAT_STATUS: refused (accepted before, then no status every 100 ms)
    (("--can", "vcan0", "--period-us", "100001"), ["--period-us", "'100001'", "100 ms"]),
    (("--can", "vcan0", "--period-us", "1000000"), ["--period-us", "'1000000'"]),
    (("--can", "vcan0", "--timeout-ms", "0"), ["--timeout-ms"]),
    (("--can", "vcan0", "--timeout-ms", "-5"), ["--timeout-ms"]),
    (("--can", "vcan0", "--max-per-tick", "0"), ["--max-per-tick"]),
    (("--can", "vcan0", "--max-per-tick", "16x"), ["--max-per-tick"]),
    (("--can", "vcan0", "--ramp-nm-per-s", ""), ["--ramp-nm-per-s"]),
    (("--can", "a_name_longer_than_15"), ["interface name", "for --can"]),
    (("--can=",), ["for --can", "1..15 characters"]),
    # getopt_long: names in full (its abbreviations refused), values missing or not allowed,
    # operands (eps-sim takes none)
    (("--ca", "vcan0"), ["unknown option '--ca'"]),
    (("--can", "vcan0", "--period=1000"), ["unknown option '--period=1000'"]),
    (("--can", "vcan0", "--timeout-ms"), ["--timeout-ms needs a value"]),
    (("--help=1",), ["--help takes no value"]),
    (("-x",), ["unknown option '-x'"]),
    (("--can", "vcan0", "foo"), ["unexpected argument 'foo'"]),
    (("--can", "vcan0", "--", "foo"), ["unexpected argument 'foo'"]),
    # --xcp-ids CMD,RES: two 11-bit identifiers, different, none of the protocol's; not with
    # --no-xcp
    (("--can", "vcan0", "--xcp-ids", "abc,0x7F1"), ["'abc,0x7F1' for --xcp-ids", "CMD,RES"]),
    (("--can", "vcan0", "--xcp-ids", "0x7F0"), ["'0x7F0' for --xcp-ids", "CMD,RES"]),
    (("--can", "vcan0", "--xcp-ids", "0x7F0,0x7F1,0x7F2"), ["for --xcp-ids", "CMD,RES"]),
    (("--can", "vcan0", "--xcp-ids=0x800,0x7F1"), ["'0x800,0x7F1' for --xcp-ids", "above 0x7FF"]),
    (("--can", "vcan0", "--xcp-ids", "0x7F0,2048"), ["for --xcp-ids", "above 0x7FF"]),
    (("--can", "vcan0", "--xcp-ids", "0x7F0,2032"), ["for --xcp-ids", "must be different"]),
    *[(("--can", "vcan0", "--xcp-ids", ids), ["for --xcp-ids", f"{bad} is an identifier of the protocol"])
      for bad in ("0x110", "0x111", "0x112", "0x120", "0x121")
      for ids in (f"{bad},0x7F1", f"0x7F0,{bad}")],
    (("--can", "vcan0", "--no-xcp", "--xcp-ids", "0x7E0,0x7E1"), ["--no-xcp and --xcp-ids"]),
    (("--can", "vcan0", "--xcp-ids", "0x7E0,0x7E1", "--no-xcp"), ["--no-xcp and --xcp-ids"]),
    (("--can", "vcan0", "--no-xcp=1"), ["--no-xcp takes no value"]),
    (("--can", "vcan0", "--xcp-ids"), ["--xcp-ids needs a value"]),
])
def test_bad_options(args, words):
    one_line_error(run(*args), *words)


def test_double_dash_ends_the_options():
    """`--` ends the options (getopt_long): what follows it is an operand (refused above);
    before it everything is parsed, so the run gets as far as opening the interface."""
    r = run("--can", "nosuchcan7", "--")
    one_line_error(r, "SocketCAN" if not kernel_has_can() else "no network interface 'nosuchcan7'")


def test_help_comes_first_only_in_order():
    """Options are read in order: --help before a bad option prints the usage (exit 0), after
    it the bad option's line (exit 2)."""
    r = run("--help", "--bogus")
    assert r.returncode == 0 and r.stdout.startswith("usage: eps-sim") and r.stderr == ""
    one_line_error(run("--bogus", "--help"), "unknown option '--bogus'")


def test_version_is_the_one_of_sat_h():
    """--version: one line "eps-sim MAJOR.MINOR.PATCH" with the numbers of lib/'s sat.h (the
    repository's version), exit 0, before anything after it; it takes no value."""
    import re
    header = (ROOT / "lib" / "include" / "sat" / "sat.h").read_text()
    version = ".".join(re.search(rf"^#define SAT_VERSION_{part} (\d+)$", header, re.M).group(1)
                       for part in ("MAJOR", "MINOR", "PATCH"))
    r = run("--version")
    assert (r.returncode, r.stdout, r.stderr) == (0, f"eps-sim {version}\n", "")
    assert run("--version", "--bogus").stdout == f"eps-sim {version}\n"
    assert "--version" in run("--help").stdout
    one_line_error(run("--version=1"), "--version takes no value")


def test_max_per_tick_limit_is_the_firmware_s():
    """--max-per-tick takes 1..EPS_MAX_PER_TICK_LIMIT (eps_loop.h), no more."""
    import re
    header = (ROOT / "firmware" / "include" / "eps" / "eps_loop.h").read_text()
    limit = int(re.search(r"#define EPS_MAX_PER_TICK_LIMIT (\d+)u", header).group(1))
    assert f"1..{limit};" in run("--help").stdout
    one_line_error(run("--can", "vcan0", "--max-per-tick", str(limit + 1)),
                   "--max-per-tick", f"1..{limit}")


def test_attach_measured_option():
    assert "--attach-measured SLOT" in run("--help").stdout  # always built (lib/ ships the table)
    one_line_error(run("--can", "vcan0", "--attach-measured", "16"), "--attach-measured")
    one_line_error(run("--can", "vcan0", "--attach-measured", "x"), "--attach-measured")


def test_help_prints_the_xcp_ids_as_the_default_only():
    """The XCP identifiers are configurable (--xcp-ids): --help names them once, as the
    default, not as fixed identifiers of the slave."""
    out = run("--help").stdout
    assert "(default 0x7F0/0x7F1)" in out
    assert out.count("0x7F0") == 1 and out.count("0x7F1") == 1, out


@pytest.mark.parametrize("xcp", [("--no-xcp",), ("--xcp-ids", "0x7E0,0x7E1"), ("--xcp-ids=100,101",)])
def test_xcp_options_accepted_up_to_the_interface(xcp):
    """Valid XCP options pass the parser: the run gets as far as opening the interface."""
    r = run("--can", "nosuchcan7", *xcp)
    one_line_error(r, "SocketCAN" if not kernel_has_can() else "no network interface 'nosuchcan7'")


def test_vcan0_here():
    """`eps-sim --can vcan0` on a machine without CAN (or without vcan0): one line, exit 2."""
    if kernel_has_can() and has_interface("vcan0"):
        pytest.skip("vcan0 exists here: see test_runs_and_stops_on_signal")
    r = run("--can", "vcan0")
    if kernel_has_can():
        one_line_error(r, "no network interface 'vcan0'")
    else:
        one_line_error(r, "SocketCAN", "PF_CAN")


def test_missing_interface():
    r = run("--can", "nosuchcan7")
    if kernel_has_can():
        one_line_error(r, "no network interface 'nosuchcan7'")
    else:
        one_line_error(r, "SocketCAN")


@pytest.mark.skipif(not (kernel_has_can() and has_interface("vcan0")), reason="needs vcan0")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_runs_and_stops_on_signal(sig):
    p = subprocess.Popen([str(EPS_SIM), "--can", "vcan0"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    time.sleep(0.5)
    assert p.poll() is None, p.stderr.read()
    p.send_signal(sig)
    out, err = p.communicate(timeout=5)
    assert p.returncode == 0, err
    assert "stopped after" in err


@pytest.mark.skipif(not (kernel_has_can() and has_interface("vcan0")), reason="needs vcan0")
@pytest.mark.parametrize("xcp, running, counters", [
    ((), "XCP on 0x7F0/0x7F1 (locked: no --xcp-secret)", True),
    (("--xcp-ids", "0x7E0,0x7E1"), "XCP on 0x7E0/0x7E1 (locked: no --xcp-secret)", True),
    (("--xcp-secret", "SECRET_FILE"), "XCP on 0x7F0/0x7F1 (seed & key: HMAC-SHA-256 of "
     "--xcp-secret)", True),
    (("--no-xcp",), "no XCP slave", False),
])
def test_start_and_stop_lines_name_the_xcp_slave(xcp, running, counters, tmp_path):
    """The start line names the slave's identifiers and whether it can unlock (or that there is
    none), the stop line ends with its counters only when there is one."""
    import re
    secret = tmp_path / "secret"
    secret.write_bytes(b"a secret of the test\n")
    xcp = tuple(str(secret) if a == "SECRET_FILE" else a for a in xcp)
    p = subprocess.Popen([str(EPS_SIM), "--can", "vcan0", *xcp], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    time.sleep(0.5)
    assert p.poll() is None, p.stderr.read()
    p.send_signal(signal.SIGTERM)
    out, err = p.communicate(timeout=5)
    assert p.returncode == 0, err
    start = [ln for ln in err.splitlines() if ln.startswith("eps-sim: running on vcan0")]
    stop = [ln for ln in err.splitlines() if ln.startswith("eps-sim: stopped after")]
    assert len(start) == 1 and start[0].endswith(f", {running}"), err
    assert len(stop) == 1, err
    assert ("xcp_cmds" in stop[0]) == counters, err
    last = "xcp_tx_refused" if counters else "activations"
    assert re.search(rf", {last} \d+$", stop[0]) is not None, err
