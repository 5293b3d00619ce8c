"""Resource and time limits of one submission, and the error raised when its child ends.

A leaf module: the grader side, the zygote and the jail all read :class:`Limits` without importing
each other.
"""
from __future__ import annotations

import dataclasses
import os


UID_BASE = 61000  # one unprivileged uid per worker slot, so RLIMIT_NPROC counts only that slot


@dataclasses.dataclass
class Limits:
    """Resource and time limits of one submission (seconds, megabytes, counts)."""

    cell_timeout: float = 30.0        # one notebook cell (alarm inside the child, kill 2 s later)
    notebook_timeout: float = 120.0   # all cells together
    call_timeout: float = 60.0        # upper bound for one student.call; each check asks for its own (default 10 s)
    submission_timeout: float = 300.0  # everything, including restarts
    cpu_seconds: int = 300
    memory_mb: int = 1024             # address space on top of the pre-imported zygote
    nproc: int = 64
    fsize_mb: int = 32
    nofile: int = 256
    tmp_mb: int = 64
    max_notebook_mb: float = 20.0
    restarts: int = 3                 # fresh children after a crash or a hung cell
    uid_base: int = dataclasses.field(default_factory=lambda: int(os.environ.get("AUTOGRADER_UID_BASE", UID_BASE)))

    def to_dict(self):
        return dataclasses.asdict(self)


class ChildDied(Exception):
    """The child running the student's code ended or stopped answering."""

    def __init__(self, reason, timed_out=False):
        super().__init__(reason)
        self.reason = reason
        self.timed_out = timed_out
