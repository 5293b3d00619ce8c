# course/examples/actuators.py
"""Section 6.6 of the lecture notes (DC motor and gearbox), recomputed by the models."""
from __future__ import annotations

import math

import numpy as np
import sympy
from sympy.physics import units

from course.examples import WorkedExample
from course.models.dc_motor import DCMotor, power_balance
from course.models.gearbox import (backdrive_damping, backdrive_inertia, eta_from_reduction, output_speed,
                                   output_torque, reflected_damping, reflected_inertia)

__all__ = ["worked_examples", "equation_6_25"]

_NOTES = "lecture notes 003, sec. 6.6"


def equation_6_25():
    """Rearrange the rotor equation of section 6.6 with sympy, and compare with eq. 6.25 as printed.

    The rotor balance is ``J theta'' = K I`` with ``I = (V - K theta')/R`` (inductance
    and friction neglected, ``K = Kt = Kb``). Moving everything to the left-hand side gives the
    derived form; the printed form has ``+ K V/(J R)``.

    Returns
    -------
    dict
        ``"derived"`` and ``"printed"``: the left-hand sides (``= 0``) as sympy expressions in
        ``theta_ddot``, ``theta_dot``; ``"difference"``: derived minus printed, simplified;
        ``"steady_speed_derived"``, ``"steady_speed_printed"``: the speed each predicts once
        the acceleration has died out.

    Examples
    --------
    >>> e = equation_6_25()
    >>> e["steady_speed_derived"], e["steady_speed_printed"]
    (V/K, -V/K)
    """
    K, J, R, V = sympy.symbols("K J R V", positive=True)
    acc, vel = sympy.symbols("theta_ddot theta_dot")
    current = V / R - K * vel / R
    derived = sympy.expand((J * acc - K * current) / J)     # J theta'' - K I = 0, divided by J
    printed = acc + K**2 / (J * R) * vel + K * V / (J * R)
    steady = {name: sympy.solve(expr.subs(acc, 0), vel)[0] for name, expr in (("derived", derived),
                                                                              ("printed", printed))}
    return {"derived": derived, "printed": printed, "difference": sympy.simplify(derived - printed),
            "steady_speed_derived": steady["derived"], "steady_speed_printed": steady["printed"]}


def _eq_6_25():
    e = equation_6_25()
    # the motor model's own no-load speed (frictionless rotor) must be V/K, the derived one
    motor = DCMotor(R=2.0, L=0.0, Kt=0.05, J=1e-5, B=0.0)
    K, V = sympy.symbols("K V", positive=True)
    model_speed = motor.no_load_speed(12.0)
    derived_speed = float(e["steady_speed_derived"].subs({K: motor.Kt, V: 12.0}))
    agrees = sympy.simplify(e["difference"]) == 0
    return WorkedExample(
        key="actuators.eq_6_25_sign",
        title="Rotor equation of the motor without inductance (eq. 6.25)",
        source=f"{_NOTES}, eq. 6.25",
        printed="theta'' + K^2/(J R) theta' + K V/(J R) = 0",
        computed=f"{sympy.sstr(e['derived'])} = 0 (steady speed {e['steady_speed_derived']}; "
                 f"for an example motor DCMotor.no_load_speed gives {model_speed:.4g} rad/s and V/K {derived_speed:.4g})",
        agrees=bool(agrees),
        note=("The voltage term has the wrong sign in the printed equation: rearranging J theta'' = K (V - K theta')/R "
              "puts -K V/(J R) on the left-hand side. As printed, the speed would settle at -V/K, so a positive "
              "voltage would spin the motor backwards; the corrected form settles at +V/K, the no-load speed."),
    )


def _lorentz_current():
    charge_times_velocity = units.coulomb * units.meter / units.second
    dims = units.systems.si.dimsys_SI
    q_v = units.systems.SI.get_dimensional_expr(charge_times_velocity)
    current = units.systems.SI.get_dimensional_expr(units.ampere)
    same = dims.equivalent_dims(sympy.sympify(q_v), sympy.sympify(current))
    ratio = dims.get_dimensional_dependencies(sympy.sympify(q_v) / sympy.sympify(current))
    ratio = " ".join(f"{d.name}^{p}" for d, p in ratio.items()) or "1"
    return WorkedExample(
        key="actuators.lorentz_qv",
        title="What the product q v in the Lorentz force measures",
        source=f"{_NOTES}, 6.6.1 (Lorentz force remark)",
        printed="torque proportional to the current (qV)",
        computed=f"dimension of (q v) / dimension of current = {ratio} (a length, not a pure number)",
        agrees=bool(same),
        note=("The remark equates the current with q V. A charge times its velocity has units of A m (current "
              "times length), not A; and V is the symbol the notes use for the supply voltage. What is proportional "
              "to the current is the force per unit length of wire, I x B, so the torque goes as Kt I with Kt "
              "collecting the number of turns, the loop geometry and the field."),
    )


def _induced_current_direction():
    # A conductor of the armature lies along the shaft (z). Turning with the rotor it moves
    # tangentially (y) through the magnets' radial field (x).
    axis = np.array([0.0, 0.0, 1.0])
    velocity = np.array([0.0, 1.0, 0.0])
    field = np.array([1.0, 0.0, 0.0])
    push = np.cross(velocity, field)                 # direction of q v x B on a positive charge
    along = abs(float(push @ axis)) / float(np.linalg.norm(push))
    perpendicular = math.isclose(along, 0.0, abs_tol=1e-12)
    return WorkedExample(
        key="actuators.induced_current_direction",
        title="Direction of the current the back-emf drives in an armature conductor",
        source=f"{_NOTES}, 6.6.1 (text with Figure 6.11)",
        printed="current perpendicular to the axis of the conductor",
        computed=f"q v x B is along the conductor: |cos| of its angle with the conductor axis = {along:.3g}",
        agrees=perpendicular,
        note=("For a conductor parallel to the shaft, moving with the rotor through the magnets' field, the force "
              "q v x B on its charges points along the conductor, so the induced emf and current run along its "
              "axis (opposing the supply current), not across it; a current in a wire cannot flow across the wire."),
    )


def _kt_equals_kb():
    kt = power_balance()["Kt"]
    kb = sympy.Symbol("K_b", positive=True)
    return WorkedExample(
        key="actuators.kt_equals_kb",
        title="Torque constant from the steady power balance",
        source=f"{_NOTES}, power balance after eq. 6.24",
        printed="K_t = K_b",
        computed=f"K_t = {kt}",
        agrees=bool(sympy.simplify(kt - kb) == 0),
    )


def _hundred_to_one():
    eta = eta_from_reduction(100)
    J_M = 1.0  # any rotor inertia: only the ratio matters
    amplification = backdrive_inertia(J_M, 0.0, eta) / J_M
    torque_gain = output_torque(1.0, eta)
    speed_gain = output_speed(1.0, eta)
    ok = (math.isclose(amplification, 10_000.0, rel_tol=1e-12) and math.isclose(torque_gain, 100.0, rel_tol=1e-12)
          and math.isclose(speed_gain, 0.01, rel_tol=1e-12))
    return WorkedExample(
        key="actuators.hundred_to_one",
        title="A 100:1 reduction (eta = 0.01) seen from the output shaft",
        source=f"{_NOTES}, eq. 6.26 and the backdrive paragraph",
        printed="rotor inertia amplified 10,000 times; 100 times the torque at 1/100 the speed",
        computed=(f"backdriven rotor inertia x {amplification:,.0f}; output torque x {torque_gain:.0f}; "
                  f"output speed x {speed_gain:.2g}"),
        agrees=ok,
    )


def _reflected_load():
    J_M, J_L, B_M, B_L, eta, w = sympy.symbols("J_M J_L B_M B_L eta omega_M", positive=True)
    # kinetic energy and dissipated power, each written per motor speed and per load speed
    energy = J_M * w**2 / 2 + J_L * (eta * w)**2 / 2
    dissipated = B_M * w**2 + B_L * (eta * w)**2
    checks = [
        sympy.simplify(2 * energy / w**2 - (J_M + eta**2 * J_L)),
        sympy.simplify(dissipated / w**2 - (B_M + eta**2 * B_L)),
        sympy.simplify(2 * energy / (eta * w)**2 - (J_L + J_M / eta**2)),
        sympy.simplify(dissipated / (eta * w)**2 - (B_L + B_M / eta**2)),
    ]
    # and the numerical functions against the same expressions at one point
    values = {J_M: 1.1e-6, J_L: 0.01, B_M: 2e-6, B_L: 1e-3, eta: 0.02}
    numeric = [reflected_inertia(1.1e-6, 0.01, 0.02), reflected_damping(2e-6, 1e-3, 0.02),
               backdrive_inertia(1.1e-6, 0.01, 0.02), backdrive_damping(2e-6, 1e-3, 0.02)]
    exprs = [J_M + eta**2 * J_L, B_M + eta**2 * B_L, J_L + J_M / eta**2, B_L + B_M / eta**2]
    numeric_ok = all(math.isclose(n, float(e.subs(values)), rel_tol=1e-12) for n, e in zip(numeric, exprs))
    return WorkedExample(
        key="actuators.reflected_load",
        title="Inertia and damping through the gearbox, from either shaft",
        source=f"{_NOTES}, eq. 6.27 and the backdrive equations",
        printed="J_eff = J_M + eta^2 J_L, B_eff = B_M + eta^2 B_L; backdriven J_L + J_M/eta^2, B_L + B_M/eta^2",
        computed="energy and dissipation give the same four expressions" if all(c == 0 for c in checks)
        else f"residuals {checks}",
        agrees=all(c == 0 for c in checks) and numeric_ok,
    )


def worked_examples():
    """Return the worked examples of section 6.6, recomputed.

    Returns
    -------
    list of WorkedExample

    Examples
    --------
    >>> [ex.key for ex in worked_examples() if not ex.agrees]
    ['actuators.eq_6_25_sign', 'actuators.lorentz_qv', 'actuators.induced_current_direction']
    """
    return [_kt_equals_kb(), _eq_6_25(), _lorentz_current(), _induced_current_direction(), _hundred_to_one(),
            _reflected_load()]
