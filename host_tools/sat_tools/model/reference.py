"""The double-precision reference of every equation of the paper, (1)-(14).

Units are the paper's: slip angle delta and the angles theta in deg, C_theta in N·m/deg,
a in m, R_N = G_w and forces in N, k_s = k_bo in N/deg, torque in N·m. Every function works
on Python floats and on numpy arrays alike (element-wise). This module is the one reference
that the fixed-point C code, the lookup tables and the ECU's CAN answers are compared to.

The `model*` functions add the rules of CAN protocol v1 (Models section): M(-delta) =
-M(delta), closed validity ranges, and beyond the range the value at its end with the
out-of-range flag set.
"""
from __future__ import annotations

import numpy as np

from .params import TireParams

LITVINOV_COEF_MIN = 0.015
LITVINOV_COEF_MAX = 0.0225
# (3)-(5): boundaries of the zones in u = k_bo * delta / (phi * R_N), and the zero of (5)
SH_U1 = 0.1
SH_U2 = 0.55
SH_U_ZERO = 0.2925 / 0.1  # 2.925
# (2) is used up to 20 % beyond delta_Mtmax (the paper's own range)
PARABOLA_RANGE = 1.2


class NotAvailable(ValueError):
    """The model needs a parameter that the set does not have (protocol result 3)."""


# --- the paper's equations ------------------------------------------------------------------

def eq1_mtmax_litvinov(g_w, coef=LITVINOV_COEF_MIN):
    """(1) M_tmax = (0.015...0.0225) * G_w."""
    if not LITVINOV_COEF_MIN - 1e-15 <= coef <= LITVINOV_COEF_MAX + 1e-15:  # decimal inputs
        raise ValueError(f"(1): coefficient {coef} outside 0.015..0.0225")
    return coef * np.asarray(g_w, dtype=float)


def eq2_parabola(delta, mtmax, delta_mtmax):
    """(2) M_t / M_tmax = 2 x - x^2, x = delta / delta_Mtmax."""
    x = np.asarray(delta, dtype=float) / delta_mtmax
    return mtmax * (2.0 * x - x * x)


def eq3_smiley_horne(delta, a, k_bo):
    """(3) M = 0.4 a k_bo delta, for u <= 0.1."""
    return 0.4 * a * k_bo * np.asarray(delta, dtype=float)


def eq4_smiley_horne(delta, a, k_bo, phi, r_n):
    """(4) M = a/2 [k_bo delta (1 - k_bo delta / (phi R_N)) - 0.01 phi R_N], 0.1 <= u <= 0.55."""
    kd = k_bo * np.asarray(delta, dtype=float)
    return a / 2.0 * (kd * (1.0 - kd / (phi * r_n)) - 0.01 * phi * r_n)


def eq5_smiley_horne(delta, a, k_bo, phi, r_n):
    """(5) M = a/2 [0.2925 phi R_N - 0.1 k_bo delta], u >= 0.55."""
    return a / 2.0 * (0.2925 * phi * r_n - 0.1 * k_bo * np.asarray(delta, dtype=float))


def eq3_5_smiley_horne(delta, a, k_bo, phi, r_n):
    """(3)-(5) joined by their zones in u = k_bo delta / (phi R_N) (delta >= 0)."""
    delta = np.asarray(delta, dtype=float)
    u = k_bo * delta / (phi * r_n)
    return np.where(u <= SH_U1, eq3_smiley_horne(delta, a, k_bo),
                    np.where(u <= SH_U2, eq4_smiley_horne(delta, a, k_bo, phi, r_n),
                             eq5_smiley_horne(delta, a, k_bo, phi, r_n)))


def eq6_mtmax_smiley_horne(a, phi, r_n):
    """(6) M_tmax = 0.12 a phi R_N."""
    return 0.12 * a * phi * r_n


def eq7_torque_lateral(p_s, a):
    """(7) M_t = P_s a / 6 (triangular lateral-force diagram)."""
    return np.asarray(p_s, dtype=float) * a / 6.0


def eq8_mtmax_lateral(p_mtmax, a):
    """(8) M_tmax = P_Mtmax a / 6."""
    return np.asarray(p_mtmax, dtype=float) * a / 6.0


def eq9_lateral_force(k_s, delta_mtmax):
    """(9) P_Mtmax = k_s delta_Mtmax."""
    return k_s * np.asarray(delta_mtmax, dtype=float)


def eq10_ks(c_theta, a):
    """(10) k_s = 2 C_theta / a, N/deg."""
    return 2.0 * c_theta / a


def eq11_mtmax(c_theta, theta_a):
    """(11) M_tmax = C_theta theta_A / 3."""
    return c_theta * np.asarray(theta_a, dtype=float) / 3.0


def eq12_mtmax(k_t, c_theta, theta_a):
    """(12) M_tmax = K_t C_theta theta_A / 3."""
    return k_t * c_theta * np.asarray(theta_a, dtype=float) / 3.0


def eq13(delta, mtmax, theta_a):
    """(13) M = M_tmax [1 - (delta / theta_A - 1)^2], 0 < delta <= theta_A."""
    x = np.asarray(delta, dtype=float) / theta_a - 1.0
    return mtmax * (1.0 - x * x)


def eq14(delta, mtmax, theta_a, theta_b):
    """(14) M = M_tmax [1 - ((delta - theta_A) / (theta_B - theta_A))^2], theta_A < delta <= theta_B."""
    x = (np.asarray(delta, dtype=float) - theta_a) / (theta_b - theta_a)
    return mtmax * (1.0 - x * x)


# --- the models of CAN protocol v1, with its symmetry and range rules -----------------------

def _odd_clamped(slip_deg, end_deg, curve):
    """Applies M(-d) = -M(d) and 'beyond the closed range [0, end]: the value at end'."""
    slip = np.asarray(slip_deg, dtype=float)
    mag = np.abs(slip)
    out_of_range = mag > end_deg
    torque = np.sign(slip) * curve(np.minimum(mag, end_deg))
    return torque, out_of_range


def mtmax(p: TireParams):
    """M_tmax of a set by (12), N·m."""
    return float(eq12_mtmax(p.k_t, p.c_theta, p.theta_a))


def model0_analytic(p: TireParams, slip_deg):
    """Model 0: (13) on [0, theta_A], (14) on (theta_A, theta_B]; -> (torque N·m, out_of_range)."""
    m = mtmax(p)
    return _odd_clamped(slip_deg, p.theta_b, lambda d: np.where(
        d <= p.theta_a, eq13(d, m, p.theta_a), eq14(d, m, p.theta_a, p.theta_b)))


def model1_range_deg(p: TireParams) -> float:
    return PARABOLA_RANGE * p.theta_a


def model1_parabola(p: TireParams, slip_deg):
    """Model 1: (2) with M_tmax by (12) and delta_Mtmax = theta_A, range [0, 1.2 theta_A]."""
    m = mtmax(p)
    return _odd_clamped(slip_deg, model1_range_deg(p), lambda d: eq2_parabola(d, m, p.theta_a))


def smiley_horne_kbo(p: TireParams) -> float:
    """k_bo = k_s by (10), N/deg; raises NotAvailable without a or R_N."""
    if p.contact_len_e4_m == 0 or p.r_n_N == 0:
        raise NotAvailable("Smiley-Horne (3)-(5) needs the contact length a and the load R_N")
    return float(eq10_ks(p.c_theta, p.a))


def model2_range_deg(p: TireParams) -> float:
    """The slip angle where (5) reaches zero: u = 2.925."""
    return SH_U_ZERO * p.phi * p.r_n / smiley_horne_kbo(p)


def model2_smiley_horne(p: TireParams, slip_deg):
    """Model 2: (3)-(5) with k_bo = 2 C_theta / a, range up to the zero of (5)."""
    k = smiley_horne_kbo(p)
    return _odd_clamped(slip_deg, model2_range_deg(p),
                        lambda d: eq3_5_smiley_horne(d, p.a, k, p.phi, p.r_n))


def model3_measured(slip_mdeg_points, torque_mNm_points, slip_deg):
    """Model 3: measured bench points (slip 0..max mdeg, torque mN·m, as read by
    bench_csv.read_measured_csv), linear between points, odd, clamped beyond the last point
    with the out-of-range flag; -> (torque N·m, out_of_range)."""
    xs = np.asarray(slip_mdeg_points, dtype=float) / 1000.0
    ys = np.asarray(torque_mNm_points, dtype=float) / 1000.0
    return _odd_clamped(slip_deg, float(xs[-1]), lambda d: np.interp(d, xs, ys))
