"""The course's models, one module per topic.

Modules: :mod:`closed_loop`, :mod:`direct_drive`, :mod:`laplace`, :mod:`latency`,
:mod:`dc_motor`, :mod:`gearbox`, :mod:`flexible_joint`, :mod:`tendon_finger`,
:mod:`two_link_arm`, :mod:`roger`, :mod:`timeresp`; the thesis's tables are in :mod:`sources`. :mod:`latency`,
:mod:`flexible_joint` and :mod:`tendon_finger` are packages of single-purpose modules that
re-export every name. Import the module you need (``from course.models import
gearbox``); the package itself exports no names.
Gains follow the convention ``u = -K x``.
Plants are classes, analyses are functions, and every time response is a
:class:`~course.models.timeresp.TimeResponse` (it unpacks as ``t, y``); units are written in
square brackets after a description (``[s]``, ``[N m]``).
"""

__all__: list[str] = []
