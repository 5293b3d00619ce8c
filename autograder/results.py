"""The grader's result records: one check's result and one submission's, built in one place.

:class:`CheckResult` and :class:`SubmissionResult` are dicts with a fixed set of keys (so the JSON
files, the CSV writer and every reader that indexes ``record["points"]`` keep working) that also
read as attributes (``record.points``) and round-trip through :meth:`to_json` / :meth:`from_json`.

A check that crashes (a bug in the check, not the student's fault) keeps its traceback in
:attr:`CheckResult.traceback`, which is *not* one of the record's keys: it never reaches a JSON file,
a feedback page or a student's ``check()`` table unless an instructor asks for it with
``to_json(instructor=True)`` (``course check`` prints it).
"""
from __future__ import annotations

__all__ = ["CheckResult", "SubmissionResult", "summarise"]


class _Record(dict):
    """A dict of fixed keys that also reads as attributes."""

    #: Keys every record has, in the order they are written.
    FIELDS = ()
    #: Keys a record may have on top of :attr:`FIELDS`.
    OPTIONAL = ()

    def __getattr__(self, name):
        if name in self.FIELDS or name in self.OPTIONAL:
            try:
                return self[name]
            except KeyError:
                return None
        raise AttributeError(f"{type(self).__name__} has no field {name!r}")

    @classmethod
    def _check_keys(cls, data):
        if not isinstance(data, dict):
            raise ValueError(f"a {cls.__name__} is a JSON object, not {type(data).__name__}")
        missing = [k for k in cls.FIELDS if k not in data]
        if missing:
            raise ValueError(f"a {cls.__name__} needs {', '.join(missing)}")


class CheckResult(_Record):
    """The result of one check against one submission.

    Parameters
    ----------
    name : str
        The check's name.
    functions : list of str
        The student functions it exercises.
    hidden : bool
        Hidden from the student's ``check()``.
    points, max_points : float
        Points earned and possible.
    passed : bool
    status : str
        ``"passed"``, ``"failed"``, ``"check error"``, ``"not run"`` or the kind of student error
        (``"missing"``, ``"not yet done"``, ``"exception"``, ``"timeout"``, ``"wrong type"``).
    message : str
        What the student reads.
    seconds : float
        Time the check took.
    traceback : str, optional
        Instructor-only: the traceback of a crashed check (not a key of the record).

    Examples
    --------
    >>> r = CheckResult(name="test_f", functions=["f"], hidden=False, points=0.0, max_points=2.0,
    ...                 passed=False, status="check error", message="The check itself failed.",
    ...                 seconds=0.01, traceback="Traceback ...")
    >>> r["status"], r.max_points, "traceback" in r.to_json(), r.to_json(instructor=True)["traceback"]
    ('check error', 2.0, False, 'Traceback ...')
    """

    FIELDS = ("name", "functions", "hidden", "points", "max_points", "passed", "status", "message", "seconds")

    def __init__(self, *, name, functions, hidden, points, max_points, passed, status, message, seconds,
                 traceback=None):
        super().__init__(name=str(name), functions=list(functions), hidden=bool(hidden), points=float(points),
                         max_points=float(max_points), passed=bool(passed), status=str(status),
                         message=str(message), seconds=float(seconds))
        self.traceback = traceback

    @classmethod
    def of(cls, spec, *, passed, status, message, seconds=0.0, traceback=None):
        """Return the result of the check described by ``spec`` (its points follow from ``passed``).

        Parameters
        ----------
        spec : autograder.framework.CheckSpec
            The check's ``__check__``.
        passed : bool
        status, message : str
        seconds : float, optional
        traceback : str, optional
            Instructor-only traceback of a crashed check.

        Returns
        -------
        CheckResult

        Examples
        --------
        >>> from types import SimpleNamespace
        >>> spec = SimpleNamespace(name="t", functions=("f",), hidden=True, points=3.0)
        >>> CheckResult.of(spec, passed=True, status="passed", message="").points
        3.0
        """
        return cls(name=spec.name, functions=spec.functions, hidden=spec.hidden,
                   points=spec.points if passed else 0.0, max_points=spec.points, passed=passed, status=status,
                   message=message, seconds=round(seconds, 4), traceback=traceback)

    @classmethod
    def not_run(cls, spec, reason):
        """Return the record of a check that could not run (the notebook was unusable, the sandbox died).

        Parameters
        ----------
        spec : autograder.framework.CheckSpec
            The check's ``__check__``.
        reason : str
            What the student reads.

        Returns
        -------
        CheckResult
            No points, status ``"not run"``.

        Examples
        --------
        >>> from types import SimpleNamespace
        >>> spec = SimpleNamespace(name="t", functions=("f",), hidden=False, points=1.0)
        >>> CheckResult.not_run(spec, "no notebook").status
        'not run'
        """
        return cls.of(spec, passed=False, status="not run", message=reason)

    def to_json(self, *, instructor=False):
        """Return the record as plain JSON data.

        Parameters
        ----------
        instructor : bool, optional
            Add the instructor-only ``traceback`` (when there is one).

        Returns
        -------
        dict
        """
        out = dict(self)
        if instructor and self.traceback:
            out["traceback"] = self.traceback
        return out

    @classmethod
    def from_json(cls, data):
        """Rebuild a record from :meth:`to_json` output.

        Parameters
        ----------
        data : dict

        Returns
        -------
        CheckResult

        Raises
        ------
        ValueError
            When a key is missing.

        Examples
        --------
        >>> r = CheckResult.of(type("S", (), {"name": "t", "functions": ("f",), "hidden": False, "points": 1})(),
        ...                    passed=False, status="failed", message="no")
        >>> CheckResult.from_json(r.to_json()) == r
        True
        """
        cls._check_keys(data)
        return cls(**{k: data[k] for k in cls.FIELDS}, traceback=data.get("traceback"))


def summarise(checks, cell_errors=(), *, notebook_error=None, fatal=None):
    """Return ``(score, max_score, status, message)`` for a list of check records.

    Parameters
    ----------
    checks : list of dict
        Check records (:class:`CheckResult`).
    cell_errors : list of dict, optional
        ``{"cell": index, "error": text}`` of the cells that raised.
    notebook_error : str, optional
        The notebook could not be used: status ``"invalid"``, no points.
    fatal : dict, optional
        ``{"status": ..., "message": ...}`` of a submission that could not be graded to the end.

    Returns
    -------
    tuple
        ``(score, max_score, status, message)``.

    Examples
    --------
    >>> summarise([{"points": 1.0, "max_points": 2.0, "passed": False, "status": "failed"}])
    (1.0, 2.0, 'graded', '1/2 points; 1 failed')
    """
    score = round(sum(c["points"] for c in checks), 6)
    total = round(sum(c["max_points"] for c in checks), 6)
    if notebook_error:
        return 0.0, total, "invalid", notebook_error
    failed = [c for c in checks if not c["passed"]]
    kinds = {}
    for c in failed:
        kinds[c["status"]] = kinds.get(c["status"], 0) + 1
    status = "graded"
    parts = [f"{score:g}/{total:g} points"]
    if fatal:
        status = fatal.get("status", "error")
        parts.append(fatal["message"])
    if failed:
        parts.append(", ".join(f"{n} {k}" for k, n in sorted(kinds.items())))
    if cell_errors:
        first = cell_errors[0]["error"]
        more = f" (+{len(cell_errors) - 1} more)" if len(cell_errors) > 1 else ""
        parts.append(f"{len(cell_errors)} cell(s) raised errors: {first}{more}")
    return score, total, status, "; ".join(parts)


class SubmissionResult(_Record):
    """The result of grading one submission: its checks, its score and what went wrong.

    Build one with :meth:`build`, which derives the score, status and message from the checks.

    Parameters
    ----------
    lab, student_id : str
    score, max_score : float
    status : str
        ``"graded"``, ``"invalid"`` (the notebook could not be used) or the fatal status
        (``"error"``, ``"timeout"``...).
    message : str
        One line for the grade sheet.
    checks : list of CheckResult
    cell_errors : list of dict
        ``{"cell": index, "error": text}``.
    **extra
        Further keys, such as ``notebook``, ``sandbox``, ``sandbox_detail``, ``seconds``, ``graded_at``.

    Examples
    --------
    >>> r = SubmissionResult.build("lab1", "ana", [])
    >>> r.status, r["score"], SubmissionResult.from_json(r.to_json()) == r
    ('graded', 0.0, True)
    """

    FIELDS = ("lab", "student_id", "score", "max_score", "status", "message", "checks", "cell_errors")
    OPTIONAL = ("notebook", "sandbox", "sandbox_detail", "seconds", "graded_at")

    def __init__(self, *, lab, student_id, score, max_score, status, message, checks, cell_errors, **extra):
        checks = [c if isinstance(c, CheckResult) else CheckResult.from_json(c) for c in checks]
        super().__init__(lab=lab, student_id=student_id, score=float(score), max_score=float(max_score),
                         status=str(status), message=str(message), checks=checks, cell_errors=list(cell_errors))
        self.update(extra)

    @classmethod
    def build(cls, lab, student_id, checks, cell_errors=(), *, notebook_error=None, fatal=None, notes=(),
              max_score=None, **extra):
        """Return the record of a submission from its check records (the one place one is made).

        Parameters
        ----------
        lab, student_id : str
        checks : list of CheckResult
        cell_errors : list of dict, optional
        notebook_error : str, optional
            See :func:`summarise`.
        fatal : dict, optional
            See :func:`summarise`.
        notes : sequence of str, optional
            What the sandbox noticed (a child that died...); up to three that no cell error already
            says are added to the message of a graded submission.
        max_score : float, optional
            The lab's total, used when no check ran.
        **extra
            Optional keys (see the class).

        Returns
        -------
        SubmissionResult

        Examples
        --------
        >>> SubmissionResult.build("lab1", "ben", [], notebook_error="the file is empty", max_score=5).message
        'the file is empty'
        """
        score, total, status, message = summarise(checks, cell_errors, notebook_error=notebook_error, fatal=fatal)
        if not checks and max_score is not None:
            total = max_score
        more = [n for n in notes if not any(n == e.get("error") for e in cell_errors)]
        if more and status == "graded":
            message += "; " + "; ".join(more[:3])
        return cls(lab=lab, student_id=student_id, score=score, max_score=total, status=status, message=message,
                   checks=checks, cell_errors=cell_errors, **extra)

    def to_json(self, *, instructor=False):
        """Return the record as plain JSON data.

        Parameters
        ----------
        instructor : bool, optional
            Keep the crashed checks' tracebacks (see :meth:`CheckResult.to_json`).

        Returns
        -------
        dict
        """
        out = dict(self)
        out["checks"] = [c.to_json(instructor=instructor) for c in self["checks"]]
        return out

    @classmethod
    def from_json(cls, data):
        """Rebuild a record from :meth:`to_json` output (a ``results/<id>.json`` file).

        Parameters
        ----------
        data : dict

        Returns
        -------
        SubmissionResult

        Raises
        ------
        ValueError
            When a key is missing.
        """
        cls._check_keys(data)
        extra = {k: v for k, v in data.items() if k not in cls.FIELDS}
        return cls(**{k: data[k] for k in cls.FIELDS}, **extra)
