"""The double reference reproduces the paper's own numbers and derivations."""
import math

import numpy as np
import pytest

from sat_tools import reference as ref
from sat_tools.params import TireParams


def test_mtmax_eq12_paper(vi3, rhs):
    # "M_tmax 489.5 N·m (VI-3) and 979 N·m (RHS)" from K_t = 1.1, theta_A = 5 deg, Table 1
    assert ref.mtmax(vi3) == pytest.approx(489.5, abs=1e-9)
    assert ref.mtmax(rhs) == pytest.approx(979.0, abs=1e-9)
    assert float(ref.eq12_mtmax(1.1, 267.0, 5.0)) == pytest.approx(1.1 * float(ref.eq11_mtmax(267.0, 5.0)))


def test_derivation_8_to_11():
    # (8) with (9) and (10), at delta_Mtmax = theta_A, is (11): P a / 6 = (2C/a) theta a / 6
    rng = np.random.default_rng(1)
    for c, a, theta in rng.uniform([1, 0.01, 0.1], [1e5, 2.0, 45.0], size=(200, 3)):
        p = ref.eq9_lateral_force(ref.eq10_ks(c, a), theta)
        assert float(ref.eq8_mtmax_lateral(p, a)) == pytest.approx(float(ref.eq11_mtmax(c, theta)), rel=1e-12)
        assert float(ref.eq7_torque_lateral(p, a)) == pytest.approx(float(ref.eq8_mtmax_lateral(p, a)))


@pytest.mark.parametrize("tire", ["vi3", "rhs"])
def test_13_and_2_coincide_up_to_theta_a(tire, request):
    p = request.getfixturevalue(tire)
    d = np.linspace(0.0, p.theta_a, 5001)
    m0, _ = ref.model0_analytic(p, d)
    m1, _ = ref.model1_parabola(p, d)
    assert np.max(np.abs(m0 - m1)) <= 1e-12 * ref.mtmax(p)
    # and differ beyond it
    m0b, _ = ref.model0_analytic(p, 6.0)
    m1b, _ = ref.model1_parabola(p, 6.0)
    assert m0b > m1b


@pytest.mark.parametrize("tire", ["vi3", "rhs"])
def test_difference_at_6_deg_is_2_4_percent(tire, request):
    # the paper: "At delta = 6 degree the difference is 2.4 %" (of M_tmax) for both tires
    p = request.getfixturevalue(tire)
    m0, _ = ref.model0_analytic(p, 6.0)
    m1, _ = ref.model1_parabola(p, 6.0)
    assert round(100.0 * float(m0 - m1) / ref.mtmax(p), 1) == 2.4


@pytest.mark.parametrize("tire", ["vi3", "rhs"])
def test_zero_at_13_deg_and_peak_at_theta_a(tire, request):
    p = request.getfixturevalue(tire)
    m, oor = ref.model0_analytic(p, np.array([12.999, 13.0, 13.001, 5.0]))
    assert m[0] > 0 and m[1] == 0.0 and m[2] == 0.0
    assert list(oor) == [False, False, True, False]
    assert m[3] == pytest.approx(ref.mtmax(p))
    d = np.linspace(0, 14, 14001)
    assert d[np.argmax(ref.model0_analytic(p, d)[0])] == pytest.approx(5.0)


def test_model_rules_symmetry_and_clamp(vi3):
    d = np.arange(-40000, 40001) / 1000.0
    for model in (ref.model0_analytic, ref.model1_parabola, ref.model2_smiley_horne):
        m, oor = model(vi3, d)
        assert np.array_equal(m, -m[::-1])
        assert np.array_equal(oor, oor[::-1])
    m1, oor1 = ref.model1_parabola(vi3, np.array([6.0, 6.001, 30.0]))
    assert list(oor1) == [False, True, True]
    assert m1[1] == m1[2] == pytest.approx(ref.mtmax(vi3) * (2.4 - 1.44))


def test_smiley_horne_paper_vi3(vi3):
    # (3)-(5) on VI-3 with a = 0.225 m: maximum near 3.98 deg (0.5 phi R_N / k), value (6),
    # zero near 23.29 deg
    k = ref.smiley_horne_kbo(vi3)
    assert k == pytest.approx(2 * 267.0 / 0.225)
    d = np.linspace(0, 30, 300001)
    m = ref.eq3_5_smiley_horne(d, vi3.a, k, vi3.phi, vi3.r_n)
    assert d[np.argmax(m)] == pytest.approx(0.5 * vi3.phi * vi3.r_n / k, abs=1e-4)
    assert d[np.argmax(m)] == pytest.approx(3.98, abs=0.005)
    assert np.max(m) == pytest.approx(ref.eq6_mtmax_smiley_horne(vi3.a, vi3.phi, vi3.r_n), rel=1e-9)
    assert ref.model2_range_deg(vi3) == pytest.approx(23.29, abs=0.005)
    assert float(ref.eq5_smiley_horne(ref.model2_range_deg(vi3), vi3.a, k, vi3.phi, vi3.r_n)) == pytest.approx(0, abs=1e-9)


def test_smiley_horne_zones_join(vi3):
    k = ref.smiley_horne_kbo(vi3)
    for u, lo, hi in ((ref.SH_U1, ref.eq3_smiley_horne, ref.eq4_smiley_horne),
                      (ref.SH_U2, ref.eq4_smiley_horne, ref.eq5_smiley_horne)):
        d = u * vi3.phi * vi3.r_n / k
        a = lo(d, vi3.a, k) if lo is ref.eq3_smiley_horne else lo(d, vi3.a, k, vi3.phi, vi3.r_n)
        b = hi(d, vi3.a, k, vi3.phi, vi3.r_n)
        assert float(a) == pytest.approx(float(b), rel=1e-12)


def test_smiley_horne_needs_a_and_rn(rhs):
    with pytest.raises(ref.NotAvailable):
        ref.model2_smiley_horne(rhs, 1.0)


def test_litvinov_eq1():
    assert float(ref.eq1_mtmax_litvinov(27000.0, 0.015)) == pytest.approx(405.0)
    assert float(ref.eq1_mtmax_litvinov(27000.0, 0.0225)) == pytest.approx(607.5)
    for bad in (0.0149, 0.0226):
        with pytest.raises(ValueError):
            ref.eq1_mtmax_litvinov(27000.0, bad)


def test_eq6_and_eq10_values(vi3):
    assert ref.eq6_mtmax_smiley_horne(0.225, 0.7, 27000) == pytest.approx(510.3)
    assert ref.eq10_ks(267.0, 0.225) == pytest.approx(2373.3333333)
    assert math.isclose(vi3.a, 0.225)
