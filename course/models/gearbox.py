# course/models/gearbox.py
"""An ideal (lossless, rigid, backlash-free) gearbox between a motor and its load.

Convention (the notes', section 6.6): the ratio ``eta`` maps motor angle to load angle,

    theta_L = eta * theta_M,

so a *reduction* has ``eta < 1``: a "100:1" gearhead is ``eta = 0.01`` (see
:func:`eta_from_reduction`). Power is conserved, so torque goes the other way,
``tau_out = tau_in / eta``. Seen from the motor, load inertia and damping shrink by
``eta**2``; seen from the load, the rotor's grow by ``1 / eta**2``.

Many catalogues and textbooks use the inverse ``N = 1 / eta`` (``N = 100`` for the same
gearhead); every function here takes ``eta``.
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["eta_from_reduction", "reflected_inertia", "reflected_damping", "backdrive_inertia",
           "backdrive_damping", "output_torque", "output_speed", "load_torque_at_motor",
           "load_acceleration", "optimal_ratio", "derive_optimal_ratio"]


def _ratio(eta):
    arr = np.asarray(eta, dtype=float)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ValueError(f"gearbox: expected a ratio eta > 0 (theta_L = eta theta_M; 0.01 for 100:1), got {eta!r}")
    return arr if np.ndim(eta) else float(arr)


def _out(value, *inputs):
    return value if any(np.ndim(x) for x in inputs) else float(value)


def eta_from_reduction(n):
    """Return ``eta`` for a gearhead sold as ``n:1`` (motor turns ``n`` times per load turn).

    Parameters
    ----------
    n : float
        Reduction as printed on the gearhead, ``n > 0`` (``n > 1`` slows the load down).

    Returns
    -------
    float
        ``1 / n``.

    Examples
    --------
    >>> eta_from_reduction(100)
    0.01
    """
    n = float(n)
    if not (n > 0 and math.isfinite(n)):
        raise ValueError(f"eta_from_reduction: expected a reduction n > 0 (100 for 100:1), got {n!r}")
    return 1.0 / n


def reflected_inertia(J_motor, J_load, eta):
    """Return the inertia the motor feels: ``J_M + eta**2 J_L`` [kg m^2].

    Parameters
    ----------
    J_motor : float or array_like
        Rotor inertia (plus anything rigidly on the motor shaft) [kg m^2].
    J_load : float or array_like
        Load inertia on the output shaft [kg m^2].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M`` (< 1 for a reduction).

    Returns
    -------
    float or ndarray
        Effective inertia on the motor shaft [kg m^2].

    Examples
    --------
    >>> reflected_inertia(1e-5, 1.0, 0.01)   # a 100:1 box hides most of a 1 kg m^2 load
    0.00011
    """
    eta = _ratio(eta)
    return _out(np.asarray(J_motor, dtype=float) + eta**2 * np.asarray(J_load, dtype=float), J_motor, J_load, eta)


def reflected_damping(B_motor, B_load, eta):
    """Return the viscous damping the motor feels: ``B_M + eta**2 B_L`` [N m s/rad].

    Parameters
    ----------
    B_motor : float or array_like
        Viscous friction on the motor shaft [N m s/rad].
    B_load : float or array_like
        Viscous friction on the output shaft [N m s/rad].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M``.

    Returns
    -------
    float or ndarray
        Effective damping on the motor shaft [N m s/rad].

    Examples
    --------
    >>> round(reflected_damping(1e-6, 0.1, 0.1), 12)
    0.001001
    """
    eta = _ratio(eta)
    return _out(np.asarray(B_motor, dtype=float) + eta**2 * np.asarray(B_load, dtype=float), B_motor, B_load, eta)


def backdrive_inertia(J_motor, J_load, eta):
    """Return the inertia felt when turning the output shaft by hand: ``J_L + J_M / eta**2``.

    Parameters
    ----------
    J_motor, J_load : float or array_like
        Rotor and load inertias [kg m^2].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M``.

    Returns
    -------
    float or ndarray
        Effective inertia on the output shaft [kg m^2].

    Examples
    --------
    >>> round(backdrive_inertia(1e-5, 0.0, 0.01), 12)   # the rotor alone, 10 000 times heavier
    0.1
    """
    eta = _ratio(eta)
    return _out(np.asarray(J_load, dtype=float) + np.asarray(J_motor, dtype=float) / eta**2, J_motor, J_load, eta)


def backdrive_damping(B_motor, B_load, eta):
    """Return the damping felt on the output shaft: ``B_L + B_M / eta**2`` [N m s/rad].

    Parameters
    ----------
    B_motor, B_load : float or array_like
        Viscous friction on the motor and output shafts [N m s/rad].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M``.

    Returns
    -------
    float or ndarray
        Effective damping on the output shaft [N m s/rad].

    Examples
    --------
    >>> round(backdrive_damping(1e-6, 0.0, 0.01), 12)
    0.01
    """
    eta = _ratio(eta)
    return _out(np.asarray(B_load, dtype=float) + np.asarray(B_motor, dtype=float) / eta**2, B_motor, B_load, eta)


def output_torque(tau_in, eta):
    """Return the torque on the output shaft for a torque ``tau_in`` on the input: ``tau_in / eta``.

    Parameters
    ----------
    tau_in : float or array_like
        Input (motor-side) torque [N m].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M``.

    Returns
    -------
    float or ndarray
        Output torque [N m] (a lossless box conserves power, so torque scales as ``1/eta``).

    Examples
    --------
    >>> round(output_torque(0.2, 0.01), 9)
    20.0
    """
    eta = _ratio(eta)
    return _out(np.asarray(tau_in, dtype=float) / eta, tau_in, eta)


def output_speed(omega_in, eta):
    """Return the output shaft speed for an input speed ``omega_in``: ``eta * omega_in`` [rad/s].

    Parameters
    ----------
    omega_in : float or array_like
        Input (motor) speed [rad/s].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M``.

    Returns
    -------
    float or ndarray
        Output speed [rad/s].

    Examples
    --------
    >>> output_speed(1000.0, 0.01)
    10.0
    """
    eta = _ratio(eta)
    return _out(eta * np.asarray(omega_in, dtype=float), omega_in, eta)


def load_torque_at_motor(tau_load, eta):
    """Return a torque on the output shaft as the motor feels it: ``eta * tau_load`` [N m].

    Parameters
    ----------
    tau_load : float or array_like
        Torque acting on the output shaft [N m].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M``.

    Returns
    -------
    float or ndarray
        The equivalent torque on the motor shaft [N m].

    Examples
    --------
    >>> load_torque_at_motor(5.0, 0.01)
    0.05
    """
    eta = _ratio(eta)
    return _out(eta * np.asarray(tau_load, dtype=float), tau_load, eta)


def load_acceleration(tau_motor, J_motor, J_load, eta):
    """Return the output shaft's angular acceleration from rest under a motor torque.

    ``eta * tau_M / (J_M + eta**2 J_L)``: the motor accelerates the reflected inertia and the
    load turns ``eta`` times as fast. Damping plays no part from rest.

    Parameters
    ----------
    tau_motor : float or array_like
        Torque on the motor shaft [N m].
    J_motor, J_load : float or array_like
        Rotor and load inertias [kg m^2].
    eta : float or array_like
        Ratio, ``theta_L = eta theta_M``.

    Returns
    -------
    float or ndarray
        Load acceleration [rad/s^2].

    Examples
    --------
    >>> round(load_acceleration(0.1, 1e-5, 0.1, 0.01), 9)
    50.0
    """
    eta = _ratio(eta)
    acc = eta * np.asarray(tau_motor, dtype=float) / reflected_inertia(J_motor, J_load, eta)
    return _out(acc, tau_motor, J_motor, J_load, eta)


def optimal_ratio(J_motor, J_load):
    """Return the ratio that gives the load the largest acceleration: ``sqrt(J_M / J_L)``.

    At this ratio the load inertia reflected onto the motor, ``eta**2 J_L``, equals the rotor
    inertia ("inertia matching"). It does not depend on the motor torque.
    :func:`derive_optimal_ratio` derives it.

    Parameters
    ----------
    J_motor : float
        Rotor inertia [kg m^2] (> 0).
    J_load : float
        Load inertia [kg m^2] (> 0).

    Returns
    -------
    float
        ``eta*`` in the convention ``theta_L = eta theta_M`` (< 1 when the load is the heavier).

    Examples
    --------
    >>> round(optimal_ratio(1e-5, 0.1), 9)   # a 100:1 reduction
    0.01
    """
    J_motor, J_load = float(J_motor), float(J_load)
    if not (J_motor > 0 and J_load > 0):
        raise ValueError(f"optimal_ratio: expected inertias > 0, got J_motor={J_motor!r}, J_load={J_load!r}")
    return math.sqrt(J_motor / J_load)


def derive_optimal_ratio():
    """Derive the acceleration-maximising ratio with sympy.

    Sets the derivative of :func:`load_acceleration` with respect to ``eta`` to zero and keeps
    the positive root, then checks the second derivative is negative there.

    Returns
    -------
    dict
        ``"symbols"``: ``(tau, J_M, J_L, eta)``; ``"acceleration"``: the load acceleration as
        a sympy expression; ``"eta_star"``: the maximising ratio; ``"second_derivative"``: the
        second derivative at ``eta_star`` (negative: a maximum); ``"peak"``: the acceleration
        there.

    Examples
    --------
    >>> d = derive_optimal_ratio()
    >>> d["eta_star"]
    sqrt(J_M)/sqrt(J_L)
    """
    import sympy  # here, not at the top: the graders of the labs using this module do no algebra

    tau, J_M, J_L, eta = sympy.symbols("tau J_M J_L eta", positive=True)
    acc = eta * tau / (J_M + eta**2 * J_L)
    (eta_star,) = sympy.solve(sympy.Eq(sympy.diff(acc, eta), 0), eta)
    second = sympy.simplify(sympy.diff(acc, eta, 2).subs(eta, eta_star))
    peak = sympy.simplify(acc.subs(eta, eta_star))
    return {"symbols": (tau, J_M, J_L, eta), "acceleration": acc, "eta_star": eta_star,
            "second_derivative": second, "peak": peak}
