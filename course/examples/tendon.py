"""Worked examples and errata of the thesis's chapter 11 (two-time-scale control of a tendon finger).

The chapter prints almost no numbers; what it does print are equations, matrix dimensions and
claims. Each entry below tests one of them by computation with :mod:`course.models.tendon_finger`
(shapes that do or do not multiply, eigenvalues, equilibria, Lyapunov derivatives along simulated
trajectories) and records whether the printed form holds.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import scipy.integrate

from course.examples import WorkedExample
from course.models import tendon_finger as tf
from course.models.flexible_joint import TABLE_12_1
from course.models.timeresp import TimeResponse

__all__ = ["worked_examples", "nominal_controller", "lyapunov_along_held_loop", "printed_W_is_never_positive",
           "measured_ff_frequency"]

SOURCE = "thesis (seed 000), ch. 11"


def nominal_controller(pretension=20.0, k_imp=4e-3, omega=1000.0):
    """The kit's nominal two-time-scale controller on :func:`~course.models.tendon_finger.default_finger`.

    Force loop at ``omega`` rad/s (damping 0.7), impedance ``k_imp`` Nm/rad (damping 0.3).

    Examples
    --------
    >>> nominal_controller().pretension
    20.0
    """
    fg = tf.default_finger()
    Kp, Kd = tf.force_gains_for_bandwidth(fg, omega)
    Kpi, Kdi = tf.impedance_gains(fg, k_imp)
    return tf.FingerController(fg, Kp, Kd, Kpi, Kdi, pretension=pretension)


def _shape_error(fn):
    try:
        fn()
    except ValueError as exc:
        return str(exc).split("\n")[0]
    return None


def lyapunov_along_held_loop(feedforward="desired", over_compensation=1.0, t_final=0.08):
    """Eq. 11.5's Lyapunov function along the link-held force loop, and its largest increase.

    Parameters
    ----------
    feedforward : {"desired", "measured"}
        Which force the law feeds forward: ``f_des`` (what the proof of eq. 11.7 needs) or the
        measured ``f_t`` (what eq. 11.3 prints).
    over_compensation : float
        Friction estimate as a multiple of the true friction.
    t_final : float
        Duration [s].

    Returns
    -------
    TimeResponse
        Unpacks as ``t, y``: times [s] and values of ``V`` [J] (also named ``V``); ``x`` holds the
        motor states ``[theta, theta']`` [rad, rad/s] as rows.

    Examples
    --------
    >>> t, V = lyapunov_along_held_loop()
    >>> bool(np.all(np.diff(V) <= 1e-12 * V[0]))
    True
    """
    fg = tf.default_finger()
    Kp, Kd = tf.force_gains_for_bandwidth(fg, 100.0)
    f_des = np.array([35.0, 25.0])
    q = np.zeros(1)
    th_des = fg.motor_positions_for_forces(f_des, q)

    def rhs(t, z):
        th, thd = z[:2], z[2:]
        f_ff = f_des if feedforward == "desired" else fg.tendon_force(th, q)
        b_hat = over_compensation * tf.friction_compensation(thd, fg.pulley, fg.motor_viscous, fg.motor_coulomb,
                                                             fg.coulomb_velocity)
        tau = tf.force_control_torque(th, thd, th_des, f_ff, fg.pulley, Kp, Kd, b_hat)
        thdd, _ = fg.accelerations(th, q, thd, q, tau)
        return np.concatenate([thd, thdd])

    x0 = np.concatenate([fg.motor_positions_for_forces([20.0, 20.0], q), np.zeros(2)])
    t = np.linspace(0.0, t_final, 801)
    sol = scipy.integrate.solve_ivp(rhs, (0, t_final), x0, t_eval=t, rtol=1e-10, atol=1e-12)
    V = np.array([tf.force_lyapunov(fg, a, b, th_des, Kp) for a, b in zip(sol.y[:2].T, sol.y[2:].T)])
    return TimeResponse(sol.t, V, x=sol.y.T, signals={"V": V})


def measured_ff_frequency(omega=60.0):
    """Natural frequency (rad/s) of the clamped force loop when the *measured* tendon force is fed forward.

    With ``f_ff = f_t`` the tendon force cancels in ``B theta'' = -r f_t + r (f_ff + Kp (theta_des - theta) -
    Kd theta')``, leaving ``B s^2 + r Kd s + r Kp = 0``: a stable PD loop at ``sqrt(r Kp / B)``, exact at rest.

    Parameters
    ----------
    omega : float, optional
        Force-loop tuning of :func:`~course.models.tendon_finger.force_gains_for_bandwidth`, rad/s.

    Returns
    -------
    float

    Examples
    --------
    >>> round(measured_ff_frequency(), 1)
    58.7
    """
    fg = tf.default_finger()
    Kp, _ = tf.force_gains_for_bandwidth(fg, omega)
    return float(np.sqrt(fg.pulley[0] * Kp[0] / fg.motor_inertia[0]))


def printed_W_is_never_positive(trials=200, seed=0):
    """Fraction of random positive definite ``(Kd_imp, G)`` for which eq. 11.21's ``W`` (with ``-G``) is positive definite.

    Returns
    -------
    (float, float)
        The fraction for the printed ``W`` and for ``W`` with ``+G``.

    Examples
    --------
    >>> float(printed_W_is_never_positive(20)[0])
    0.0
    """
    rng = np.random.default_rng(seed)
    printed = corrected = 0
    for _ in range(trials):
        n, m = 1, 2
        Kd = np.atleast_2d(rng.uniform(0.1, 2.0))
        P = rng.normal(size=(m, n))
        C = rng.normal(size=(m, m))
        G = C @ C.T + 0.1 * np.eye(m)
        printed += np.linalg.eigvalsh(tf.printed_W(Kd, P, G)).min() > 0
        corrected += np.linalg.eigvalsh(tf.cascade_W(Kd, P, G)).min() > 0
    return float(printed / trials), float(corrected / trials)


def _lyapunov_rate(fg, Kp, Kd, th, thd, th_des, f_ff, b_hat=None):
    """dV/dt of eq. 11.5 along the link-held force loop at one state, by a central difference along the flow."""
    q0 = np.zeros(fg.n)
    if b_hat is None:
        b_hat = tf.friction_compensation(thd, fg.pulley, fg.motor_viscous, fg.motor_coulomb, fg.coulomb_velocity)
    tau = tf.force_control_torque(th, thd, th_des, f_ff, fg.pulley, Kp, Kd, b_hat)
    thdd, _ = fg.accelerations(th, q0, thd, q0, tau)
    h = 1e-7
    V = lambda a, c: tf.force_lyapunov(fg, a, c, th_des, Kp)  # noqa: E731
    return float((V(th + h * thd, thd + h * thdd) - V(th - h * thd, thd - h * thdd)) / (2 * h))


def worked_examples():
    """Chapter 11's equations, dimensions and claims, checked by computation.

    Returns
    -------
    list of WorkedExample
    """
    out = []
    fg = tf.default_finger()
    ctrl = nominal_controller()
    m, n = fg.m, fg.n
    f = np.array([25.0, 15.0])

    # -- dimensions of P ---------------------------------------------------------------------
    P_stated = fg.P.T  # n x m, as stated below eq. 11.2
    err_stated = _shape_error(lambda: P_stated.T @ f)
    tau_ok = fg.P.T @ f
    out.append(WorkedExample(
        key="tendon.P_dimensions",
        title="Shape of the coupling matrix P in tau = P^T f_t",
        source=f"{SOURCE}, text after eq. 11.2",
        printed="P in R^(n x m)",
        computed=(f"with m={m} tendons and n={n} joint, an n x m P gives P^T of shape {P_stated.T.shape}, which "
                  f"{'cannot' if err_stated else 'can'} multiply f_t of shape {f.shape}; an m x n P gives "
                  f"P^T f_t of shape {tau_ok.shape}"),
        agrees=err_stated is None,
        note=("The text gives P the shape n x m, but P^T f_t must map m tendon forces to n joint torques, so P is "
              "m x n (tendon travel per joint angle); the Schur condition after eq. 11.21, P^T G^-1 P with an "
              "m x m G, only has the right size with this shape too."),
    ))

    # -- dimensions of Kp,imp ----------------------------------------------------------------
    q = np.array([0.1])
    K_stated = np.eye(m)
    err_k = None
    try:
        K_stated @ q
    except ValueError as exc:
        err_k = str(exc).split("\n")[0]
    out.append(WorkedExample(
        key="tendon.Kimp_dimensions",
        title="Shape of the impedance gains K_p,imp and K_d,imp",
        source=f"{SOURCE}, text after eq. 11.4",
        printed="K_p,imp, K_d,imp in R^(m x m)",
        computed=(f"an m x m gain of shape {K_stated.shape} {'cannot multiply' if err_k else 'multiplies'} q of "
                  f"shape {q.shape}; the gains must be n x n = ({n}, {n})"),
        agrees=err_k is None,
        note=("The impedance gains multiply joint errors q_des - q (n entries), so they are n x n, not m x m; the "
              "two only coincide when there are as many tendons as joints, which an antagonistic finger never has."),
    ))

    # -- eq. 11.10: damping on q instead of q_dot ---------------------------------------------
    M, Kpi, Kdi = fg.link_inertia, np.atleast_2d(ctrl.Kp_imp), np.atleast_2d(ctrl.Kd_imp)
    Mi = np.linalg.inv(M)
    A_printed = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ (Kpi + Kdi), np.zeros((n, n))]])
    A_fixed = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ Kpi, -Mi @ Kdi]])
    re_printed = float(np.linalg.eigvals(A_printed).real.max())
    re_fixed = float(np.linalg.eigvals(A_fixed).real.max())
    out.append(WorkedExample(
        key="tendon.eq_11_10_damping",
        title="Damping term of the impedance law (eq. 11.10)",
        source=f"{SOURCE}, eq. 11.10",
        printed="-K_d,imp (q - q_des)",
        computed=(f"with that term the link loop M q'' + (Kp+Kd) q = 0 has poles with largest real part "
                  f"{re_printed:.3g} 1/s (undamped); with -K_d,imp (q_dot - q_dot_des) it is {re_fixed:.3g} 1/s"),
        agrees=bool(re_printed < -1e-9),
        note=("Eq. 11.10 applies the damping gain to the position error, which only adds stiffness and leaves the "
              "link oscillating forever; eq. 11.14 (V' = -q'^T K_d,imp q') only follows with the velocity error "
              "q_dot - q_dot_des, as in eq. 11.4."),
    ))

    # -- eq. 11.16, first line: Kp twice ------------------------------------------------------
    bl = np.sort_complex(tf.boundary_layer_poles(ctrl))[:1]
    r, B = fg.pulley[0], fg.motor_inertia[0]
    k_force = r * (r * float(fg.tendon.stiffness_at_force(ctrl.pretension)) + ctrl.Kp[0])
    printed_poles = np.roots([B, k_force, k_force])
    fixed_poles = np.roots([B, r * ctrl.Kd[0], k_force])
    agrees_11_16a = bool(np.min(np.abs(printed_poles - bl[0])) < 1e-6 * abs(bl[0]))
    out.append(WorkedExample(
        key="tendon.eq_11_16_force_error",
        title="Force-error dynamics of the cascade (eq. 11.16, first line)",
        source=f"{SOURCE}, eq. 11.16",
        printed="B_f e_f'' + K_p e_f' + K_p e_f = 0",
        computed=(f"the force loop of the model (link held) has poles {bl[0]:.4g} (and conjugate); "
                  f"B_f s^2 + K s + K gives {np.sort_complex(printed_poles)[0]:.4g}, "
                  f"B_f s^2 + K_d s + K gives {np.sort_complex(fixed_poles)[0]:.4g}"),
        agrees=agrees_11_16a,
        note=("The first line of eq. 11.16 uses the stiffness gain K_p also as the damping of the force error; the "
              "loop's poles come out right only with the damping gain K_d in front of e_f' (a stiffness and a "
              "damping do not even share units)."),
    ))

    # -- eq. 11.16, second line: q_dot - q_des ------------------------------------------------
    q_des = 0.1
    # equilibrium (q'' = q' = 0) of M q'' + Kd (q' - q_des) + Kp (q - q_des) = 0
    q_eq_printed = q_des + float(Kdi[0, 0] * q_des / Kpi[0, 0])
    out.append(WorkedExample(
        key="tendon.eq_11_16_link",
        title="Link line of the cascade (eq. 11.16, second line) for a constant target",
        source=f"{SOURCE}, eqs. 11.16 and 11.18",
        printed="M q'' + K_d,imp (q' - q_des) + K_p,imp (q - q_des) = P^T e_f",
        computed=(f"for q_des = {q_des} rad the printed line rests at q = {q_eq_printed:.6g} rad, not at q_des; "
                  f"with q' - q_dot_des it rests at q_des"),
        agrees=bool(abs(q_eq_printed - q_des) < 1e-12),
        note=("Eq. 11.16 (and 11.18) damp q' - q_des, mixing a velocity with a position; for a constant target the "
              "link then settles off target by K_d,imp q_des / K_p,imp. The damping acts on q' - q_dot_des. With "
              "e_f = f_des - f_t the forcing is also -P^T e_f (as eq. 11.19 has it), not +P^T e_f."),
    ))

    # -- eq. 11.21: the sign of G ----------------------------------------------------------------
    frac_printed, frac_fixed = printed_W_is_never_positive()
    Gs = tf.cascade_G(ctrl.Kd_imp, fg.P)
    ok, margins = tf.schur_condition(ctrl.Kd_imp, fg.P, Gs)
    eig_printed = float(np.linalg.eigvalsh(tf.printed_W(ctrl.Kd_imp, fg.P, Gs)).min())
    out.append(WorkedExample(
        key="tendon.eq_11_21_sign",
        title="Sign of the G block in W versus the Schur condition (eq. 11.21)",
        source=f"{SOURCE}, eq. 11.21 and the text after it",
        printed="W = [[K_d,imp, P^T/2], [P/2, -G]]; W > 0 iff K_d,imp > 0 and K_d,imp - P^T G^-1 P / 4 > 0",
        computed=(f"printed W positive definite in {frac_printed:.0%} of 200 random positive definite (K_d, G); "
                  f"with +G in {frac_fixed:.0%}; for the kit's finger and G = {Gs[0, 0]:.3g} I the printed W has "
                  f"smallest eigenvalue {eig_printed:.3g}, while the Schur test holds ({ok}, margin "
                  f"{margins['schur']:.3g})"),
        agrees=frac_printed > 0,
        note=("With -G (G > 0) in its lower block W has a negative definite diagonal block and can never be "
              "positive definite; the Schur condition printed next to it is the one for +G. The kit uses "
              "W = [[K_d,imp, P^T/2], [P/2, G]], G being the rate at which the force-error Lyapunov function "
              "falls (A_f^T S + S A_f = -diag(G, Q))."),
    ))

    # -- eq. 11.18: derivative of e^T G e --------------------------------------------------------
    rng = np.random.default_rng(1)
    e, ed = rng.normal(size=2), rng.normal(size=2)
    G = np.diag([2.0, 3.0])
    h = 1e-6
    numeric = float(((e + h * ed) @ G @ (e + h * ed) - (e - h * ed) @ G @ (e - h * ed)) / (2 * h))
    printed_val = float(0.5 * ed @ G @ e + 0.5 * e @ G @ ed)
    out.append(WorkedExample(
        key="tendon.eq_11_18_factor",
        title="Time derivative of the term e^T G e (eqs. 11.17-11.19)",
        source=f"{SOURCE}, eqs. 11.17-11.19",
        printed="d/dt (e^T G e) = 1/2 e'^T G e + 1/2 e^T G e'",
        computed=f"for a random e, e': finite difference {numeric:.6g}, printed expression {printed_val:.6g}",
        agrees=bool(abs(numeric - printed_val) < 1e-6 * abs(numeric)),
        note=("V in eq. 11.17 holds e^T G e without a factor 1/2, so its derivative is 2 e'^T G e, twice what "
              "eq. 11.18 writes; and e'^T G e alone has no sign, so the force error needs its own Lyapunov "
              "function (the kit solves a Lyapunov equation for it)."),
    ))

    # -- eq. 11.3: which force is fed forward ----------------------------------------------------
    Kp, Kd = tf.force_gains_for_bandwidth(fg, 100.0)
    q0 = np.zeros(1)
    f_des = np.array([35.0, 25.0])
    th_des = fg.motor_positions_for_forces(f_des, q0)
    th = fg.motor_positions_for_forces([30.0, 25.0], q0)   # tendon 1 below its target ...
    thd = np.array([-0.01, 0.0])                              # ... and slackening slowly
    dV_des = _lyapunov_rate(fg, Kp, Kd, th, thd, th_des, f_des)
    dV_meas = _lyapunov_rate(fg, Kp, Kd, th, thd, th_des, fg.tendon_force(th, q0))
    out.append(WorkedExample(
        key="tendon.eq_11_3_feedforward",
        title="The force fed forward in the tendon controller (eq. 11.3 vs the proof of eq. 11.7)",
        source=f"{SOURCE}, eqs. 11.3, 11.5-11.8",
        printed="tau_m = E^T (f_t + K_p (theta_des - theta) - K_d theta' + b_hat)",
        computed=(f"dV/dt of eq. 11.5 at a state with tendon 1 at 30 N (target 35 N) slackening at 0.01 rad/s: "
                  f"{dV_des:.4g} W with f_des fed forward, {dV_meas:.4g} W with the measured f_t fed forward"),
        agrees=bool(dV_meas <= 0),
        note=("Eq. 11.3 feeds forward the measured tendon force f_t, yet the derivation 11.7-11.8 and Fig. 11.1a "
              "use the desired force f_t,des; only with f_t,des is eq. 11.5 a Lyapunov function "
              "(V' = -theta'^T E K_d theta' <= 0). With f_t fed forward V' can be positive, but the printed law is "
              f"not wrong as a controller: with the joint clamped, the measured force cancels the tendon and the "
              f"motor loop is the linear PD B theta'' = r Kp (theta_des - theta) - r Kd theta' (natural frequency "
              f"{measured_ff_frequency():.1f} rad/s for the 60 rad/s soft tuning of chapter 8), stable and exact at "
              "rest; only the energy proof of eq. 11.5 needs f_t,des. The kit feeds forward f_t,des."),
    ))

    # -- eq. 11.8: sign of the friction terms ------------------------------------------------------
    th = fg.motor_positions_for_forces([30.0, 28.0], q0)
    thd = np.array([3.0, -2.0])
    b = fg.motor_friction(thd)                              # acts on the motor (eq. 11.1)
    b_hat = 3.0 * tf.friction_compensation(thd, fg.pulley, fg.motor_viscous, fg.motor_coulomb, fg.coulomb_velocity)
    dV = _lyapunov_rate(fg, Kp, Kd, th, thd, th_des, f_des, b_hat)
    kit = float(-thd @ (fg.pulley * Kd * thd) + thd @ (b + fg.pulley * b_hat))
    printed_v = float(-thd @ (fg.pulley * Kd * thd + fg.pulley * b_hat - b))
    out.append(WorkedExample(
        key="tendon.eq_11_8_friction_sign",
        title="Friction terms in the Lyapunov derivative (eq. 11.8 vs the signs of eqs. 11.1 and 11.3)",
        source=f"{SOURCE}, eqs. 11.1, 11.3, 11.8",
        printed="V' = -theta'^T (K_d theta' + b_hat - b)",
        computed=(f"at a test state with the friction estimate 3x too large: chain rule {dV:.5g} W, "
                  f"kit's -theta'^T(E K_d theta') + theta'^T(b + E b_hat) = {kit:.5g} W, printed form {printed_v:.5g} W"),
        agrees=bool(abs(printed_v - dV) < 1e-6 * abs(dV)),
        note=("With b entering eq. 11.1 as +b and the estimate entering eq. 11.3 as +E^T b_hat, the two add in V'; "
              "eq. 11.8 subtracts them, which would make an over-estimated friction harmless. In fact "
              "over-compensation feeds energy in: the loop stays dissipative only while b + E b_hat is smaller "
              "than the injected damping, which is what the text after eq. 11.8 says in words."),
    ))

    # -- proof of positive definiteness: gradient of Gamma ----------------------------------------
    s_des = fg.stretch(th_des, q0)
    grad_Vk = fg.pulley * fg.tendon.force(s_des)
    grad_gamma = fg.pulley * (fg.tendon.force(fg.stretch(th_des, q0)) - fg.tendon.force(s_des))
    out.append(WorkedExample(
        key="tendon.gamma_gradient",
        title="Gradient of Gamma at theta_des (positive definiteness of eq. 11.5)",
        source=f"{SOURCE}, paragraph after eq. 11.8",
        printed="dGamma/dtheta (theta_des) = dV_k/dtheta |theta_des = 0",
        computed=(f"dGamma/dtheta(theta_des) = {np.round(grad_gamma, 12).tolist()}, "
                  f"dV_k/dtheta(theta_des) = E^T f_des = {np.round(grad_Vk, 6).tolist()} N m"),
        agrees=bool(np.allclose(grad_Vk, 0.0)),
        note=("Gamma's gradient vanishes at theta_des because the spring gradient there is subtracted; the spring "
              "gradient itself is E^T f_des, not zero."),
    ))

    # -- departures of the kit from the printed law and values -------------------------------------
    def slowest(c):
        ev = np.linalg.eigvals(tf.closed_loop_matrix(c))
        return ev[np.argsort(np.abs(ev))][0]
    p_motor = slowest(dataclasses.replace(ctrl, relative_damping=False))
    p_rel = slowest(ctrl)
    red = tf.reduced_poles(ctrl)
    out.append(WorkedExample(
        key="tendon.eq_11_3_relative_damping",
        title="Damping term of the force controller under a moving link (eq. 11.3; kit's chapter 8 and lab 5 A)",
        source=f"{SOURCE}, eq. 11.3",
        printed="-K_d theta' (pure motor damping)",
        computed=(f"nominal cascade (1000 rad/s, 4e-3 Nm/rad, 20 N): slowest closed-loop pole {p_motor.real:.3f} 1/s "
                  f"with -K_d theta', {p_rel.real:.1f}{p_rel.imag:+.1f}i 1/s with K_d (E^-1 P q' - theta'); the "
                  f"reduced model asks for {red[0].real:.1f} +- {abs(red[0].imag):.1f}i 1/s"),
        # the printed law is kept only if its slowest pole is as close to the designed link as the kit's
        agrees=bool(np.abs(red - p_motor).min() <= np.abs(red - p_rel).min()),
        note=("With the joint moving, pure motor damping -K_d theta' also brakes the motor motion that keeps the "
              "stretch constant, so the joint feels the motor damper through the tendon and the link crawls. The kit "
              "damps the motor relative to that motion, K_d (E^-1 P q' - theta'), in every cascade result of chapter 8 "
              "and in lab 5 part A; with the link clamped (q' = 0) the two laws coincide."),
    ))

    Kpi, Kdi = ctrl.Kp_imp, ctrl.Kd_imp
    M = float(fg.link_inertia[0, 0])
    zeta_gain = Kdi / (2 * np.sqrt(Kpi * M))
    zeta_link = (Kdi + fg.link_viscous[0]) / (2 * np.sqrt(Kpi * M))
    zeta_red = float(-red[0].real / abs(red[0]))
    out.append(WorkedExample(
        key="tendon.eq_11_4_no_friction_compensation",
        title="Joint friction in the impedance law (eq. 11.4; kit's FingerController and reduced model)",
        source=f"{SOURCE}, eq. 11.4",
        printed="tau_des = M q''_des + C q'_des + K_p,imp (q_des - q) + K_d,imp (q'_des - q') + b_hat_q + g",
        computed=(f"the kit leaves out b_hat_q, so the link is damped by K_d,imp + D_q: the impedance gain alone "
                  f"gives zeta = {zeta_gain:.2f}, the link {zeta_link:.2f} (reduced-model poles: {zeta_red:.2f})"),
        agrees=False,
        note=("The kit does not compensate the joint friction (its estimate would have to come from a joint "
              "velocity the finger does not measure well); the joint friction then adds to the impedance damping. "
              "impedance_gains(..., zeta=0.3) sets only the gain, and the damping ratio the link is designed to "
              f"have is {zeta_link:.2f}, with a step overshoot of "
              f"{100 * np.exp(-np.pi * zeta_link / np.sqrt(1 - zeta_link**2)):.1f} % in the reduced model."),
    ))

    out.append(WorkedExample(
        key="tendon.link_viscous_value",
        title="Joint friction of the finger versus Table 12.1's d_q",
        source="thesis (seed 000), Table 12.1 (used for chapter 11's finger)",
        printed=f"d_q = {TABLE_12_1['d_q']:g} Nm s/rad",
        computed=(f"kit's finger: D_q = {fg.link_viscous[0]:g} Nm s/rad; with Table 12.1's value the link's damping "
                  f"ratio would be {tf.link_damping_ratio(TABLE_12_1['d_q'], TABLE_12_1['k']):.2f} on the "
                  f"{TABLE_12_1['k']:g} Nm/rad spring and {tf.link_damping_ratio(TABLE_12_1['d_q'], Kpi):.0f} on the "
                  f"{Kpi:g} Nm/rad impedance"),
        agrees=bool(np.isclose(fg.link_viscous[0], TABLE_12_1["d_q"])),
        note=("The thesis gives no joint friction for the finger of chapter 11; Table 12.1's flexible joint would "
              "over-damp this light link so that no impedance could be felt, so the kit assumes "
              f"{fg.link_viscous[0]:g} Nm s/rad for the finger (chapter 8, lab 5). Chapters 9-10 keep Table 12.1's "
              "value for the flexible joint of the pole-placement and LQR studies: they are different joints."),
    ))

    # -- claims of sec. 11.6 ------------------------------------------------------------------------
    low = tf.pretension_for_joint_stiffness(fg, tf.PARAMETERS["stiffness_range"][0][0])
    high = tf.pretension_for_joint_stiffness(fg, tf.PARAMETERS["stiffness_range"][0][1])
    e_low = tf.slow_pole_error(nominal_controller(pretension=low))
    e_high = tf.slow_pole_error(nominal_controller(pretension=high))
    out.append(WorkedExample(
        key="tendon.sp_validity_vs_pretension",
        title="Singular-perturbation validity as the pretension rises",
        source=f"{SOURCE}, introduction and sec. 11.7",
        printed="(claim, paraphrased) more pretension makes the singular-perturbation assumption less valid",
        computed=(f"relative slow-pole error of the reduced model: {e_low:.3f} at {low:.1f} N (k = 0.43 Nm/rad), "
                  f"{e_high:.3f} at {high:.1f} N (k = 1.15 Nm/rad)"),
        agrees=bool(e_high > e_low),
    ))

    w = np.logspace(0.5, 2.5, 300)
    peaks = []
    for f0 in (low, high):
        g = np.abs(tf.frequency_response(nominal_controller(pretension=f0), w, delay=tf.CONTROL_DELAY))
        peaks.append(float(w[np.argmax(g)]))
    out.append(WorkedExample(
        key="tendon.resonance_shift",
        title="Link resonance of the frequency sweep moves with the mechanical stiffness",
        source=f"{SOURCE}, Fig. 11.4",
        printed="(claim, paraphrased) the link resonance moves when the mechanical stiffness changes",
        computed=f"gain peak of q/q_des at {peaks[0]:.1f} rad/s (k = 0.43 Nm/rad) and {peaks[1]:.1f} rad/s (k = 1.15 Nm/rad)",
        agrees=bool(abs(peaks[0] - peaks[1]) > 0.02 * peaks[0]),
    ))

    def slow_damping(f0):
        ev = np.linalg.eigvals(tf.closed_loop_matrix(nominal_controller(pretension=f0)))
        p = ev[np.argsort(np.abs(ev))][0]
        return float(-p.real / abs(p))
    z_low, z_high = slow_damping(low), slow_damping(high)
    out.append(WorkedExample(
        key="tendon.oscillation_vs_stiffness",
        title="Link oscillation for two mechanical stiffnesses (Fig. 11.3)",
        source=f"{SOURCE}, sec. 11.6",
        printed="(claim, paraphrased) a stiffer mechanism should oscillate less",
        computed=(f"damping ratio of the slow link poles: {z_low:.3f} at k = 0.43 Nm/rad, {z_high:.3f} at "
                  f"k = 1.15 Nm/rad"),
        agrees=bool(z_high > z_low),
        note=("In the kit's model (no friction that grows with pretension) a stiffer tendon lets more of the motor "
              "inertia through to the link and the slow link poles get less damped, not more. The thesis explains "
              "its measured trend partly by tendon-guide friction that rises with the pretension, which the model "
              "leaves out; the claim is therefore not reproduced from the printed equations alone."),
    ))
    return out
