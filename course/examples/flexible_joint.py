"""Worked examples of the thesis's chapters 12 (pole placement) and 13 (LQR), recomputed.

Every value here comes from :mod:`course.models.flexible_joint` and the thesis's own tables
(Table 12.1 for the plant and the target dynamics, Table 13.1 and eqs. 13.9-13.10 for the LQR).
Printed values are quoted only to compare with.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from course.examples import WorkedExample
from course.models.flexible_joint import (
    STIFFNESS_RANGE, TABLE_12_1, TABLE_12_1_TARGET, TABLE_13_1_Q, TABLE_13_1_R,
    FlexibleJoint, characteristic_polynomial_coefficients, identification_jacobian_symbolic,
    sort_poles, thesis_alpha, two_oscillator_poles,
)

__all__ = [
    "worked_examples",
    "PRINTED_POLES_12_17",
    "PRINTED_GAINS_12_18",
    "PRINTED_POLES_12_19",
    "PRINTED_LQR_13_11",
    "printed_gain_hypotheses",
    "lqr_damping_dependence",
]

SOURCE = "thesis (seed 000)"

#: What the thesis prints (quotations, used only for comparison).
PRINTED_POLES_12_17 = np.array([-100 + 0.66j, -100 - 0.66j, -10 + 0.38j, -10 - 0.38j])
PRINTED_GAINS_12_18 = np.array([4395.0, 6.177, -4395.0, 288.99])  # alpha, closed loop A + B alpha
PRINTED_POLES_12_19 = np.array([-318.78, 53.27 + 225.14j, 53.27 - 225.14j, -0.058])
PRINTED_LQR_13_11 = np.array([-126.21, -0.11, 159.37, 1.52])  # u = -K x
PRINTED_DQ_RANGE_FIG_12_3 = (0.43, 1.15)


def _fmt_poles(poles, digits=2):
    return ", ".join(f"{complex(p).real:.{digits}f}{complex(p).imag:+.{digits}f}i" if abs(complex(p).imag) > 1e-9
                     else f"{complex(p).real:.{digits}f}" for p in sort_poles(poles))


def _fmt_vec(v, fmt="{:.4g}"):
    return "[" + ", ".join(fmt.format(float(x)) for x in v) + "]"


def _close(a, b, rtol):
    a, b = sort_poles(a), sort_poles(b)
    return bool(np.allclose(a, b, rtol=rtol, atol=rtol * np.abs(b).max()))


def printed_gain_hypotheses():
    """Gains ``alpha`` under a few readings of the thesis, to see whether any gives eq. 12.18.

    Returns
    -------
    dict
        Name of the reading -> alpha (thesis convention, closed loop ``A + B alpha``).

    Examples
    --------
    >>> sorted(printed_gain_hypotheses())[0]
    'Table 12.1 as printed'
    """
    joint = FlexibleJoint.table_12_1()
    swapped = FlexibleJoint.table_12_1(m=TABLE_12_1["b"], b=TABLE_12_1["m"])
    return {
        "Table 12.1 as printed": thesis_alpha(joint.pole_placement_gains(**TABLE_12_1_TARGET)),
        "double poles at -100 and -10 (what eq. 12.17 suggests)": thesis_alpha(
            joint.pole_placement_gains(100.0, 10.0, 1.0, 1.0)),
        "link and motor inertia swapped": thesis_alpha(swapped.pole_placement_gains(**TABLE_12_1_TARGET)),
        "no damping (d_q = d_theta = 0)": thesis_alpha(
            joint.with_parameters(d_q=0.0, d_theta=0.0).pole_placement_gains(**TABLE_12_1_TARGET)),
    }


def lqr_damping_dependence(values=(0.0, 1e-4, 5e-4, 1e-3, 1.2e-3, 2e-3)):
    """LQR gains of eqs. 13.9-13.10 for several dampings ``d_q = d_theta`` (Table 13.1 gives none).

    Parameters
    ----------
    values : sequence of float
        Dampings (Nm s/rad) applied to both the link and the motor.

    Returns
    -------
    list of (float, numpy.ndarray)

    Examples
    --------
    >>> rows = lqr_damping_dependence([0.0, 1.2e-3])
    >>> bool(abs(rows[0][1][0]) > abs(rows[1][1][0]))   # less damping: larger position gains
    True
    """
    rows = []
    for d in values:
        joint = FlexibleJoint.table_12_1(d_q=d, d_theta=d)
        rows.append((float(d), joint.lqr_gains(TABLE_13_1_Q, TABLE_13_1_R)))
    return rows


def worked_examples():
    """The thesis's pole-placement and LQR numbers, recomputed.

    Returns
    -------
    list of WorkedExample
    """
    joint = FlexibleJoint.table_12_1()
    target = TABLE_12_1_TARGET
    K = joint.pole_placement_gains(**target)
    alpha = thesis_alpha(K)
    out = []

    # -- eq. 12.5: the exponent of the free response ---------------------------------------
    t = sp.symbols("t", positive=True)
    ode = lambda f: sp.cancel(f.diff(t, 2) + 3 * f.diff(t) + 2 * f)  # roots gamma = -1, -2
    gammas = sp.solve(sp.Symbol("s") ** 2 + 3 * sp.Symbol("s") + 2)
    plus_solves = all(ode(sp.exp(g * t)) == 0 for g in gammas)
    minus_solves = all(ode(sp.exp(-g * t)) == 0 for g in gammas)
    out.append(WorkedExample(
        key="flexible_joint.free_response_exponent",
        title="Free response of the second-order loop: x(t) is a sum of exp(gamma t)",
        source=f"{SOURCE}, eq. 12.5", printed="x(t) = A exp(-gamma1 t) + B exp(-gamma2 t)",
        computed=(f"for x'' + 3x' + 2x = 0 (gamma = {gammas}): exp(+gamma t) solves it: {plus_solves}; "
                  f"exp(-gamma t) solves it: {minus_solves}"),
        agrees=minus_solves,
        note="The roots gamma of eq. 12.4 already carry their sign, so the modes are exp(+gamma t); with the "
             "printed exp(-gamma t) a stable loop (negative gamma) would appear to diverge."))

    # -- eq. 12.12: the characteristic polynomial and its sign convention ------------------
    m, b, k, d_q, d_t = sp.symbols("m b k d_q d_theta", positive=True)
    a1, a2, a3, a4 = sp.symbols("K1:5")
    printed_1212 = [-k / (m * b) * (a1 + a3), (-d_q * a3 - k * (a2 + a4 - d_q - d_t)) / (m * b),
                    (d_q * d_t - m * a3 + k * (m + b) - d_q * a4) / (m * b), (m * d_t - m * a4 + d_q * b) / (m * b)]
    plus = characteristic_polynomial_coefficients(convention="u=+alpha x")
    minus = characteristic_polynomial_coefficients(convention="u=-Kx")
    same_plus = all(sp.cancel(p - c) == 0 for p, c in zip(printed_1212, plus))
    same_minus = all(sp.cancel(p - c) == 0 for p, c in zip(printed_1212, minus))
    out.append(WorkedExample(
        key="flexible_joint.char_poly_12_12",
        title="Closed-loop characteristic coefficients of the flexible joint (sympy)",
        source=f"{SOURCE}, eqs. 12.9-12.12",
        printed="c0 = -k(a1+a3)/(mb), ..., c3 = (m d_theta - m a4 + d_q b)/(mb)",
        computed=(f"sympy: matches the printed coefficients for the closed loop A + B alpha: {same_plus}; "
                  f"for A - B K: {same_minus}"),
        agrees=same_plus,
        note="The printed coefficients hold for positive feedback u = +alpha x (closed loop A + B alpha), although "
             "eq. 12.9 is written x' = A x + K B u; the kit uses u = -K x, so K = -alpha."))

    # -- eq. 12.14: the coefficient identification -----------------------------------------
    s, w1, w2, x1, x2 = sp.symbols("s omega1 omega2 xi1 xi2", positive=True)
    quartic = sp.Poly(sp.expand((s ** 2 + 2 * x1 * w1 * s + w1 ** 2) * (s ** 2 + 2 * x2 * w2 * s + w2 ** 2)), s)
    c1 = sp.factor(quartic.coeff_monomial(s))
    printed_c1 = 2 * (x2 * w1 ** 2 * w2 + x2 * w1 * w2 ** 2)
    out.append(WorkedExample(
        key="flexible_joint.identification_12_14",
        title="Coefficient of s in the two-oscillator target polynomial",
        source=f"{SOURCE}, eq. 12.14 (second line)", printed="2 (xi2 w1^2 w2 + xi2 w1 w2^2)",
        computed=f"sympy expansion: {sp.expand(c1)}",
        agrees=sp.cancel(c1 - printed_c1) == 0,
        note="The printed coefficient uses xi2 in both terms; expanding the product gives "
             "2 (xi2 w1^2 w2 + xi1 w1 w2^2). With xi1 = xi2 = 0.7 (Table 12.1) the slip changes no number."))

    # -- eq. 12.16: J and its determinant --------------------------------------------------
    J_plus = identification_jacobian_symbolic("u=+alpha x")
    printed_J = (k / (b * m)) * sp.Matrix([[-1, 0, -1, 0], [0, -1, -d_q / k, -1],
                                           [0, 0, -m / k, -d_q / k], [0, 0, 0, -m / k]])
    det = sp.factor(J_plus.det())
    same_J = (J_plus - printed_J).applyfunc(sp.cancel) == sp.zeros(4, 4)
    out.append(WorkedExample(
        key="flexible_joint.jacobian_12_16",
        title="Identification matrix J and its determinant",
        source=f"{SOURCE}, eq. 12.16", printed="J as printed; det J = k^2/(m^2 b^4) > 0",
        computed=f"sympy Jacobian equals the printed J: {same_J}; det J = {det}",
        agrees=bool(same_J and sp.cancel(det - k ** 2 / (m ** 2 * b ** 4)) == 0),
        note="J and its determinant follow (in the thesis's sign convention; for u = -K x, J changes sign and "
             "the 4 x 4 determinant does not)."))

    # -- eq. 12.17: nominal closed-loop poles ----------------------------------------------
    design_poles = two_oscillator_poles(**target)
    achieved = joint.closed_loop_poles(K)
    out.append(WorkedExample(
        key="flexible_joint.nominal_poles_12_17",
        title="Nominal closed-loop poles for omega = 100, 30 rad/s and xi = 0.7",
        source=f"{SOURCE}, eq. 12.17 with Table 12.1", printed=_fmt_poles(PRINTED_POLES_12_17),
        computed=f"{_fmt_poles(design_poles)} (eigenvalues of A - B K: {_fmt_poles(achieved)})",
        agrees=_close(design_poles, PRINTED_POLES_12_17, 0.02),
        note="Two oscillators with omega = 100 and 30 rad/s and xi = 0.7 have poles -xi omega +/- i omega "
             "sqrt(1 - xi^2) = -70 +/- 71.41i and -21 +/- 21.42i. The printed poles sit near double real poles "
             "at -100 and -10, i.e. critical damping with omega2 = 10 rad/s, split slightly by round-off; they "
             "do not follow from Table 12.1."))

    # -- eq. 12.18: the gains --------------------------------------------------------------
    hyp = printed_gain_hypotheses()
    hyp_txt = "; ".join(f"{name}: {_fmt_vec(a)}" for name, a in hyp.items() if name != "Table 12.1 as printed")
    printed_cl = np.linalg.eigvals(joint.A + joint.B @ PRINTED_GAINS_12_18[None, :])
    out.append(WorkedExample(
        key="flexible_joint.gains_12_18",
        title="Pole-placement gains alpha (thesis sign, alpha = -K) for Table 12.1",
        source=f"{SOURCE}, eq. 12.18", printed=_fmt_vec(PRINTED_GAINS_12_18, "{:.6g}"),
        computed=f"{_fmt_vec(alpha)}; closed loop A + B alpha_printed has poles {_fmt_poles(printed_cl, 1)}",
        agrees=bool(np.allclose(alpha, PRINTED_GAINS_12_18, rtol=0.01)),
        note=("Solving J gamma = mu with Table 12.1 gives alpha = " + _fmt_vec(alpha) + ", confirmed by "
              "control.place. The printed gains have alpha1 + alpha3 = 0, which puts a closed-loop pole at the "
              "origin (c0 = -k (alpha1 + alpha3)/(m b) = 0), and applied to the Table 12.1 plant with the "
              "thesis's own sign they give an unstable loop. Other readings do not reproduce them either: "
              + hyp_txt + ". Only the sign pattern (+, +, -, +) agrees.")))

    out.append(WorkedExample(
        key="flexible_joint.link_velocity_gain_sign",
        title="The link-velocity gain pushes the link (positive feedback on q')",
        source=f"{SOURCE}, remark after Table 12.1", printed="alpha2 > 0",
        computed=f"alpha2 = {alpha[1]:.4g} (K2 = {K[1]:.4g} in u = -K x)",
        agrees=bool(alpha[1] > 0)))

    # -- eq. 12.19: perturbed stiffness ----------------------------------------------------
    perturbed = joint.real_plant_poles(K, k=0.600)
    out.append(WorkedExample(
        key="flexible_joint.perturbed_poles_12_19",
        title="Closed-loop poles when the real stiffness is 0.600 Nm/rad instead of 0.605",
        source=f"{SOURCE}, eq. 12.19", printed=_fmt_poles(PRINTED_POLES_12_19),
        computed=_fmt_poles(perturbed),
        agrees=_close(perturbed, PRINTED_POLES_12_19, 0.02),
        note=("With the Table 12.1 design and k = 0.600 Nm/rad the kit finds " + _fmt_poles(perturbed)
              + ". The conclusion holds -- a complex pair crosses into the right half-plane and a slow real pole "
              "stays near -0.05 -- but the printed numbers differ, as they come from the printed gains, which "
              "themselves do not follow from Table 12.1.")))

    # -- eqs. 12.17 and 12.19 against each other: invariants of A - B K under a change of k --------
    # trace(A - B K) = -(d_q/m + d_theta/b + K4/b) does not contain k; det(A - B K) = c0 = k (K1 + K3)/(m b)
    # scales with k. Both hold for any gains, so two printed pole sets for one design must obey them.
    trace_nominal = float(np.trace(joint.closed_loop_A(K)))
    trace_real = float(np.trace(joint.with_parameters(k=0.600).closed_loop_A(K)))
    sum_1217, sum_1219 = float(PRINTED_POLES_12_17.sum().real), float(PRINTED_POLES_12_19.sum().real)
    prod_ratio = float((np.prod(PRINTED_POLES_12_19) / np.prod(PRINTED_POLES_12_17)).real)
    k_ratio = 0.600 / TABLE_12_1["k"]
    # the -0.058 of eq. 12.19 has two digits: half a unit of its last digit is this relative uncertainty
    rounding = 0.0005 / 0.058
    within = "within" if abs(prod_ratio / k_ratio - 1.0) < rounding else "outside"
    out.append(WorkedExample(
        key="flexible_joint.pole_invariants_12_17_12_19",
        title="Sum and product of the printed poles before and after the stiffness change",
        source=f"{SOURCE}, eqs. 12.17 and 12.19",
        printed=f"sum of poles {sum_1217:.2f} (12.17) and {sum_1219:.2f} (12.19); "
                f"product ratio {prod_ratio:.4f}",
        computed=(f"trace(A - B K) = {trace_nominal:.2f} at k = 0.605 and {trace_real:.2f} at k = 0.600 (the sum of "
                  f"the poles cannot change); the product must scale by k'/k = {k_ratio:.4f}"),
        agrees=bool(abs(sum_1217 - sum_1219) < 0.01 * abs(sum_1217)),
        note=(f"The sum of the poles is the trace of A - B K, which does not depend on k, yet the printed sets sum to "
              f"{sum_1217:.2f} and {sum_1219:.2f}, so they cannot come from one set of gains. Their products, in "
              f"contrast, scale by {prod_ratio:.4f}, {within} the rounding of the printed -0.058 (about "
              f"{100 * rounding:.1f} %) of k'/k = {k_ratio:.4f}; and the printed product "
              f"{float(np.prod(PRINTED_POLES_12_17).real):.4g} is close to omega1^2 omega2^2 for omega2 = 10 rad/s "
              f"({(100.0 * 10.0) ** 2:.4g}), not for Table 12.1's 30 rad/s ({(100.0 * 30.0) ** 2:.4g}).")))

    # -- Fig. 12.4: the closed loop over the stiffness range --------------------------------
    k_sweep = np.linspace(*STIFFNESS_RANGE, 145)
    stable = joint.root_locus(K, "k", k_sweep).real.max(axis=1) < 0
    k_fine = np.linspace(0.600, 0.610, 2001)
    fine_stable = k_fine[joint.root_locus(K, "k", k_fine).real.max(axis=1) < 0]
    out.append(WorkedExample(
        key="flexible_joint.stiffness_sweep_fig_12_4",
        title="Pole-placement loop over the stiffness range K = [0.43, 1.15] Nm/rad",
        source=f"{SOURCE}, Fig. 12.4 and the text before it",
        printed="(paraphrased) the poles are sensitive to the stiffness, but these gains do not make the system unstable",
        computed=(f"stable at {int(stable.sum())} of {stable.size} sampled stiffnesses; stable only for k in "
                  f"[{fine_stable.min():.5f}, {fine_stable.max():.5f}] Nm/rad"),
        agrees=bool(stable.all()),
        note=("With the gains that follow from Table 12.1 the loop is unstable almost everywhere in the range: "
              f"only k between {fine_stable.min():.5f} and {fine_stable.max():.5f} Nm/rad keeps every pole in the "
              "left half-plane. The claim also contradicts the thesis's own eq. 12.19, where k = 0.600 Nm/rad, "
              "inside the range, gives an unstable loop.")))

    # -- Fig. 12.3: the damping range ------------------------------------------------------
    lo, hi = PRINTED_DQ_RANGE_FIG_12_3
    nominal_inside = lo <= TABLE_12_1["d_q"] <= hi
    out.append(WorkedExample(
        key="flexible_joint.damping_range_fig_12_3",
        title="Range of link damping swept in the open-loop root locus",
        source=f"{SOURCE}, caption of Fig. 12.3", printed=f"D_q = [{lo}, {hi}] (same numbers as K = {list(STIFFNESS_RANGE)})",
        computed=(f"nominal d_q = {TABLE_12_1['d_q']} Nm s/rad lies inside the printed range: {nominal_inside}; "
                  f"the range is {lo / TABLE_12_1['d_q']:.0f} to {hi / TABLE_12_1['d_q']:.0f} times the nominal"),
        agrees=nominal_inside,
        note="The damping interval repeats the stiffness interval and does not contain the nominal d_q = 0.0012, "
             "so the square 'start value' cannot be the nominal plant; the kit's chapter sweeps d_q over the same "
             "relative spread as the stiffness (0.71 to 1.90 times nominal) and also shows the printed interval."))

    # -- eq. 13.11: LQR gains --------------------------------------------------------------
    K_lqr = joint.lqr_gains(TABLE_13_1_Q, TABLE_13_1_R)
    rows = lqr_damping_dependence()
    rows_txt = "; ".join(f"d = {d:g}: {_fmt_vec(g)}" for d, g in rows)
    out.append(WorkedExample(
        key="flexible_joint.lqr_gains_13_11",
        title="LQR gains for Q = diag(10, 0.01, 1, 0.01), R = 0.01",
        source=f"{SOURCE}, eq. 13.11 with Tables 12.1 and 13.1", printed="u = -" + _fmt_vec(PRINTED_LQR_13_11, "{:.5g}") + " x",
        computed=f"u = -{_fmt_vec(K_lqr)} x with d_q = d_theta = 0.0012 Nm s/rad (Table 12.1)",
        agrees=bool(np.allclose(K_lqr, PRINTED_LQR_13_11, rtol=0.02)),
        note=("Table 13.1 gives no damping; the kit assumes Table 12.1's d_q = d_theta = 0.0012 Nm s/rad. The "
              "gains depend strongly on the link damping: " + rows_txt + ". None of these matches all four "
              "printed gains; the sum K1 + K3 does (next example), so Q and R are as printed.")))

    v = np.array([1.0, 0.0, 1.0, 0.0])  # rigid motion: the null vector of A
    rigid = float(np.sqrt(v @ TABLE_13_1_Q @ v / TABLE_13_1_R))
    out.append(WorkedExample(
        key="flexible_joint.lqr_rigid_mode_gain",
        title="LQR position gains on the rigid mode, K1 + K3 = sqrt(v^T Q v / R)",
        source=f"{SOURCE}, eq. 13.11", printed=f"K1 + K3 = {PRINTED_LQR_13_11[0] + PRINTED_LQR_13_11[2]:.2f}",
        computed=f"K1 + K3 = {K_lqr[0] + K_lqr[2]:.3f}; sqrt((Q11 + Q33)/R) = {rigid:.3f}",
        agrees=bool(abs((PRINTED_LQR_13_11[0] + PRINTED_LQR_13_11[2]) - (K_lqr[0] + K_lqr[2])) < 0.02)))
    return out
