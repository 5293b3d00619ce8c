"""Flexible joint (link and motor coupled by a spring): pole placement by identification and LQR.

The joint is two inertias joined by a torsion spring. The link (inertia ``m``, position ``q``)
is pulled by the spring only; the motor (inertia ``b``, position ``theta``) is driven by the
torque ``u``::

    m q''     = -d_q q'         + k (theta - q)
    b theta'' = -d_theta theta' - k (theta - q) + u

With the state ``x = [q, q', theta, theta']`` this is ``x' = A x + B u`` with
``B = [0, 0, 0, 1/b]^T``.

Sign convention
---------------
Every gain in the kit follows ``u = -K x`` (python-control's convention), so the closed loop is
``A - B K``. The thesis writes its state feedback with gains ``alpha`` such that the closed loop is
``A + B alpha`` (its characteristic polynomial, eq. 12.12, only follows with that sign). The two are
related by ``alpha = -K``; :func:`thesis_alpha` converts. The thesis's LQR result (eq. 13.11) is
already written as ``u = -K x``.

The second-order mass-spring-damper used to introduce both methods is :class:`MassSpringDamper`.

Modules: :mod:`~course.models.flexible_joint.joint` (:class:`FlexibleJoint`),
:mod:`~course.models.flexible_joint.mass_spring` (:class:`MassSpringDamper`),
:mod:`~course.models.flexible_joint.poles` (target poles, the thesis's gain sign) and
:mod:`~course.models.flexible_joint.symbolic` (the sympy derivations); the thesis's tables are in
:mod:`course.models.sources`. Every name is re-exported here.
"""
from __future__ import annotations

from course.models._linear import _as_gain_row, _closed_loop_matrix, _lqr_row, _propagate, _riccati
from course.models.flexible_joint.joint import FlexibleJoint
from course.models.flexible_joint.mass_spring import MassSpringDamper
from course.models.flexible_joint.poles import (sort_poles, thesis_alpha, two_oscillator_coefficients,
                                                two_oscillator_poles)
from course.models.sources import (STIFFNESS_RANGE, TABLE_12_1, TABLE_12_1_TARGET, TABLE_13_1_INPUT_COSTS,
                                   TABLE_13_1_Q, TABLE_13_1_R)

__all__ = [
    "TABLE_12_1",
    "TABLE_12_1_TARGET",
    "TABLE_13_1_Q",
    "TABLE_13_1_R",
    "TABLE_13_1_INPUT_COSTS",
    "STIFFNESS_RANGE",
    "FlexibleJoint",
    "MassSpringDamper",
    "characteristic_polynomial_coefficients",
    "identification_jacobian_symbolic",
    "two_oscillator_coefficients",
    "two_oscillator_poles",
    "thesis_alpha",
    "sort_poles",
]


#: The names of :mod:`~course.models.flexible_joint.symbolic`, imported at first use: sympy costs
#: about a second to import, and the graders using this package do no algebra.
_SYMBOLIC = ("_symbolic_closed_loop", "characteristic_polynomial_coefficients", "identification_jacobian_symbolic")


def __getattr__(name):
    if name in _SYMBOLIC:
        from course.models.flexible_joint import symbolic

        return getattr(symbolic, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
