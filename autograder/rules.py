"""A lab's rules: what its graded functions may not call, and the watcher that enforces them.

Each check module declares, near its top, the library calls its graded functions may not make::

    FORBIDDEN_CALLS = {
        "*": ("course.models", "control.feedback"),     # every graded function of the lab
        "step_metrics": ("control.step_info",),          # added for one function
    }

A name is a module (everything defined in it and below it), a function, a method or a class (all
its methods). While a graded function runs (one ``student.call``, inside the sandbox), a
:class:`Watcher` follows every Python function that starts, in the calling thread and in threads
it starts, with ``sys.settrace``; it recognises the forbidden functions by their code objects and
source files, resolved before the student's code runs, so aliases, ``getattr``, ``importlib``,
re-exports, wrappers and reloaded copies are all caught. A permanent audit hook sees what could
switch the watch off or move the work elsewhere while the function runs (``sys.settrace``,
``sys.setprofile``, a thread started without the watch, a new process, ``gc`` object walks) and
reports that as a broken rule too. Calls made outside graded functions are never watched.
"""
from __future__ import annotations

import importlib
import inspect
import os
import sys
import threading
import types
import weakref

__all__ = ["DECLARATION", "LabRules", "Watcher", "Violation"]

#: The name of the declaration in a check module.
DECLARATION = "FORBIDDEN_CALLS"
_EVERY = "*"
_NONE = frozenset()
# audit events that mean the work could leave the watched thread or the watch could be switched off
_ESCAPES = {"sys.settrace": "switched off the rule watcher (sys.settrace)",
            "sys.setprofile": "changed the interpreter's profiler (sys.setprofile)",
            "os.fork": "started a new process (os.fork)", "os.forkpty": "started a new process (os.forkpty)",
            "os.posix_spawn": "started a program (os.posix_spawn)", "os.exec": "started a program (os.exec*)",
            "os.spawn": "started a program (os.spawn*)", "os.system": "started a program (os.system)",
            "subprocess.Popen": "started a program (subprocess)",
            "gc.get_referrers": "searched the interpreter's objects (gc.get_referrers)",
            "gc.get_referents": "searched the interpreter's objects (gc.get_referents)",
            "gc.get_objects": "searched the interpreter's objects (gc.get_objects)"}


class Violation(Exception):
    """A graded function broke its lab's rule; ``str()`` is the message for the student."""


class LabRules:
    """The declaration of one check module: which names each graded function may not call.

    Parameters
    ----------
    declaration : dict
        ``{"*": names, function: names}`` as in a check module's ``FORBIDDEN_CALLS``.
    lab : str, optional
        Named in messages.

    Examples
    --------
    >>> rules = LabRules({"*": ("course.models",), "f": ("control.margin",)}, lab="lab3")
    >>> rules.patterns_for("f")
    ('control.margin', 'course.models')
    >>> rules.patterns_for("g")
    ('course.models',)
    """

    def __init__(self, declaration=None, lab=""):
        declaration = dict(declaration or {})
        for key, names in declaration.items():
            if not isinstance(key, str) or isinstance(names, str) or not all(isinstance(n, str) and n for n in names):
                raise TypeError(f"{DECLARATION}: expected {{function: (dotted names, ...)}}, got {key!r}: {names!r}")
        self.lab = lab
        self._every = tuple(declaration.pop(_EVERY, ()))
        self._per = {k: tuple(v) for k, v in declaration.items()}

    @classmethod
    def of(cls, module):
        """The rules a check module declares (none when it declares nothing)."""
        ns = module if isinstance(module, dict) else vars(module)
        return cls(ns.get(DECLARATION), lab=str(ns.get("LAB", "")))

    def patterns_for(self, function):
        """Sorted names ``function`` may not call."""
        return tuple(sorted(set(self._every) | set(self._per.get(function, ()))))

    def all_patterns(self):
        """Every name the lab forbids somewhere (resolved once, before the student's code runs)."""
        return tuple(sorted(set(self._every).union(*self._per.values())))

    def validate(self):
        """Resolve every name now; raise ``LookupError`` naming the first that does not exist."""
        _Resolved(self.all_patterns())

    def __bool__(self):
        return bool(self._every or self._per)


# --------------------------------------------------------------------------------------------
# resolving names to code
# --------------------------------------------------------------------------------------------

def _import_prefix(pattern):
    parts = pattern.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            try:
                obj = getattr(obj, attr)
            except AttributeError:
                raise LookupError(f"{DECLARATION}: {pattern!r} does not exist") from None
        return obj
    raise LookupError(f"{DECLARATION}: no module for {pattern!r}")


def _import_all(package):
    """Import every submodule of a forbidden package now, so that an ``import`` inside a graded
    function finds it loaded and runs none of its module-level code under the watch."""
    import pkgutil

    for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
        importlib.import_module(info.name)


def _functions_of(obj):
    """The plain functions behind a function, method, property or class (its members)."""
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    if isinstance(obj, property):
        return [f for f in (obj.fget, obj.fset, obj.fdel) if f is not None]
    if isinstance(obj, type):
        out = []
        for value in vars(obj).values():
            if isinstance(value, (types.FunctionType, staticmethod, classmethod, property)):
                out += _functions_of(value)
        return out
    obj = inspect.unwrap(obj) if callable(obj) else obj
    if isinstance(obj, types.MethodType):
        obj = obj.__func__
    return [obj] if isinstance(obj, types.FunctionType) else []


def _real(path):
    try:
        return os.path.realpath(path)
    except (TypeError, ValueError, OSError):
        return str(path)


class _Resolved:
    """The forbidden code of some names: code objects, (file, line, name) keys, and module files."""

    def __init__(self, patterns):
        self.codes = {}      # code -> (pattern, shown name)
        self.keys = {}       # (realpath, first line, qualname) -> (pattern, shown name), survives reloads
        self.files = []      # (realpath prefix or file, module name, pattern)
        for pattern in patterns:
            obj = _import_prefix(pattern)
            if isinstance(obj, types.ModuleType):
                path = getattr(obj, "__file__", None)
                if not path:
                    raise LookupError(f"{DECLARATION}: {pattern!r} is a module without a file")
                if hasattr(obj, "__path__"):
                    _import_all(obj)
                # code carries the path it was imported by; the resolved path covers a copy loaded by its real name
                for variant in dict.fromkeys((os.path.abspath(path), _real(path))):
                    if os.path.basename(variant) == "__init__.py":
                        self.files.append((os.path.dirname(variant) + os.sep, obj.__name__, pattern, True))
                    else:
                        self.files.append((variant, obj.__name__, pattern, False))
                continue
            functions = _functions_of(obj)
            if not functions:
                raise LookupError(f"{DECLARATION}: {pattern!r} is neither a module, a class nor a function")
            for fn in functions:
                code = fn.__code__
                shown = f"{getattr(fn, '__module__', '') or ''}.{fn.__qualname__}".lstrip(".")
                self.codes[code] = (pattern, shown)
                for variant in (code.co_filename, _real(code.co_filename)):
                    self.keys[(variant, code.co_firstlineno, code.co_qualname)] = (pattern, shown)

    def classify(self, code):
        """``{pattern: shown name}`` of the forbidden names this code belongs to (usually empty)."""
        if not code.co_flags & inspect.CO_OPTIMIZED:
            return {}  # a module or class body: importing a module is not calling it
        found = {}
        hit = self.codes.get(code)
        if hit is not None:
            found[hit[0]] = hit[1]
        filename = code.co_filename
        hit = self.keys.get((filename, code.co_firstlineno, code.co_qualname))
        if hit is not None:
            found.setdefault(hit[0], hit[1])
        for prefix, module, pattern, package in self.files:
            if (filename.startswith(prefix) if package else filename == prefix):
                if package:
                    rel = filename[len(prefix):]
                    rel = rel[: -len(".py")] if rel.endswith(".py") else rel
                    sub = rel.replace(os.sep, ".")
                    sub = sub[: -len(".__init__")] if sub.endswith(".__init__") else ("" if sub == "__init__" else sub)
                    module_name = f"{module}.{sub}" if sub else module
                else:
                    module_name = module
                found.setdefault(pattern, f"{module_name}.{code.co_qualname}")
        return found


# --------------------------------------------------------------------------------------------
# the watcher
# --------------------------------------------------------------------------------------------

_HOOK_LOCK = threading.Lock()
_HOOKED = weakref.WeakSet()  # the watchers the process's one audit hook reports to (a hook cannot be removed)


def _audit(event, args):
    message = _ESCAPES.get(event)
    if message is None:
        return
    for watcher in list(_HOOKED):
        watcher._on_audit(event, message)


def _guard_threads():
    """Route every new thread through a check (Python 3.11 has no audit event for starting one).

    A thread started by ``threading`` while a graded function runs gets the watcher's tracer from
    ``threading.settrace``; any other thread would run unwatched, so starting one breaks the rule.
    Installed once, before the student's code runs, so the student's references are the guarded ones.
    """
    import _thread

    original = _thread.start_new_thread
    if getattr(original, "_autograder_guard", False):
        return

    def start_new_thread(function, args, kwargs=None):
        for watcher in list(_HOOKED):
            if watcher._active and watcher._watched_here():
                caller = sys._getframe(1).f_code
                if caller is not _THREAD_START or threading._trace_hook is not watcher._tracer:
                    watcher._record("started a thread the rule watcher cannot follow")
        return original(function, args) if kwargs is None else original(function, args, kwargs)

    start_new_thread._autograder_guard = True
    _thread.start_new_thread = start_new_thread
    _thread.start_new = start_new_thread
    threading._start_new_thread = start_new_thread


class Watcher:
    """Follows the calls a graded function makes and records the first forbidden one.

    Parameters
    ----------
    patterns : iterable of str
        Every name that will be forbidden to some function (resolved now, so before student code
        runs when the watcher is made first).

    Examples
    --------
    >>> import json
    >>> w = Watcher(["json.dumps"])
    >>> def honest(x):
    ...     return [x]
    >>> def delegating(x):
    ...     f = getattr(json, "du" + "mps")
    ...     return f(x)
    >>> w.run("honest", ("json.dumps",), honest, (1,), {})
    [1]
    >>> w.violation is None
    True
    >>> _ = w.run("delegating", ("json.dumps",), delegating, (1,), {})
    >>> print(w.violation)
    delegating called json.dumps; this lab asks you to build it yourself (not allowed in delegating: json.dumps)
    """

    def __init__(self, patterns=()):
        self._resolved = _Resolved(tuple(sorted(set(patterns))))
        self._cache = {}
        self._active = _NONE
        self._thread = None
        self._function = None
        self.violation = None
        self._tracer = self._make_tracer()
        with _HOOK_LOCK:
            if not getattr(sys, "_autograder_audit", False):
                sys.addaudithook(_audit)
                sys._autograder_audit = True
                _guard_threads()
            _HOOKED.add(self)

    def _make_tracer(self):
        cache, classify = self._cache, self._resolved.classify

        def tracer(frame, event, arg):
            # keyed by id: hashing a code object hashes its bytecode and constants, on every call; the
            # entry keeps the code alive, so its id is not reused
            code = frame.f_code
            entry = cache.get(id(code))
            if entry is None or entry[0] is not code:
                entry = cache[id(code)] = (code, classify(code) or _NONE)
            hits = entry[1]
            if hits and self._active and self.violation is None:
                for pattern in self._active:
                    if pattern in hits:
                        self._record(f"called {hits[pattern]}", pattern)
                        break
            return None

        return tracer

    def _record(self, what, pattern=None):
        if self.violation is not None:
            return
        rule = f" (not allowed in {self._function}: {pattern})" if pattern else ""
        tail = "; this lab asks you to build it yourself" if pattern else \
            "; graded functions must run in the calling thread with the rule watcher on"
        self.violation = Violation(f"{self._function} {what}{tail}{rule}")

    def _watched_here(self):
        """True in the thread running the graded function and in the threads it started."""
        return threading.current_thread() is self._thread or sys.gettrace() is self._tracer

    def _on_audit(self, event, message):
        # a thread started by the function installs the watcher's own tracer: it is not watched yet
        if self._active and self._watched_here():
            self._record(message)

    def run(self, function, patterns, fn, args, kwargs):
        """Call ``fn(*args, **kwargs)`` as graded function ``function`` with ``patterns`` forbidden.

        Parameters
        ----------
        function : str
            The graded function's name (named in the message).
        patterns : iterable of str
            Names forbidden in this call (a subset of the watcher's).
        fn : callable
        args : sequence
        kwargs : dict

        Returns
        -------
        object
            What ``fn`` returned; afterwards :attr:`violation` holds the first broken rule, or ``None``.
        """
        active = frozenset(patterns)
        self.violation = None
        self._function = function
        if not active:
            return fn(*args, **kwargs)
        previous_thread_hook = threading._trace_hook
        self._thread = threading.current_thread()
        threading.settrace(self._tracer)
        sys.settrace(self._tracer)
        self._active = active
        try:
            return fn(*args, **kwargs)
        finally:
            self._active = _NONE
            if sys.gettrace() is not self._tracer:
                self._record("switched off the rule watcher (sys.settrace)")
            sys.settrace(None)
            threading.settrace(previous_thread_hook)
            self._thread = None

    def close(self):
        """Stop reporting to this watcher (the process's audit hook stays, doing nothing)."""
        with _HOOK_LOCK:
            _HOOKED.discard(self)


_THREAD_START = threading.Thread.start.__code__
