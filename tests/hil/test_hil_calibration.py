"""The calibration round trip on eps-sim over vcan0: bench points of a tire the ECU does not
hold (generated from known parameters with seeded noise) -> `sat-fit` -> its catalogue file ->
`sat-host config write` into a free set -> `sat-host sweep --bench-csv` at the bench slips ->
the answers' residuals against the bench points.

What is asserted, and why it holds:
- the fit recovers the truth within test_fit's tolerances (0.05 deg, 1 % of K_t);
- the ECU holds exactly the catalogue file's values (read back over SAT_PARAM_WRITE);
- every answer matches the reference of those values by the sweep's acceptance rule;
- the residuals RMS(answer - bench) are those of the reference within the largest answer
  error the sweep measured (the triangle inequality of the RMS norm), and stay within 1.5
  sigma of the noise: the ECU answers with the fitted tire.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from hilsim import sat_host
from sat_tools.fit import cli as fit_cli
from sat_tools.model import reference as ref
from sat_tools.model.params import TireParams, load_tire
from sat_tools.spec import can as proto

# a tire unlike the built-in sets: C_theta 300 N·m/deg, theta_A 4.2 deg, theta_B 11.5 deg,
# K_t 1.25, phi 0.7
TRUTH = TireParams(300_000, 4_200, 11_500, 12_500, 0, 7_000, 0)
NOISE_NM = 2.0
SET = 6


def _bench(path):
    slip = np.round(np.arange(57) * 0.25, 3)  # 0..14 deg
    torque = ref.model0_analytic(TRUTH, slip)[0]
    torque = torque + np.random.default_rng(20261216).normal(0.0, NOISE_NM, slip.size)
    torque[0] = 0.0
    path.write_text("# synthetic bench points: model 0 of TRUTH + noise\nslip_deg,torque_Nm\n"
                    + "".join(f"{s:.3f},{t:.4f}\n" for s, t in zip(slip, torque, strict=True)))
    return slip, torque


def _residual_row(stdout: str, st: int, model: int) -> tuple[int, float, float]:
    """(points, RMS, max) of the bench table's row of (set, model)."""
    head = stdout.index("against the bench data of ")
    for line in stdout[head:].splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 6 and cells[0] == str(st) and cells[1].split()[0] == str(model):
            return int(cells[2]), float(cells[3]), float(cells[4])
    raise AssertionError(f"no bench row for set {st} model {model}:\n{stdout}")


# two sat-host processes (~12 s of imports each in the TCG VM, more under load) and a fit
@pytest.mark.timeout(600)
def test_fit_config_write_sweep_round_trip(start_sim, tmp_path):
    sim = start_sim()
    bench = tmp_path / "bench.csv"
    slip, torque = _bench(bench)
    toml = tmp_path / "fitted.toml"
    rc = fit_cli.main([str(bench), "--c-theta", "300", "--phi", "0.7", "-o", str(toml),
                   "--slot", str(SET), "--name", "round trip"])
    assert rc == 0
    tire = load_tire(toml)
    assert abs(tire.params.theta_a - TRUTH.theta_a) <= 0.05
    assert abs(tire.params.theta_b - TRUTH.theta_b) <= 0.05
    assert abs(tire.params.k_t - TRUTH.k_t) <= 0.01 * TRUTH.k_t

    r = sat_host("config", "write", "--set", str(SET), "--tire", str(toml))
    assert r.returncode == 0, r.stdout + r.stderr
    assert "commit: OK" in r.stdout
    sim.drain()  # the status frames of the subprocess's run, which read_set would decode first
    assert sim.ecu.read_set(SET) == tire.params

    out = tmp_path / "sweep"
    r = sat_host("sweep", "--set", str(SET), "--model", "0", "1", "--bench-csv", str(bench),
                 "--out", str(out), "--no-plot")
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "mismatches: 0" in r.stdout and "missing 0" in r.stdout

    rows = [ln.split(",") for ln in (out / "sweep.csv").read_text().splitlines()[1:]]
    for model in (0, 1):
        n, rms, mx = _residual_row(r.stdout, SET, model)
        assert n == slip.size
        curve = (ref.model0_analytic if model == 0 else ref.model1_parabola)(tire.params, slip)[0]
        ref_rms = math.sqrt(float(np.mean((curve - torque) ** 2)))
        max_err_Nm = max(float(c[9]) for c in rows if c[1] == str(model)) * proto.TORQUE_LSB_NM
        assert abs(rms - ref_rms) <= max_err_Nm + 5e-5, (model, rms, ref_rms)  # + rounding
        assert mx >= rms
    n, rms0, _ = _residual_row(r.stdout, SET, 0)
    assert rms0 <= 1.5 * NOISE_NM
