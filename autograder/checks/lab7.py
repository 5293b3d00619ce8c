"""Checks of lab 7, "Roger looks and reaches": the student's pieces run in the simulator, in the grader.

Every expected value comes from :mod:`course.models.roger`, :mod:`course.models.two_link_arm` and
:mod:`course.models.direct_drive`; the simulated episodes run here, in the grader process, and
call the student's functions through ``student.call`` once per control period (5 ms), except
that an eye image already seen in the check reuses the student's answer for it (``eye_angle_error``
is a function of the image alone; an eye at rest sees the same image period after period). Only the
checks of ``controller_gains`` and ``damping_cases`` simulate: the other functions are pure and
are checked on designed inputs, so a submission costs well under a second of CPU.

Precision
---------
Every numeric check accepts results computed in float32 (about 7 significant digits): the
tolerances are 1e-6 relative (PD torques, second-order figures, joint positions reached), 1e-6 rad
(image angles, wrapped errors), 1e-6 s (times) and 1e-5 relative for the triangulated position,
whose two nearly parallel rays amplify rounding by up to 1 / (gamma_R - gamma_L), about 10 here.
Each listed mistake moves a result by orders of magnitude more. The damping classes of part d are
inclusive (zeta <= 0.8, zeta >= 1.2) with 1e-9 of slack for the rounding of kd / (2 sqrt(kp)).

Input design (per graded function: what every student gets, and what is drawn per student)
-------------------------------------------------------------------------------------------
``pd_torque``
    Drawn: six-element arrays with gains far from 1 and of the eye and the arm scale in one call
    (as the controller calls it), errors and rates of both signs. Fixed: at the reference while
    moving (the damper alone: catches +kd), at rest on the reference (exactly 0), gains 1e3 apart
    on one call (catches a shared or swapped gain).
``eye_angle_error``
    Drawn: rendered images of a ball from random eye poses, half of them with a hand in front.
    Fixed: a centred ball (the answer is exactly 0.0, not None), a ball cut by the image edge, a
    one-pixel ball on the last pixel, a ball split in two by a hand (mean of ball pixels only),
    hand pixels only (None), an empty image (None). Catches pixels for radians, the missing
    ``+ 0.5``, first/last pixel instead of the mean, hand pixels counted, degrees, a flipped sign.
``triangulate``
    Drawn: points from 0.2 m to 2.5 m ahead and up to 1.5 m to the side. Fixed: a point on the
    x axis (gamma_L = -gamma_R), a point straight ahead of the left eye (gamma_L = 0), a far
    point (2.5 m, nearly parallel rays), a near point (0.25 m); and the angles at which the
    course's own foveation comes to rest on a seeded ball. Catches swapped eyes, the full
    baseline for the half, sine and cosine swapped, a degree conversion.
``choose_arm``
    Drawn: points on both sides. Fixed: points 0.1 mm either side of y = 0, a point far ahead with
    a small y (catches a choice by x, by the distance to the wrong axis, or with a margin). At
    exactly y = 0 both arms are equally near and either answer is accepted (the lab says so).
``arm_inverse_kinematics``
    Drawn: points in the whole annulus, all four quadrants (catches atan for atan2), both elbows.
    Fixed: the arm stretched (|p| = l1 + l2, where rounding pushes cos q2 past 1), the arm nearly
    folded (|p| = 0.05 m), points on the negative x axis and on the positive y axis. The hand
    position is compared (any angle equivalent mod 2 pi is right) and the elbow sign is checked.
``controller_gains``
    Drawn: a ball per check from the region both eyes see and one arm reaches, on both sides.
    Fixed: the whole look-and-reach behaviour is simulated with the student's own pieces.
``second_order_metrics``
    Drawn: omega_n from 2 to 30 rad/s, zeta from 0.05 to 2.5. Fixed: zeta = 1 exactly with
    omega_n = 0.5 (kp < 1, so kp and sqrt(kp) differ the other way), zeta = 0.3 with omega_n = 30,
    zeta = 0.999, zeta = 1.8. Catches omega_n = kp, zeta without the root, overshoot as a fraction,
    NaN at zeta = 1.
``damping_cases``
    Fixed: the class boundaries of the text; drawn: a step of each joint of one arm, simulated
    with the course's computed-torque compensator every 1 ms (one simulation step; part d
    compares with continuous-time theory, so it does not run at the 5 ms period of parts a-c).
``error_traces``
    Drawn: a log of the lab's shape (1 ms samples, six joints, a reach step, errors that decay),
    with each joint's actual angle shifted by a drawn multiple of 2 pi (-4 pi to 4 pi). Fixed:
    t_start and t_contact exactly on samples (catches < for <=) and between samples, errors of
    exactly +-pi (either end accepted), and t_contact on the last sample. The whole arrays are
    compared, not a summary.
"""
import functools
import math

import numpy as np

from autograder.framework import check, expect_close, expect_equal, expect_true, fail
from course.models import roger as R
from course.models.direct_drive import overshoot_for_damping, step_metrics
from course.models.roger import pd_torque
from course.models.two_link_arm import forward_kinematics, wrap_angle
from sim import Simulation
from sim.reach import LookAndReach
from sim.roger import RogerScene

LAB = "lab7"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states the rule. Constants such as R.I_EYE and R.REACH_ELBOW are data, not calls, and stay allowed.
FORBIDDEN_CALLS = {
    "*": ("course.models",),
}

#: The lab's look-and-reach controller runs every 5 ms (200 Hz).
CONTROL_PERIOD = 5
#: Part d's computed-torque compensator runs every simulation step (1 ms): it is compared with
#: continuous-time second-order theory, which a 5 ms hold would blur by up to 1.3 percentage points.
THEORY_PERIOD = 1
#: Simulated seconds within which the hand must touch the ball in the reach checks (the window's test uses it too).
TOUCH_LIMIT = 4.0

#: Relative precision a correct float32 computation reaches in the pure checks (see the module text).
RTOL = 1e-6


# ---------------------------------------------------------------------------------------------
# seeded scenarios
# ---------------------------------------------------------------------------------------------

def ball_position(rng, margin=0.05):
    """A ball both eyes see from their home angle (bearing within 40 deg) that one arm can touch."""
    for _ in range(1000):
        x, y = float(rng.uniform(0.45, 1.0)), float(rng.uniform(-0.7, 0.7))
        if abs(y) < margin or math.hypot(x, y) < 0.45:
            continue
        bearings = [math.atan2(y - R.eye_position(e)[1], x) for e in ("left", "right")]
        if max(abs(b) for b in bearings) > math.radians(40):
            continue
        sx, sy = R.shoulder_position(R.choose_arm(x, y))
        if math.hypot(x - sx, y - sy) < 0.95:
            return round(x, 3), round(y, 3)
    raise RuntimeError("no ball position found")      # pragma: no cover


def _image_with_ball(rng, with_hand=False):
    eye = ("left", "right")[int(rng.integers(2))]
    theta = float(rng.uniform(-0.6, 0.6))
    d, rel = float(rng.uniform(0.6, 1.8)), float(rng.uniform(-0.6, 0.6))
    ex, ey = R.eye_position(eye)
    ball = (ex + d * math.cos(theta + rel), ey + d * math.sin(theta + rel))
    circles = [(R.BALL, ball, R.R_BALL)]
    if with_hand:
        f = float(rng.uniform(0.3, 0.6))
        off = float(rng.uniform(-0.15, 0.15))
        circles.append((R.HAND, (ex + f * d * math.cos(theta + rel + off), ey + f * d * math.sin(theta + rel + off)),
                        R.R_TACTILE))
    image = R.eye_image((ex, ey), theta, circles)
    return image, {"eye": eye, "eye angle": round(theta, 4), "ball": tuple(round(c, 4) for c in ball)}


def _label_image(spans):
    """An image with ``label`` on pixels ``first..last`` for each ``(label, first, last)``, painted in order."""
    image = np.zeros(R.NPIXELS, dtype=np.int8)
    for label, first, last in spans:
        image[first:last + 1] = label
    return image


#: Images every student gets: (description, image).
_EDGE_IMAGES = (
    ("a ball centred on the optical axis (pixels 54 to 73): the answer is 0.0, not None",
     _label_image([(R.BALL, 54, 73)])),
    ("a ball cut by the left edge of the image (pixels 0 to 4)", _label_image([(R.BALL, 0, 4)])),
    ("a one-pixel ball on the last pixel (127)", _label_image([(R.BALL, 127, 127)])),
    ("a ball (pixels 30 to 69) split in two by a hand in front of it (pixels 38 to 49)",
     _label_image([(R.BALL, 30, 69), (R.HAND, 38, 49)])),
    ("a ball filling the whole image", _label_image([(R.BALL, 0, 127)])),
    ("only hand pixels (70 to 90), no ball: None", _label_image([(R.HAND, 70, 90)])),
)


# ---------------------------------------------------------------------------------------------
# the student's pieces, wrapped so that a wrong shape fails with a message (not a crash)
# ---------------------------------------------------------------------------------------------

def _is_real_number(value):
    """A real scalar of any kind (Python, numpy float32/float64, integer); not a bool."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def _student_pieces(student):
    def pd(kp, kd, ref, q, qd):
        tau = student.call("pd_torque", kp, kd, ref, q, qd)
        arr = np.asarray(tau, dtype=float) if np.ndim(tau) or isinstance(tau, (int, float)) else None
        if arr is None or arr.shape != (6,) or not np.all(np.isfinite(arr)):
            fail("pd_torque must work element by element: called with six-element arrays it must return six "
                 f"finite torques, got {tau!r}", function="pd_torque")
        return arr

    # eye_angle_error is a function of the image alone (what the lab asks), and an eye at rest or
    # creeping sees the same 128 labels period after period: each distinct image is sent to the
    # student once per check, the repeats reuse that answer (about 30 calls instead of 600 in a
    # 1.5 s look).
    seen_images = {}

    def eye_error(image):
        image = np.asarray(image)
        key = (image.dtype.str, image.shape, image.tobytes())
        if key in seen_images:
            return seen_images[key]
        e = student.call("eye_angle_error", image)
        if e is not None and not (_is_real_number(e) and math.isfinite(e)):
            fail(f"eye_angle_error must return a float (rad) or None, got {e!r}", function="eye_angle_error")
        seen_images[key] = e
        return e

    def tri(gl, gr):
        xy = student.call("triangulate", gl, gr)
        if not (isinstance(xy, (tuple, list, np.ndarray)) and len(xy) == 2):
            fail(f"triangulate must return a pair (x, y), got {xy!r}", function="triangulate")
        return float(xy[0]), float(xy[1])

    def arm(x, y):
        side = student.call("choose_arm", x, y)
        if side not in ("left", "right"):
            fail(f'choose_arm must return "left" or "right", got {side!r}', function="choose_arm",
                 inputs={"x": x, "y": y})
        return side

    def ik(x, y, elbow):
        q = student.call("arm_inverse_kinematics", x, y, elbow)
        if not (isinstance(q, (tuple, list, np.ndarray)) and len(q) == 2):
            fail(f"arm_inverse_kinematics must return a pair (q1, q2), got {q!r}", function="arm_inverse_kinematics")
        return float(q[0]), float(q[1])

    return {"pd_torque": pd, "eye_angle_error": eye_error, "triangulate": tri, "choose_arm": arm,
            "arm_inverse_kinematics": ik}


def _student_gains(student):
    g = student.call("controller_gains")
    ok = isinstance(g, dict) and all(
        isinstance(g.get(k), (list, tuple, np.ndarray)) and len(g[k]) == 2 for k in ("eye", "arm"))
    if not ok:
        fail(f'controller_gains must return {{"eye": (kp, kd), "arm": (kp, kd)}}, got {g!r}',
             function="controller_gains")
    gains = {k: (float(g[k][0]), float(g[k][1])) for k in ("eye", "arm")}
    if not all(v > 0 and math.isfinite(v) for pair in gains.values() for v in pair):
        fail(f"all four gains must be positive numbers, got {gains}", function="controller_gains")
    return gains


def _episode(pieces, gains, ball, seconds, reach=True):
    """Run Roger with the given pieces until contact (or ``seconds``); return (controller, scene, recorder)."""
    scene = RogerScene(ball=ball)
    ctrl = LookAndReach(pieces=pieces, gains=gains, reach=reach)
    simulation = Simulation(scene, ctrl, control_period=CONTROL_PERIOD)
    # a reach stops at the control period that reports the touch (the phase stays "touch"), not up to
    # 100 ms later: about 10 fewer calls of the student's pd_torque per reach
    chunk = CONTROL_PERIOD if reach else 100
    while simulation.steps < int(seconds * 1000):
        simulation.advance(chunk)
        q = scene.read()[0]
        if not all(math.isfinite(v) for v in q):
            fail(f"the simulation blew up (joint angles {q}) with the ball at {ball} m: gains too high, or a "
                 "sign error that pushes away from the reference")
        if reach and ctrl.phase == "touch":
            break
    return ctrl, scene, simulation.recorder


def _gain_text(gains):
    """The gains as the student would write them (4 significant digits), for messages."""
    return ", ".join(f"{part}: kp = {kp:.4g}, kd = {kd:.4g}" for part, (kp, kd) in gains.items())


def _offset_text(offset):
    return "not in view" if math.isinf(offset) else f"{offset:.2f} px from the image centre"


def _pixel_offsets(scene):
    offsets = []
    for image in scene.sense(0.0).images:
        u = R.ball_pixel_centre(image)
        offsets.append(math.inf if u is None else abs(u - R.NPIXELS / 2))
    return offsets


# ---------------------------------------------------------------------------------------------
# a. PD law
# ---------------------------------------------------------------------------------------------

def _expect_torques(got, kp, kd, ref, q, qd, what):
    expected = pd_torque(kp, kd, ref, q, qd)
    scale = float(np.max(np.abs(expected))) if np.size(expected) else 1.0
    expect_close(got, expected, rtol=RTOL, atol=RTOL * scale + 1e-12,
                 what=f"{what} (N m, element by element; float32 precision, 1e-6 of the largest torque, is enough)",
                 inputs={"kp": kp, "kd": kd, "theta_ref": ref, "theta": q, "theta_dot": qd}, function="pd_torque",
                 hint="tau = kp (theta_ref - theta) - kd theta_dot: the damper opposes the velocity.")


def _check_pd(student, rng, n):
    kp, kd = rng.uniform(0.5, 50.0, n), rng.uniform(0.1, 5.0, n)
    ref, q, qd = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)
    _expect_torques(student.call("pd_torque", kp, kd, ref, q, qd), kp, kd, ref, q, qd, "PD torques")
    # as the controller calls it: eye gains and arm gains in one six-element call
    ke, de = float(rng.uniform(0.02, 0.2)), float(rng.uniform(1e-3, 1e-2))
    ka, da = float(rng.uniform(20.0, 200.0)), float(rng.uniform(2.0, 20.0))
    kp6, kd6 = np.array([ke, ke, ka, ka, ka, ka]), np.array([de, de, da, da, da, da])
    ref6, q6, qd6 = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6), rng.uniform(-3, 3, 6)
    _expect_torques(student.call("pd_torque", kp6, kd6, ref6, q6, qd6), kp6, kd6, ref6, q6, qd6,
                    "torques of the six joints with eye and arm gains")
    # the damper alone: at the reference, moving forward, the torque must brake
    _expect_torques(student.call("pd_torque", 2.0, 0.5, 1.0, 1.0, 2.0), 2.0, 0.5, 1.0, 1.0, 2.0,
                    "torque at the reference while moving")
    # at rest on the reference: nothing to do
    _expect_torques(student.call("pd_torque", 7.0, 0.3, -0.4, -0.4, 0.0), 7.0, 0.3, -0.4, -0.4, 0.0,
                    "torque at rest on the reference")


@check("pd_torque", points=1)
def test_pd_torque_public(student, rng):
    _check_pd(student, rng, 6)


@check("pd_torque", points=2, hidden=True)
def test_pd_torque_hidden(student, rng):
    _check_pd(student, rng, 25)


# ---------------------------------------------------------------------------------------------
# b. eyes: angular error of the ball, triangulation
# ---------------------------------------------------------------------------------------------

_EYE_HINT = ("Mean of the ball pixels' centres (i + 0.5), minus the image centre 64, through atan2(., focal length "
             "64): radians, not pixels; hand pixels (label 2) are not the ball.")


def _expect_eye_error(student, image, inputs):
    expected = R.image_angle_error(image)
    got = student.call("eye_angle_error", image)
    if expected is None:
        expect_true(got is None, f"no ball pixel in the image: return None, got {got!r}", what="angular error",
                    inputs=inputs, function="eye_angle_error")
        return
    if not _is_real_number(got):
        fail(f"expected the angle in radians as a number (float, or a numpy float), got {got!r}", what="angular error of the ball",
             inputs=inputs, function="eye_angle_error")
    expect_close(got, expected, rtol=0, atol=RTOL,
                 what="angular error of the ball from the image centre (rad, within 1e-6 rad)",
                 inputs=inputs, function="eye_angle_error", hint=_EYE_HINT)


def _check_eye_errors(student, rng, n, with_hands, edges=()):
    for k in range(n):
        image, where = _image_with_ball(rng, with_hand=with_hands and k % 2 == 1)
        _expect_eye_error(student, image, {"image": image, **where})
    for text, image in edges:
        _expect_eye_error(student, image, {"image": text})
    got = student.call("eye_angle_error", np.zeros(R.NPIXELS, dtype=np.int8))
    expect_true(got is None, "an image without ball pixels must give None", what="angular error of an empty image",
                inputs={"image": "128 background pixels"}, function="eye_angle_error")


@check("eye_angle_error", points=1)
def test_eye_angle_error_public(student, rng):
    _check_eye_errors(student, rng, 3, with_hands=False, edges=_EDGE_IMAGES[:1])


@check("eye_angle_error", points=2, hidden=True)
def test_eye_angle_error_hidden(student, rng):
    _check_eye_errors(student, rng, 8, with_hands=True, edges=_EDGE_IMAGES)


def _bearings(x, y):
    return math.atan2(y - R.BASELINE, x), math.atan2(y + R.BASELINE, x)


def _expect_triangulation(student, gl, gr):
    got = student.call("triangulate", gl, gr)
    x, y = R.triangulate(gl, gr)
    expect_close(got, (x, y), rtol=1e-5, atol=1e-6,
                 what="ball position (x, y) in m (within 1e-5 relative: float32 is precise enough)",
                 inputs={"gamma_left": gl, "gamma_right": gr}, function="triangulate",
                 hint="The left eye is at (0, +b), the right eye at (0, -b), b = 0.08 m; gamma is measured "
                      "from the x axis. Intersect the two rays.")


#: Points every student gets (m): on the x axis, straight ahead of the left eye, far (nearly parallel rays), near.
_EDGE_POINTS = ((1.0, 0.0), (0.7, R.BASELINE), (2.5, 0.4), (0.25, -0.1))


def _check_triangulation(student, rng, n, edges=()):
    points = [(float(rng.uniform(0.2, 2.5)), float(rng.uniform(-1.5, 1.5))) for _ in range(n)]
    for x, y in points + list(edges):
        _expect_triangulation(student, *_bearings(x, y))


@check("triangulate", points=1)
def test_triangulate_public(student, rng):
    _check_triangulation(student, rng, 3, edges=_EDGE_POINTS[:1])


@check("triangulate", points=2, hidden=True)
def test_triangulate_hidden(student, rng):
    _check_triangulation(student, rng, 8, edges=_EDGE_POINTS)


def foveated_eye_angles(ball, iterations=25):
    """The eye angles at which the course's foveation comes to rest on ``ball`` (rad, left and right).

    Each eye is turned by the angular error of its rendered image until the error vanishes (or
    the pixel grid makes it hop between two neighbours): the fixed point of the look phase,
    without simulating the eyes' dynamics. The rays then miss the ball's centre by the pixel
    bias, as after a real foveation.
    """
    angles = []
    for eye in ("left", "right"):
        xy = R.eye_position(eye)
        theta = math.atan2(ball[1] - xy[1], ball[0] - xy[0])
        for _ in range(iterations):
            error = R.image_angle_error(R.eye_image(xy, theta, [(R.BALL, ball, R.R_BALL)]))
            if error is None or abs(error) < 1e-12:
                break
            theta += error
        angles.append(theta)
    return tuple(angles)


@check("triangulate", points=1, hidden=True)
def test_triangulate_after_foveation_in_simulator(student, rng):
    # The eye angles come from the simulator's camera model; the expected position is the
    # reference triangulation of the same angles (the foveation's own few-mm bias is not the
    # student's error).
    gl, gr = foveated_eye_angles(ball_position(rng))
    _expect_triangulation(student, gl, gr)


# ---------------------------------------------------------------------------------------------
# c. reaching: arm choice and inverse kinematics
# ---------------------------------------------------------------------------------------------

#: Points every student gets: 0.1 mm either side of y = 0, far ahead with a small y, far to the side.
_EDGE_ARM_POINTS = ((0.6, 1e-4), (0.6, -1e-4), (2.0, -0.03), (0.1, 0.9), (0.3, -0.9))


def _check_arm_choice(student, rng, n, edges=()):
    points = [(float(rng.uniform(0.2, 1.2)), float(rng.choice([-1, 1]) * rng.uniform(0.02, 1.0))) for _ in range(n)]
    for x, y in points + list(edges):
        expect_equal(student.call("choose_arm", x, y), R.choose_arm(x, y), what="arm for the ball",
                     inputs={"x": x, "y": y}, function="choose_arm",
                     hint="The left shoulder is at (0, +0.18) m, the right one at (0, -0.18) m.")
    got = student.call("choose_arm", 0.8, 0.0)
    expect_true(got in ("left", "right"), f'at y = 0 either arm is right, but the answer must be "left" or "right", '
                f"got {got!r}", what="arm for a ball on the x axis", inputs={"x": 0.8, "y": 0.0}, function="choose_arm")


@check("choose_arm", points=1)
def test_choose_arm_public(student, rng):
    _check_arm_choice(student, rng, 4, edges=_EDGE_ARM_POINTS[:2])


@check("choose_arm", points=1, hidden=True)
def test_choose_arm_hidden(student, rng):
    _check_arm_choice(student, rng, 12, edges=_EDGE_ARM_POINTS)


def _stretched_point():
    """A point at distance l1 + l2 at which rounding gives cos q2 > 1 (found once, the same for everyone)."""
    l1, l2 = R.ARM.l1, R.ARM.l2
    for k in range(1, 2000):
        a = 0.001 * k
        x, y = (l1 + l2) * math.cos(a), (l1 + l2) * math.sin(a)
        if (x * x + y * y - l1 ** 2 - l2 ** 2) / (2 * l1 * l2) > 1.0:
            return x, y
    return l1 + l2, 0.0     # pragma: no cover


#: Points every student gets (shoulder frame, m): stretched, nearly folded, negative x axis, positive y axis.
_EDGE_IK_POINTS = (_stretched_point(), (0.05 * math.cos(2.0), 0.05 * math.sin(2.0)), (-0.6, 0.0), (0.0, 0.7))


def _expect_ik(student, x, y, elbow):
    inputs = {"x": x, "y": y, "elbow": elbow}
    got = student.call("arm_inverse_kinematics", x, y, elbow)
    if not (isinstance(got, (tuple, list, np.ndarray)) and len(got) == 2):
        fail(f"expected a pair (q1, q2) in rad, got {got!r}", what="joint angles", inputs=inputs,
             function="arm_inverse_kinematics")
    q = (float(got[0]), float(got[1]))
    expect_close(forward_kinematics(R.ARM, q), (x, y), rtol=0, atol=RTOL,
                 what="hand position reached by your angles (forward kinematics, m, within 1e-6 m)", inputs=inputs,
                 function="arm_inverse_kinematics",
                 hint="cos q2 = (x^2 + y^2 - l1^2 - l2^2) / (2 l1 l2), clipped to [-1, 1]; "
                      "q1 = atan2(y, x) - atan2(l2 sin q2, l1 + l2 cos q2).")
    bent = wrap_angle(q[1])
    if abs(bent) > 1e-6 and (bent > 0) != (elbow == "down"):
        fail(f"the elbow bends the wrong way: q2 = {q[1]:.4f} rad; 'down' means q2 >= 0 and 'up' q2 <= 0",
             what="elbow solution", inputs=inputs, function="arm_inverse_kinematics")


def _check_ik(student, rng, n, edges=()):
    for k in range(n):
        r = float(rng.uniform(0.15, 0.98))
        a = float(rng.uniform(-math.pi, math.pi))
        _expect_ik(student, r * math.cos(a), r * math.sin(a), ("down", "up")[k % 2])
    for k, (x, y) in enumerate(edges):
        for elbow in ("down", "up"):
            _expect_ik(student, x, y, elbow)


@check("arm_inverse_kinematics", points=1)
def test_arm_inverse_kinematics_public(student, rng):
    _check_ik(student, rng, 4, edges=_EDGE_IK_POINTS[2:3])


@check("arm_inverse_kinematics", points=2, hidden=True)
def test_arm_inverse_kinematics_hidden(student, rng):
    _check_ik(student, rng, 12, edges=_EDGE_IK_POINTS)


# ---------------------------------------------------------------------------------------------
# b + c in the simulator, with the student's gains
# ---------------------------------------------------------------------------------------------

def _check_foveation(student, rng):
    ball = ball_position(rng)
    pieces = _student_pieces(student)
    gains = _student_gains(student)
    _, scene, _ = _episode(pieces, gains, ball, 1.5, reach=False)
    offsets = _pixel_offsets(scene)
    rates = scene.read()[1][:2]
    expect_true(max(offsets) <= 1.0 and max(abs(w) for w in rates) < 0.5,
                f"after 1.5 s the ball's image is {_offset_text(offsets[0])} (left eye) and "
                f"{_offset_text(offsets[1])} (right eye), eye rates {rates[0]:.3f} and {rates[1]:.3f} rad/s (wanted: "
                "within 1 px of the centre, eyes at rest)",
                what=(f"foveation in the simulator (ball at {ball} m, your gains ({_gain_text({'eye': gains['eye']})}); "
                      "it also runs your pd_torque and eye_angle_error, so make their checks pass first)"),
                function="controller_gains")


@check("controller_gains", points=2)
def test_foveation_public(student, rng):
    _check_foveation(student, rng)


@check("controller_gains", points=1, hidden=True)
def test_foveation_hidden(student, rng):
    _check_foveation(student, rng)


def _check_reach(student, rng, n, limit=TOUCH_LIMIT):
    pieces = _student_pieces(student)
    gains = _student_gains(student)
    for _ in range(n):
        ball = ball_position(rng)
        ctrl, scene, _ = _episode(pieces, gains, ball, limit, reach=True)
        what = (f"visually guided reach (ball at {ball} m, your gains ({_gain_text(gains)}); it runs all your pieces, "
                "so make their own checks pass first)")
        if ctrl.phase == "look":
            fail(f"the eyes never settled on the ball within {limit:g} s (both image errors below 0.01 rad and "
                 "eye rates below 0.2 rad/s for 10 control periods), so Roger never reached",
                 what=what, function="controller_gains")
        if ctrl.phase == "reach":
            fail(f"Roger reached with the {ctrl.arm} arm toward the estimated ball position "
                 f"({ctrl.estimate[0]:.3f}, {ctrl.estimate[1]:.3f}) m but the hand did not touch the ball within "
                 f"{limit:g} s", what=what, function="controller_gains")


@check("controller_gains", points=2)
def test_reach_public(student, rng):
    _check_reach(student, rng, 1)


@check("controller_gains", points=3, hidden=True)
def test_reach_hidden(student, rng):
    _check_reach(student, rng, 2)


# ---------------------------------------------------------------------------------------------
# d. computed torque: damping of each DOF against second-order theory
# ---------------------------------------------------------------------------------------------

#: (omega_n, zeta) every student gets: critical with kp < 1, light damping at a high frequency, near-critical, over.
_EDGE_SECOND_ORDER = ((0.5, 1.0), (30.0, 0.3), (4.0, 0.999), (7.0, 1.8))


def _check_metrics(student, rng, n, edges=_EDGE_SECOND_ORDER[:1]):
    drawn = list(zip(rng.uniform(2, 30, n), rng.uniform(0.05, 2.5, n)))
    for w, z in list(edges) + drawn:
        kp, kd = float(w) ** 2, 2 * float(z) * float(w)
        zeta, wn = kd / (2 * math.sqrt(kp)), math.sqrt(kp)
        got = student.call("second_order_metrics", kp, kd)
        inputs = {"kp": kp, "kd": kd}
        if not (isinstance(got, dict) and {"zeta", "omega_n", "overshoot"} <= set(got)):
            fail(f'expected a dict with keys "zeta", "omega_n", "overshoot", got {got!r}',
                 what="second-order figures", inputs=inputs, function="second_order_metrics")
        expect_close(got["omega_n"], wn, rtol=RTOL, what="natural frequency (rad/s, within 1e-6 relative)",
                     inputs=inputs, function="second_order_metrics",
                     hint="qdd + kd qd + kp q = kp ref: compare with s^2 + 2 zeta wn s + wn^2.")
        expect_close(got["zeta"], zeta, rtol=RTOL, what="damping ratio (within 1e-6 relative)", inputs=inputs,
                     function="second_order_metrics")
        expect_close(got["overshoot"], overshoot_for_damping(zeta), rtol=RTOL, atol=1e-6,
                     what="overshoot in percent of the step (within 1e-6 relative)", inputs=inputs,
                     function="second_order_metrics",
                     hint="100 exp(-pi zeta / sqrt(1 - zeta^2)) below critical damping, 0 from zeta = 1 on.")


@check("second_order_metrics", points=1)
def test_second_order_metrics_public(student, rng):
    _check_metrics(student, rng, 3)


@check("second_order_metrics", points=2, hidden=True)
def test_second_order_metrics_hidden(student, rng):
    _check_metrics(student, rng, 6, edges=_EDGE_SECOND_ORDER)


def second_order_step(kp, kd, t):
    """Unit step response of ``kp / (s^2 + kd s + kp)`` on the times ``t``, in closed form.

    Parameters
    ----------
    kp, kd : float
        Positive coefficients (1/s^2 and 1/s).
    t : array_like
        Times from 0, s.

    Returns
    -------
    numpy.ndarray
        y(t), starting at 0 and tending to 1.

    Examples
    --------
    >>> y = second_order_step(36.0, 12.0, np.array([0.0, 1.0]))     # critical, omega_n = 6
    >>> round(float(y[0]), 12), round(float(y[1]), 6)
    (0.0, 0.982649)
    """
    t = np.asarray(t, dtype=float)
    wn = math.sqrt(kp)
    zeta = kd / (2 * wn)
    if abs(zeta - 1.0) < 1e-6:
        return 1.0 - np.exp(-wn * t) * (1.0 + wn * t)
    if zeta < 1.0:
        wd = wn * math.sqrt(1.0 - zeta ** 2)
        return 1.0 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    root = wn * math.sqrt(zeta ** 2 - 1.0)
    p1, p2 = -zeta * wn + root, -zeta * wn - root          # the slow and the fast pole
    return 1.0 + (p2 * np.exp(p1 * t) - p1 * np.exp(p2 * t)) / (p1 - p2)


@functools.lru_cache(maxsize=64)
def _theory(kp, kd, t_end, dt):
    """Overshoot and 2 % settling time of the ideal second-order step, on the simulator's time grid."""
    t = np.arange(int(round(t_end / dt))) * dt
    return step_metrics(t, second_order_step(kp, kd, t), final_value=1.0)


def _settled_time(kp, kd):
    """A record length after which the ideal response has settled for good (1.2 x a bound on the 2 % time + 0.3 s).

    The bound is ln(50 (1 + zeta)) over the slowest decay rate, which exceeds the 2 % settling time
    of every damping ratio; the response must stay in the band for the rest of the record.
    """
    zeta, wn = kd / (2 * math.sqrt(kp)), math.sqrt(kp)
    slow = zeta * wn if zeta <= 1 else wn * (zeta - math.sqrt(zeta ** 2 - 1))
    return max(1.0, 1.2 * math.log(50.0 * (1 + zeta)) / slow + 0.3)


def computed_torque_step(kp, kd, reference, i, seconds, dt=1e-3):
    """Simulate one arm of Roger stepping to ``reference`` under the course's computed-torque PD.

    The same simulation as ``sim.run(RogerScene(), ComputedTorquePD(scene.model, (kp, kp), (kd, kd),
    reference, joints=(i, i + 1), n_dof=6), seconds, control_period=THEORY_PERIOD)`` (bit for bit: the
    same readings, the same law ``tau = M(q) (kp wrap(ref - q) - kd qd) + V(q, qd)`` as
    :func:`course.models.two_link_arm.computed_torque`, the same motor limits and steps), without the
    runner's per-step sensor objects and recorder rows and with the arm's constant products computed
    once: the check reads only the two joint angles, and this loop is most of its cost.

    Parameters
    ----------
    kp, kd : float
        Gains of both joints, 1/s^2 and 1/s.
    reference : sequence of float, length 2
        Setpoints of the shoulder and the elbow, rad.
    i : int
        Index of the arm's shoulder in ``course.models.roger.DOF_NAMES`` (2 left, 4 right).
    seconds : float
        Duration, s.
    dt : float, optional
        Physics step, s (the compensator acts at every step).

    Returns
    -------
    time : numpy.ndarray, shape (n,)
        Times of the readings, s.
    actual : numpy.ndarray, shape (n, 2)
        Shoulder and elbow angles read at those times, rad.

    Examples
    --------
    >>> q0 = np.array(R.HOME)
    >>> time, actual = computed_torque_step(36.0, 12.0, q0[2:4] + (0.5, -0.5), 2, 2.0)
    >>> time.shape, actual.shape, bool(np.allclose(actual[-1], q0[2:4] + (0.5, -0.5), atol=1e-3))
    ((2000,), (2000, 2), True)
    """
    scene = RogerScene()
    arm = scene.model
    scene.set_step(dt)
    read, cycle = scene.read, scene.cycle
    r1, r2 = float(reference[0]), float(reference[1])
    pi, two_pi = math.pi, 2 * math.pi
    # computed_torque's M(q) and V(q, qd) with its pose-independent products taken out of the loop,
    # each grouped as computed_torque groups it (the same rounding; the test against sim.run proves it)
    a22, i1, i2 = arm.l2 ** 2 * arm.m2, arm.i1, arm.i2
    m22 = a22 + i2
    k12, k11, kh = arm.l1 * arm.l2 * arm.m2, 2 * arm.l1 * arm.l2 * arm.m2, arm.m2 * arm.l1 * arm.l2
    a11 = arm.l1 ** 2 * (arm.m1 + arm.m2)
    n = int(round(seconds / dt))
    shoulder, elbow = [], []
    for _ in range(n):
        q, qd = read()
        x1, x2, w1, w2 = q[i], q[i + 1], qd[i], qd[i + 1]
        # the PD law in acceleration with the model's wrap_angle written out for floats
        acc1 = kp * ((r1 - x1 + pi) % two_pi - pi) - kd * w1
        acc2 = kp * ((r2 - x2 + pi) % two_pi - pi) - kd * w2
        c2, s2 = math.cos(x2), math.sin(x2)
        m12 = m22 + k12 * c2
        m11 = a22 + k11 * c2 + a11 + i1 + i2
        h = kh * s2
        torques = [0.0] * 6
        torques[i] = m11 * acc1 + m12 * acc2 - h * (w2 ** 2 + 2 * w1 * w2)
        torques[i + 1] = m12 * acc1 + m22 * acc2 + h * w1 ** 2
        shoulder.append(x1)
        elbow.append(x2)
        cycle(torques, qd, dt)
    return np.arange(n) * dt, np.column_stack((shoulder, elbow))


_ZETA_SLACK = 1e-9
_CLASSES = {"under": lambda z: z <= 0.8 + _ZETA_SLACK, "critical": lambda z: abs(z - 1.0) <= 1e-6,
            "over": lambda z: z >= 1.2 - _ZETA_SLACK}
_CLASS_TEXT = {"under": "zeta <= 0.8 (0.8 itself is allowed)", "critical": "zeta = 1 (kd^2 = 4 kp, within 1e-6)",
               "over": "zeta >= 1.2 (1.2 itself is allowed)"}


def _check_damping(student, rng, side):
    got = student.call("damping_cases")
    if not (isinstance(got, dict) and set(_CLASSES) <= set(got)):
        fail(f'expected a dict with keys "under", "critical", "over", each a pair (kp, kd); got {got!r}',
             what="damping cases", function="damping_cases")
    i = 2 if side == "left" else 4
    step = np.array([float(rng.uniform(0.3, 0.8)), float(rng.uniform(-0.9, -0.4))])
    pairs = {}
    for case, ok in _CLASSES.items():
        pair = got[case]
        if not (isinstance(pair, (list, tuple, np.ndarray)) and len(pair) == 2):
            fail(f"expected a pair (kp, kd) for {case!r}, got {pair!r}", what="damping cases", function="damping_cases")
        kp, kd = float(pair[0]), float(pair[1])
        inputs = {"case": case, "kp": kp, "kd": kd}
        if not (kp > 0 and kd > 0 and math.isfinite(kp) and math.isfinite(kd)):
            fail("the gains must be positive", what="damping cases", inputs=inputs, function="damping_cases")
        zeta, wn = kd / (2 * math.sqrt(kp)), math.sqrt(kp)
        expect_true(ok(zeta), f"zeta = {zeta:.4g}: the {case}-damped case needs {_CLASS_TEXT[case]}",
                    what="damping ratio", inputs=inputs, function="damping_cases")
        expect_true(3.0 - 1e-9 <= wn <= 10.0 + 1e-9, f"omega_n = {wn:.4g} rad/s: keep it between 3 and 10 rad/s "
                    "so that the motors stay inside their torque-speed limits", what="natural frequency",
                    inputs=inputs, function="damping_cases")
        pairs[case] = (kp, kd)
    for case, (kp, kd) in pairs.items():
        inputs = {"case": case, "kp": kp, "kd": kd}
        q0 = np.array(R.HOME)
        # the record ends 15 % + 0.25 s after the theory has settled: long enough to measure a settling
        # time up to the tolerance (5 % + 10 ms) past the theory's, and to see a response that never settles
        bound = _settled_time(kp, kd)
        settle = _theory(kp, kd, bound, 1e-3).settling_time
        seconds = min(bound, 1.15 * settle + 0.25)
        time, actual = computed_torque_step(kp, kd, q0[i:i + 2] + step, i, seconds)
        theory = _theory(kp, kd, float(time[-1]) + 1e-3, 1e-3)
        for j, name in zip((i, i + 1), R.DOF_NAMES[i:i + 2]):
            y = (actual[:, j - i] - q0[j]) / step[j - i]
            m = step_metrics(time, y, final_value=1.0)
            expect_close(m.overshoot, theory.overshoot, rtol=0, atol=1.5,
                         what=f"{name}: measured overshoot (percent) against the theory for your gains",
                         inputs=inputs, function="damping_cases")
            expect_close(m.settling_time, theory.settling_time, rtol=0.05, atol=0.01,
                         what=f"{name}: measured 2 % settling time (s) against the theory for your gains",
                         inputs=inputs, function="damping_cases")


@check("damping_cases", points=2)
def test_damping_cases_public(student, rng):
    _check_damping(student, rng, "left")


@check("damping_cases", points=2, hidden=True)
def test_damping_cases_hidden(student, rng):
    _check_damping(student, rng, "right")


# ---------------------------------------------------------------------------------------------
# e. the data behind the error plot
# ---------------------------------------------------------------------------------------------

def _reference_traces(time, reference, actual, t_start, t_contact):
    # A second method, not the lab's: the window by binary search on the (sorted) time axis, the
    # wrap through the unit circle, moved from (-pi, pi] to the lab's [-pi, pi).
    lo = np.searchsorted(time, t_start - 1e-12, side="left")
    hi = np.searchsorted(time, t_contact + 1e-12, side="right")
    error = np.angle(np.exp(1j * (reference[lo:hi] - actual[lo:hi])))
    return time[lo:hi] - t_start, np.where(error >= np.pi, error - 2 * np.pi, error)


def trace_log(rng, n=900, on_grid=True):
    """A log shaped like the lab's: 1 ms samples, six joints, a reach step at a drawn time.

    Returns ``(time, reference, actual, t_start, t_contact)``; each joint's actual angle carries a
    drawn multiple of 2 pi (-4 pi to 4 pi), two samples have errors of exactly +pi and -pi, and
    ``t_start`` and ``t_contact`` fall on samples (``on_grid``) or between them.
    """
    time = np.arange(n) * 1e-3
    home = np.array(R.HOME)
    goal = home + rng.uniform(-1.5, 1.5, 6)
    k_reach = int(rng.integers(n // 5, n // 2))
    reference = np.tile(home, (n, 1))
    reference[k_reach:] = goal
    tau = rng.uniform(0.02, 0.1, 6)
    lag = np.where(time[:, None] < time[k_reach], 0.0, 1.0 - np.exp(-(time[:, None] - time[k_reach]) / tau))
    actual = home + (goal - home) * lag + 0.01 * np.sin(37.0 * time[:, None] + rng.uniform(0, 6, 6))
    actual += 2 * np.pi * rng.integers(-2, 3, 6)
    k_pi = int(rng.integers(k_reach, n - 2))
    reference[k_pi, 1], actual[k_pi, 1] = 0.0, -np.pi          # an error of exactly +pi
    reference[k_pi + 1, 4], actual[k_pi + 1, 4] = 0.0, np.pi   # and of exactly -pi
    k_start, k_contact = int(rng.integers(0, n // 5)), int(rng.integers(k_pi + 2, n))
    if on_grid:
        t_start, t_contact = float(time[k_start]), float(time[k_contact])
    else:
        t_start, t_contact = float(time[k_start] + 4e-4), float(time[k_contact] + 6e-4)
    return time, reference, actual, t_start, t_contact


def _check_traces(student, time, reference, actual, t_start, t_contact):
    got = student.call("error_traces", time, reference, actual, t_start=t_start, t_contact=t_contact)
    inputs = {"time": f"{len(time)} samples from 0 to {time[-1]:.3f} s", "t_start": t_start,
              "t_contact": t_contact, "reference/actual": "arrays of shape (n, 6)"}
    if not (isinstance(got, dict) and {"time", "error"} <= set(got)):
        fail(f'expected a dict with keys "time" and "error", got {type(got).__name__}', what="error traces",
             inputs=inputs, function="error_traces")
    t_exp, e_exp = _reference_traces(time, reference, actual, t_start, t_contact)
    t_got, e_got = np.asarray(got["time"], dtype=float), np.asarray(got["error"], dtype=float)
    if t_got.shape != t_exp.shape or e_got.shape != e_exp.shape:
        fail(f"expected time of shape {t_exp.shape} and error of shape {e_exp.shape} (the samples from t_start to "
             f"t_contact, both included), got {t_got.shape} and {e_got.shape}", what="error traces", inputs=inputs,
             function="error_traces")
    expect_close(t_got, t_exp, rtol=0, atol=RTOL, what="time since t_start (s, within 1e-6 s)", inputs=inputs,
                 function="error_traces")
    # at exactly +-pi both ends of the interval are the same pose: compare on the circle there
    boundary = np.isclose(np.abs(e_exp), np.pi, rtol=0, atol=1e-12) & np.isclose(np.abs(e_got), np.pi, rtol=0,
                                                                                   atol=RTOL)
    e_cmp = np.where(boundary, e_exp, e_got)
    expect_close(e_cmp, e_exp, rtol=0, atol=RTOL,
                 what="errors reference - actual, wrapped to [-pi, pi) (rad, within 1e-6 rad)",
                 inputs=inputs, function="error_traces",
                 hint="error = reference - actual; an angle and the same angle plus 2 pi are the same pose.")


@check("error_traces", points=1)
def test_error_traces_public(student, rng):
    _check_traces(student, *trace_log(rng, on_grid=True))


@check("error_traces", points=2, hidden=True)
def test_error_traces_hidden(student, rng):
    _check_traces(student, *trace_log(rng, on_grid=True))
    _check_traces(student, *trace_log(rng, n=400, on_grid=False))
    time, reference, actual, t_start, _ = trace_log(rng, n=300, on_grid=True)
    _check_traces(student, time, reference, actual, t_start, float(time[-1]))
