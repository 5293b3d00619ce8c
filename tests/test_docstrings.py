"""Every public function and class of the library has a numpydoc docstring with the sections the guide asks for.

The developers' guide (python-control style) wants, for each name a module exports in ``__all__``:
a docstring; a ``Parameters`` section naming every parameter (``*args`` and ``**kwargs`` may share one
entry; ``self``/``cls`` are left out); a ``Returns`` (or ``Yields``) section on functions; and an
``Examples`` section on every function and class. For a class the constructor's parameters go in the
class docstring (a dataclass may list its fields under ``Attributes`` instead), and each public method
defined on the class itself is held to the same rules as a function (a property needs a docstring
or an entry under the class's ``Attributes``). A method that overrides a documented
base-class method (a simulator scene's ``read``/``actuate``/``step``) may leave to the base class the
sections it does not repeat: the contract is written once, on the base. A name a package re-exports from
one of the checked modules is checked where it is defined. The test for a module lists every offender at once.
"""
import dataclasses
import functools
import importlib
import inspect
import pkgutil
import re

import pytest

import course.models
import sim

#: Top-level ``course`` modules held to the rule (``course.commands`` and the CLI are not library API).
COURSE_TOP_LEVEL = ["seeding", "site", "site.execute", "site.sources", "site.static", "site.book", "site.serve",
                    "errata", "labtools", "notebook_authoring", "layout", "nbcells"]


@functools.lru_cache(maxsize=None)
def _module_names():
    names = [course.models.__name__, sim.__name__]
    for pkg in (course.models, sim):
        names += [info.name for info in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + ".")]
    names += [f"course.{name}" for name in COURSE_TOP_LEVEL]
    return tuple(sorted(names))


_HEADER = re.compile(r"^(?P<title>[A-Z][A-Za-z ]*)\n(?P<rule>-{3,})$", re.MULTILINE)


def parse_sections(doc):
    """Split a numpydoc docstring into ``{section title: body text}`` (the summary is left out)."""
    text = inspect.cleandoc(doc or "")
    matches = list(_HEADER.finditer(text))
    sections = {}
    for i, match in enumerate(matches):
        end = matches[i + 1].start() if i + 1 < len(matches) else len(text)
        sections[match.group("title").strip()] = text[match.end():end]
    return sections


def documented_names(body):
    """The parameter names listed in the body of a ``Parameters``-like section.

    An entry starts at the section's left margin: ``name : type``, ``name``, ``a, b : type``,
    ``*args, **kwargs``. Indented lines are descriptions and are skipped.
    """
    names = set()
    for line in body.splitlines():
        if not line.strip() or line[0].isspace():
            continue
        head = line.split(" : ", 1)[0].rstrip(":").strip()
        for part in head.split(","):
            part = part.strip()
            if part:
                names.add(part)
    return names


def _parameters(func):
    try:
        signature = inspect.signature(func)
    except (TypeError, ValueError):
        return []
    wanted = []
    for name, param in signature.parameters.items():
        if name in ("self", "cls"):
            continue
        if param.kind is param.VAR_POSITIONAL:
            wanted.append("*" + name)
        elif param.kind is param.VAR_KEYWORD:
            wanted.append("**" + name)
        else:
            wanted.append(name)
    return wanted


def _missing_parameters(func, sections, allowed=("Parameters",)):
    wanted = _parameters(func)
    if not wanted:
        return []
    listed = set()
    for title in allowed:
        listed |= documented_names(sections.get(title, ""))
    if not any(title in sections for title in allowed):
        return [f"no {' or '.join(allowed)} section (parameters: {', '.join(wanted)})"]
    missing = [name for name in wanted if name not in listed and name.lstrip("*") not in listed]
    return [f"{' / '.join(allowed)} do not name: {', '.join(missing)}"] if missing else []


def function_problems(func, *, needs_returns=True, inherited=None):
    """What is missing from ``func``'s docstring, as a list of short phrases (empty when complete).

    ``inherited`` is the docstring of the base-class method ``func`` overrides, if any: sections
    missing from ``func``'s own docstring are looked up there.
    """
    doc = inspect.getdoc(func) or inherited
    if not doc:
        return ["no docstring"]
    sections = {**parse_sections(inherited), **parse_sections(doc)}
    problems = _missing_parameters(func, sections)
    if needs_returns and not ({"Returns", "Yields"} & set(sections)):
        problems.append("no Returns (or Yields) section")
    if "Examples" not in sections:
        problems.append("no Examples section")
    return problems


def class_problems(cls):
    """What is missing from a class's docstring and from its own public methods' docstrings."""
    problems = []
    doc = inspect.getdoc(cls)
    if not doc or doc == inspect.getdoc(object):
        problems.append("no class docstring")
    else:
        sections = parse_sections(cls.__doc__)
        init = cls.__init__ if "__init__" in vars(cls) or dataclasses.is_dataclass(cls) else None
        if init is not None and init is not object.__init__:
            allowed = ("Parameters", "Attributes") if dataclasses.is_dataclass(cls) else ("Parameters",)
            problems += [f"constructor: {p}" for p in _missing_parameters(init, sections, allowed)]
        if "Examples" not in sections:
            problems.append("no Examples section")
    attributes = documented_names(parse_sections(cls.__doc__).get("Attributes", ""))
    for name, member in vars(cls).items():
        if name.startswith("_"):
            continue
        if isinstance(member, property):
            # A property is documented by its own docstring or under the class's Attributes.
            if not member.__doc__ and name not in attributes:
                problems.append(f"property {name}: no docstring and not under the class's Attributes")
            continue
        if isinstance(member, (staticmethod, classmethod)):
            member = member.__func__
        if inspect.isfunction(member):
            base = next((vars(b)[name] for b in cls.__mro__[1:] if name in vars(b)), None)
            inherited = inspect.getdoc(base) if base is not None else None
            problems += [f"method {name}: {p}" for p in function_problems(member, inherited=inherited)]
    return problems


def module_problems(module):
    """Every offender in ``module`` as ``"name: problem"`` lines."""
    exported = getattr(module, "__all__", None)
    if exported is None:
        return [f"{module.__name__} has no __all__"]
    problems = []
    checked = set(_module_names())
    for name in exported:
        obj = getattr(module, name, None)
        if obj is None and not hasattr(module, name):
            problems.append(f"{name}: listed in __all__ but not defined")
            continue
        home = getattr(obj, "__module__", module.__name__)
        if home != module.__name__ and home in checked:
            continue  # a re-export: checked in the module that defines it
        elif inspect.isclass(obj):
            problems += [f"{name}: {p}" for p in class_problems(obj)]
        elif inspect.isfunction(obj):
            problems += [f"{name}: {p}" for p in function_problems(obj)]
    return problems


@pytest.mark.parametrize("name", _module_names())
def test_public_docstrings_have_required_sections(name):
    module = importlib.import_module(name)
    problems = module_problems(module)
    assert not problems, f"{name}: {len(problems)} docstring problem(s):\n  " + "\n  ".join(problems)


# The checker itself must catch what it is meant to catch.

def _complete(x, *args, **kwargs):
    """Do nothing.

    Parameters
    ----------
    x : float
        A number.
    *args, **kwargs
        Passed on.

    Returns
    -------
    None

    Examples
    --------
    >>> _complete(1.0)
    """


def _incomplete(x, y):
    """Do nothing.

    Parameters
    ----------
    x : float
        A number.
    """


class _Undocumented:
    """A class.

    Examples
    --------
    >>> _Undocumented(1)._x
    1
    """

    def __init__(self, x):
        self._x = x

    def method(self, z):
        return z


def test_checker_accepts_a_complete_docstring():
    assert function_problems(_complete) == []


def test_checker_names_each_missing_piece():
    problems = function_problems(_incomplete)
    assert any("y" in p and "Parameters" in p for p in problems), problems
    assert "no Returns (or Yields) section" in problems
    assert "no Examples section" in problems


def test_checker_looks_at_constructor_and_methods():
    problems = class_problems(_Undocumented)
    assert any(p.startswith("constructor:") and "x" in p for p in problems), problems
    assert "method method: no docstring" in problems


def test_checker_fails_a_module_without_all_and_lists_every_offender():
    import types

    bare = types.ModuleType("bare")
    assert module_problems(bare) == ["bare has no __all__"]
    partial = types.ModuleType("partial_module")
    partial.__all__ = ["_incomplete", "_Undocumented", "missing"]
    partial._incomplete, partial._Undocumented = _incomplete, _Undocumented
    problems = module_problems(partial)
    assert "missing: listed in __all__ but not defined" in problems
    assert any(p.startswith("_incomplete:") for p in problems)
    assert any(p.startswith("_Undocumented: method method") for p in problems)
