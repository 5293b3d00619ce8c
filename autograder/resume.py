"""What was graded: the keys that decide whether ``course grade`` may reuse a result.

A result is reused only when it was produced from the same submission bytes (SHA-256), the same
nbgrader timestamp and the same version of the lab's checks (a hash of the check module and of
the points of the lab's grade cells). Anything else is regraded, and the reason is reported.
The output folder also remembers its lab (``course-grade.json``), so one ``--out`` never mixes
two labs.
"""
from __future__ import annotations

import hashlib
import json
import os
import stat
from pathlib import Path

__all__ = ["content_hash", "file_hash", "checks_version", "read_timestamp", "regrade_reason", "claim_out",
           "OutFolderError", "RETRY_STATUSES", "STATE_FILE"]

#: Statuses that say the grader (not the student) failed: such results are always retried.
RETRY_STATUSES = ("error", "lost")
#: The file in an output folder that records which lab it holds.
STATE_FILE = "course-grade.json"


class OutFolderError(ValueError):
    """The output folder belongs to another lab (or cannot be claimed)."""


def content_hash(data):
    """Return the SHA-256 hex digest of a submission's bytes (``""`` when there is no notebook).

    Parameters
    ----------
    data : bytes or None

    Returns
    -------
    str

    Examples
    --------
    >>> content_hash(b"abc")[:12]
    'ba7816bf8f01'
    >>> content_hash(None)
    ''
    """
    if data is None:
        return ""
    return hashlib.sha256(data).hexdigest()


def file_hash(path, limit=None):
    """Return the SHA-256 of the first ``limit + 1`` bytes of ``path`` (as the grader reads them).

    Parameters
    ----------
    path : Path or None
    limit : int, optional
        Bytes the grader reads at most (it reads ``limit + 1`` to detect an oversized file).

    Returns
    -------
    str
        ``""`` for ``None``; ``"unreadable"`` when the file cannot be read.

    Examples
    --------
    >>> file_hash(None)
    ''
    """
    if path is None:
        return ""
    digest = hashlib.sha256()
    remaining = None if limit is None else limit + 1
    try:
        # never follow a link or block on a FIFO: the grader's own reading code refuses those too
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            os.close(fd)
            return "not a regular file"
        with os.fdopen(fd, "rb") as fh:
            while remaining is None or remaining > 0:
                chunk = fh.read(1 << 20 if remaining is None else min(1 << 20, remaining))
                if not chunk:
                    break
                digest.update(chunk)
                if remaining is not None:
                    remaining -= len(chunk)
    except OSError:
        return "unreadable"
    return digest.hexdigest()


def checks_version(root, lab, grade_cells=()):
    """Return a short hash of what grades ``lab``: its check module and the points of its grade cells.

    Parameters
    ----------
    root : Path
        Course folder.
    lab : str
    grade_cells : iterable, optional
        ``(grade_id, points, ...)`` tuples of the lab's grade cells (autograded and manual).

    Returns
    -------
    str
        16 hex digits; changes whenever a check, its points or a cell's points change.

    Examples
    --------
    >>> checks_version("/nonexistent", "lab1") == checks_version("/nonexistent", "lab1", [])
    True
    """
    digest = hashlib.sha256()
    path = Path(root) / "autograder" / "checks" / f"{lab}.py"
    try:
        digest.update(path.read_bytes())
    except OSError:
        digest.update(b"<no check module>")
    spec = sorted((str(c[0]), float(c[1])) for c in grade_cells)
    digest.update(json.dumps(spec).encode())
    return digest.hexdigest()[:16]


def read_timestamp(notebook_path):
    """Return the text of nbgrader's ``timestamp.txt`` beside a submitted notebook, or ``None``.

    Parameters
    ----------
    notebook_path : Path or None
        ``submitted/<student>/<lab>/<notebook>.ipynb``.

    Returns
    -------
    str or None

    Examples
    --------
    >>> read_timestamp(None) is None
    True
    """
    if notebook_path is None:
        return None
    from autograder.submission_files import RefusedFile, read_submission_file

    try:  # the student's own regular file only: a link or a FIFO is ignored, never followed
        text = read_submission_file(Path(notebook_path).parent, "timestamp.txt", limit=200)[:200]
    except (RefusedFile, OSError):
        return None
    return text.decode("utf-8", "replace").strip() or None


def regrade_reason(previous, *, sha256, timestamp, version, forced=False):
    """Why a submission must be graded (``None``: the earlier result still holds).

    Parameters
    ----------
    previous : dict or None
        The earlier result record.
    sha256 : str
        Hash of the submission as it is now.
    timestamp : str or None
        Its nbgrader timestamp now.
    version : str
        :func:`checks_version` now.
    forced : bool, optional

    Returns
    -------
    str or None
        ``"new"``, ``"forced"``, ``"changed submission"``, ``"changed checks"``, ``"earlier attempt failed"``
        or ``None``.

    Examples
    --------
    >>> old = {"submission_sha256": "a", "timestamp": None, "checks_version": "v", "status": "graded"}
    >>> regrade_reason(old, sha256="a", timestamp=None, version="v") is None
    True
    >>> regrade_reason(old, sha256="b", timestamp=None, version="v")
    'changed submission'
    >>> regrade_reason(old, sha256="a", timestamp=None, version="w")
    'changed checks'
    """
    if previous is None:
        return "new"
    if forced:
        return "forced"
    if previous.get("submission_sha256") != sha256 or previous.get("timestamp") != timestamp:
        return "changed submission"
    if previous.get("checks_version") != version:
        return "changed checks"
    if previous.get("status") in RETRY_STATUSES:
        return "earlier attempt failed"
    return None


def claim_out(out, lab):
    """Record that ``out`` holds results of ``lab``; refuse a folder that holds another lab's.

    Parameters
    ----------
    out : Path
    lab : str

    Raises
    ------
    OutFolderError
        When ``out`` already belongs to another lab.

    Examples
    --------
    >>> import tempfile
    >>> d = tempfile.mkdtemp()
    >>> claim_out(d, "lab1"); claim_out(d, "lab1")
    >>> try:
    ...     claim_out(d, "lab2")
    ... except OutFolderError as exc:
    ...     print("refused")
    refused
    """
    out = Path(out)
    state = out / STATE_FILE
    owner = None
    if state.is_file():
        try:
            owner = json.loads(state.read_text(encoding="utf-8")).get("lab")
        except (OSError, ValueError, AttributeError):
            raise OutFolderError(f"{state} is damaged; remove it or choose another --out") from None
    else:
        # a folder written before the lab was recorded: its result files say which lab it holds
        for path in sorted((out / "results").glob("*.json"))[:50] if (out / "results").is_dir() else []:
            try:
                owner = json.loads(path.read_text(encoding="utf-8", errors="replace")).get("lab")
            except (OSError, ValueError, AttributeError):
                continue
            if owner:
                break
    if owner and owner != lab:
        raise OutFolderError(f"{out} holds results of {owner}, not {lab}: choose another --out for {lab}")
    if not state.is_file():
        from autograder.batch import write_atomic  # a run killed here never leaves a half-written file

        out.mkdir(parents=True, exist_ok=True)
        write_atomic(state, (json.dumps({"lab": lab}) + "\n").encode("utf-8"))
