"""The Laplace transform as sympy objects: the table of pairs, three theorems, partial fractions.

``F(s) = integral_0^oo f(t) exp(-s t) dt``. The integral exists for ``Re(s)`` beyond some
abscissa when ``f`` is piecewise continuous and of exponential order (``|f(t)| <= M exp(c t)`` for
all ``t`` larger than some finite ``T``).

:data:`TRANSFORM_PAIRS` holds the pairs commonly met in linear systems and :data:`THEOREMS` the
derivative, integral and time-shift theorems. :func:`partial_fractions` splits a rational ``F(s)``
into terms ``c / (s - p)^k`` (repeated poles included) and :func:`inverse_laplace` turns each term
into ``c t^(k-1) exp(p t) / (k-1)!``, pairing complex-conjugate poles into real sines and cosines.
"""
from __future__ import annotations

import dataclasses
from typing import Callable

import numpy as np
import sympy as sp

__all__ = [
    "t",
    "s",
    "LaplacePair",
    "LaplaceTheorem",
    "TRANSFORM_PAIRS",
    "THEOREMS",
    "pair",
    "laplace_transform",
    "PartialFractionTerm",
    "PartialFractions",
    "partial_fractions",
    "inverse_laplace",
    "initial_value",
    "final_value",
]

#: Time (nonnegative: the one-sided transform only sees t >= 0) and the complex frequency.
t = sp.Symbol("t", nonnegative=True)
s = sp.Symbol("s")

_a = sp.Symbol("a", positive=True)
_w = sp.Symbol("omega", positive=True)
_n = sp.Symbol("n", integer=True, positive=True)
_t0 = sp.Symbol("t_0", positive=True)


@dataclasses.dataclass(frozen=True)
class LaplacePair:
    """A time function and its transform.

    Attributes
    ----------
    name : str
        Short name, e.g. ``"damped sine"``.
    f : sympy.Expr
        Function of :data:`t` (and of the pair's parameters).
    F : sympy.Expr
        Its transform, function of :data:`s`.
    params : tuple of sympy.Symbol
        Parameters of the pair (``a``, ``omega``, ``n``); substitute numbers to specialise it.

    Examples
    --------
    >>> p = LaplacePair("ramp", t, 1 / s**2)
    >>> p.F, laplace_transform(p.f) == p.F
    (s**(-2), True)
    """

    name: str
    f: sp.Expr
    F: sp.Expr
    params: tuple = ()

    def subs(self, **values):
        """Return ``(f, F)`` with parameters replaced by ``values`` (keyed by symbol name).

        Parameters
        ----------
        **values
            Numbers (or expressions) for the pair's parameters, keyed by symbol name (``a``,
            ``omega``, ``n``); names the pair does not have are ignored.

        Returns
        -------
        f, F : sympy.Expr
            The time function and its transform with the parameters substituted.

        Examples
        --------
        >>> pair("exponential").subs(a=3)
        (exp(-3*t), 1/(s + 3))
        """
        mapping = {p: values[p.name] for p in self.params if p.name in values}
        return self.f.subs(mapping), self.F.subs(mapping)


def _ramped_exponential_f():
    return t ** (_n - 1) * sp.exp(-_a * t) / sp.factorial(_n - 1)


#: The transform pairs, in the order of the notes' table.
TRANSFORM_PAIRS = (
    LaplacePair("unit impulse", sp.DiracDelta(t), sp.Integer(1)),
    LaplacePair("unit step", sp.Heaviside(t), 1 / s),
    LaplacePair("ramp", t, 1 / s**2),
    LaplacePair("nth-order ramp", t**_n, sp.factorial(_n) / s ** (_n + 1), (_n,)),
    LaplacePair("exponential", sp.exp(-_a * t), 1 / (s + _a), (_a,)),
    LaplacePair("ramped exponential", _ramped_exponential_f(), 1 / (s + _a) ** _n, (_a, _n)),
    LaplacePair("sine", sp.sin(_a * t), _a / (s**2 + _a**2), (_a,)),
    LaplacePair("cosine", sp.cos(_a * t), s / (s**2 + _a**2), (_a,)),
    LaplacePair("damped sine", sp.exp(-_a * t) * sp.sin(_w * t), _w / ((s + _a) ** 2 + _w**2), (_a, _w)),
    LaplacePair("damped cosine", sp.exp(-_a * t) * sp.cos(_w * t), (s + _a) / ((s + _a) ** 2 + _w**2), (_a, _w)),
    LaplacePair("hyperbolic sine", sp.sinh(_a * t), _a / (s**2 - _a**2), (_a,)),
    LaplacePair("hyperbolic cosine", sp.cosh(_a * t), s / (s**2 - _a**2), (_a,)),
)


def pair(name):
    """Return the entry of :data:`TRANSFORM_PAIRS` called ``name``.

    Parameters
    ----------
    name : str
        The pair's ``name``, e.g. ``"damped sine"``.

    Returns
    -------
    LaplacePair
        The matching entry.

    Raises
    ------
    KeyError
        If no pair has that name (the message lists the known names).

    Examples
    --------
    >>> pair("ramp").F
    s**(-2)
    """
    for p in TRANSFORM_PAIRS:
        if p.name == name:
            return p
    raise KeyError(f"no transform pair named {name!r}; known: {[p.name for p in TRANSFORM_PAIRS]}")


def laplace_transform(f):
    """Return the one-sided Laplace transform of ``f(t)`` (conditions of convergence dropped).

    Parameters
    ----------
    f : sympy.Expr
        A function of :data:`t`.

    Returns
    -------
    sympy.Expr
        A function of :data:`s`.

    Examples
    --------
    >>> laplace_transform(t * sp.exp(-2 * t))
    (s + 2)**(-2)
    """
    return sp.laplace_transform(sp.sympify(f), t, s, noconds=True)


@dataclasses.dataclass(frozen=True)
class LaplaceTheorem:
    """A theorem of the transform, stated symbolically and checkable on a concrete function.

    Attributes
    ----------
    name : str
    statement : sympy.Eq
        The theorem for a generic ``f`` (``LaplaceTransform`` objects on both sides).
    sides : callable
        ``sides(f)`` returns ``(lhs, rhs)`` as explicit functions of :data:`s` for a concrete
        ``f(t)``; the theorem holds for that ``f`` when they are equal.

    Examples
    --------
    >>> derivative = THEOREMS[0]
    >>> derivative.name, derivative.check(sp.exp(-2 * t))
    ('derivative', True)
    """

    name: str
    statement: sp.Eq
    sides: Callable

    def check(self, f):
        """Return True when both sides agree for the concrete function ``f(t)``.

        Parameters
        ----------
        f : sympy.Expr or str
            A concrete function of :data:`t` whose transforms sympy can compute.

        Returns
        -------
        bool
            Whether ``lhs - rhs`` simplifies to zero.

        Examples
        --------
        >>> THEOREMS[0].check(sp.sin(3 * t))
        True
        """
        lhs, rhs = self.sides(sp.sympify(f))
        return sp.simplify(lhs - rhs) == 0


_f = sp.Function("f")
_tau = sp.Symbol("tau", nonnegative=True)


def _derivative_sides(f):
    return laplace_transform(sp.diff(f, t)), s * laplace_transform(f) - sp.limit(f, t, 0, "+")


def _integral_sides(f):
    return laplace_transform(sp.integrate(f.subs(t, _tau), (_tau, 0, t))), laplace_transform(f) / s


def _shift_sides(f, t0=sp.Rational(3, 2)):
    # A fixed numeric delay keeps sympy's integrals simple; the statement holds for every t0 >= 0.
    delayed = f.subs(t, t - t0) * sp.Heaviside(t - t0)
    return laplace_transform(delayed), sp.exp(-t0 * s) * laplace_transform(f)


#: Derivative, integral and time-shift theorems.
THEOREMS = (
    LaplaceTheorem(
        "derivative",
        sp.Eq(sp.LaplaceTransform(sp.Derivative(_f(t), t), t, s),
              s * sp.LaplaceTransform(_f(t), t, s) - _f(0)),
        _derivative_sides,
    ),
    LaplaceTheorem(
        "integral",
        sp.Eq(sp.LaplaceTransform(sp.Integral(_f(_tau), (_tau, 0, t)), t, s),
              sp.LaplaceTransform(_f(t), t, s) / s),
        _integral_sides,
    ),
    LaplaceTheorem(
        "shifting",
        sp.Eq(sp.LaplaceTransform(_f(t - _t0) * sp.Heaviside(t - _t0), t, s),
              sp.exp(-_t0 * s) * sp.LaplaceTransform(_f(t), t, s)),
        _shift_sides,
    ),
)


@dataclasses.dataclass(frozen=True)
class PartialFractionTerm:
    """One term ``coefficient / (s - pole)**power`` of a partial-fraction expansion.

    Attributes
    ----------
    pole : sympy.Expr
        The pole ``p`` (exact; complex for an oscillatory term).
    power : int
        The power ``k >= 1`` of ``(s - p)``.
    coefficient : sympy.Expr
        The residue-like coefficient ``c`` of the term.

    Examples
    --------
    >>> term = PartialFractionTerm(pole=-2, power=1, coefficient=5)
    >>> term.expr, inverse_laplace(term.expr)
    (5/(s + 2), 5*exp(-2*t))
    """

    pole: sp.Expr
    power: int
    coefficient: sp.Expr

    @property
    def expr(self):
        """The term as a sympy expression in :data:`s`.

        Examples
        --------
        >>> PartialFractionTerm(-1, 2, 3).expr
        3/(s + 1)**2
        """
        return self.coefficient / (s - self.pole) ** self.power


@dataclasses.dataclass(frozen=True)
class PartialFractions:
    """A partial-fraction expansion ``F(s) = direct(s) + sum of terms``.

    Attributes
    ----------
    terms : tuple of PartialFractionTerm
        Ordered by pole (real part descending, then imaginary part descending), then by power ascending.
    direct : sympy.Expr
        Polynomial part (zero when ``F`` is strictly proper).
    expr : sympy.Expr
        ``direct`` plus the sum of the terms.

    Examples
    --------
    >>> pf = partial_fractions([1, 0, 0], [1, 1])
    >>> pf.direct, pf.terms[0].coefficient
    (s - 1, 1)
    """

    terms: tuple
    direct: sp.Expr
    expr: sp.Expr

    def as_list(self):
        """Return the terms as ``[(pole, power, coefficient), ...]``.

        Returns
        -------
        list of tuple
            ``(pole, power, coefficient)`` of each term, in the order of :attr:`terms`.

        Examples
        --------
        >>> partial_fractions([1], [1, 1, 0]).as_list()
        [(0, 1, 1), (-1, 1, -1)]
        """
        return [(term.pole, term.power, term.coefficient) for term in self.terms]


def _as_poly(p, name):
    """A polynomial in :data:`s` from a coefficient list (highest power first) or an expression."""
    if isinstance(p, sp.Basic):
        # exact arithmetic throughout: 1.5 becomes 3/2, so roots and coefficients stay exact
        return sp.Poly(sp.nsimplify(p, rational=True), s)
    if isinstance(p, (int, float, sp.Rational)) and not isinstance(p, bool):
        return sp.Poly(sp.nsimplify(p), s)
    try:
        coeffs = [sp.nsimplify(c, rational=True) if isinstance(c, float) else sp.sympify(c) for c in p]
    except TypeError as exc:
        raise TypeError(f"{name} must be a sympy expression in s or a coefficient sequence "
                        f"(highest power first); got {type(p).__name__}") from exc
    if not coeffs:
        raise ValueError(f"{name} has no coefficients")
    return sp.Poly(coeffs, s)


def _pole_key(pole):
    value = complex(sp.N(pole))
    return (-round(value.real, 12), -round(value.imag, 12))


def partial_fractions(num, den):
    """Expand ``num(s)/den(s)`` into partial fractions, repeated poles included.

    For a pole ``p`` of multiplicity ``m`` the coefficients of ``1/(s - p)^k``, ``k = 1..m``, are
    ``c_k = 1/(m - k)! d^(m-k)/ds^(m-k) [(s - p)^m F(s)]`` evaluated at ``s = p``.

    Parameters
    ----------
    num, den : sequence or sympy.Expr
        Numerator and denominator, as coefficient sequences (highest power first; floats are
        turned into exact rationals) or as sympy polynomials in :data:`s`.

    Returns
    -------
    PartialFractions
        Exact (sympy) poles and coefficients. Poles come from :func:`sympy.roots`; a denominator
        with an irreducible cubic or quartic factor raises ``ValueError``.

    Examples
    --------
    The notes' step response of the arm with K = 1, a = 2:

    >>> pf = partial_fractions([1], [1, 2, 1, 0])
    >>> pf.as_list()
    [(0, 1, 1), (-1, 1, -1), (-1, 2, -1)]
    >>> pf.expr
    -1/(s + 1) - 1/(s + 1)**2 + 1/s
    """
    N, D = _as_poly(num, "num"), _as_poly(den, "den")
    if D.is_zero:
        raise ZeroDivisionError("den is the zero polynomial")
    direct, remainder = sp.div(N, D)
    g = sp.gcd(remainder, D)
    remainder, D = sp.quo(remainder, g), sp.quo(D, g)  # cancel common factors: they are not poles of F
    # Cubic and quartic formulas give unwieldy radicals; only factors that split into rational
    # roots and quadratics are accepted (every example of the course does).
    roots = sp.roots(D, cubics=False, quartics=False)
    if sum(roots.values()) != D.degree():
        raise ValueError(f"the roots of {D.as_expr()} have no simple closed form (cubic or quartic factor); "
                         "partial fractions need them exactly")
    terms = []
    for pole in sorted(roots, key=_pole_key):
        m = roots[pole]
        # (s - p)^m F(s) built from the other factors directly: cancelling (s - p) out of an
        # irreducible quadratic is beyond sympy's cancel() when p is irrational or complex.
        others = sp.Mul(*[(s - q) ** roots[q] for q in roots if q != pole])
        reduced = remainder.as_expr() / (D.LC() * others)
        for k in range(1, m + 1):
            coefficient = sp.diff(reduced, s, m - k).subs(s, pole) / sp.factorial(m - k)
            coefficient = sp.simplify(coefficient)
            if coefficient.is_number:  # a + b*I with rationalised denominators, for reading
                coefficient = sp.radsimp(sp.expand_complex(coefficient))
            if coefficient != 0:
                terms.append(PartialFractionTerm(pole, k, coefficient))
    direct_expr = direct.as_expr()
    expr = direct_expr + sp.Add(*[term.expr for term in terms])
    return PartialFractions(tuple(terms), direct_expr, expr)


def _term_time_function(term):
    k = term.power
    return term.coefficient * t ** (k - 1) / sp.factorial(k - 1) * sp.exp(term.pole * t)


def _conjugate_pair_time_function(term):
    """Sum of the term and its conjugate: 2 t^(k-1)/(k-1)! e^(sigma t) (Re c cos wt - Im c sin wt)."""
    k = term.power
    sigma, omega = sp.re(term.pole), sp.im(term.pole)
    c_re, c_im = sp.re(term.coefficient), sp.im(term.coefficient)
    envelope = 2 * t ** (k - 1) / sp.factorial(k - 1) * sp.exp(sigma * t)
    return envelope * (sp.simplify(c_re) * sp.cos(omega * t) - sp.simplify(c_im) * sp.sin(omega * t))


def _rational_parts(F):
    F = sp.cancel(sp.together(sp.sympify(F)))
    num, den = sp.fraction(F)
    if not (num.is_polynomial(s) and den.is_polynomial(s)):
        return None
    if num.free_symbols - {s} or den.free_symbols - {s}:
        return None
    return num, den


def inverse_laplace(F):
    """Return the time function ``f(t)``, ``t >= 0``, whose transform is ``F(s)``.

    A rational ``F`` with numeric coefficients goes through :func:`partial_fractions` and the table
    (real result: conjugate poles give damped sines and cosines; a polynomial part gives impulses);
    anything else is handed to :func:`sympy.inverse_laplace_transform` with ``Heaviside(t) = 1``.

    Parameters
    ----------
    F : sympy.Expr
        A function of :data:`s`.

    Returns
    -------
    sympy.Expr
        A function of :data:`t`.

    Examples
    --------
    >>> inverse_laplace(1 / (s * (s + 1) ** 2))
    -t*exp(-t) + 1 - exp(-t)
    >>> inverse_laplace(1 / (s**2 + 2 * s + 5))
    exp(-t)*sin(2*t)/2
    """
    parts = _rational_parts(F)
    if parts is None:
        f = sp.inverse_laplace_transform(sp.sympify(F), s, t)
        return sp.simplify(f.subs(sp.Heaviside(t), 1))
    pf = partial_fractions(*parts)
    pieces = []
    direct = sp.Poly(pf.direct, s)
    for (power,), c in direct.terms():
        pieces.append(c * sp.diff(sp.DiracDelta(t), t, power) if power else c * sp.DiracDelta(t))
    for term in pf.terms:
        imag = sp.im(term.pole)
        if imag == 0:
            pieces.append(_term_time_function(term))
        elif imag.is_positive:  # real-coefficient F: the conjugate term is folded in here
            pieces.append(_conjugate_pair_time_function(term))
    # expand, not simplify: simplify likes to fold a cos and a sin into one phase-shifted cosine
    return sp.Add(*[sp.expand(piece) for piece in pieces])


def initial_value(F):
    """Return ``f(0+) = lim_{s -> oo} s F(s)`` (the initial-value theorem).

    Parameters
    ----------
    F : sympy.Expr or str
        A transform, function of :data:`s`.

    Returns
    -------
    sympy.Expr
        The limit (``oo`` when ``F`` is not strictly proper, as for an impulse).

    Examples
    --------
    >>> initial_value((s + 3) / (s**2 + 3 * s + 2))
    1
    """
    return sp.limit(s * sp.sympify(F), s, sp.oo)


def final_value(F):
    """Return ``lim_{t -> oo} f(t) = lim_{s -> 0} s F(s)`` when the final-value theorem applies.

    The theorem needs every pole of ``s F(s)`` in the open left half-plane; otherwise ``f`` has no
    limit (it grows or oscillates) and ``ValueError`` is raised rather than returning a misleading
    number.

    Parameters
    ----------
    F : sympy.Expr or str
        A transform, function of :data:`s`.

    Returns
    -------
    sympy.Expr
        ``lim_{s -> 0} s F(s)``.

    Raises
    ------
    ValueError
        If ``s F(s)`` is rational and has a pole with real part ``>= -1e-9`` (poles found numerically).

    Examples
    --------
    >>> final_value(1 / (s * (s + 1) ** 2))
    1
    >>> final_value(1 / (s**2 + 1))
    Traceback (most recent call last):
    ...
    ValueError: the final-value theorem does not apply: s F(s) has poles [-I, I] with real part >= 0
    """
    sF = sp.cancel(s * sp.sympify(F))
    parts = _rational_parts(sF)
    if parts is not None:
        coeffs = [complex(c) for c in sp.Poly(parts[1], s).all_coeffs()]
        poles = np.roots(coeffs) if len(coeffs) > 1 else []
        bad = [complex(p) for p in poles if p.real >= -1e-9]
        if bad:
            shown = sorted((sp.nsimplify(round(p.real, 9)) + sp.I * sp.nsimplify(round(p.imag, 9)) for p in bad),
                           key=lambda p: complex(p).imag)
            raise ValueError(f"the final-value theorem does not apply: s F(s) has poles {shown} with real part >= 0")
    return sp.limit(sF, s, 0)

