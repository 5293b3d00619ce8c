"""Roger's look-then-reach behaviour, assembled from pluggable pieces (the lab swaps in the student's).

Phase ``"look"``: each eye is driven by PD toward ``eye angle + angular error of the ball in
its image``. When both errors and eye rates have stayed small for a few control periods,
the ball is triangulated from the two eye angles, an arm is chosen, its joint angles come
from inverse kinematics, and phase ``"reach"`` drives that arm there by PD (the other arm
holds its pose, the eyes hold theirs). Phase ``"touch"`` starts at the first contact.
"""
from __future__ import annotations

import math

import numpy as np

from course.models import roger as R
from course.models.two_link_arm import inverse_kinematics

__all__ = ["pd_torque", "LookAndReach", "REFERENCE_PIECES"]

pd_torque = R.pd_torque          # the PD law is a model: written once, in course.models.roger


def _arm_ik(x, y, elbow):
    return inverse_kinematics(R.ARM, x, y, elbow)


#: The course's own pieces (what the lab's graded functions must agree with).
REFERENCE_PIECES = {
    "pd_torque": pd_torque,
    "eye_angle_error": R.image_angle_error,
    "triangulate": R.triangulate,
    "choose_arm": R.choose_arm,
    "arm_inverse_kinematics": _arm_ik,
}

#: Gains that work on Roger at a 5 ms control period: eyes (N m/rad, N m s/rad) and arm joints.
DEFAULT_GAINS = {"eye": (0.08, 0.004), "arm": (40.0, 4.0)}


class LookAndReach:
    """Controller for :class:`sim.roger.RogerScene`: foveate on the ball, then reach for it.

    Parameters
    ----------
    pieces : dict of str to callable, optional
        Replacements for entries of :data:`REFERENCE_PIECES` (same names and signatures):
        ``pd_torque(kp, kd, ref, q, qd)`` on 6-vectors, ``eye_angle_error(image)`` (rad or None),
        ``triangulate(gamma_left, gamma_right)``, ``choose_arm(x, y)`` and
        ``arm_inverse_kinematics(x, y, elbow)`` in the shoulder frame.
    gains : dict, optional
        ``{"eye": (kp, kd), "arm": (kp, kd)}``.
    reach : bool, optional
        False: only look (the eyes keep foveating, the arms hold).
    settle_angle, settle_rate : float, optional
        The eyes count as settled when both image errors are below ``settle_angle`` (rad)
        and both eye rates below ``settle_rate`` (rad/s) ...
    settle_periods : int, optional
        ... for this many control periods in a row.
    search : bool, optional
        An eye that sees no ball turns to where the other eye sees it, and when neither sees
        it both sweep from one limit to the other (the window's default; off in the lab, where
        the ball starts in view).

    Attributes
    ----------
    phase : str
        ``"look"``, ``"reach"`` or ``"touch"``.
    estimate : tuple of float or None
        Triangulated ball position, m.
    arm : str or None
        The arm chosen.
    reach_time, contact_time : float or None
        When the reach started and when the chosen hand first touched, s.
    reference : list of float
        Current setpoints (the recorder stores them).

    Examples
    --------
    >>> from sim import run
    >>> from sim.roger import RogerScene
    >>> ctrl = LookAndReach()
    >>> rec = run(RogerScene(ball=(0.8, 0.5)), ctrl, 1.5, control_period=5)
    >>> ctrl.arm, ctrl.phase, math.dist(ctrl.estimate, (0.8, 0.5)) < 0.02
    ('left', 'touch', True)
    """

    def __init__(self, pieces=None, gains=None, reach=True, settle_angle=0.01, settle_rate=0.2,
                 settle_periods=10, search=False):
        self.pieces = {**REFERENCE_PIECES, **(pieces or {})}
        gains = gains or DEFAULT_GAINS
        self.kp, self.kd = np.zeros(6), np.zeros(6)
        for part in ("eye", "arm"):
            self.set_gains(part, *gains[part])
        self.reach, self.search = reach, search
        self.settle_angle, self.settle_rate, self.settle_periods = settle_angle, settle_rate, settle_periods
        self.reference = list(R.HOME)
        self._sweep = 1.0
        self.forget()

    @property
    def gains(self):
        """The gains in use, ``{"eye": (kp, kd), "arm": (kp, kd)}``."""
        return {"eye": (float(self.kp[0]), float(self.kd[0])), "arm": (float(self.kp[2]), float(self.kd[2]))}

    def set_gains(self, part, kp, kd):
        """Change the PD gains of the eyes or of the arm joints (takes effect at the next call).

        Parameters
        ----------
        part : {"eye", "arm"}
            Which joints.
        kp, kd : float
            N m/rad and N m s/rad.

        Returns
        -------
        None

        Examples
        --------
        >>> ctrl = LookAndReach(); ctrl.set_gains("arm", 20.0, 1.0); ctrl.gains["arm"]
        (20.0, 1.0)
        """
        joints = {"eye": slice(0, 2), "arm": slice(2, 6)}[part]
        self.kp[joints], self.kd[joints] = float(kp), float(kd)

    def forget(self):
        """Start over from the look phase (after the ball moved): the arms' setpoints go home.

        Returns
        -------
        None
            ``phase`` is ``"look"`` again; ``estimate``, ``arm``, ``reach_time`` and
            ``contact_time`` are cleared; the eyes keep their setpoints.

        Examples
        --------
        >>> ctrl = LookAndReach()
        >>> ctrl.phase, ctrl.estimate, ctrl.reference[2] = "touch", (0.8, 0.5), 1.0
        >>> ctrl.forget(); ctrl.phase, ctrl.estimate, ctrl.reference[2] == R.HOME[2]
        ('look', None, True)
        """
        self.phase, self.estimate, self.arm = "look", None, None
        self.reach_time = self.contact_time = None
        self.reference[2:] = R.HOME[2:]
        self._settled = 0

    def reach_for(self, x, y, t=None):
        """Reach for ``(x, y)`` now, without looking (the viewer's modifier-click).

        Parameters
        ----------
        x, y : float
            Goal of the hand in m, world frame.
        t : float, optional
            Time, s (kept as ``reach_time``).

        Returns
        -------
        str
            The arm that reaches.

        Raises
        ------
        ValueError
            When the goal is out of the chosen arm's reach.

        Examples
        --------
        >>> ctrl = LookAndReach(); ctrl.reach_for(0.8, -0.5), ctrl.phase
        ('right', 'reach')
        """
        arm, angles = self._arm_goal(float(x), float(y))
        i = 2 if arm == "left" else 4
        self.reference[i:i + 2] = angles
        self.estimate, self.arm, self.phase, self.reach_time = None, arm, "reach", t
        self.contact_time = None
        return arm

    def __call__(self, t, s):
        p = self.pieces
        q, qd = s.q, s.qd
        if self.phase == "look":
            errors = [p["eye_angle_error"](image) for image in s.images]
            for k in (0, 1):
                if errors[k] is not None:
                    self.reference[k] = max(-R.EYE_LIMIT, min(R.EYE_LIMIT, q[k] + float(errors[k])))
            if self.search and (errors[0] is None or errors[1] is None):
                self._look_around(q, errors)
            calm = (all(e is not None and abs(float(e)) < self.settle_angle for e in errors)
                    and abs(qd[0]) < self.settle_rate and abs(qd[1]) < self.settle_rate)
            self._settled = self._settled + 1 if calm else 0
            if self.reach and self._settled >= self.settle_periods:
                self._start_reach(t, q)
        elif self.phase == "reach" and s.contact[0 if self.arm == "left" else 1]:
            self.phase, self.contact_time = "touch", t
        # arm errors wrapped to [-pi, pi): hand the PD law a reference near the current angle
        ref = list(self.reference)
        for j in range(2, 6):
            ref[j] = q[j] + (ref[j] - q[j] + math.pi) % (2 * math.pi) - math.pi
        tau = p["pd_torque"](self.kp, self.kd, np.array(ref), np.array(q), np.array(qd))
        return [float(v) for v in np.asarray(tau, dtype=float).ravel()]

    def _look_around(self, q, errors):
        for k in (0, 1):
            if errors[k] is None and errors[1 - k] is not None:
                # the ball is far against the baseline: look along the other eye's line of sight
                self.reference[k] = self.reference[1 - k]
        if errors[0] is None and errors[1] is None:
            # neither eye sees it: sweep both from one limit to the other
            goal = 0.95 * R.EYE_LIMIT * self._sweep
            if abs(q[0] - goal) < 0.05:
                self._sweep = -self._sweep
                goal = -goal
            self.reference[0] = self.reference[1] = goal

    def _choose_arm(self, x, y):
        arm = self.pieces["choose_arm"](x, y)
        if arm not in ("left", "right"):
            raise ValueError(f"choose_arm must return 'left' or 'right', got {arm!r}")
        return arm

    def _arm_angles(self, arm, x, y):
        sx, sy = R.shoulder_position(arm)
        angles = self.pieces["arm_inverse_kinematics"](x - sx, y - sy, R.REACH_ELBOW[arm])
        return [float(a) for a in angles]

    def _arm_goal(self, x, y):
        arm = self._choose_arm(x, y)
        return arm, self._arm_angles(arm, x, y)

    def _start_reach(self, t, q):
        x, y = (float(v) for v in self.pieces["triangulate"](q[0], q[1]))
        arm = self._choose_arm(x, y)
        try:
            angles = self._arm_angles(arm, x, y)
        except ValueError:          # out of reach: keep looking
            self._settled = 0
            return
        i = 2 if arm == "left" else 4
        self.reference[i:i + 2] = angles
        self.estimate, self.arm, self.phase, self.reach_time = (x, y), arm, "reach", t
