"""DC motor model against independent results: ODE integration, linear algebra, sympy."""
import doctest

import control
import numpy as np
import pytest
import sympy
from scipy.integrate import solve_ivp

from course.models import dc_motor
from course.models.dc_motor import DCMotor, power_balance, rpm_to_rad_per_s, volts_per_krpm_to_si

# Motors of different shapes: inductance small or large next to the mechanics, with and
# without friction, and one whose Kb was given separately from Kt.
MOTORS = {
    "small": DCMotor(R=2.3, L=0.24e-3, Kt=0.0235, J=1.1e-6, B=2e-6),
    "slow-electrics": DCMotor(R=1.0, L=20e-3, Kt=0.05, J=1e-4, B=0.0),
    "separate-kb": DCMotor(R=4.0, L=2e-3, Kt=0.1, J=5e-5, B=1e-4, Kb=0.08),
}


def integrate(motor, V, t_end, n=400, inductance=True, tau_load=0.0):
    """Integrate the armature and rotor equations directly; returns t, theta, omega, current."""
    t = np.linspace(0.0, t_end, n)
    if inductance:
        def rhs(_, x):
            theta, omega, current = x
            return [omega,
                    (motor.Kt * current - motor.B * omega - tau_load) / motor.J,
                    (V - motor.R * current - motor.Kb * omega) / motor.L]
        sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0, 0.0], t_eval=t, method="LSODA", rtol=1e-10, atol=1e-12)
        return t, sol.y[0], sol.y[1], sol.y[2]

    def rhs(_, x):  # current is algebraic: I = (V - Kb w)/R
        theta, omega = x
        current = (V - motor.Kb * omega) / motor.R
        return [omega, (motor.Kt * current - motor.B * omega - tau_load) / motor.J]
    sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0], t_eval=t, method="LSODA", rtol=1e-10, atol=1e-12)
    return t, sol.y[0], sol.y[1], (V - motor.Kb * sol.y[1]) / motor.R


def test_docstring_examples():
    assert doctest.testmod(dc_motor).failed == 0


@pytest.mark.parametrize("name", MOTORS)
@pytest.mark.parametrize("inductance", [True, False])
def test_step_responses_match_ode(name, inductance):
    motor = MOTORS[name]
    V = 12.0
    t_end = 6 * motor.mechanical_time_constant + 6 * motor.electrical_time_constant
    t, theta, omega, _ = integrate(motor, V, t_end, inductance=inductance)
    w_tf = V * control.step_response(motor.speed_tf(inductance), timepts=t).outputs
    th_tf = V * control.step_response(motor.position_tf(inductance), timepts=t).outputs
    scale_w = np.max(np.abs(omega))
    assert np.max(np.abs(w_tf - omega)) < 1e-6 * scale_w
    assert np.max(np.abs(th_tf - theta)) < 1e-6 * np.max(np.abs(theta))


@pytest.mark.parametrize("name", MOTORS)
def test_inductance_to_zero_limit(name):
    base = MOTORS[name]
    w = np.logspace(-1, 1, 7) / base.mechanical_time_constant
    without = base.speed_tf(inductance=False)(1j * w)
    errors = []
    for L in (1e-3 * base.L, 1e-6 * base.L):
        motor = DCMotor(R=base.R, L=L, Kt=base.Kt, J=base.J, B=base.B, Kb=base.Kb)
        errors.append(np.max(np.abs(motor.speed_tf()(1j * w) - without) / np.abs(without)))
    assert errors[1] < errors[0] < 1e-2  # converges as L shrinks
    assert errors[1] < 1e-5
    zero = DCMotor(R=base.R, L=0.0, Kt=base.Kt, J=base.J, B=base.B, Kb=base.Kb)
    assert np.allclose(zero.speed_tf().den[0][0], base.speed_tf(inductance=False).den[0][0], rtol=1e-15)


@pytest.mark.parametrize("name", MOTORS)
def test_no_load_speed_is_the_ode_final_value(name):
    motor = MOTORS[name]
    V = 9.0
    _, _, omega, _ = integrate(motor, V, 30 * motor.mechanical_time_constant + 30 * motor.electrical_time_constant)
    assert motor.no_load_speed(V) == pytest.approx(omega[-1], rel=1e-8)
    assert motor.no_load_speed(V) == pytest.approx(V * float(motor.speed_tf().dcgain()), rel=1e-12)


@pytest.mark.parametrize("name", MOTORS)
def test_torque_speed_line_from_steady_state_equations(name):
    motor = MOTORS[name]
    V = 24.0
    # steady state with a load torque: [R Kb; Kt -B] [I, w] = [V, tau_L]
    A = np.array([[motor.R, motor.Kb], [motor.Kt, -motor.B]])
    for tau_load in np.linspace(0.0, 0.9, 5) * motor.stall_torque(V):
        current, omega = np.linalg.solve(A, [V, tau_load])
        assert motor.torque_speed_line(V, omega) == pytest.approx(tau_load, abs=1e-12 * motor.stall_torque(V))
    # stall: w = 0 forced, unknowns I and tau_L
    current, tau_stall = np.linalg.solve(np.array([[motor.R, 0.0], [motor.Kt, -1.0]]), [V, 0.0])
    assert motor.stall_torque(V) == pytest.approx(tau_stall, rel=1e-12)
    assert motor.stall_current(V) == pytest.approx(current, rel=1e-12)
    line = motor.torque_speed_line(V, np.array([0.0, motor.no_load_speed(V)]))
    assert line[0] == pytest.approx(tau_stall, rel=1e-12) and abs(line[1]) < 1e-12 * tau_stall


def test_ode_with_stall_load_stays_at_rest():
    motor = MOTORS["small"]
    V = 12.0
    # without inductance the stall current flows at once, so a load equal to the stall torque holds the rotor
    _, _, omega, current = integrate(motor, V, 1e-2, inductance=False, tau_load=motor.stall_torque(V))
    assert np.max(np.abs(omega)) < 1e-9 * motor.no_load_speed(V)


@pytest.mark.parametrize("name", MOTORS)
def test_max_power_by_search(name):
    motor = MOTORS[name]
    w = np.linspace(0.0, motor.no_load_speed(12.0), 20001)
    assert motor.max_mechanical_power(12.0) == pytest.approx(np.max(w * motor.torque_speed_line(12.0, w)), rel=1e-6)


@pytest.mark.parametrize("name", MOTORS)
def test_time_constants(name):
    motor = MOTORS[name]
    # mechanical: the single pole of the first-order model
    (pole,) = motor.speed_tf(inductance=False).poles()
    assert -1.0 / pole.real == pytest.approx(motor.mechanical_time_constant, rel=1e-12)
    # electrical: a locked rotor (w = 0) gives a first-order current rise; 63.2 % at L/R
    locked = solve_ivp(lambda _, i: [(12.0 - motor.R * i[0]) / motor.L], (0, motor.electrical_time_constant),
                       [0.0], rtol=1e-11, atol=1e-14)
    assert locked.y[0, -1] / (12.0 / motor.R) == pytest.approx(1 - np.exp(-1), rel=1e-8)


def test_two_poles_separate_when_electrics_are_fast():
    motor = MOTORS["small"]
    assert motor.electrical_time_constant < 0.05 * motor.mechanical_time_constant
    poles = np.sort(motor.speed_tf().poles().real)
    assert poles[0] == pytest.approx(-1 / motor.electrical_time_constant, rel=0.06)
    assert poles[1] == pytest.approx(-1 / motor.mechanical_time_constant, rel=0.06)


def test_power_balance_gives_kt_equals_kb():
    pb = power_balance()
    I, w, R, Kt, Kb = pb["symbols"]
    assert sympy.simplify(pb["Kt"] - Kb) == 0
    # the balance holds identically only with Kt = Kb, and fails for any other value
    lhs_minus_rhs = pb["balance"].lhs - pb["balance"].rhs
    assert sympy.simplify(lhs_minus_rhs.subs(Kt, Kb)) == 0
    assert sympy.simplify(lhs_minus_rhs.subs(Kt, 2 * Kb)) != 0


@pytest.mark.parametrize("kb_ratio", [1.0, 0.8])
def test_power_balance_numerically(kb_ratio):
    """At a steady operating point, shaft power + friction + heat = supply power exactly when Kt = Kb."""
    motor = DCMotor(R=3.0, L=1e-3, Kt=0.05, J=1e-5, B=1e-5, Kb=0.05 * kb_ratio)
    V = 12.0
    _, _, omega, current = integrate(motor, V, 40 * motor.mechanical_time_constant)
    w, i = omega[-1], current[-1]
    mechanical = motor.Kt * i * w               # torque on the rotor times speed
    electrical = V * i - i**2 * motor.R
    if kb_ratio == 1.0:
        assert mechanical == pytest.approx(electrical, rel=1e-8)
    else:
        assert abs(mechanical - electrical) > 1e-3 * electrical


def test_unit_conversions():
    assert rpm_to_rad_per_s(np.array([60.0, 120.0])) == pytest.approx([2 * np.pi, 4 * np.pi])
    # 1 V/krpm: one volt at 1000 rev/min = 1000 * 2 pi / 60 rad/s
    assert volts_per_krpm_to_si(1.0) == pytest.approx(60.0 / (2 * np.pi * 1000.0), rel=1e-15)


@pytest.mark.parametrize("bad", [dict(R=0.0), dict(L=-1e-3), dict(Kt=-0.1), dict(J=0.0), dict(B=float("nan")),
                                 dict(Kb=0.0)])
def test_bad_constants_are_refused(bad):
    args = dict(R=1.0, L=1e-3, Kt=0.05, J=1e-5, B=0.0) | bad
    with pytest.raises(ValueError, match="DCMotor: expected"):
        DCMotor(**args)


def test_worked_examples_of_section_6_6():
    from course.examples import actuators

    assert doctest.testmod(actuators).failed == 0
    e = actuators.equation_6_25()
    K, V = sympy.symbols("K V", positive=True)
    motor = DCMotor(R=1.5, L=0.0, Kt=0.07, J=2e-5, B=0.0)
    # the corrected equation's steady speed is the model's no-load speed; the printed one runs backwards
    assert float(e["steady_speed_derived"].subs({K: 0.07, V: 6.0})) == pytest.approx(motor.no_load_speed(6.0))
    assert float(e["steady_speed_printed"].subs({K: 0.07, V: 6.0})) == pytest.approx(-motor.no_load_speed(6.0))
    assert all(isinstance(ex.agrees, bool) for ex in actuators.worked_examples())
