"""How far the board's outputs may stray from the controller FMU's when
both are fed the same measurements: a first-order bound, the worst case of
every rounding aligned over the whole run (docs/firmware.md derives it).

Both compute the same IEEE double arithmetic in the same order (no fused
multiply-add on either side, the same tanh, correctly rounded square roots),
so with no transcendental in the law they agree bit for bit (reference 0 and
2: the bound is 0). With the paper's reference (1) the seed is exp, sin and
cos, which glibc (the FMU) and libm (the firmware) each round to within
1 ulp, so 2 ulp apart; the difference is fed forward from the reference
through U, σ̂ and the command filter to the attitude loop and the allocation,
never back (both see the same measurement).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

#: the unit roundoff of a double: ulp(x) <= 2 U |x|
U = 2.0**-53
#: glibc's and libm's exp, sin, cos of a value of magnitude <= 1: 2 ulp apart
TRANSCENDENTAL = 4 * U
#: max_x x sech²(x): the steepest d(x tanh x)/dx is 1 plus this
X_SECH2_MAX = 0.4477
#: headroom over the L1 norms of the continuous filter for its RK4 stages,
#: and over the attitude loop's leading terms for the neglected products
FILTER_MARGIN, ATTITUDE_MARGIN = 1.1, 2.0


def ulp(x: float) -> float:
    return 2 * U * abs(x)


def reference_seed(stop: float) -> tuple[float, float, float]:
    """|δp_c|, |δv_c|, |δa_c| of the paper's reference over [0, stop]: each
    coefficient times the transcendentals' 2 ulp, plus 3 roundings of the
    largest value (sec. 4's lift 10(1 - e^-0.3t) and figure-eight
    20(1 - cos wt), 10 sin 2wt, w = 2π/23)."""
    w = 2 * math.pi / 23
    p_max = 40.0 if stop > 10 else 10.0
    dp = max(20, 2 * 10 * 2, 10) * TRANSCENDENTAL + 3 * ulp(p_max)
    dv = max(20 * w, 20 * w * 4, 3) * TRANSCENDENTAL + 3 * ulp(20 * w)
    da = max(20 * w * w, 40 * w * w * 4, 0.9) * TRANSCENDENTAL + 3 * ulp(3.0)
    return dp, dv, da


def filter_l1(omega: float, zeta: float) -> tuple[float, float, float]:
    """The L1 norms of the command filter's impulse responses from U to x1,
    x2 and dx2/dt (its direct feedthrough omega² included): how much of a
    bounded difference in U each can gather."""
    t = np.linspace(0.0, 40.0 / (zeta * omega), 200_001)
    dt = t[1] - t[0]
    wd = omega * math.sqrt(1 - zeta * zeta)
    decay = np.exp(-zeta * omega * t)
    x1 = omega * omega / wd * decay * np.sin(wd * t)
    x2 = np.gradient(x1, dt)
    x2_dot = np.gradient(x2, dt)
    l1 = [float(np.sum(np.abs(h)) * dt) for h in (x1, x2, x2_dot)]
    return l1[0], l1[1], l1[2] + omega * omega


def transcendental_bound(
    params: Mapping[str, float], reference: int, stop: float, t_m: tuple[float, float]
) -> dict[str, float]:
    """The bound of |board - FMU| of each actuator and of p_c for the
    controller's parameters `params` (by the FMU's names), over a run to
    `stop` s whose main-rotor thrust stays within `t_m` (its least sets the
    command attitude's sensitivity to U, 1/|U|)."""
    names = ("T_m", "T_t", "a_s", "b_s", "p_c_x", "p_c_y", "p_c_z")
    if reference != 1:
        return dict.fromkeys(names, 0.0)
    p = params
    kappa = max(p["kappa_f_x"], p["kappa_f_y"], p["kappa_f_z"])
    steep = kappa / p["eps_f"]
    dp, dv, da = reference_seed(stop)
    # (14): U through tanh(k_p p_e + l_p v_e), tanh(l_p v_e) and Tanh(ϑ/ε_f) σ̂
    ab = p["alpha_p"] + p["beta_p"]
    k_p = p["alpha_p"] * p["k_p"] + steep * p["alpha_p"] * p["l_p"] * p["k_p"]
    k_v = ab * p["l_p"] + steep * (ab * p["l_p"] ** 2 + p["k_p"])
    d_vartheta = p["alpha_p"] * p["l_p"] * p["k_p"] * dp + (ab * p["l_p"] ** 2 + p["k_p"]) * dv
    # (15): σ̂ integrates γ_f Tanh(ϑ/ε_f) ϑ, no leak
    d_sigma = p["gamma_f"] * (1 + X_SECH2_MAX) * d_vartheta * stop
    u_max = p["g"] + 2 * kappa + 2 * ab
    d_u = k_p * dp + k_v * dv + da + d_sigma + 4 * ulp(u_max)
    # (20)
    m = p["m"]
    d_t_m = m * math.sqrt(3) * d_u + 2 * ulp(m * u_max)
    # the command filter, then R_c, ω_c, ω̇_c of (21) at |x1| >= n
    l1, l2, l3 = (FILTER_MARGIN * x for x in filter_l1(p["filter_omega"], p["filter_zeta"]))
    t_m_min, t_m_max = t_m
    n = t_m_min / m
    j = max(p["J_x"], p["J_y"], p["J_z"])
    k_r, k_w = p["k_R"], p["k_omega"]
    # (28): J R_eᵀ ω̇_c, k_ω ω̃ and J α̇_R through ω_c, k_ω α_R through e_R
    d_tau = ATTITUDE_MARGIN * (
        j * l3 * d_u / n + (k_w + j * k_r) * l2 * d_u / n + k_w * k_r * 2 * l1 * d_u / n
    )
    # (38): T_t from the yaw row, a_s and b_s from the hub rows at T_m >= t_m_min
    tau_m_slope = 1.5 * p["C_m"] * math.sqrt(t_m_max)
    d_t_t = (d_tau + tau_m_slope * d_t_m) / p["l_t"]
    hub = t_m_min * p["h_m"] + min(p["L_b"], p["M_a"])
    d_flap = (d_tau + p["h_m"] * d_t_m) / hub
    return {
        "T_m": d_t_m,
        "T_t": d_t_t,
        "a_s": d_flap,
        "b_s": d_flap,
        "p_c_x": dp,
        "p_c_y": dp,
        "p_c_z": dp,
    }
