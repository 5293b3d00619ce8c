"""Reading files on a student's behalf: only the student's own regular files, never through a link.

The grader reads submissions as the instructor, outside the sandbox, so a link in the
submissions folder would make it read whatever the link points at (the solution notebook, the
checks, ``/etc/passwd``). :func:`read_submission_file` walks down from the submissions folder one
path component at a time, opening each with ``O_NOFOLLOW`` relative to the folder opened before
it (``dir_fd``), so a symbolic link anywhere below the submissions folder is refused even if it is
swapped in between a check and the read. The file itself must be a regular file with a single
name on disk: FIFOs, devices, sockets and hard links are refused too. Every refusal is a
:class:`RefusedFile` whose message says what was found, and never what the link points at.

Every file the grader reads for a student (the notebook, ``timestamp.txt``, extra files a lab
allows) goes through :func:`read_submission_file`.
"""
from __future__ import annotations

import errno
import os
import stat
from pathlib import Path, PurePosixPath

__all__ = ["RefusedFile", "read_submission_file"]

_KINDS = ((stat.S_ISLNK, "a symbolic link"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"),
          (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"))
_RULE = "submissions must be the student's own regular files"


class RefusedFile(Exception):
    """A file the grader was asked to read for a student is not the student's own regular file.

    The message names the path inside the submissions folder and what was found there, e.g.
    ``"alice/lab1/lab1.ipynb is a symbolic link; submissions must be the student's own regular files"``.
    It is picklable, so it can travel to a grading worker in place of the file's bytes.

    Parameters
    ----------
    message : str
        What was found.
    """

    def __init__(self, message):
        super().__init__(message)
        self.message = message

    def __reduce__(self):
        return (RefusedFile, (self.message,))

    def __str__(self):
        return self.message


def _kind(mode):
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def _parts(relpath):
    parts = PurePosixPath(os.fspath(relpath)).parts
    if not parts or any(p in ("", ".", "..") for p in parts) or PurePosixPath(os.fspath(relpath)).is_absolute():
        raise ValueError(f"not a relative path inside the submissions folder: {relpath!r}")
    return parts


def _refuse(shown, what):
    raise RefusedFile(f"{shown} is {what}; {_RULE}")


def read_submission_file(base, relpath, *, limit=64 << 20):
    """Return the bytes of ``base/relpath``, refusing links and anything but a regular file.

    Parameters
    ----------
    base : str or Path
        The submissions folder (the instructor's; it may itself be reached through a link).
    relpath : str or Path
        The file's path below ``base``, e.g. ``"alice/lab1/lab1.ipynb"``.
    limit : int, optional
        Read at most ``limit + 1`` bytes (so the caller can tell a file that is too large).

    Returns
    -------
    bytes

    Raises
    ------
    RefusedFile
        When a component below ``base`` is a symbolic link, the file is a FIFO, device or socket,
        or has more than one name on disk (a hard link); the message says which.
    FileNotFoundError
        When the file does not exist.
    ValueError
        When ``relpath`` is absolute or contains ``..``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> (d / "ana").mkdir(); _ = (d / "ana" / "t.txt").write_text("2026-01-01")
    >>> read_submission_file(d, "ana/t.txt")
    b'2026-01-01'
    >>> (d / "ana" / "link.txt").symlink_to("/etc/passwd")
    >>> try:
    ...     read_submission_file(d, "ana/link.txt")
    ... except RefusedFile as exc:
    ...     print(exc)
    ana/link.txt is a symbolic link; submissions must be the student's own regular files
    """
    parts = _parts(relpath)
    fd = os.open(os.fspath(base), os.O_RDONLY | os.O_DIRECTORY | os.O_CLOEXEC)
    try:
        for i, name in enumerate(parts):
            shown = "/".join(parts[: i + 1])
            last = i == len(parts) - 1
            try:
                st = os.stat(name, dir_fd=fd, follow_symlinks=False)
            except FileNotFoundError:
                raise FileNotFoundError(errno.ENOENT, "no such file", shown) from None
            if stat.S_ISLNK(st.st_mode):
                _refuse(shown if last else f"the folder {shown}", "a symbolic link")
            if not last and not stat.S_ISDIR(st.st_mode):
                _refuse(f"{shown}", f"{_kind(st.st_mode)}, not a folder")
            if last and not stat.S_ISREG(st.st_mode):
                _refuse(shown, _kind(st.st_mode))
            # O_NOFOLLOW: a link swapped in after the stat above makes the open fail (ELOOP) instead of
            # following it; O_NONBLOCK: a FIFO swapped in does not block the grader.
            flags = os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC | (os.O_NONBLOCK if last else os.O_DIRECTORY)
            try:
                nxt = os.open(name, flags, dir_fd=fd)
            except OSError as exc:
                if exc.errno in (errno.ELOOP, errno.ENOTDIR, errno.ENXIO, errno.EMLINK):
                    _refuse(shown if last else f"the folder {shown}",
                            "a symbolic link or special file (it changed while being read)")
                raise
            os.close(fd)
            fd = nxt
            st = os.fstat(fd)
            if last:
                if not stat.S_ISREG(st.st_mode):
                    _refuse(shown, f"{_kind(st.st_mode)} (it changed while being read)")
                if st.st_nlink > 1:
                    _refuse(shown, f"a hard link (the same file has {st.st_nlink} names on disk, so it may be "
                                   "someone else's file)")
            elif not stat.S_ISDIR(st.st_mode):
                _refuse(f"the folder {shown}", f"{_kind(st.st_mode)} (it changed while being read)")
        os.set_blocking(fd, True)
        chunks, left = [], limit + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
        return b"".join(chunks)
    finally:
        os.close(fd)

