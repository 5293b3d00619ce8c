"""A lab's rules: what its graded functions may not call, and the watcher that enforces them.

Each check module declares, near its top, the library calls its graded functions may not make::

    FORBIDDEN_CALLS = {
        "*": ("course.models", "control.feedback"),     # every graded function of the lab
        "step_metrics": ("control.step_info",),          # added for one function
    }

A name is a module (everything defined in it and below it), a function, a method or a class (all
its methods). While a graded function runs (one ``student.call``, inside the sandbox), a
:class:`Watcher` notes every forbidden function that starts, in the calling thread and in threads
it starts. The forbidden code reports itself: before the student's code runs, the code object of
each forbidden function is replaced by a checked copy that calls a guard whenever its frame starts
or resumes, so aliases, ``getattr``, ``importlib``, re-exports, wrappers, methods and properties
all reach the guard, and calls that reach no forbidden code cost nothing. A copy the guards have
not seen (a reload, a module loaded again from a forbidden file, code compiled, unmarshalled or
rebuilt under a forbidden file name, a code object the guards could not rewrite or that something
else still holds) is noticed by a permanent audit hook and switches on, for the rest of the
process, ``sys.settrace`` on graded calls, which recognises forbidden code by its code object and
source file as the guards' names do. The audit hook also sees what could switch the watch off or
move the work elsewhere while the function runs (``sys.settrace``, ``sys.setprofile``, a thread
started without the watch, a new process, ``gc`` object walks) and reports that as a broken rule
too. Calls made outside graded functions are never watched.
"""
from __future__ import annotations

import dis
import gc
import importlib
import inspect
import opcode
import os
import sys
import threading
import types
import weakref

__all__ = ["DECLARATION", "LabRules", "Watcher", "Violation", "prepare"]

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
        """Look every name up now; raise ``LookupError`` naming the first that does not exist.

        Only the names are looked up (the grader's process, which runs no student code, need not
        load every submodule of a forbidden package; the sandbox resolves them in full)."""
        for pattern in self.all_patterns():
            _lookup(pattern)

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


def _lookup(pattern):
    """``(module, None)`` or ``(obj, its functions)`` for a declared name; ``LookupError`` when it names nothing."""
    obj = _import_prefix(pattern)
    if isinstance(obj, types.ModuleType):
        if not getattr(obj, "__file__", None):
            raise LookupError(f"{DECLARATION}: {pattern!r} is a module without a file")
        return obj, None
    functions = _functions_of(obj)
    if not functions:
        raise LookupError(f"{DECLARATION}: {pattern!r} is neither a module, a class nor a function")
    return obj, functions


def _import_all(package):
    """Import every submodule of a forbidden package and guard its code (see :func:`_prepare`), once,
    before any student code runs: the sandbox's zygote calls this for ``course.models`` so that each
    submission's process inherits the guarded code instead of rewriting it again."""
    _import_submodules(package)
    with _HOOK_LOCK:
        _install_hooks()
        _prepare(_Resolved((package.__name__,)))


def _import_submodules(package):
    """Import every submodule of a forbidden package now, so that an ``import`` inside a graded
    function finds it loaded and runs none of its module-level code under the watch.

    A submodule that cannot be imported now (the zygote keeps sympy out of most labs) is left
    out, here and in the processes forked from this one, which would otherwise import it at
    their first watcher: if it is imported later, its fresh code is seen by the import guard and
    the graded calls are traced from then on (still caught).
    """
    import pkgutil

    for info in pkgutil.walk_packages(package.__path__, package.__name__ + ".", onerror=lambda name: None):
        if info.name in _LEFT_OUT:
            continue
        try:
            importlib.import_module(info.name)
        except ImportError:
            _LEFT_OUT.add(info.name)


_LEFT_OUT = set()  # submodules of forbidden packages that could not be imported when resolved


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

    #: made by :func:`prepare` before any student code ran in this process (the zygote's)
    before_student_code = False

    def __init__(self, patterns):
        self.patterns = tuple(patterns)
        self.functions = []  # the functions resolved from names (not modules)
        self.codes = {}      # code -> (pattern, shown name)
        self.keys = {}       # (realpath, first line, qualname) -> (pattern, shown name), survives reloads
        self.files = []      # (realpath prefix or file, module name, pattern)
        for pattern in patterns:
            obj, functions = _lookup(pattern)
            if functions is None:
                path = obj.__file__
                if hasattr(obj, "__path__"):
                    _import_submodules(obj)
                # code carries the path it was imported by; the resolved path covers a copy loaded by its real name
                for variant in dict.fromkeys((os.path.abspath(path), _real(path))):
                    if os.path.basename(variant) == "__init__.py":
                        self.files.append((os.path.dirname(variant) + os.sep, obj.__name__, pattern, True))
                    else:
                        self.files.append((variant, obj.__name__, pattern, False))
                continue
            self.functions += functions
            for fn in functions:
                code = fn.__code__
                shown = f"{getattr(fn, '__module__', '') or ''}.{fn.__qualname__}".lstrip(".")
                self.codes[code] = (pattern, shown)
                for variant in (code.co_filename, _real(code.co_filename)):
                    self.keys[(variant, code.co_firstlineno, code.co_qualname)] = (pattern, shown)

    def touches(self, filename):
        """True when a code object with this file name would belong to a forbidden module or function."""
        if not isinstance(filename, str):
            try:
                filename = os.fsdecode(filename)
            except TypeError:
                return False
        if filename in self._filenames:
            return True
        return any(filename.startswith(prefix) for prefix, _m, _p, package in self.files if package)

    @property
    def _filenames(self):
        names = self.__dict__.get("_names")
        if names is None:
            names = self.__dict__["_names"] = frozenset(
                [f for f, _m, _p, package in self.files if not package] + [k[0] for k in self.keys])
        return names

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
# guards: the forbidden code itself reports when it runs (Python 3.11 bytecode)
# --------------------------------------------------------------------------------------------
# A guarded copy of a code object calls _guard() right after each RESUME (a frame starting or a
# generator resuming) and, in generators, at each exception handler (throw/close): the points where
# a tracer gets its "call" event. Every code is checked after rewriting (same instructions,
# positions); one that cannot be rewritten leaves the watch to the tracer.

_OP = dis.opmap
_RESUME, _EXT = _OP["RESUME"], _OP["EXTENDED_ARG"]
_JREL = frozenset(dis.hasjrel)
_BACK = frozenset(op for op in _JREL if "BACKWARD" in dis.opname[op])
_NCACHE = opcode._inline_cache_entries
_RESUMABLE = inspect.CO_GENERATOR | inspect.CO_COROUTINE | inspect.CO_ASYNC_GENERATOR


def _decode(raw):
    """[(first unit incl. EXTENDED_ARG prefixes, op, arg, caches)] of 3.11 bytecode."""
    out, i, ext, start, n = [], 0, 0, None, len(raw) // 2
    while i < n:
        op, arg = raw[2 * i], raw[2 * i + 1] | ext
        start = i if start is None else start
        if op == _EXT:
            ext, i = arg << 8, i + 1
            continue
        out.append((start, i, op, arg, _NCACHE[op]))
        ext, start, i = 0, None, i + 1 + _NCACHE[op]
    return out


def _nprefix(arg):
    return 0 if arg < 1 << 8 else 1 if arg < 1 << 16 else 2 if arg < 1 << 24 else 3


def _emit(buf, op, arg, caches):
    for shift in range(8 * _nprefix(arg), 0, -8):
        buf += bytes((_EXT, (arg >> shift) & 255))
    buf += bytes((op, arg & 255)) + bytes(2 * caches)


def _parse_exctable(table):
    it, out = iter(table), []

    def varint():
        b = next(it)
        val = b & 63
        while b & 64:
            b = next(it)
            val = (val << 6) | (b & 63)
        return val
    try:
        while True:
            start = varint(); size = varint(); target = varint(); dl = varint()
            out.append((start, start + size, target, dl))
    except StopIteration:
        return out


def _exc_varint(buf, value, msb):
    parts = []
    while True:
        parts.append(value & 63)
        value >>= 6
        if not value:
            break
    parts.reverse()
    for k, p in enumerate(parts):
        buf.append(p | (64 if k < len(parts) - 1 else 0) | (msb if k == 0 else 0))


def _varint(buf, v):
    while v >= 64:
        buf.append(64 | (v & 63)); v >>= 6
    buf.append(v)


def _linetable(positions, firstline):
    buf, line, i, n = bytearray(), firstline, 0, len(positions)
    while i < n:
        pos = positions[i]
        j = i + 1
        while j < n and j - i < 8 and positions[j] == pos:
            j += 1
        length = j - i
        if pos[0] is None:
            buf.append(0x80 | (15 << 3) | (length - 1))
        else:
            l, el, c, ec = pos
            if el is None:
                return None
            buf.append(0x80 | (14 << 3) | (length - 1))
            d = l - line
            _varint(buf, (-d << 1) | 1 if d < 0 else d << 1)
            _varint(buf, el - l)
            _varint(buf, 0 if c is None else c + 1)
            _varint(buf, 0 if ec is None else ec + 1)
            line = l
        i = j
    return bytes(buf)


def _guard_block(k_const):
    block = bytearray()
    _emit(block, _OP["PUSH_NULL"], 0, 0)
    _emit(block, _OP["LOAD_CONST"], k_const, 0)
    _emit(block, _OP["PRECALL"], 0, _NCACHE[_OP["PRECALL"]])
    _emit(block, _OP["CALL"], 0, _NCACHE[_OP["CALL"]])
    _emit(block, _OP["POP_TOP"], 0, 0)
    return bytes(block)


def _guarded_start(code, guard):
    """The common case, a plain function: one guard right after its first RESUME, where no jump
    crosses and the location table has an entry boundary; None when that does not hold."""
    raw = code.co_code
    p = None
    for start, at, op, arg, nc in _decode(raw[:64]):
        if op == _RESUME:
            p = at + 1
            break
    if p is None:
        return None
    table = _parse_exctable(code.co_exceptiontable)
    if any(start < p or target < p for start, _e, target, _d in table):
        return None
    lines, unit, i, cut = code.co_linetable, 0, 0, None
    while i < len(lines):
        if unit == p:
            cut = i
            break
        unit += (lines[i] & 7) + 1
        i += 1
        while i < len(lines) and not lines[i] & 128:
            i += 1
    if cut is None:
        return None
    block = _guard_block(len(code.co_consts))
    bsize = len(block) // 2
    none = bytearray()
    for left in range(bsize, 0, -8):
        none.append(0x80 | (15 << 3) | (min(left, 8) - 1))
    exc = bytearray()
    for start, end, target, dl in table:
        _exc_varint(exc, start + bsize, 128); _exc_varint(exc, end - start, 0)
        _exc_varint(exc, target + bsize, 0); _exc_varint(exc, dl, 0)
    new = code.replace(co_code=raw[:2 * p] + block + raw[2 * p:], co_consts=code.co_consts + (guard,),
                       co_linetable=lines[:cut] + bytes(none) + lines[cut:], co_exceptiontable=bytes(exc),
                       co_stacksize=code.co_stacksize + 2)
    old_pos = list(code.co_positions())
    if list(new.co_positions()) != old_pos[:p] + [(None, None, None, None)] * bsize + old_pos[p:]:
        return None
    return new


def _guarded(code, guard):
    """A copy of ``code`` that calls ``guard()`` whenever its frame starts or resumes (after each
    RESUME, and at exception handlers of generators), or None when the copy cannot be verified."""
    if not code.co_flags & _RESUMABLE:
        new = _guarded_start(code, guard)
        if new is not None:
            return new
    raw = code.co_code
    ins = _decode(raw)
    units = len(raw) // 2
    index = {start: k for k, (start, *_r) in enumerate(ins)}
    block = _guard_block(len(code.co_consts))
    bsize = len(block) // 2
    table_in = _parse_exctable(code.co_exceptiontable)
    handlers = {t for (_s, _e, t, _d) in table_in} if code.co_flags & _RESUMABLE else set()
    before = [(k > 0 and ins[k - 1][2] == _RESUME) or ins[k][0] in handlers for k in range(len(ins))]
    if not any(before):
        return None
    targets = {}
    for k, (start, at, op, arg, nc) in enumerate(ins):
        if op in _JREL:
            if nc:
                return None
            t = at + 1 + (-arg if op in _BACK else arg)
            if t not in index and t != units:
                return None
            targets[k] = t
    args = [arg for (_s, _a, _o, arg, _n) in ins]
    for _ in range(8):
        new_start, pre, pos = [], [], 0
        for k, (start, at, op, arg, nc) in enumerate(ins):
            pre.append(pos)
            if before[k]:
                pos += bsize
            new_start.append(pos)
            pos += _nprefix(args[k]) + 1 + nc
        total = pos
        where = lambda t: total if t == units else new_start[index[t]]
        changed = False
        for k, t in targets.items():
            op_unit = new_start[k] + _nprefix(args[k])
            new = (op_unit + 1 - where(t)) if ins[k][2] in _BACK else (where(t) - op_unit - 1)
            if new < 0:
                return None
            if new != args[k]:
                args[k], changed = new, True
        if not changed:
            break
    else:
        return None
    out = bytearray()
    old_pos = list(code.co_positions())
    positions = []
    for k, (start, at, op, arg, nc) in enumerate(ins):
        if before[k]:
            out += block
            positions += [old_pos[ins[k - 1][1]]] * bsize
        _emit(out, op, args[k], nc)
        positions += [old_pos[at]] * (_nprefix(args[k]) + 1) + old_pos[at + 1: at + 1 + nc]
    table = bytearray()
    for start, end, target, dl in table_in:
        s = pre[index[start]]
        e = total if end == units else pre[index[end]]
        _exc_varint(table, s, 128); _exc_varint(table, e - s, 0)
        _exc_varint(table, pre[index[target]], 0); _exc_varint(table, dl, 0)
    lines = _linetable(positions, code.co_firstlineno)
    if lines is None:
        return None
    new = code.replace(co_code=bytes(out), co_consts=code.co_consts + (guard,), co_linetable=lines,
                       co_exceptiontable=bytes(table), co_stacksize=code.co_stacksize + 2)
    # verify: the same instructions, jumps landing on the same instructions, same positions
    got = _decode(new.co_code)
    if len(got) != len(ins) + 5 * sum(before) or list(new.co_positions()) != positions:
        return None
    return new


# --------------------------------------------------------------------------------------------
# the watcher
# --------------------------------------------------------------------------------------------

_HOOK_LOCK = threading.Lock()
_HOOKED = weakref.WeakSet()  # the watchers the process's one audit hook reports to (a hook cannot be removed)
_RUNNING = []                # the watchers inside run(); the guards report to them
_PREPARED = []               # the resolved names whose code is guarded in this process
_DONE = set()                # their patterns
# Set for good once an unguarded copy of forbidden code may exist (a fresh load, compile or
# rewrite of a forbidden file's code, a code object the guards could not rewrite or still held
# elsewhere): from then on every graded call runs under the tracer, as before the guards.
_UNGUARDED = [False]
_BUSY = [0]                  # our own code rewriting and settrace calls: not the student's


def _guard():
    """Called by guarded code when its frame starts or resumes: report it to the running watchers."""
    if _RUNNING:
        code = sys._getframe(1).f_code
        for watcher in tuple(_RUNNING):
            if watcher._watched_here():
                watcher._check(code)


def _touches(filename):
    return any(resolved.touches(filename) for resolved in _PREPARED)


def _marshalled(args):
    data = args[0] if args else None
    if not isinstance(data, (bytes, bytearray, memoryview)):
        return True
    data = bytes(data)
    return any(os.fsencode(name) in data for r in _PREPARED for name in r._filenames) or any(
        os.fsencode(prefix) in data for r in _PREPARED for prefix, _m, _p, package in r.files if package)


# audit events that can make code of a forbidden file the guards have not seen
_NEW_CODE = {
    "compile": lambda args: _touches(args[1]),
    "exec": lambda args: isinstance(args[0], types.CodeType) and _touches(args[0].co_filename),
    "code.__new__": lambda args: _touches(args[1]),
    "marshal.loads": _marshalled,
    "marshal.load": lambda args: True,
    "object.__setattr__": lambda args: args[0] is _guard or args[0] is _audit,
}


def _unguarded():
    """An unguarded copy of forbidden code may exist: trace from now on, starting with the graded
    calls running in this thread."""
    _UNGUARDED[0] = True
    for watcher in tuple(_RUNNING):
        if watcher._watched_here() and not watcher._tracing:
            watcher._tracing = True
            _BUSY[0] += 1
            try:
                sys.settrace(watcher._tracer)
            finally:
                _BUSY[0] -= 1


def _audit(event, args):
    if _BUSY[0]:
        return
    message = _ESCAPES.get(event)
    if message is None:
        check = _NEW_CODE.get(event)
        if check is not None and _PREPARED and not _UNGUARDED[0] and check(args):
            _unguarded()
        return
    for watcher in list(_HOOKED):
        watcher._on_audit(event, message)


def _install_hooks():
    """The process's audit hook and its thread and import guards, once (under ``_HOOK_LOCK``)."""
    if getattr(sys, "_autograder_audit", False):
        return
    sys.addaudithook(_audit)
    sys._autograder_audit = True
    _guard_threads()
    import _imp

    fix = _imp._fix_co_filename
    # importlib renames a loaded .pyc's code to its source file without an audit event
    def _fix_co_filename(code, path):
        if _PREPARED and _touches(path):
            _unguarded()
        return fix(code, path)

    _imp._fix_co_filename = _fix_co_filename


def _module_functions(resolved):
    """The functions defined in the forbidden modules, and the forbidden functions themselves.

    Found by walking each module's namespace (functions, the classes defined there, closures and
    wrapped functions); every function holds its module's namespace, so when that namespace has
    more holders than the walk explains, the interpreter's whole heap is searched instead.
    """
    dicts = {}
    for pattern in resolved.patterns:
        for name, module in list(sys.modules.items()):
            if (name == pattern or name.startswith(pattern + ".")) and isinstance(module, types.ModuleType):
                dicts[id(vars(module))] = vars(module)
    # a function named alone: a copy of it elsewhere would still hold its code (_held_elsewhere)
    found = {id(f): f for f in resolved.functions}
    seen = set()

    def visit(obj, ns, depth=0):
        if id(obj) in seen or depth > 8:
            return
        seen.add(id(obj))
        if isinstance(obj, (staticmethod, classmethod, types.MethodType)):
            visit(obj.__func__, ns, depth + 1)
        elif isinstance(obj, property):
            for f in (obj.fget, obj.fset, obj.fdel):
                visit(f, ns, depth + 1)
        elif isinstance(obj, type):
            if obj.__module__ == ns.get("__name__"):
                for value in list(vars(obj).values()):
                    visit(value, ns, depth + 1)
        elif type(obj) is types.FunctionType:
            if obj.__globals__ is ns:
                found[id(obj)] = obj
            for cell in obj.__closure__ or ():
                try:
                    visit(cell.cell_contents, ns, depth + 1)
                except ValueError:
                    pass
            if "__wrapped__" in obj.__dict__:
                visit(obj.__dict__["__wrapped__"], ns, depth + 1)
        elif callable(getattr(obj, "__wrapped__", None)) or hasattr(type(obj), "__wrapped__"):
            try:
                visit(obj.__wrapped__, ns, depth + 1)
            except Exception:
                pass

    missed, ns = [], None
    for ns in dicts.values():
        for value in list(ns.values()):
            visit(value, ns)
        mine = sum(1 for f in found.values() if f.__globals__ is ns)
        # holders: its module, its functions, the dicts mapping and this frame's ns, getrefcount's argument
        if sys.getrefcount(ns) > mine + 4 + (1 if any(v is ns for v in ns.values()) else 0):
            missed.append(ns)
    del ns
    if missed:
        for obj in gc.get_referrers(*missed):
            if type(obj) is types.FunctionType:
                found[id(obj)] = obj
    return list(found.values())


def _prepare(resolved):
    """Guard every code object of ``resolved``'s names (under ``_HOOK_LOCK``, before student code runs)."""
    if set(resolved.patterns) <= _DONE:
        return
    _BUSY[0] += 1
    try:
        memo, failed = {}, []

        def guard(code):
            hit = memo.get(id(code))
            if hit is not None:
                return hit[1]
            out = code
            if not any(c is _guard for c in code.co_consts):
                consts = tuple(guard(c) if isinstance(c, types.CodeType) else c for c in code.co_consts)
                if any(a is not b for a, b in zip(consts, code.co_consts)):
                    out = code.replace(co_consts=consts)
                if resolved.classify(code):
                    new = _guarded(out, _guard)
                    if new is None:
                        failed.append(code.co_qualname)
                    else:
                        out = new
            memo[id(code)] = (code, out)
            return out

        for fn in _module_functions(resolved):
            new = guard(fn.__code__)
            if new is not fn.__code__:
                fn.__code__ = new
        resolved.codes = {memo[id(c)][1] if id(c) in memo else c: v for c, v in resolved.codes.items()}
        originals = [c for c, out in memo.values() if out is not c]
        memo.clear()
        if failed or _held_elsewhere(originals):
            _UNGUARDED[0] = True
        del originals
        _PREPARED.append(resolved)
        _DONE.update(resolved.patterns)
    finally:
        _BUSY[0] -= 1


def prepare(patterns):
    """Resolve and guard the code of ``patterns`` now, as a :class:`Watcher` of them would.

    The sandbox's zygote calls this with a lab's forbidden names before it forks the children:
    each child's watcher then finds them prepared (see :class:`Watcher`). Only for a process that
    has run no student code: the names resolve to what they are now.

    Parameters
    ----------
    patterns : iterable of str
        Forbidden names (``module``, ``module.function`` or ``module.Class.method``).

    Examples
    --------
    >>> prepare(["json.dumps"])
    >>> Watcher(["json.dumps"])._resolved.patterns in [r.patterns for r in _PREPARED]
    True
    """
    resolved = _Resolved(tuple(sorted(set(patterns))))
    resolved.before_student_code = True
    with _HOOK_LOCK:
        _install_hooks()
        _prepare(resolved)


def _held_elsewhere(originals):
    """True when something other than the list (and the originals' own constants) still holds one of
    the replaced code objects: a function the search missed, a generator, a frame."""
    parents = {}
    for const_id in [id(c) for code in originals for c in code.co_consts if isinstance(c, types.CodeType)]:
        parents[const_id] = parents.get(const_id, 0) + 1
    for i in range(len(originals)):
        # references: the list, the getrefcount argument, and the parents' constants
        if sys.getrefcount(originals[i]) > 2 + parents.get(id(originals[i]), 0):
            return True
    return False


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
        key = tuple(sorted(set(patterns)))
        # resolved and guarded already (the zygote's prepare, inherited by this child): the same
        # names resolve to the same code as long as no student code has run, which is when watchers start
        self._resolved = next((r for r in _PREPARED if r.before_student_code and r.patterns == key),
                              None) or _Resolved(key)
        self._cache = {}
        self._active = _NONE
        self._thread = None
        self._function = None
        self.violation = None
        self._tracer = self._make_tracer()
        self._tracing = False
        with _HOOK_LOCK:
            _install_hooks()
            _prepare(self._resolved)
            _HOOKED.add(self)

    def _make_tracer(self):
        cache, classify = self._cache, self._resolved.classify

        def check(code):
            # keyed by id: hashing a code object hashes its bytecode and constants, on every call; the
            # entry keeps the code alive, so its id is not reused
            entry = cache.get(id(code))
            if entry is None or entry[0] is not code:
                entry = cache[id(code)] = (code, classify(code) or _NONE)
            hits = entry[1]
            if hits and self._active and self.violation is None:
                for pattern in self._active:
                    if pattern in hits:
                        self._record(f"called {hits[pattern]}", pattern)
                        break

        def tracer(frame, event, arg):
            code = frame.f_code
            entry = cache.get(id(code))
            if entry is None or entry[0] is not code or entry[1]:
                check(code)
            return None

        self._check = check  # what the guards call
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
        # threads the call starts are traced; this thread only once the guards may be bypassed
        threading.settrace(self._tracer)
        self._tracing = _UNGUARDED[0]
        if self._tracing:
            sys.settrace(self._tracer)
        self._active = active
        _RUNNING.append(self)
        try:
            return fn(*args, **kwargs)
        finally:
            _RUNNING.remove(self)
            self._active = _NONE
            if sys.gettrace() is not (self._tracer if self._tracing else None):
                self._record("switched off the rule watcher (sys.settrace)")
            if sys.gettrace() is not None:
                sys.settrace(None)
            threading.settrace(previous_thread_hook)
            self._thread = None

    def close(self):
        """Stop reporting to this watcher (the process's audit hook stays, doing nothing)."""
        with _HOOK_LOCK:
            _HOOKED.discard(self)


_THREAD_START = threading.Thread.start.__code__
