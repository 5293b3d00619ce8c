"""The student seen from a check when its functions live in this process: :class:`NamespaceStudent`.

:func:`raise_for` turns a call's failure kind into the matching
:class:`~autograder.framework.StudentError`.
"""
from __future__ import annotations

import json

from autograder import framework, plain
from autograder.execution import call_function
from autograder.rules import LabRules, Watcher

__all__ = [
    "NamespaceStudent",
    "raise_for",
]


_ERRORS = {"missing": framework.MissingFunction, "not yet done": framework.NotYetDone,
           "exception": framework.StudentException, "timeout": framework.CallTimeout,
           "wrong type": framework.WrongType, "forbidden": framework.ForbiddenCall,
           "changed its input": framework.ChangedInput}


def raise_for(name, kind, detail):
    """Raise the :class:`~autograder.framework.StudentError` subclass for ``kind``."""
    raise _ERRORS.get(kind, framework.StudentException)(name, str(detail)[:600])


class NamespaceStudent:
    """A :class:`~autograder.framework.Student` whose functions live in a namespace of this process.

    Return values make the same plain-data round trip as in the sandbox, so checks see the
    same types either way.
    """

    def __init__(self, namespace, timeout=10.0, rules=None, cell_errors=()):
        self.namespace = namespace
        self.timeout = timeout
        self.rules = rules or LabRules()
        self.watcher = Watcher(self.rules.all_patterns()) if self.rules else None
        self.cell_errors = list(cell_errors)

    def set_call_timeout(self, seconds):
        self.timeout = seconds

    def call(self, name, *args, **kwargs):
        framework.note_call(name)
        status, value = call_function(self.namespace, name, args, kwargs, self.timeout, watcher=self.watcher,
                                      forbid=self.rules.patterns_for(name))
        if status == "forbidden":
            framework.rule_broken(name, value["message"])
            status, value = value["then"]
        if status != "ok":
            raise_for(name, status, value)
        try:
            return plain.from_plain(json.loads(json.dumps(value, allow_nan=False)))
        except (plain.PlainError, ValueError) as exc:
            raise framework.WrongType(name, str(exc)) from None
