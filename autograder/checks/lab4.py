"""Checks of lab 4, "DC motor and gearbox": every expected value comes from course.models.

Input design (drawn per student from the check's ``rng``, plus fixed edge cases every student gets):

* ``motor_transfer_functions``: small motors with friction large enough to matter (R B / Kt^2 from 5 % to
  50 %), with and without inductance; the L = 0 motors have poles up to 1e5 rad/s, so every test is
  scale-free (the integrator of position_tf is tested by w |G(j w)| -> the speed DC gain as w -> 0, not
  by a threshold in absolute units); frequencies span the motor's own poles.
* ``torque_constant_from_power_balance``: the expression at random positive values of I, omega, R, K_b.
* ``stall_torque``/``no_load_speed``: voltages from 3 to 48 V (not the notebook's 24 V), B = 0 edge case.
* gearbox functions: reductions 5:1 to 200:1, the notes' 100:1, and a speed-up (eta > 1) that a formula
  written with the reduction n = 1/eta gets wrong.
* ``load_acceleration``/``best_gear_ratio``: load/rotor inertia ratios 10 to 1e5, plus fixed cases with the
  optimum far outside a plausible search bracket: a 1e8 ratio (eta* = 1e-4, a 10000:1 box) and a load
  lighter than the rotor (eta* > 1, a speed-up).
"""

import control
import numpy as np
import sympy

from autograder.framework import check, evaluate_tf, expect_close, expect_siso_tf, expect_true, fail
from course.models import gearbox
from course.models.dc_motor import DCMotor, power_balance

LAB = "lab4"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states the rule.
FORBIDDEN_CALLS = {
    "*": ("course.models",),
}


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def _motor_constants(rng, inductance=True):
    """A plausible small motor; friction large enough that forgetting it changes the answers."""
    R = float(rng.uniform(0.5, 8.0))
    Kt = float(rng.uniform(0.01, 0.2))
    J = float(10 ** rng.uniform(-6, -4))
    B = float(rng.uniform(0.05, 0.5) * Kt**2 / R)        # R B / Kt^2 between 5 % and 50 %
    L = float(rng.uniform(0.05, 5.0) * 1e-3) if inductance else 0.0
    return {"R": R, "L": L, "Kt": Kt, "J": J, "B": B}


def _gear_inputs(rng):
    """Motor- and load-side values (inertias in kg m^2, or dampings in N m s/rad) and a ratio eta < 1.

    The load-side value is 10 to 100 000 times the motor's, as in a geared robot joint, and
    eta = theta_L / theta_M is a reduction between 5:1 and 200:1.
    """
    motor = float(10 ** rng.uniform(-6, -4))
    load = float(motor * 10 ** rng.uniform(1, 5))
    eta = float(1.0 / rng.uniform(5.0, 200.0))
    return motor, load, eta


# ---------------------------------------------------------------------------------------------
# comparing transfer functions by their frequency response
# ---------------------------------------------------------------------------------------------

def _frequencies(expected):
    """Frequencies spanning the poles of ``expected`` (rad/s)."""
    mags = [abs(p) for p in expected.poles() if abs(p) > 0]
    return np.geomspace(0.1 * min(mags), 10 * max(mags), 7)


def _check_motor_tfs(student, constants, hidden=False):
    inputs = dict(constants)
    got = student.call("motor_transfer_functions", *[constants[k] for k in ("R", "L", "Kt", "J", "B")])
    if not (isinstance(got, (tuple, list)) and len(got) == 2):
        fail("expected a pair (speed_tf, position_tf)", what="motor transfer functions", inputs=inputs)
    speed, position = got
    motor = DCMotor(**constants)
    expect_siso_tf(speed, what="voltage-to-speed transfer function", inputs=inputs, input_name="voltage")
    expect_siso_tf(position, what="voltage-to-position transfer function", inputs=inputs, input_name="voltage")
    w = _frequencies(motor.speed_tf())
    s = 1j * w
    # the frequencies are placed around the expected poles, so a hidden check does not list them
    at = ("at 7 frequencies spanning the motor's poles" if hidden
          else f"at s = j w for w = {np.array2string(w, precision=3)} rad/s")
    # steady state first: the speed per volt the motor settles at
    expect_close(evaluate_tf(speed, 1e-12 * min(w)), float(motor.speed_tf().dcgain()), rtol=1e-5,
                 what="steady-state speed per volt of speed_tf, W(0)/V(0) in (rad/s)/V", inputs=inputs,
                 hint="In steady state the back-emf Kb w opposes the supply and the friction B w loads the rotor.")
    expect_close(evaluate_tf(speed, s), motor.speed_tf()(s), rtol=1e-6, atol=0,
                 what=f"speed_tf evaluated {at}", inputs=inputs,
                 hint="Eliminate I between V = (L s + R) I + Kb W and (J s + B) W = Kt I, with Kb = Kt.")
    # scale-free test of the integrator: w |G(j w)| tends to the speed DC gain as w -> 0, whatever the
    # units (an L = 0 motor may have its pole above 1e4 rad/s, so no absolute threshold would be fair)
    w_low = 1e-6 * min(w)
    low = evaluate_tf(position, 1j * w_low)
    speed_dc = abs(float(motor.speed_tf().dcgain()))
    integrated = w_low * abs(low) if np.isfinite(low) else np.inf
    expect_true(np.isfinite(integrated) and abs(integrated - speed_dc) <= 1e-4 * speed_dc,
                "the angle must integrate the speed, so position_tf = speed_tf / s: at low frequency "
                "w |position_tf(j w)| must tend to the steady-state speed per volt; "
                f"yours gives w |G(j w)| = {integrated:.4g} at w = {w_low:.3g} rad/s"
                + ("" if hidden else f" (speed per volt: {speed_dc:.4g})"),
                what="voltage-to-position transfer function", inputs=inputs)
    expect_close(evaluate_tf(position, s), motor.position_tf()(s), rtol=1e-6, atol=0,
                 what=f"position_tf evaluated {at}", inputs=inputs,
                 hint="Theta(s) = W(s) / s.")


@check("motor_transfer_functions", points=1)
def test_motor_tfs_public(student, rng):
    _check_motor_tfs(student, _motor_constants(rng))


@check("motor_transfer_functions", points=2, hidden=True)
def test_motor_tfs_hidden(student, rng):
    for _ in range(2):
        _check_motor_tfs(student, _motor_constants(rng), hidden=True)
    _check_motor_tfs(student, _motor_constants(rng, inductance=False), hidden=True)   # L = 0: a first-order speed model


# ---------------------------------------------------------------------------------------------
# Kt = Kb from the power balance
# ---------------------------------------------------------------------------------------------

_PB_NAMES = {"I", "omega", "R", "K_b"}


def _check_power_balance(student, rng, trials):
    got = student.call("torque_constant_from_power_balance")
    what = "K_t solved from the power balance"
    if not isinstance(got, sympy.Basic):
        fail(f"expected a sympy expression in the symbols I, omega, R, K_b; got {type(got).__name__}", what=what)
    names = {str(sym) for sym in got.free_symbols}
    if "V" in names:
        fail("the result still contains V; replace it with the loop equation V = I R + K_b omega", what=what)
    if "K_t" in names:
        fail("the result still contains K_t; solve the balance for K_t", what=what)
    if not names <= _PB_NAMES:
        fail(f"the result uses symbols {sorted(names - _PB_NAMES)} that are not among I, omega, R, K_b", what=what)
    reference = power_balance()["Kt"]
    ref_symbols = {str(sym): sym for sym in power_balance()["symbols"]}
    for _ in range(trials):
        values = {name: float(rng.uniform(0.1, 5.0)) for name in _PB_NAMES}
        got_value = _real_if_close(complex(got.subs({sym: values[str(sym)] for sym in got.free_symbols}).evalf()))
        expected = _real_if_close(complex(reference.subs({ref_symbols[n]: v for n, v in values.items()
                                                          if n in ref_symbols}).evalf()))
        point = ", ".join(f"{k}={v:.4g}" for k, v in sorted(values.items()))
        expect_close(got_value, expected, rtol=1e-9, what=f"{what}, with the symbols set to {point}",
                     hint="Mechanical power out = electrical power in minus the I^2 R losses.")


def _real_if_close(z):
    return z.real if abs(z.imag) <= 1e-12 * max(1.0, abs(z.real)) else z


@check("torque_constant_from_power_balance", points=1)
def test_power_balance_public(student, rng):
    _check_power_balance(student, rng, trials=1)


@check("torque_constant_from_power_balance", points=2, hidden=True)
def test_power_balance_hidden(student, rng):
    _check_power_balance(student, rng, trials=4)


# ---------------------------------------------------------------------------------------------
# stall torque and no-load speed
# ---------------------------------------------------------------------------------------------

def _check_stall(student, rng):
    c = _motor_constants(rng)
    V = float(rng.uniform(3.0, 48.0))
    inputs = {"V": V, "R": c["R"], "Kt": c["Kt"]}
    got = student.call("stall_torque", V, c["R"], c["Kt"])
    expect_close(got, DCMotor(**c).stall_torque(V), rtol=1e-9, what="stall torque in N m", inputs=inputs,
                 hint="With the rotor held still there is no back-emf.")


@check("stall_torque", points=1)
def test_stall_torque_public(student, rng):
    _check_stall(student, rng)


@check("stall_torque", points=2, hidden=True)
def test_stall_torque_hidden(student, rng):
    for _ in range(3):
        _check_stall(student, rng)


def _check_no_load(student, rng):
    c = _motor_constants(rng)
    V = float(rng.uniform(3.0, 48.0))
    inputs = {"V": V, "R": c["R"], "Kt": c["Kt"], "B": c["B"]}
    got = student.call("no_load_speed", V, c["R"], c["Kt"], c["B"])
    expect_close(got, DCMotor(**c).no_load_speed(V), rtol=1e-9, what="no-load speed in rad/s", inputs=inputs,
                 hint="In steady state the torque Kt I only balances the friction B w, and V = R I + Kb w.")


@check("no_load_speed", points=1)
def test_no_load_speed_public(student, rng):
    _check_no_load(student, rng)


@check("no_load_speed", points=2, hidden=True)
def test_no_load_speed_hidden(student, rng):
    for _ in range(3):
        _check_no_load(student, rng)
    # without friction the answer is V / Kb
    c = _motor_constants(rng) | {"B": 0.0}
    got = student.call("no_load_speed", 12.0, c["R"], c["Kt"], 0.0)
    expect_close(got, DCMotor(**c).no_load_speed(12.0), rtol=1e-9, what="no-load speed in rad/s with B = 0",
                 inputs={"V": 12.0, "R": c["R"], "Kt": c["Kt"], "B": 0.0})


# ---------------------------------------------------------------------------------------------
# reflected and backdriven inertia and damping
# ---------------------------------------------------------------------------------------------

_GEAR = {
    "reflected_inertia": (gearbox.reflected_inertia, "J", "inertia felt by the motor, kg m^2",
                          "The load turns eta times as fast as the motor; compare kinetic energies."),
    "reflected_damping": (gearbox.reflected_damping, "B", "damping felt by the motor, N m s/rad",
                          "Compare the power the two dampers dissipate at a given motor speed."),
    "backdrive_inertia": (gearbox.backdrive_inertia, "J", "inertia felt at the output shaft, kg m^2",
                          "Seen from the load, the motor turns 1/eta times as fast."),
    "backdrive_damping": (gearbox.backdrive_damping, "B", "damping felt at the output shaft, N m s/rad",
                          "Seen from the load, the motor turns 1/eta times as fast."),
}


def _check_gear(student, rng, function, cases):
    reference, kind, what, hint = _GEAR[function]
    for i in range(cases):
        motor, load, eta = _gear_inputs(rng)
        if i == cases - 1 and cases > 1:
            eta = gearbox.eta_from_reduction(100)          # the notes' 100:1 reduction
        elif i == cases - 2 and cases > 2:
            eta = round(float(rng.uniform(1.5, 4.0)), 3)   # a speed-up: eta > 1
        names = (f"{kind}_motor", f"{kind}_load", "eta")
        inputs = dict(zip(names, (motor, load, eta)))
        got = student.call(function, motor, load, eta)
        # atol=0: the values are as small as 1e-6, where the default atol would hide a wrong answer
        expect_close(got, reference(motor, load, eta), rtol=1e-9, atol=0, what=what, inputs=inputs, hint=hint)


@check("reflected_inertia", points=1)
def test_reflected_inertia_public(student, rng):
    _check_gear(student, rng, "reflected_inertia", 1)


@check("reflected_inertia", points=2, hidden=True)
def test_reflected_inertia_hidden(student, rng):
    _check_gear(student, rng, "reflected_inertia", 4)


@check("reflected_damping", points=1)
def test_reflected_damping_public(student, rng):
    _check_gear(student, rng, "reflected_damping", 1)


@check("reflected_damping", points=2, hidden=True)
def test_reflected_damping_hidden(student, rng):
    _check_gear(student, rng, "reflected_damping", 4)


@check("backdrive_inertia", points=1)
def test_backdrive_inertia_public(student, rng):
    _check_gear(student, rng, "backdrive_inertia", 1)


@check("backdrive_inertia", points=2, hidden=True)
def test_backdrive_inertia_hidden(student, rng):
    _check_gear(student, rng, "backdrive_inertia", 4)


@check("backdrive_damping", points=1)
def test_backdrive_damping_public(student, rng):
    _check_gear(student, rng, "backdrive_damping", 1)


@check("backdrive_damping", points=2, hidden=True)
def test_backdrive_damping_hidden(student, rng):
    _check_gear(student, rng, "backdrive_damping", 4)


# ---------------------------------------------------------------------------------------------
# load acceleration and the best ratio
# ---------------------------------------------------------------------------------------------

def _check_acceleration(student, rng, eta=None):
    tau = float(rng.uniform(0.01, 1.0))
    J_M, J_L, drawn = _gear_inputs(rng)
    eta = drawn if eta is None else eta
    inputs = {"tau_motor": tau, "J_motor": J_M, "J_load": J_L, "eta": eta}
    got = student.call("load_acceleration", tau, J_M, J_L, eta)
    expect_close(got, gearbox.load_acceleration(tau, J_M, J_L, eta), rtol=1e-9,
                 what="load acceleration from rest in rad/s^2", inputs=inputs,
                 hint="The motor accelerates the reflected inertia; the load turns eta times as fast.")


@check("load_acceleration", points=1)
def test_load_acceleration_public(student, rng):
    _check_acceleration(student, rng)


@check("load_acceleration", points=2, hidden=True)
def test_load_acceleration_hidden(student, rng):
    for _ in range(3):
        _check_acceleration(student, rng)
    _check_acceleration(student, rng, eta=round(float(rng.uniform(1.5, 4.0)), 3))    # a speed-up


def _check_best_ratio(student, rng, inertia_ratio=None):
    J_M, J_L, _ = _gear_inputs(rng)
    if inertia_ratio is not None:
        J_L = J_M * inertia_ratio
    inputs = {"J_motor": J_M, "J_load": J_L}
    got = student.call("best_gear_ratio", J_M, J_L)
    expected = gearbox.optimal_ratio(J_M, J_L)
    expect_true(np.ndim(got) == 0, "return one number, the ratio eta = theta_L / theta_M",
                what="gear ratio maximising load acceleration", inputs=inputs)
    got = float(np.real(got))
    if got > 1.0 and J_L > J_M:
        # true of every load heavier than the rotor, so the message gives nothing away in a hidden check
        fail("got a ratio above 1 (a speed-up); for a load heavier than the rotor the best ratio is a reduction. "
             "Return eta = theta_L / theta_M, not the reduction n = 1/eta", what="gear ratio maximising load acceleration",
             inputs=inputs)
    # 1e-4: a closed form passes easily, and so does a careful numerical maximisation
    expect_close(got, expected, rtol=1e-4, atol=0, what="gear ratio eta* maximising load acceleration", inputs=inputs,
                 hint="Differentiate the load acceleration with respect to eta and set it to zero.")


@check("best_gear_ratio", points=1)
def test_best_gear_ratio_public(student, rng):
    _check_best_ratio(student, rng)


@check("best_gear_ratio", points=2, hidden=True)
def test_best_gear_ratio_hidden(student, rng):
    for _ in range(3):
        _check_best_ratio(student, rng)
    # the optimum far outside a plausible search bracket: a 10000:1 box, and a speed-up for a light load
    _check_best_ratio(student, rng, inertia_ratio=float(10 ** rng.uniform(7.5, 8.5)))
    _check_best_ratio(student, rng, inertia_ratio=float(rng.uniform(0.05, 0.5)))
