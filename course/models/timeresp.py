"""The one result type of every time response in :mod:`course.models`.

The house rule for the models: plants are classes, analyses are functions, and every function or
method that simulates a time response returns a :class:`TimeResponse`. Like python-control's
``TimeResponseData`` it unpacks as ``t, y = response``, so code written for a ``(t, y)`` pair keeps
working; the state, the input and any other signal the simulation produced are attributes.
"""
import numpy as np

__all__ = ["TimeResponse"]

_FIELDS = ("t", "y", "x", "u")


class TimeResponse:
    """A simulated time response: the time points, the output and optionally state, input and named signals.

    Unpacks as ``t, y = response`` (iteration yields ``t`` then ``y``; ``response[0]`` and
    ``response[1]`` index the same pair). Every other signal is read by name: ``response.x``,
    ``response.u`` and the keys of ``signals`` (``response.theta``, ...). Signals are stored as
    given (no copy), one row per time point; the attributes cannot be reassigned.

    Parameters
    ----------
    t : array_like, shape (n,)
        Time points [s].
    y : array_like, shape (n,) or (n, p)
        Output, one row per time point: the signal the response is about (the measured or
        tracked quantity).
    x : array_like, shape (n, k), optional
        State, one row per time point.
    u : array_like, shape (n,) or (n, m), optional
        Input applied at each time point.
    signals : dict of str to array_like, optional
        Further named signals, each with one row per time point (for example the angle under a
        name that says what it is, or an estimate). A name must be an identifier, must not start
        with an underscore and must not be one of ``t``, ``y``, ``x``, ``u``.

    Returns
    -------
    TimeResponse

    Raises
    ------
    ValueError
        If ``t`` is not one-dimensional, a signal does not have one row per time point, or a
        signal name is not allowed.

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 3)
    >>> resp = TimeResponse(t, 2 * t, u=np.ones(3), signals={"theta": 2 * t})
    >>> t, y = resp
    >>> y.tolist(), resp.u.tolist(), resp.theta.tolist()
    ([0.0, 1.0, 2.0], [1.0, 1.0, 1.0], [0.0, 1.0, 2.0])
    >>> resp
    TimeResponse(3 samples, t 0..1 s; y (3,), u (3,); signals: theta)
    """

    __slots__ = ("t", "y", "x", "u", "_signals")

    def __init__(self, t, y, x=None, u=None, *, signals=None):
        t = np.asarray(t, dtype=float)
        if t.ndim != 1:
            raise ValueError(f"t must be one-dimensional, got shape {t.shape}")
        values = {"t": t, "y": np.asarray(y), "x": x, "u": u}
        extra = {}
        for name, value in dict(signals or {}).items():
            if not (isinstance(name, str) and name.isidentifier()) or name.startswith("_") or name in _FIELDS:
                raise ValueError(f"signal name {name!r} is not allowed: use an identifier that does not start "
                                 f"with '_' and is not one of {', '.join(_FIELDS)}")
            extra[name] = value
        for name, value in list(values.items()) + list(extra.items()):
            if value is None or name == "t":
                continue
            arr = np.asarray(value)
            if arr.ndim == 0 or arr.shape[0] != t.size:
                raise ValueError(f"signal {name!r} must have one row per time point ({t.size}), "
                                 f"got shape {arr.shape}")
            if name in values:
                values[name] = arr
            else:
                extra[name] = arr
        for name in _FIELDS:
            object.__setattr__(self, name, values[name])
        object.__setattr__(self, "_signals", extra)

    @property
    def signals(self):
        """The named signals beyond ``t``, ``y``, ``x`` and ``u``.

        Returns
        -------
        dict of str to numpy.ndarray
            A new dict each call (the arrays are the stored ones).

        Examples
        --------
        >>> sorted(TimeResponse([0.0], [1.0], signals={"b": [2.0], "a": [3.0]}).signals)
        ['a', 'b']
        """
        return dict(self._signals)

    def __getattr__(self, name):
        # only called when normal lookup fails: the named signals
        try:
            return object.__getattribute__(self, "_signals")[name]
        except KeyError:
            names = ", ".join(sorted(self._signals)) or "none"
            raise AttributeError(f"TimeResponse has no signal {name!r} (named signals: {names})") from None

    def __setattr__(self, name, value):
        raise AttributeError("a TimeResponse cannot be changed; build a new one")

    def __dir__(self):
        return sorted(set(object.__dir__(self)) | set(self._signals))

    def __iter__(self):
        return iter((self.t, self.y))

    def __len__(self):
        return 2

    def __getitem__(self, index):
        return (self.t, self.y)[index]

    def __reduce__(self):
        # pickling and copying go through the constructor (the attributes cannot be set one by one)
        return _rebuild, (self.t, self.y, self.x, self.u, self._signals)

    def __repr__(self):
        n = self.t.size
        span = f"t {self.t[0]:.4g}..{self.t[-1]:.4g} s" if n else "no time points"
        shapes = ", ".join(f"{name} {getattr(self, name).shape}" for name in ("y", "x", "u")
                           if getattr(self, name) is not None)
        names = f"; signals: {', '.join(self._signals)}" if self._signals else ""
        return f"TimeResponse({n} samples, {span}; {shapes}{names})"


def _rebuild(t, y, x, u, signals):
    return TimeResponse(t, y, x, u, signals=signals)
