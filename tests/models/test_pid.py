"""course.models.pid against independent methods: python-control's closed loop, the simulator, solve_ivp."""
import math

import control
import numpy as np
import pytest

from course.models import pid
from course.models.direct_drive import step_metrics
from course.models.pid import PendulumArm, PIDGains
from sim import run
from sim.pendulum_arm import PendulumArmScene, PIDController, step_at

ARM = PendulumArm(J=0.05, B=0.1, mgl=0.8)


@pytest.mark.parametrize("r, poles", [
    (1.0, [-8.0, -8.0, -8.0]),                           # chapter 7, section 7.5
    (1.0, [-8.0, -8.0, -8.0, -50.0]),
    (2.2, [-5.0, -6.0 + 3.0j, -6.0 - 3.0j]),              # above the horizontal: k < 0
    (0.4, [-30.0, -8.0, -7.0 + 2.0j, -7.0 - 2.0j]),        # four poles: the filter is designed too
])
def test_placed_poles_are_the_poles_of_python_controls_closed_loop(r, poles):
    gains = pid.gains_for_poles(ARM, r, poles)
    loop = control.feedback(gains.tf() * ARM.plant(r), 1)
    got = np.sort_complex(np.asarray(control.poles(loop), dtype=complex))
    # a triple root is found only to about the cube root of the rounding error, in either program
    atol = 1e-3 if len(set(poles)) < len(poles) else 1e-6
    assert np.allclose(got, np.sort_complex(np.asarray(poles, dtype=complex)), atol=atol)
    assert np.allclose(np.sort_complex(pid.closed_loop_poles(ARM, r, gains)), got, atol=atol)
    # the polynomials themselves are well conditioned: they agree to rounding
    den = np.asarray(loop.den[0][0], float)
    mine = pid.characteristic_polynomial(ARM, r, gains)
    assert np.allclose(mine / mine[0], den / den[0], rtol=1e-9)
    if len(poles) == 4:
        assert gains.Tf > 0


def test_characteristic_polynomial_matches_python_control_for_a_filtered_pid():
    gains = PIDGains(Kp=3.0, Ki=7.0, Kd=0.4, Tf=0.02)
    loop = control.feedback(gains.tf() * ARM.plant(0.7), 1)
    den = np.asarray(loop.den[0][0], float)
    poly = pid.characteristic_polynomial(ARM, 0.7, gains)
    assert np.allclose(poly / poly[0], den / den[0], rtol=1e-9)


def test_standard_form_round_trip_and_transfer_function():
    g = PIDGains.from_standard(K=5.0, Ti=0.8, Td=0.05, N=8)
    K, Ti, Td, N = g.standard()
    assert (K, Ti, Td, N) == pytest.approx((5.0, 0.8, 0.05, 8.0))
    s = 2.0j
    assert complex(g.tf()(s)) == pytest.approx(K * (1 + 1 / (Ti * s) + Td * s / (Td / N * s + 1)))


@pytest.mark.parametrize("r, Kp, tau_d", [(1.0, 4.0, -0.3), (1.0, 4.0, 0.0), (0.6, 2.5, -0.3), (2.0, 6.0, 0.4)])
def test_p_steady_state_error_is_where_the_simulated_arm_comes_to_rest(r, Kp, tau_d):
    """P control in the pymunk scene (continuous law at 1 ms) ends where the nonlinear balance says."""
    scene = PendulumArmScene(ARM.J, ARM.B, ARM.mgl, disturbance=tau_d)
    kd = 2.0 * math.sqrt(ARM.J * (Kp + ARM.mgl))                  # damped, so 6 s is plenty
    rec = run(scene, lambda t, s: [Kp * (r - s.q[0]) - kd * s.qd[0]], 6.0, dt=1e-3)
    expected = pid.p_steady_state_error(ARM, r, Kp, tau_d)
    assert r - rec.actual[-1, 0] == pytest.approx(expected, abs=1e-5)
    # the final-value theorem on the linearised loop is close but not equal (the load is nonlinear)
    linear = pid.linear_p_steady_state_error(ARM, r, Kp, tau_d)
    assert linear == pytest.approx(expected, rel=0.15)
    lin_loop = control.feedback(ARM.plant(r), Kp)                 # disturbance torque to angle
    assert -arm_load(r, tau_d) * control.dcgain(lin_loop) == pytest.approx(-linear)


def arm_load(r, tau_d):
    return ARM.holding_torque(r, tau_d)


def test_integral_action_removes_the_error_in_the_simulator():
    gains = pid.gains_for_poles(ARM, 1.0, [-8.0, -8.0, -8.0])
    p = dict(gains.as_dict(), Ts=0.01, u_max=math.inf, Tt=0.1)
    scene = PendulumArmScene(ARM.J, ARM.B, ARM.mgl)
    rec = run(scene, PIDController(p, 1.0, 0.01), 5.0, dt=2e-3, control_period=5,
              events=step_at(2.5, 2e-3, "disturbance", disturbance=-0.3))
    assert abs(1.0 - rec.actual[-1, 0]) < 1e-4
    assert abs(1.0 - rec.actual[int(2.5 / 2e-3) - 1, 0]) < 1e-3


def test_small_step_overshoot_matches_python_controls_linear_loop():
    """A step small enough that the limit never binds: simulator vs the continuous linearised loop."""
    r0, dr = 1.0, 0.02
    gains = pid.gains_for_poles(ARM, r0, [-8.0, -8.0, -8.0])
    p = dict(gains.as_dict(), Ts=0.002, u_max=math.inf, Tt=0.1)
    # start at rest at r0 with the integrator holding the load, then step the reference by dr
    state = (ARM.holding_torque(r0), 0.0, r0)
    ctrl = PIDController(p, r0 + dr, 0.002)
    ctrl.state = state
    rec = run(PendulumArmScene(ARM.J, ARM.B, ARM.mgl, angle=r0), ctrl, 3.0, dt=1e-3, control_period=2)
    m_sim = step_metrics(rec.time, rec.actual[:, 0] - r0, final_value=dr)
    # derivative on the measurement: the reference enters through Kp + Ki/s only
    P = ARM.plant(r0)
    Cr = PIDGains(gains.Kp, gains.Ki, 0.0).tf()
    T = Cr * P / (1 + gains.tf() * P)
    t = np.linspace(0, 3.0, 3001)
    y = np.squeeze(control.step_response(control.minreal(T, verbose=False), timepts=t).outputs)
    m_lin = step_metrics(t, y, final_value=1.0)
    assert m_sim.overshoot == pytest.approx(m_lin.overshoot, abs=0.5)
    assert m_sim.settling_time == pytest.approx(m_lin.settling_time, rel=0.05)


@pytest.mark.parametrize("scheme", pid.ANTI_WINDUP)
def test_simulator_agrees_with_solve_ivp_under_saturation(scheme):
    gains = pid.gains_for_poles(ARM, 1.0, [-8.0, -8.0, -8.0])
    p = dict(gains.as_dict(), Ts=0.01, u_max=1.2, Tt=0.05, anti_windup=scheme)
    rec = run(PendulumArmScene(ARM.J, ARM.B, ARM.mgl, max_torque=1.2), PIDController(p, 1.0, 0.01), 2.0,
              dt=5e-4, control_period=20)
    resp = pid.simulate_pid(ARM, p, 1.0, 2.0)
    theta, u = resp.theta, resp.u
    assert np.max(np.abs(rec.actual[::20, 0] - theta)) < (2e-2 if scheme == "clamping" else 2e-3)
    assert np.max(np.abs(u)) <= 1.2


@pytest.mark.parametrize("scheme", ["back-calculation", "none"])
def test_chapter_overshoots_simulator_vs_solve_ivp(scheme):
    """Chapter 7, section 7.6: the overshoot of the saturated step, pymunk scene at 2 ms vs solve_ivp."""
    gains = pid.gains_for_poles(ARM, 1.0, [-8.0, -8.0, -8.0])
    p = dict(gains.as_dict(), Ts=0.01, u_max=1.2, Tt=0.05, anti_windup=scheme)
    rec = run(PendulumArmScene(ARM.J, ARM.B, ARM.mgl, max_torque=1.2), PIDController(p, 1.0, 0.01), 3.0,
              dt=2e-3, control_period=5)
    t, theta = pid.simulate_pid(ARM, p, 1.0, 3.0)
    m_sim = step_metrics(rec.time, rec.actual[:, 0], final_value=1.0)
    m_ivp = step_metrics(t, theta, final_value=1.0)
    assert m_sim.overshoot == pytest.approx(m_ivp.overshoot, abs=0.3)
    assert m_sim.settling_time == pytest.approx(m_ivp.settling_time, abs=0.02)


def test_anti_windup_cuts_the_overshoot_of_a_saturated_step():
    gains = pid.gains_for_poles(ARM, 1.0, [-8.0, -8.0, -8.0])
    os = {}
    for scheme in pid.ANTI_WINDUP:
        p = dict(gains.as_dict(), Ts=0.01, u_max=1.2, Tt=0.05, anti_windup=scheme)
        t, theta = pid.simulate_pid(ARM, p, 1.0, 3.0)
        os[scheme] = step_metrics(t, theta, final_value=1.0).overshoot
    assert os["none"] > 30 and os["back-calculation"] < 2 and os["clamping"] < 10


def test_pid_step_back_calculation_by_hand():
    p = {"Kp": 2.0, "Ki": 4.0, "Kd": 0.5, "Tf": 0.05, "Ts": 0.01, "u_max": 1.0, "Tt": 0.2}
    u, s = pid.pid_step(p, None, 1.0, 0.2)          # v = 1.6, limited to 1
    assert u == 1.0 and s == pytest.approx((0.01 * (4.0 * 0.8 + (1.0 - 1.6) / 0.2), 0.0, 0.2))
    u2, s2 = pid.pid_step(p, s, 1.0, 0.3)           # D = (0.05*0 - 0.5*0.1)/0.06
    D = -0.05 / 0.06
    v = 2.0 * 0.7 + s[0] + D
    assert u2 == pytest.approx(min(v, 1.0)) and s2[1] == pytest.approx(D)
    with pytest.raises(ValueError):
        pid.pid_step(dict(p, anti_windup="magic"), None, 0.0, 0.0)


def test_bad_inputs_fail_loudly():
    with pytest.raises(ValueError):
        PendulumArm(0.0, 0.1, 0.5)
    with pytest.raises(ValueError):
        pid.gains_for_poles(ARM, 0.0, [-1.0, -2.0])
    with pytest.raises(ValueError):
        pid.gains_for_poles(ARM, 0.0, [-0.1, -0.1, -0.1, -0.1])   # too slow for a positive Tf
    with pytest.raises(ValueError):
        pid.p_steady_state_error(ARM, 1.0, 0.5)
