"""The course's models, one module per topic.

Modules: :mod:`closed_loop`, :mod:`direct_drive`, :mod:`laplace`, :mod:`latency`,
:mod:`dc_motor`, :mod:`gearbox`, :mod:`flexible_joint`, :mod:`tendon_finger`.
Gains follow the convention ``u = -K x``.
"""
