"""Tendon-driven finger: motors pull elastic tendons that turn the joints (two-time-scale control).

Model
-----
``m`` motors (positions ``theta``, diagonal inertia ``B``, pulley radii ``E = diag(r)``) pull ``m``
tendons that wrap ``n`` joints (positions ``q``, link inertia ``M``). A tendon's stretch is the
length the motor has wound up minus the length the joints have paid out::

    s   = E theta - P q            (P: m x n coupling matrix, metres per radian)
    f_t = phi(s)                   (tendon force, strictly increasing in s)

    B theta'' = -E^T f_t + tau_m + b_m(theta')           (motor side; b_m is the friction torque
                                                          acting on the motor, so theta'^T b_m <= 0)
    M q''     + C q' + g + b_q(q') = P^T f_t + tau_ext    (link side; b_q = D_q q' resists motion)

so ``P^T`` maps tendon forces to joint torques and ``P`` maps joint motion to tendon travel: ``P``
must be ``m x n`` (the thesis states ``n x m``; see :mod:`course.examples.tendon`). The default
finger has one joint (``C = 0`` and ``g = 0``: the finger moves in a horizontal plane) and two
antagonistic tendons.

Tendon law
----------
:class:`ExponentialTendon`: ``phi(s) = k0 s_c (exp(s / s_c) - 1)``. Its stiffness
``phi'(s) = k0 + phi(s) / s_c`` grows linearly with the force, which is how a pretension sets the
mechanical stiffness of an antagonistic joint.

Controllers
-----------
* :func:`force_control_torque`: the tendon force PD law with force feedforward and friction
  compensation (thesis eq. 11.3, with the desired force as the feedforward; see the errata).
* :func:`impedance_torque`: the joint impedance law (eq. 11.4/11.10, with velocity damping).
* :func:`tendon_forces`: tendon forces that produce a joint torque, from the pseudo-inverse of
  ``P^T`` plus a pretension along a positive null-space direction, so every tendon keeps pulling.

Stability
---------
* Singular perturbation: :func:`boundary_layer_poles` (force loop, link frozen),
  :func:`reduced_poles` (link loop with ideal tendon forces), :func:`time_scale_ratio`, and the
  full linearised loop :func:`closed_loop_matrix` with :func:`slow_pole_error`, and the kit's one
  definition of the test, :func:`singular_perturbation_test` (from arrays, as lab 5 part D writes it) and
  :func:`singular_perturbation_holds` (from a controller): speed ratio >= :data:`SP_MIN_RATIO`, slow-pole
  error <= :data:`SP_MAX_ERROR`, and a stable sampled loop with the control delay
  (:func:`sampled_spectral_radius`).
* Cascade: :func:`cascade_W`, :func:`schur_condition`, :func:`cascade_G`, :func:`cascade_system`,
  :func:`cascade_lyapunov`.

Simulation: :func:`simulate` (scipy ``solve_ivp``, sample-and-hold control with a delay).

Modules: :mod:`~course.models.tendon_finger.plant` (the tendon law, the finger, its parameters),
:mod:`~course.models.tendon_finger.control` (the control laws and their gains),
:mod:`~course.models.tendon_finger.two_time_scale` (singular perturbation and the sampled loop),
:mod:`~course.models.tendon_finger.cascade` (Lyapunov functions and the cascade condition) and
:mod:`~course.models.tendon_finger.simulate` (time and frequency responses). Every name is re-exported here.
"""
from __future__ import annotations

from course.models.sources import STIFFNESS_RANGE, TABLE_12_1  # importable from here before the split
from course.models.tendon_finger.cascade import (cascade_G, cascade_lyapunov, cascade_system, cascade_W,
                                                force_error_matrix, force_lyapunov, impedance_lyapunov, printed_W,
                                                schur_condition)
from course.models.tendon_finger.control import (FingerController, force_control_torque, force_gains_for_bandwidth,
                                                friction_compensation, impedance_gains, impedance_torque, tendon_forces)
from course.models.tendon_finger.plant import (_LINK_VISCOUS, _LINK_VISCOUS_NOTE, _NOMINAL_PRETENSION, _R, _S_C,
                                              CONTROL_DELAY, PARAMETERS, ExponentialTendon, TendonFinger, _diag,
                                              _positive_null_vector, _solve_positive_null_vector, default_finger,
                                              link_damping_ratio, positive_null_vector, pretension_for_joint_stiffness)
from course.models.tendon_finger.simulate import _rhs, frequency_response, simulate, sine_gain
from course.models.tendon_finger.two_time_scale import (SP_MAX_ERROR, SP_MIN_RATIO, _linear_friction,
                                                       _plant_and_feedback, _tendon_stiffness_matrix,
                                                       boundary_layer_poles, closed_loop_matrix,
                                                       fastest_stable_force_loop, reduced_poles,
                                                       sampled_spectral_radius, singular_perturbation_holds,
                                                       singular_perturbation_test, slow_pole_error, time_scale_ratio)

__all__ = [
    "PARAMETERS",
    "CONTROL_DELAY",
    "ExponentialTendon",
    "TendonFinger",
    "default_finger",
    "pretension_for_joint_stiffness",
    "friction_compensation",
    "force_control_torque",
    "impedance_torque",
    "positive_null_vector",
    "tendon_forces",
    "force_gains_for_bandwidth",
    "impedance_gains",
    "FingerController",
    "closed_loop_matrix",
    "boundary_layer_poles",
    "reduced_poles",
    "time_scale_ratio",
    "slow_pole_error",
    "singular_perturbation_holds",
    "singular_perturbation_test",
    "SP_MIN_RATIO",
    "SP_MAX_ERROR",
    "link_damping_ratio",
    "force_lyapunov",
    "impedance_lyapunov",
    "force_error_matrix",
    "cascade_W",
    "printed_W",
    "schur_condition",
    "cascade_G",
    "cascade_system",
    "cascade_lyapunov",
    "simulate",
    "frequency_response",
    "sine_gain",
    "sampled_spectral_radius",
    "fastest_stable_force_loop",
]
