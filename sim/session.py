"""The log of a bench session (``course sim NAME --record FILE``): one CSV row per displayed frame.

A row holds what the bench shows (:func:`sim.bench.bench_state`): time, joint angles, joint
errors, phase, chosen arm, true ball and triangulated estimate. A reset starts a new ``run``
(the scene's time starts from 0 again); placing the ball or an arm goal is kept in ``event``.
"""
from __future__ import annotations

import csv
import math

from .bench import bench_state

__all__ = ["SessionLog"]


def _number(v):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.9g}"


class SessionLog:
    """Rows of a session, written as CSV.

    Parameters
    ----------
    dof_names : sequence of str
        The scene's degrees of freedom (one angle column and one error column each).

    Attributes
    ----------
    rows : list of list
        The rows so far, in :attr:`header` order.
    run : int
        Number of the current run (incremented by :meth:`new_run`, after a reset).

    Examples
    --------
    >>> from sim.roger import RogerScene
    >>> scene = RogerScene(ball=(0.8, 0.5))
    >>> log = SessionLog(scene.dof_names)
    >>> log.add(scene, scene.default_controller(), "ball placed")
    >>> log.header[:3], log.rows[0][-5:]
    (['run', 'time_s', 'left_eye_rad'], ['0.8', '0.5', '', '', 'ball placed'])
    """

    def __init__(self, dof_names):
        self.dof_names = tuple(dof_names)
        self.header = (["run", "time_s"] + [f"{n}_rad" for n in self.dof_names]
                       + [f"{n}_error_rad" for n in self.dof_names]
                       + ["phase", "arm", "ball_x_m", "ball_y_m", "estimate_x_m", "estimate_y_m", "event"])
        self.rows = []
        self.run = 0

    def new_run(self):
        """Start the next run (the window calls it after a reset).

        Returns
        -------
        None

        Examples
        --------
        >>> log = SessionLog(("theta",)); log.new_run(); log.run
        1
        """
        self.run += 1

    def add(self, scene, controller, event=""):
        """Append a row for the scene as it is now.

        Parameters
        ----------
        scene : sim.scene.Scene
            The running scene.
        controller : callable
            Its controller.
        event : str, optional
            What the user did just before (empty for an ordinary frame).

        Returns
        -------
        None

        Examples
        --------
        >>> from sim.scenes import build, default_controller
        >>> scene = build("direct_drive"); log = SessionLog(scene.dof_names)
        >>> log.add(scene, default_controller(scene)); len(log.rows[0]) == len(log.header)
        True
        """
        s = bench_state(scene, controller)
        errors = s.errors if s.errors is not None else (None,) * len(self.dof_names)
        ball = s.ball or (None, None)
        estimate = s.estimate or (None, None)
        self.rows.append([str(self.run), f"{s.t:.4f}"] + [_number(v) for v in s.q] + [_number(v) for v in errors]
                         + [s.phase or "", s.arm or ""] + [_number(v) for v in ball + estimate] + [event])

    def to_csv(self, path):
        """Write the header and the rows to ``path``.

        Parameters
        ----------
        path : str or pathlib.Path
            The CSV file (overwritten).

        Returns
        -------
        int
            The number of rows written.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "session.csv"
        >>> SessionLog(("theta",)).to_csv(path), path.read_text().split(",")[:2]
        (0, ['run', 'time_s'])
        """
        with open(path, "w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(self.header)
            writer.writerows(self.rows)
        return len(self.rows)
