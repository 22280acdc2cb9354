"""The double reference reproduces the paper's own numbers and derivations.

Every expected value is worked out by hand from the paper's formula and inputs (the
arithmetic is in the comment next to it): Table 1 and the text give C_theta = 267.0 N·m/deg
(VI-3) and 534.0 N·m/deg (RHS), G_w = R_N = 27.0 kN and 53.4 kN, K_t = 1.1, theta_A = 5 deg,
theta_B = 13 deg, phi = 0.7; the contact length a = 0.225 m of VI-3 follows from the paper's
23.29 deg (see test_builtin_sets_are_the_papers_inputs). Shorthands used below, for VI-3:
  phi R_N = 0.7 * 27000 = 18900 N
  k = k_s = k_bo (10) = 2 * 267 / 0.225 = 7120/3 = 2373.333 N/deg
  M_tmax (12) = 1.1 * 267 * 5 / 3 = 489.5 N·m  (RHS: 1.1 * 534 * 5 / 3 = 979 N·m)
"""
import math

import numpy as np
import pytest

from sat_tools.model import reference as ref

A_VI3 = 0.225          # m
K_VI3 = 2 * 267 / 0.225  # (10), N/deg
PHI_RN_VI3 = 0.7 * 27000  # N


def test_builtin_sets_are_the_papers_inputs(vi3, rhs):
    for p, c_theta, r_n in ((vi3, 267.0, 27000), (rhs, 534.0, 53400)):  # Table 1
        assert (p.c_theta, p.theta_a, p.theta_b, p.k_t, p.phi, p.r_n) == pytest.approx(
            (c_theta, 5.0, 13.0, 1.1, 0.7, r_n), abs=1e-12)
    # the paper gives no a; (3)-(5) reach zero at 23.29 deg, where u = k delta / (phi R_N)
    # = 2.925 with k = 2 C_theta / a: a = 23.29 * 2 * 267 / (2.925 * 18900) = 0.224969 m,
    # written 0.225 m; RHS has none (0 = unknown)
    assert 23.29 * 2 * 267 / (2.925 * 0.7 * 27000) == pytest.approx(0.224969, abs=1e-6)
    assert vi3.a == pytest.approx(0.225, abs=1e-12) and rhs.contact_len_e4_m == 0


def test_eq1_litvinov():
    # (1) M_tmax = (0.015...0.0225) G_w: 0.015 * 27000 = 405, 0.0225 * 27000 = 607.5 N·m;
    # RHS: 0.015 * 53400 = 801, 0.0225 * 53400 = 1201.5 N·m
    assert float(ref.eq1_mtmax_litvinov(27000.0, 0.015)) == pytest.approx(405.0, abs=1e-9)
    assert float(ref.eq1_mtmax_litvinov(27000.0, 0.0225)) == pytest.approx(607.5, abs=1e-9)
    assert float(ref.eq1_mtmax_litvinov(53400.0, 0.015)) == pytest.approx(801.0, abs=1e-9)
    assert float(ref.eq1_mtmax_litvinov(53400.0, 0.0225)) == pytest.approx(1201.5, abs=1e-9)
    for bad in (0.0149, 0.0226):
        with pytest.raises(ValueError):
            ref.eq1_mtmax_litvinov(27000.0, bad)


@pytest.mark.parametrize("delta,want", [
    (2.5, 367.125),   # x = 2.5/5 = 0.5: 489.5 * (2 * 0.5 - 0.25) = 489.5 * 0.75
    (1.8, 289.0008),  # x = 0.36: 489.5 * (0.72 - 0.1296) = 489.5 * 0.5904
    (5.0, 489.5),     # x = 1: the maximum, 489.5 * (2 - 1)
    (6.0, 469.92),    # x = 1.2: 489.5 * (2.4 - 1.44) = 489.5 * 0.96
])
def test_eq2_parabola(delta, want):
    # (2) M_t = M_tmax (2 x - x^2), x = delta / delta_Mtmax, VI-3: M_tmax 489.5, delta_Mtmax 5
    assert float(ref.eq2_parabola(delta, 489.5, 5.0)) == pytest.approx(want, abs=1e-9)


def test_eq3_to_eq5_smiley_horne_vi3():
    k, a, phi_rn = K_VI3, A_VI3, PHI_RN_VI3
    # (3) at 0.5 deg (u = 2373.333 * 0.5 / 18900 = 0.0628 <= 0.1):
    #     0.4 * 0.225 * 2373.333 * 0.5 = 0.09 * 1186.667 = 106.8 N·m
    assert float(ref.eq3_smiley_horne(0.5, a, k)) == pytest.approx(106.8, abs=1e-9)
    # (4) at 2 deg (u = 4746.667 / 18900 = 0.2511): k delta = 4746.667 N,
    #     (k delta)^2 / (phi R_N) = 1192.108 N: 0.1125 * (4746.667 - 1192.108 - 0.01 * 18900)
    #     = 0.1125 * 3365.559 = 378.6253 N·m
    assert float(ref.eq4_smiley_horne(2.0, a, k, 0.7, 27000)) == pytest.approx(378.6253, abs=1e-4)
    # (5) at 10 deg (u = 23733.33 / 18900 = 1.2557 >= 0.55):
    #     0.1125 * (0.2925 * 18900 - 0.1 * 23733.33) = 0.1125 * (5528.25 - 2373.333)
    #     = 0.1125 * 3154.9167 = 354.928125 N·m
    assert float(ref.eq5_smiley_horne(10.0, a, k, 0.7, 27000)) == pytest.approx(354.928125, abs=1e-9)
    # joined by zones, the same three numbers
    got = ref.eq3_5_smiley_horne(np.array([0.5, 2.0, 10.0]), a, k, 0.7, 27000)
    assert got == pytest.approx([106.8, 378.6253, 354.928125], abs=1e-4)
    assert phi_rn == pytest.approx(18900.0)


def test_eq6_and_eq10_values():
    # (6) 0.12 * 0.225 * 0.7 * 27000 = 0.027 * 18900 = 510.3 N·m
    assert ref.eq6_mtmax_smiley_horne(0.225, 0.7, 27000) == pytest.approx(510.3, abs=1e-9)
    # (10) 2 * 267 / 0.225 = 2373.333 N/deg
    assert ref.eq10_ks(267.0, 0.225) == pytest.approx(2373.3333333, abs=1e-6)


def test_eq7_to_eq9_lateral_force_vi3():
    # (9) P = k_s delta, linear for delta <= theta_A, with k_s (10) = 2373.333 N/deg:
    #     at delta_Mtmax = theta_A = 5 deg: 2373.333 * 5 = 11866.667 N; at 2 deg: 4746.667 N
    assert float(ref.eq9_lateral_force(K_VI3, 5.0)) == pytest.approx(11866.6667, abs=1e-3)
    assert float(ref.eq9_lateral_force(K_VI3, 2.0)) == pytest.approx(4746.6667, abs=1e-3)
    # (7) M_t = P_s a / 6 at 2 deg: 4746.667 * 0.225 / 6 = 1068.0 / 6 = 178.0 N·m
    assert float(ref.eq7_torque_lateral(4746.6666667, 0.225)) == pytest.approx(178.0, abs=1e-6)
    # (8) M_tmax = P_Mtmax a / 6: 11866.667 * 0.225 / 6 = 2670.0 / 6 = 445.0 N·m, which is
    #     (11) 267 * 5 / 3 = 445.0 N·m: the paper's derivation of (11) from (8)-(10)
    assert float(ref.eq8_mtmax_lateral(11866.6666667, 0.225)) == pytest.approx(445.0, abs=1e-6)


def test_eq11_and_eq12_mtmax(vi3, rhs):
    # (11) C_theta theta_A / 3: 267 * 5 / 3 = 445.0, 534 * 5 / 3 = 890.0 N·m
    assert float(ref.eq11_mtmax(267.0, 5.0)) == pytest.approx(445.0, abs=1e-9)
    assert float(ref.eq11_mtmax(534.0, 5.0)) == pytest.approx(890.0, abs=1e-9)
    # (12) K_t C_theta theta_A / 3: 1.1 * 445 = 489.5, 1.1 * 890 = 979.0 N·m
    assert float(ref.eq12_mtmax(1.1, 267.0, 5.0)) == pytest.approx(489.5, abs=1e-9)
    assert float(ref.eq12_mtmax(1.1, 534.0, 5.0)) == pytest.approx(979.0, abs=1e-9)
    assert ref.mtmax(vi3) == pytest.approx(489.5, abs=1e-9)
    assert ref.mtmax(rhs) == pytest.approx(979.0, abs=1e-9)


@pytest.mark.parametrize("delta,want", [
    (1.0, 176.22),     # (13): 489.5 * (1 - (1/5 - 1)^2) = 489.5 * (1 - 0.64) = 489.5 * 0.36
    (2.5, 367.125),    # (13): 489.5 * (1 - (0.5 - 1)^2) = 489.5 * 0.75
    (5.0, 489.5),      # (13) at theta_A: M_tmax
    (6.0, 481.8515625),  # (14): 489.5 * (1 - ((6 - 5)/(13 - 5))^2) = 489.5 * 63/64
    (9.0, 367.125),    # (14): 489.5 * (1 - (4/8)^2) = 489.5 * 0.75
    (13.0, 0.0),       # (14) at theta_B: 489.5 * (1 - 1)
])
def test_eq13_eq14_vi3(delta, want):
    fn = (lambda d: ref.eq13(d, 489.5, 5.0)) if delta <= 5.0 else (lambda d: ref.eq14(d, 489.5, 5.0, 13.0))
    assert float(fn(delta)) == pytest.approx(want, abs=1e-9)


def test_derivation_8_to_11():
    # (8) with (9) and (10), at delta_Mtmax = theta_A, is (11): P a / 6 = (2C/a) theta a / 6
    # = C theta / 3 (different expressions of the reference, for any inputs)
    rng = np.random.default_rng(1)
    for c, a, theta in rng.uniform([1, 0.01, 0.1], [1e5, 2.0, 45.0], size=(200, 3)):
        p = ref.eq9_lateral_force(ref.eq10_ks(c, a), theta)
        assert float(ref.eq8_mtmax_lateral(p, a)) == pytest.approx(float(ref.eq11_mtmax(c, theta)), rel=1e-12)


@pytest.mark.parametrize("tire", ["vi3", "rhs"])
def test_13_and_2_coincide_up_to_theta_a(tire, request):
    # the paper: "In the slip angle range from 0 to 5 degrees, the values ... completely
    # coincide": 1 - (x - 1)^2 = 2x - x^2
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
    # the paper: "At delta = 6 degree the difference is 2.4 %" (of M_tmax) for both tires:
    # (14) 1 - (1/8)^2 = 0.984375, (2) 2 * 1.2 - 1.2^2 = 0.96: 0.024375 M_tmax
    p = request.getfixturevalue(tire)
    m0, _ = ref.model0_analytic(p, 6.0)
    m1, _ = ref.model1_parabola(p, 6.0)
    assert float(m0 - m1) / ref.mtmax(p) == pytest.approx(0.024375, abs=1e-12)
    assert round(100.0 * float(m0 - m1) / ref.mtmax(p), 1) == 2.4


@pytest.mark.parametrize("tire,m_tmax", [("vi3", 489.5), ("rhs", 979.0)])
def test_zero_at_13_deg_and_peak_at_theta_a(tire, m_tmax, request):
    # M_tmax (12): 1.1 * 267 * 5 / 3 = 489.5, 1.1 * 534 * 5 / 3 = 979 N·m, at theta_A = 5 deg;
    # (14) at 12.999 deg: M_tmax * (1 - (7.999/8)^2) = M_tmax * 2.4998e-4 > 0
    p = request.getfixturevalue(tire)
    m, oor = ref.model0_analytic(p, np.array([12.999, 13.0, 13.001, 5.0]))
    assert m[0] == pytest.approx(m_tmax * (1 - (7.999 / 8) ** 2), rel=1e-9) and m[0] > 0
    assert m[1] == 0.0 and m[2] == 0.0
    assert list(oor) == [False, False, True, False]
    assert m[3] == pytest.approx(m_tmax, abs=1e-9)
    d = np.linspace(0, 14, 14001)
    assert d[np.argmax(ref.model0_analytic(p, d)[0])] == pytest.approx(5.0)


def test_model_rules_symmetry_and_clamp(vi3):
    d = np.arange(-40000, 40001) / 1000.0
    for model in (ref.model0_analytic, ref.model1_parabola, ref.model2_smiley_horne):
        m, oor = model(vi3, d)
        assert np.array_equal(m, -m[::-1])
        assert np.array_equal(oor, oor[::-1])
    # model 1 ends at 1.2 theta_A = 6 deg: (2) there, 489.5 * 0.96 = 469.92 N·m, also beyond
    m1, oor1 = ref.model1_parabola(vi3, np.array([6.0, 6.001, 30.0, -30.0]))
    assert list(oor1) == [False, True, True, True]
    assert list(m1) == pytest.approx([469.92, 469.92, 469.92, -469.92], abs=1e-9)
    # model 0 beyond theta_B and model 2 beyond the zero of (5): 0 with the flag
    m0, oor0 = ref.model0_analytic(vi3, np.array([2.5, -2.5, 14.0]))
    assert list(m0) == pytest.approx([367.125, -367.125, 0.0], abs=1e-9)
    assert list(oor0) == [False, False, True]
    m2, oor2 = ref.model2_smiley_horne(vi3, np.array([-10.0, 30.0]))
    assert list(m2) == pytest.approx([-354.928125, 0.0], abs=1e-6) and list(oor2) == [False, True]


def test_smiley_horne_paper_vi3(vi3):
    k = ref.smiley_horne_kbo(vi3)
    assert k == pytest.approx(7120 / 3, abs=1e-9)  # (10) 2 * 267 / 0.225
    d = np.linspace(0, 30, 300001)
    m = ref.eq3_5_smiley_horne(d, vi3.a, k, vi3.phi, vi3.r_n)
    # (4) is largest where d/d(k delta) [k delta (1 - k delta / (phi R_N))] = 0, k delta =
    # phi R_N / 2: delta = 18900 / 2 / 2373.333 = 3.9817 deg (the paper: "4 degree"), and
    # the value there is 0.225/2 * (18900/4 - 0.01 * 18900) = 0.1125 * 4536 = 510.3 N·m = (6)
    assert d[np.argmax(m)] == pytest.approx(3.9817, abs=1e-4)
    assert np.max(m) == pytest.approx(510.3, rel=1e-9)
    # zero of (5): 0.2925 phi R_N = 0.1 k delta, delta = 2.925 * 18900 / 2373.333
    # = 23.2932 deg (the paper: "23.29 degree")
    assert ref.model2_range_deg(vi3) == pytest.approx(23.2932, abs=1e-4)
    assert round(ref.model2_range_deg(vi3), 2) == 23.29
    assert float(ref.eq5_smiley_horne(23.2932, vi3.a, k, vi3.phi, vi3.r_n)) == pytest.approx(0, abs=1e-3)


def test_smiley_horne_zones_join(vi3):
    # at u = 0.1: (3) 0.4 a (0.1 phi R_N) = 0.04 a phi R_N, (4) a/2 (0.1 * 0.9 - 0.01) phi R_N
    # = 0.04 a phi R_N: 0.04 * 0.225 * 18900 = 170.1 N·m; at u = 0.55: (4) a/2 (0.55 * 0.45
    # - 0.01) phi R_N = (5) a/2 (0.2925 - 0.055) phi R_N = 0.1125 * 0.2375 * 18900 = 504.984375 N·m
    k = ref.smiley_horne_kbo(vi3)
    for u, lo, hi, want in ((ref.SH_U1, ref.eq3_smiley_horne, ref.eq4_smiley_horne, 170.1),
                            (ref.SH_U2, ref.eq4_smiley_horne, ref.eq5_smiley_horne, 504.984375)):
        d = u * vi3.phi * vi3.r_n / k
        a = lo(d, vi3.a, k) if lo is ref.eq3_smiley_horne else lo(d, vi3.a, k, vi3.phi, vi3.r_n)
        b = hi(d, vi3.a, k, vi3.phi, vi3.r_n)
        assert float(a) == pytest.approx(want, abs=1e-9)
        assert float(b) == pytest.approx(want, abs=1e-9)


def test_smiley_horne_needs_a_and_rn(rhs):
    with pytest.raises(ref.NotAvailable):
        ref.model2_smiley_horne(rhs, 1.0)
    assert math.isclose(rhs.c_theta, 534.0)
