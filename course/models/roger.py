"""Roger-the-Crab: geometry, masses and motor limits; the pinhole eyes; triangulation; arm choice.

Roger is a planar robot seen from above with a fixed round body at the origin, two
pan-only eyes and two two-link arms. The body frame is the world frame: x ahead,
y to Roger's left. The left eye and the left arm sit on the +y side. Numbers follow the
original C simulator of Roger-the-Crab, the course sources' robot.
"""
from __future__ import annotations

import math

import numpy as np

from .two_link_arm import TwoLinkArm, inverse_kinematics, forward_kinematics, wrap_angle

__all__ = [
    "ARM", "L_ARM1", "L_ARM2", "M_ARM1", "M_ARM2", "SHOULDER_Y", "R_TACTILE",
    "M_EYE", "L_EYE", "I_EYE", "BASELINE", "EYE_LIMIT", "FOCAL_LENGTH", "NPIXELS",
    "R_BASE", "R_BALL", "M_BALL", "WORLD", "DT",
    "STALL_TORQUE", "NO_LOAD_SPEED", "DOF_NAMES", "HOME", "REACH_ELBOW",
    "BACKGROUND", "BALL", "HAND",
    "pd_torque", "shoulder_position", "eye_position", "hand_positions", "motor_torque_limit", "motor_torque_limits",
    "torque_limiter",
    "pinhole_interval", "eye_image", "ball_pixel_centre", "pixel_to_angle",
    "image_angle_error", "triangulate", "triangulation_jacobian", "triangulation_covariance",
    "choose_arm", "reach_angles",
]

# -- geometry and masses ---------------------------------------------------------------
L_ARM1 = L_ARM2 = 0.5          #: link lengths [m]
M_ARM1 = M_ARM2 = 0.2          #: point masses at elbow and hand [kg]
SHOULDER_Y = 0.18              #: shoulders at (0, +-SHOULDER_Y) [m]
R_TACTILE = 0.08               #: radius of the tactile hand [m]
M_EYE = 0.05                   #: eye mass [kg]
L_EYE = 0.04                   #: eye lever [m]
I_EYE = M_EYE * L_EYE**2       #: eye inertia about its pan axis [kg m^2]
BASELINE = 0.08                #: eyes at (0, +-BASELINE), half the distance between them [m]
EYE_LIMIT = math.pi / 2        #: eye pan limit [rad]
FOCAL_LENGTH = 64.0            #: pixels
NPIXELS = 128                  #: pixels across the 1-D image
R_BASE = 0.16                  #: body radius [m]
R_BALL = 0.20                  #: ball radius [m]
M_BALL = 0.5                   #: ball mass [kg]
WORLD = (-2.0, 2.0, -2.0, 2.0)  #: world x and y range [m]
DT = 0.001                     #: simulation step of the original simulator [s]

#: The arm as a two-link model (both arms are the same).
ARM = TwoLinkArm(L_ARM1, L_ARM2, M_ARM1, M_ARM2)

#: Degrees of freedom in the simulator's order.
DOF_NAMES = ("left_eye", "right_eye", "left_shoulder", "left_elbow", "right_shoulder", "right_elbow")
#: Home pose: arms straight out to the sides, eyes ahead.
HOME = (0.0, 0.0, math.pi / 2, 0.0, -math.pi / 2, 0.0)
#: Elbow solution used for reaching: both elbows bend away from the body.
REACH_ELBOW = {"left": "up", "right": "down"}

# -- motors: linear torque-speed line (stall torque N m, no-load speed rad/s) per DOF ----------
STALL_TORQUE = (2.7, 2.7, 205.3, 120.7, 205.3, 120.7)
NO_LOAD_SPEED = (122.2, 122.2, 30.1, 50.3, 30.1, 50.3)

# -- image labels ---------------------------------------------------------------------
BACKGROUND, BALL, HAND = 0, 1, 2


def pd_torque(kp, kd, theta_ref, theta, theta_dot):
    """Roger's PD law ``tau = kp (theta_ref - theta) - kd theta_dot``, element by element.

    Parameters
    ----------
    kp, kd, theta_ref, theta, theta_dot : float or array_like
        Gains [N m/rad, N m s/rad], reference [rad], angle [rad] and rate [rad/s].

    Returns
    -------
    float or numpy.ndarray
        Torque in N m.

    Examples
    --------
    >>> pd_torque(2.0, 0.5, 1.0, 0.25, 1.0)
    1.0
    """
    if np.ndim(theta) == 0 and np.ndim(theta_ref) == 0:
        return kp * (theta_ref - theta) - kd * theta_dot
    return (np.asarray(kp, float) * (np.asarray(theta_ref, float) - np.asarray(theta, float))
            - np.asarray(kd, float) * np.asarray(theta_dot, float))


def shoulder_position(arm):
    """Return the shoulder of ``arm`` ("left" or "right") in the body frame, in m.

    Parameters
    ----------
    arm : {"left", "right"}
        Which arm.

    Returns
    -------
    tuple of float
        ``(x, y)`` = ``(0, +SHOULDER_Y)`` for the left arm, ``(0, -SHOULDER_Y)`` for the right [m].

    Examples
    --------
    >>> shoulder_position("left")
    (0.0, 0.18)
    """
    return (0.0, _side(arm) * SHOULDER_Y)


def eye_position(eye):
    """Return the pan axis of ``eye`` ("left" or "right") in the body frame, in m.

    Parameters
    ----------
    eye : {"left", "right"}
        Which eye.

    Returns
    -------
    tuple of float
        ``(x, y)`` = ``(0, +BASELINE)`` for the left eye, ``(0, -BASELINE)`` for the right [m].

    Examples
    --------
    >>> eye_position("right")
    (0.0, -0.08)
    """
    return (0.0, _side(eye) * BASELINE)


def _side(name):
    if name == "left":
        return 1.0
    if name == "right":
        return -1.0
    raise ValueError(f"expected 'left' or 'right', got {name!r}")


def hand_positions(q):
    """Return the two hand centres for Roger's joint vector ``q`` (``DOF_NAMES`` order).

    Parameters
    ----------
    q : sequence of float, length 6
        Joint angles in rad.

    Returns
    -------
    tuple of tuple
        ``((xl, yl), (xr, yr))`` in m.

    Examples
    --------
    >>> [tuple(round(c, 6) for c in h) for h in hand_positions(HOME)]
    [(0.0, 1.18), (0.0, -1.18)]
    """
    out = []
    for arm, (i, j) in (("left", (2, 3)), ("right", (4, 5))):
        sx, sy = shoulder_position(arm)
        a1, a12 = q[i], q[i] + q[j]
        out.append((sx + L_ARM1 * math.cos(a1) + L_ARM2 * math.cos(a12),
                    sy + L_ARM1 * math.sin(a1) + L_ARM2 * math.sin(a12)))
    return tuple(out)


def motor_torque_limits(torques, speeds, stall_torque=STALL_TORQUE, no_load_speed=NO_LOAD_SPEED):
    """Clip commanded torques to the motors' linear torque-speed lines.

    Driving in the direction of motion, a motor delivers at most
    ``stall_torque (1 - |omega| / no_load_speed)`` (nothing beyond the no-load speed);
    braking against the motion it delivers up to its stall torque.

    Parameters
    ----------
    torques : sequence of float
        Commanded torques [N m].
    speeds : sequence of float
        Joint speeds [rad/s].
    stall_torque, no_load_speed : sequence of float, optional
        Each motor's line, N m and rad/s (Roger's six motors by default).

    Returns
    -------
    list of float
        The torques the motors produce [N m].

    Examples
    --------
    >>> motor_torque_limits([0.1, -9.0], [0.0, 0.0])
    [0.1, -2.7]
    """
    if stall_torque is STALL_TORQUE and no_load_speed is NO_LOAD_SPEED:
        return _ROGER_LIMITS(torques, speeds)
    return torque_limiter(stall_torque, no_load_speed)(torques, speeds)


def torque_limiter(stall_torque=STALL_TORQUE, no_load_speed=NO_LOAD_SPEED):
    """Return ``limits(torques, speeds)``: :func:`motor_torque_limits` for a fixed set of motors.

    The simulator calls it at every step; binding the motors once makes each call cheaper.

    Parameters
    ----------
    stall_torque, no_load_speed : sequence of float, optional
        Each motor's line, N m and rad/s (Roger's six motors by default).

    Returns
    -------
    callable
        ``limits(torques, speeds) -> list of float`` [N m].

    Examples
    --------
    >>> torque_limiter((2.0,), (10.0,))([5.0], [5.0])
    [1.0]
    """
    stall_torque = tuple(float(v) for v in stall_torque)
    slopes = tuple(stall / free for stall, free in zip(stall_torque, no_load_speed))

    def limits(torques, speeds):
        out = []
        append = out.append
        for tau, omega, stall, slope in zip(torques, speeds, stall_torque, slopes):
            limit = stall - slope * abs(omega) if tau * omega > 0.0 else stall   # along the motion: the line
            # inside the line: as commanded; beyond the no-load speed: nothing; else the line's value
            append(tau if -limit <= tau <= limit else 0.0 if limit <= 0.0 else limit if tau > 0.0 else -limit)
        return out
    if len(stall_torque) == 6:
        return _six_limits(stall_torque, slopes, limits)
    return limits


_SEQUENCES = (list, tuple)


def _six_limits(stall_torque, slopes, general):
    """Roger's six motors: the loop of :func:`torque_limiter` written out (the simulator calls it every step).

    The same expression per motor as ``general``, which takes any other length.
    """
    s0, s1, s2, s3, s4, s5 = stall_torque
    k0, k1, k2, k3, k4, k5 = slopes

    def unchecked(torques, speeds):
        t0, t1, t2, t3, t4, t5 = torques
        w0, w1, w2, w3, w4, w5 = speeds
        m = s0 - k0 * abs(w0) if t0 * w0 > 0.0 else s0
        u0 = t0 if -m <= t0 <= m else 0.0 if m <= 0.0 else m if t0 > 0.0 else -m
        m = s1 - k1 * abs(w1) if t1 * w1 > 0.0 else s1
        u1 = t1 if -m <= t1 <= m else 0.0 if m <= 0.0 else m if t1 > 0.0 else -m
        m = s2 - k2 * abs(w2) if t2 * w2 > 0.0 else s2
        u2 = t2 if -m <= t2 <= m else 0.0 if m <= 0.0 else m if t2 > 0.0 else -m
        m = s3 - k3 * abs(w3) if t3 * w3 > 0.0 else s3
        u3 = t3 if -m <= t3 <= m else 0.0 if m <= 0.0 else m if t3 > 0.0 else -m
        m = s4 - k4 * abs(w4) if t4 * w4 > 0.0 else s4
        u4 = t4 if -m <= t4 <= m else 0.0 if m <= 0.0 else m if t4 > 0.0 else -m
        m = s5 - k5 * abs(w5) if t5 * w5 > 0.0 else s5
        u5 = t5 if -m <= t5 <= m else 0.0 if m <= 0.0 else m if t5 > 0.0 else -m
        return [u0, u1, u2, u3, u4, u5]

    def limits(torques, speeds):
        if not (type(torques) in _SEQUENCES and type(speeds) in _SEQUENCES and len(torques) == len(speeds) == 6):
            return general(torques, speeds)  # another length, an array or an iterator: the loop
        return unchecked(torques, speeds)
    # for a caller that has checked both are six numbers (the simulator's step): no second check
    limits.unchecked = unchecked
    return limits


_ROGER_LIMITS = torque_limiter()


def motor_torque_limit(tau, omega, stall_torque, no_load_speed):
    """Clip one commanded torque to a motor's torque-speed line (see :func:`motor_torque_limits`).

    Parameters
    ----------
    tau : float
        Commanded torque [N m].
    omega : float
        Joint speed [rad/s].
    stall_torque, no_load_speed : float
        The motor's line: N m and rad/s.

    Returns
    -------
    float
        The torque the motor produces [N m].

    Examples
    --------
    >>> motor_torque_limit(500.0, 0.0, 205.3, 30.1)
    205.3
    >>> round(motor_torque_limit(500.0, 15.05, 205.3, 30.1), 3)
    102.65
    >>> motor_torque_limit(-500.0, 15.05, 205.3, 30.1)
    -205.3
    """
    return motor_torque_limits((tau,), (omega,), (stall_torque,), (no_load_speed,))[0]


def pinhole_interval(eye_xy, eye_theta, centre, radius):
    """Return the image span ``(u_low, u_high)`` of a circle seen by a pinhole eye, or None.

    The bearing of the circle relative to the optical axis is
    ``phi = atan2(dy, dx) - eye_theta`` and its angular half-width is
    ``alpha = asin(r / d)``; a ray at angle ``beta`` meets the image at
    ``u = f (1 + tan(beta))`` (pixel coordinate, 0 at one edge, 128 at the other).

    Parameters
    ----------
    eye_xy : tuple of float
        Eye position [m].
    eye_theta : float
        Eye pan angle (direction of the optical axis in the world) [rad].
    centre : tuple of float
        Circle centre [m].
    radius : float
        Circle radius [m].

    Returns
    -------
    tuple of float or None
        Pixel coordinates of the circle's two edges (clipped to the image), or None
        when it is outside the field of view or behind the eye.

    Examples
    --------
    >>> lo, hi = pinhole_interval((0.0, 0.0), 0.0, (1.0, 0.0), 0.2)
    >>> round(lo, 3), round(hi, 3)
    (50.936, 77.064)
    """
    dx, dy = centre[0] - eye_xy[0], centre[1] - eye_xy[1]
    d = math.hypot(dx, dy)
    if d <= radius:            # the eye is inside the circle: it fills the view
        return (0.0, float(NPIXELS))
    phi = wrap_angle(math.atan2(dy, dx) - eye_theta)
    alpha = math.asin(radius / d)
    lo, hi = phi - alpha, phi + alpha
    half_fov = math.atan2(NPIXELS / 2, FOCAL_LENGTH)
    if hi <= -half_fov or lo >= half_fov:
        return None
    lo, hi = max(lo, -half_fov), min(hi, half_fov)
    return (FOCAL_LENGTH * (1.0 + math.tan(lo)), FOCAL_LENGTH * (1.0 + math.tan(hi)))


def eye_image(eye_xy, eye_theta, circles):
    """Render a 1-D eye image of labelled circles, nearer circles hiding farther ones.

    Pixel ``i`` shows whatever its centre ray (``u = i + 0.5``) meets first.

    Parameters
    ----------
    eye_xy : tuple of float
        Eye position [m].
    eye_theta : float
        Eye pan angle [rad].
    circles : sequence of (label, (x, y), radius)
        Labelled circles (``BALL``, ``HAND``...).

    Returns
    -------
    numpy.ndarray of int8, shape (128,)
        The label seen by each pixel (``BACKGROUND`` = 0 where nothing is seen).

    Examples
    --------
    >>> img = eye_image((0.0, 0.0), 0.0, [(BALL, (1.0, 0.0), 0.2)])
    >>> int(img.sum()), int(np.flatnonzero(img)[0]), int(np.flatnonzero(img)[-1])
    (26, 51, 76)
    """
    image = np.zeros(NPIXELS, dtype=np.int8)
    ex, ey = eye_xy
    order = sorted(circles, key=lambda c: -math.hypot(c[1][0] - ex, c[1][1] - ey))
    for label, centre, radius in order:       # painter's order: far to near
        span = pinhole_interval(eye_xy, eye_theta, centre, radius)
        if span is None:
            continue
        first = max(0, math.ceil(span[0] - 0.5))
        last = min(NPIXELS - 1, math.floor(span[1] - 0.5))
        if last >= first:
            image[first:last + 1] = label
    return image


def ball_pixel_centre(image, label=BALL):
    """Return the mean pixel coordinate (pixel centres at ``i + 0.5``) of ``label``, or None.

    Parameters
    ----------
    image : array_like of int, shape (NPIXELS,)
        A label image as made by :func:`eye_image`.
    label : int, optional
        The label to look for (:data:`BALL` by default).

    Returns
    -------
    float or None
        The mean image coordinate of the pixels with that label, in pixels from the image's
        left edge; None when no pixel has it.

    Examples
    --------
    >>> img = np.zeros(128, dtype=np.int8); img[60:70] = BALL
    >>> ball_pixel_centre(img)
    65.0
    """
    idx = np.flatnonzero(np.asarray(image) == label)
    if idx.size == 0:
        return None
    return float(idx.mean()) + 0.5


def pixel_to_angle(u):
    """Return the bearing (rad, from the optical axis) of image coordinate ``u``.

    Parameters
    ----------
    u : float
        Image coordinate in pixels from the image's edge (the optical axis is at ``NPIXELS / 2``).

    Returns
    -------
    float
        ``atan2(u - NPIXELS/2, FOCAL_LENGTH)`` in rad.

    Examples
    --------
    >>> pixel_to_angle(64.0), round(pixel_to_angle(128.0), 6)
    (0.0, 0.785398)
    """
    return math.atan2(u - NPIXELS / 2, FOCAL_LENGTH)


def image_angle_error(image):
    """Return the angle [rad] of the ball from the image centre, or None if no ball is seen.

    Positive means the ball is counter-clockwise of the optical axis, so adding it to
    the eye angle gives the eye setpoint that centres the ball. Off the axis the image
    of a wide ball is stretched on its outer side, so the centre of its pixels lies a
    little beyond its true bearing; the bias vanishes as the eye centres the ball.

    Parameters
    ----------
    image : array_like of int, shape (NPIXELS,)
        A label image of one eye.

    Returns
    -------
    float or None
        The bearing of the centre of the ball's pixels, rad; None when no ball pixel is seen.

    Examples
    --------
    >>> img = eye_image((0.0, 0.0), 0.0, [(BALL, (1.0, 0.3), 0.2)])
    >>> round(image_angle_error(img), 3), round(math.atan2(0.3, 1.0), 3)
    (0.303, 0.291)
    """
    u = ball_pixel_centre(image)
    return None if u is None else pixel_to_angle(u)


def triangulate(gamma_left, gamma_right, baseline=BASELINE):
    """Locate a point from its bearings seen from the two eyes.

    Parameters
    ----------
    gamma_left, gamma_right : float
        World bearings [rad] of the point from the left eye at ``(0, b)`` and the right
        eye at ``(0, -b)``.
    baseline : float, optional
        Half the distance between the eyes, ``b``, in m.

    Returns
    -------
    tuple of float
        ``(x, y)`` in m.

    Raises
    ------
    ValueError
        If the two rays are parallel (no intersection).

    Examples
    --------
    >>> x, y = triangulate(math.atan2(0.3 - 0.08, 1.0), math.atan2(0.3 + 0.08, 1.0))
    >>> round(x, 9), round(y, 9)
    (1.0, 0.3)
    """
    s = math.sin(gamma_right - gamma_left)
    if abs(s) < 1e-12:
        raise ValueError(f"the rays from the eyes are parallel (bearings {gamma_left} and {gamma_right} rad)")
    dist_left = 2.0 * baseline * math.cos(gamma_right) / s
    return (dist_left * math.cos(gamma_left), baseline + dist_left * math.sin(gamma_left))


def triangulation_jacobian(gamma_left, gamma_right, baseline=BASELINE):
    """Return ``d(x, y) / d(gamma_left, gamma_right)`` of :func:`triangulate`, in m/rad.

    With ``D = gamma_right - gamma_left`` and ``lambda_L = 2 b cos(gamma_right) / sin D``,
    ``d lambda_L / d gamma_left = 2 b cos(gamma_right) cos D / sin^2 D`` and
    ``d lambda_L / d gamma_right = -2 b cos(gamma_left) / sin^2 D``; the point is
    ``(lambda_L cos gamma_left, b + lambda_L sin gamma_left)``.

    Parameters
    ----------
    gamma_left, gamma_right : float
        World bearings [rad] of the point from the left and the right eye.
    baseline : float, optional
        Half the distance between the eyes, ``b``, in m.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        Rows ``x`` and ``y``, columns ``gamma_left`` and ``gamma_right``, in m/rad.

    Raises
    ------
    ValueError
        If the two rays are parallel.

    Examples
    --------
    A point 1 m straight ahead: a bearing error of either eye moves it mostly along x.

    >>> J = triangulation_jacobian(math.atan2(-0.08, 1.0), math.atan2(0.08, 1.0))
    >>> J.round(3)
    array([[ 6.29 , -6.29 ],
           [ 0.503,  0.503]])
    """
    d = gamma_right - gamma_left
    s = math.sin(d)
    if abs(s) < 1e-12:
        raise ValueError(f"the rays from the eyes are parallel (bearings {gamma_left} and {gamma_right} rad)")
    lam = 2.0 * baseline * math.cos(gamma_right) / s
    dlam_l = 2.0 * baseline * math.cos(gamma_right) * math.cos(d) / s**2
    dlam_r = -2.0 * baseline * math.cos(gamma_left) / s**2
    cl, sl = math.cos(gamma_left), math.sin(gamma_left)
    return np.array([[dlam_l * cl - lam * sl, dlam_r * cl],
                     [dlam_l * sl + lam * cl, dlam_r * sl]])


def triangulation_covariance(x, y, sigma, baseline=BASELINE):
    """Return the covariance (m^2) of the triangulated point for bearing errors of ``sigma`` rad per eye.

    The two eyes' bearing errors are taken as independent, zero-mean, of standard deviation
    ``sigma``; to first order the point's covariance is ``sigma^2 J J^T`` with ``J`` from
    :func:`triangulation_jacobian` at the true bearings.

    Parameters
    ----------
    x, y : float
        The true point in the body frame [m].
    sigma : float
        Standard deviation of each eye's bearing error [rad].
    baseline : float, optional
        Half the distance between the eyes, ``b``, in m.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        Covariance of ``(x, y)`` in m^2; ``sqrt`` of its ``[0, 0]`` entry is the range error of a
        point straight ahead.

    Examples
    --------
    One pixel of angle (``atan(1/64)``) at 1 m straight ahead: about 14 cm of range error.

    >>> C = triangulation_covariance(1.0, 0.0, math.atan2(1.0, FOCAL_LENGTH))
    >>> round(float(np.sqrt(C[0, 0])), 4)
    0.139
    """
    gamma_left = math.atan2(y - baseline, x)
    gamma_right = math.atan2(y + baseline, x)
    jac = triangulation_jacobian(gamma_left, gamma_right, baseline)
    return sigma**2 * jac @ jac.T


def choose_arm(x, y):
    """Return the arm ("left" or "right") whose shoulder is nearer to the point ``(x, y)``.

    Parameters
    ----------
    x, y : float
        The point in the body frame [m] (only ``y`` matters: the shoulders sit at ``(0, +-SHOULDER_Y)``).

    Returns
    -------
    str
        ``"left"`` for ``y >= 0``, ``"right"`` otherwise.

    Examples
    --------
    >>> choose_arm(0.6, 0.2), choose_arm(0.6, -0.05)
    ('left', 'right')
    """
    return "left" if y >= 0.0 else "right"


def reach_angles(x, y, arm, elbow=None):
    """Return (shoulder, elbow) angles that put ``arm``'s hand at the world point ``(x, y)``.

    Parameters
    ----------
    x, y : float
        Target in the body frame [m].
    arm : {"left", "right"}
        Which arm.
    elbow : {"down", "up"}, optional
        Elbow solution; by default ``REACH_ELBOW[arm]`` (elbows bend away from the body).

    Returns
    -------
    numpy.ndarray, shape (2,)
        Joint angles in rad.

    Examples
    --------
    >>> q = reach_angles(0.7, 0.4, "left")
    >>> sx, sy = shoulder_position("left")
    >>> (forward_kinematics(ARM, q) + (sx, sy)).round(6)
    array([0.7, 0.4])
    """
    sx, sy = shoulder_position(arm)
    return inverse_kinematics(ARM, x - sx, y - sy, elbow or REACH_ELBOW[arm])
