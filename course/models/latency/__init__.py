# latency/ - the direct-drive loop with a computational delay, continuous and sampled
"""The direct-drive arm loop K/(s(s+a)) with a pure delay, its Padé models and its sampled version.

The continuous loop with a delay ``t0`` has the characteristic quasi-polynomial

    f(s) = s^2 + a s + K exp(-s t0),

which has infinitely many roots once ``t0 > 0``. :func:`delay_roots` finds the rightmost ones on
``f`` itself (Lambert-W and Padé estimates only seed Newton's method) and proves with the argument
principle that none was skipped. :func:`critical_delay` gives the delay at which the loop reaches
the edge of stability in closed form. The sampled loop (zero-order hold, period ``T``, ``d`` samples of
delay) is built with python-control; :func:`largest_stable_gain` bisects on its spectral radius and
:func:`unit_circle_crossing_gains` finds the same gain from the root-locus crossing of ``|z| = 1``.

Modules: :mod:`~course.models.latency.roots` (the quasi-polynomial, its roots and their seeds),
:mod:`~course.models.latency.response` (step and frequency responses), :mod:`~course.models.latency.pade`
(Padé models and their error) and :mod:`~course.models.latency.sampled` (the sampled loop). Every name
is re-exported here.
"""
from __future__ import annotations

from course.models.latency.pade import pade_closed_loop, pade_delay, pade_error, pade_order_for_accuracy
from course.models.latency.response import delayed_open_loop_frd, delayed_step_response, open_loop
from course.models.latency.roots import (_check_loop, _contour_phase_change, _edge_phase_change, _lambert_seeds,
                                         _lambertw_from_log, _newton, _right_bound, _unique_conjugate_closed,
                                         count_roots_in_box, critical_delay, critical_delay_by_tracking,
                                         critical_gain, delay_characteristic, delay_characteristic_derivative,
                                         delay_roots, pade_roots, real_root_merge, rightmost_root_real_part)
from course.models.latency.sampled import (_check_discrete, _zoh_unit_plant, alias_frequency, discrete_closed_loop,
                                           discrete_open_loop, discrete_poles, largest_stable_gain, spectral_radius,
                                           unit_circle_crossing_gains)

__all__ = [
    "delay_characteristic",
    "delay_characteristic_derivative",
    "delay_roots",
    "count_roots_in_box",
    "rightmost_root_real_part",
    "critical_delay",
    "critical_delay_by_tracking",
    "critical_gain",
    "real_root_merge",
    "delayed_step_response",
    "open_loop",
    "delayed_open_loop_frd",
    "pade_delay",
    "pade_closed_loop",
    "pade_roots",
    "pade_error",
    "pade_order_for_accuracy",
    "alias_frequency",
    "discrete_open_loop",
    "discrete_closed_loop",
    "discrete_poles",
    "spectral_radius",
    "largest_stable_gain",
    "unit_circle_crossing_gains",
]
