"""A recorder of every degree of freedom of a run (reference, actual, error, torque) and its plots."""
from __future__ import annotations

import csv

import numpy as np

__all__ = ["Recorder"]


#: What a row holds, in order (see :meth:`Recorder.append`).
_COLUMNS = ("time", "actual", "velocity", "reference", "torque", "probes")


class Recorder:
    """The time history of a simulation run, one row per step.

    Filled by :func:`sim.run`; read through the array attributes, which are built on
    first use.

    Parameters
    ----------
    dof_names : sequence of str
        Names of the degrees of freedom, one column each.
    dof_units : sequence of str, optional
        Unit of each degree of freedom; ``"rad"`` for all of them by default.
    probe_names : sequence of str, optional
        Names of the scene's extra per-step quantities (none by default).
    probe_units : sequence of str, optional
        Their units (empty strings by default).
    title : str, optional
        Description of the run, used in plot titles.

    Attributes
    ----------
    dof_names, dof_units : tuple of str
        Names and units of the degrees of freedom (columns).
    time : numpy.ndarray, shape (n,)
        Step times in s.
    reference, actual, velocity, torque : numpy.ndarray, shape (n, n_dof)
        The controller's reference (NaN where it gave none), the positions, the rates
        and the torques applied (after the scene's motor limits).
    error : numpy.ndarray, shape (n, n_dof)
        ``reference - actual``.
    probes : dict of str to numpy.ndarray
        The scene's extra per-step quantities (``Scene.probe_names``).

    Examples
    --------
    >>> rec = Recorder(("joint",), ("rad",))
    >>> rec.append(0.0, [0.0], [0.0], [1.0], [2.0], ())
    >>> rec.append(0.001, [0.1], [1.0], [1.0], [1.8], ())
    >>> rec.error[:, 0].round(3)
    array([1. , 0.9])
    """

    def __init__(self, dof_names, dof_units=None, probe_names=(), probe_units=(), title=""):
        self.dof_names = tuple(dof_names)
        self.dof_units = tuple(dof_units or ("rad",) * len(self.dof_names))
        self.probe_names = tuple(probe_names)
        self.probe_units = tuple(probe_units or ("",) * len(self.probe_names))
        self.title = title
        self.rows = []
        self.events = []
        self._arrays = None

    def append(self, t, q, qd, reference, torque, probe):
        """Add one step (normally called by the runner).

        Parameters
        ----------
        t : float
            Time of the step in s.
        q, qd : sequence of float
            Positions and rates of every degree of freedom.
        reference : sequence of float or None
            The controller's reference, or None when it gives none (recorded as NaN).
        torque : sequence of float
            Torques applied in this step (N m, or N for a linear DOF).
        probe : sequence of float
            Values of the scene's probes, in ``probe_names`` order (empty without probes).

        Returns
        -------
        None

        Examples
        --------
        >>> rec = Recorder(("joint",))
        >>> rec.append(0.0, [0.0], [0.0], None, [0.0], ())
        >>> len(rec), bool(np.isnan(rec.reference[0, 0]))
        (1, True)
        """
        self.rows.append((t, q, qd, reference, torque, probe))
        self._arrays = None

    def mark(self, t, text):
        """Note an event (a ball placed, a contact) at time ``t``.

        Parameters
        ----------
        t : float
            Time of the event in s.
        text : str
            What happened; plots draw a dotted line at ``t``.

        Returns
        -------
        None

        Examples
        --------
        >>> rec = Recorder(("joint",))
        >>> rec.mark(0.5, "ball placed"); rec.events
        [(0.5, 'ball placed')]
        """
        self.events.append((t, text))

    def __len__(self):
        return len(self.rows)

    def _build(self, key):
        # one column at a time, when first read: a check reading the angles alone does not pay
        # for converting the other five (3-5 us a row each)
        arrays = self._arrays
        if arrays is None:
            arrays = self._arrays = {}
        out = arrays.get(key)
        if out is None:
            i = _COLUMNS.index(key)
            n, rows = len(self.rows), self.rows
            width = 1 if key == "time" else (len(self.probe_names) if key == "probes" else len(self.dof_names))
            values = [r[i] for r in rows]
            if key == "reference":
                nan = [float("nan")] * width
                values = [nan if v is None else v for v in values]
            out = arrays[key] = np.array(values, dtype=float).reshape((n,) if key == "time" else (n, width))
        return out

    time = property(lambda self: self._build("time"))
    actual = property(lambda self: self._build("actual"))
    velocity = property(lambda self: self._build("velocity"))
    reference = property(lambda self: self._build("reference"))
    torque = property(lambda self: self._build("torque"))
    error = property(lambda self: self.reference - self.actual)

    @property
    def probes(self):
        p = self._build("probes")
        return {name: p[:, i] for i, name in enumerate(self.probe_names)}

    def column(self, dof):
        """Return the column index of a DOF given by name or index.

        Parameters
        ----------
        dof : str or int
            A name from ``dof_names`` or a column index.

        Returns
        -------
        int
            The column index.

        Raises
        ------
        KeyError
            If ``dof`` is a name that is not among ``dof_names``.

        Examples
        --------
        >>> rec = Recorder(("shoulder", "elbow"))
        >>> rec.column("elbow"), rec.column(0)
        (1, 0)
        """
        if isinstance(dof, str):
            if dof not in self.dof_names:
                raise KeyError(f"no DOF named {dof!r}; the DOFs are {self.dof_names}")
            return self.dof_names.index(dof)
        return int(dof)

    def to_csv(self, path):
        """Write the log as CSV: time, then reference/actual/error/torque of each DOF, then probes.

        Parameters
        ----------
        path : str or pathlib.Path
            File to write.

        Returns
        -------
        None
            The file is written; the header row names each column with its unit.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> rec = Recorder(("joint",), ("rad",))
        >>> rec.append(0.0, [0.0], [0.0], [1.0], [2.0], ())
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "log.csv"
        >>> rec.to_csv(path)
        >>> path.read_text().splitlines()[1]
        '0.000000,1,0,1,2'
        """
        header = ["time_s"]
        for name, unit in zip(self.dof_names, self.dof_units):
            tu = "N m" if unit == "rad" else "N"
            header += [f"{name}_reference_{unit}", f"{name}_actual_{unit}",
                       f"{name}_error_{unit}", f"{name}_torque_{tu}"]
        header += [f"{n}_{u}" if u else n for n, u in zip(self.probe_names, self.probe_units)]
        ref, act, err, tau = self.reference, self.actual, self.error, self.torque
        probes = self._build("probes")
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(header)
            for k, t in enumerate(self.time):
                row = [f"{t:.6f}"]
                for j in range(len(self.dof_names)):
                    row += [f"{ref[k, j]:.9g}", f"{act[k, j]:.9g}", f"{err[k, j]:.9g}", f"{tau[k, j]:.9g}"]
                row += [f"{v:.9g}" for v in probes[k]]
                w.writerow(row)

    def plot(self, quantity="error", dofs=None, ax=None, title=None):
        """Plot one quantity of the selected DOFs against time.

        Parameters
        ----------
        quantity : {"error", "actual", "reference", "torque", "velocity"} or a probe name
            What to draw; ``"actual"`` also draws the reference dashed.
        dofs : list of str or int, optional
            Which DOFs (all by default).
        ax : matplotlib.axes.Axes, optional
            Axes to draw in (a new figure otherwise).
        title : str, optional
            Figure title (a description of the run by default).

        Returns
        -------
        matplotlib.axes.Axes
            The axes drawn in.

        Examples
        --------
        >>> rec = Recorder(("joint",), ("rad",), title="demo")
        >>> rec.append(0.0, [0.0], [0.0], [1.0], [2.0], ())
        >>> rec.append(0.1, [0.5], [1.0], [1.0], [1.0], ())
        >>> ax = rec.plot("error")
        >>> ax.get_xlabel(), ax.get_ylabel(), ax.get_title()
        ('time [s]', 'error [rad]', 'demo: error against time')
        """
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(7, 3.5))
        t = self.time
        if quantity in self.probe_names:
            i = self.probe_names.index(quantity)
            ax.plot(t, self.probes[quantity], label=quantity)
            unit = self.probe_units[i]
            ax.set_ylabel(f"{quantity.replace('_', ' ')} [{unit}]" if unit else quantity)
        else:
            cols = [self.column(d) for d in (dofs if dofs is not None else range(len(self.dof_names)))]
            data = getattr(self, quantity)
            for j in cols:
                line, = ax.plot(t, data[:, j], label=self.dof_names[j])
                if quantity == "actual":
                    ax.plot(t, self.reference[:, j], "--", color=line.get_color(), lw=1)
            units = {self.dof_units[j] for j in cols}
            unit = units.pop() if len(units) == 1 else "mixed"
            if quantity == "torque":
                unit = "N m" if unit == "rad" else "N"
            if quantity == "velocity":
                unit = f"{unit}/s"
            label = {"actual": "position", "velocity": "rate"}.get(quantity, quantity)
            ax.set_ylabel(f"{label} [{unit}]")
        for te, text in self.events:
            ax.axvline(te, color="grey", lw=0.8, ls=":")
        ax.set_xlabel("time [s]")
        ax.set_title(title or f"{self.title}: {quantity} against time".strip(": "))
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        return ax
