"""Checks of lab 7, "Roger looks and reaches": the student's pieces run in the simulator, in the grader.

Every expected value comes from :mod:`course.models.roger`, :mod:`course.models.two_link_arm` and
:mod:`course.models.direct_drive`; the simulated episodes run here, in the grader process, and
call the student's functions through ``student.call`` once per control period (5 ms), so a
submission costs a few seconds of CPU at most.
"""
import math

import control
import numpy as np

from autograder.framework import check, expect_close, expect_equal, expect_true, fail
from course.models import roger as R
from course.models.direct_drive import overshoot_for_damping, step_metrics
from course.models.roger import pd_torque
from course.models.two_link_arm import forward_kinematics, wrap_angle
from sim import Simulation, run
from sim.controllers import ComputedTorquePD
from sim.reach import LookAndReach
from sim.roger import RogerScene

LAB = "lab7"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states the rule. Constants such as R.I_EYE and R.REACH_ELBOW are data, not calls, and stay allowed.
FORBIDDEN_CALLS = {
    "*": ("course.models",),
}

#: The lab's controller runs every 5 ms (200 Hz).
CONTROL_PERIOD = 5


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


# ---------------------------------------------------------------------------------------------
# the student's pieces, wrapped so that a wrong shape fails with a message (not a crash)
# ---------------------------------------------------------------------------------------------

def _student_pieces(student):
    def pd(kp, kd, ref, q, qd):
        tau = student.call("pd_torque", kp, kd, ref, q, qd)
        arr = np.asarray(tau, dtype=float) if np.ndim(tau) or isinstance(tau, (int, float)) else None
        if arr is None or arr.shape != (6,) or not np.all(np.isfinite(arr)):
            fail("pd_torque must work element by element: called with six-element arrays it must return six "
                 f"finite torques, got {tau!r}", function="pd_torque")
        return arr

    def eye_error(image):
        e = student.call("eye_angle_error", image)
        if e is not None and not (isinstance(e, (int, float)) and math.isfinite(e)):
            fail(f"eye_angle_error must return a float (rad) or None, got {e!r}", function="eye_angle_error")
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
    chunk = 100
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

def _check_pd(student, rng, n):
    kp, kd = rng.uniform(0.5, 50.0, n), rng.uniform(0.1, 5.0, n)
    ref, q, qd = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)
    inputs = {"kp": kp, "kd": kd, "theta_ref": ref, "theta": q, "theta_dot": qd}
    got = student.call("pd_torque", kp, kd, ref, q, qd)
    expect_close(got, pd_torque(kp, kd, ref, q, qd), rtol=1e-9, atol=1e-9, what="PD torques (N m), element by element",
                 inputs=inputs, function="pd_torque",
                 hint="tau = kp (theta_ref - theta) - kd theta_dot: the damper opposes the velocity.")
    # the damper alone: at the reference, moving forward, the torque must brake
    got = student.call("pd_torque", 2.0, 0.5, 1.0, 1.0, 2.0)
    expect_close(got, pd_torque(2.0, 0.5, 1.0, 1.0, 2.0), rtol=1e-9, what="torque at the reference while moving",
                 inputs={"kp": 2.0, "kd": 0.5, "theta_ref": 1.0, "theta": 1.0, "theta_dot": 2.0},
                 function="pd_torque")


@check("pd_torque", points=1)
def test_pd_torque_public(student, rng):
    _check_pd(student, rng, 6)


@check("pd_torque", points=2, hidden=True)
def test_pd_torque_hidden(student, rng):
    _check_pd(student, rng, 25)


# ---------------------------------------------------------------------------------------------
# b. eyes: angular error of the ball, triangulation
# ---------------------------------------------------------------------------------------------

def _check_eye_errors(student, rng, n, with_hands):
    for k in range(n):
        image, where = _image_with_ball(rng, with_hand=with_hands and k % 2 == 1)
        expected = R.image_angle_error(image)
        got = student.call("eye_angle_error", image)
        inputs = {"image": image, **where}
        if expected is None:
            expect_true(got is None, "no ball pixel in the image: return None", what="angular error",
                        inputs=inputs, function="eye_angle_error")
            continue
        if got is None or not isinstance(got, (int, float)):
            fail(f"expected the angle in radians as a float, got {got!r}", what="angular error of the ball",
                 inputs=inputs, function="eye_angle_error")
        expect_close(got, expected, rtol=0, atol=1e-9, what="angular error of the ball from the image centre (rad)",
                     inputs=inputs, function="eye_angle_error",
                     hint="Mean of the ball pixels' centres (i + 0.5), minus the image centre 64, through "
                          "atan2(., focal length 64): radians, not pixels; hand pixels (label 2) are not the ball.")
    got = student.call("eye_angle_error", np.zeros(R.NPIXELS, dtype=np.int8))
    expect_true(got is None, "an image without ball pixels must give None", what="angular error of an empty image",
                inputs={"image": "128 background pixels"}, function="eye_angle_error")


@check("eye_angle_error", points=1)
def test_eye_angle_error_public(student, rng):
    _check_eye_errors(student, rng, 3, with_hands=False)


@check("eye_angle_error", points=2, hidden=True)
def test_eye_angle_error_hidden(student, rng):
    _check_eye_errors(student, rng, 8, with_hands=True)


def _check_triangulation(student, rng, n):
    for _ in range(n):
        x, y = float(rng.uniform(0.3, 1.8)), float(rng.uniform(-1.5, 1.5))
        gl = math.atan2(y - R.BASELINE, x)
        gr = math.atan2(y + R.BASELINE, x)
        got = student.call("triangulate", gl, gr)
        expect_close(got, R.triangulate(gl, gr), rtol=1e-7, atol=1e-9, what="ball position (x, y) in m",
                     inputs={"gamma_left": gl, "gamma_right": gr}, function="triangulate",
                     hint="The left eye is at (0, +b), the right eye at (0, -b), b = 0.08 m; gamma is measured "
                          "from the x axis. Intersect the two rays.")


@check("triangulate", points=1)
def test_triangulate_public(student, rng):
    _check_triangulation(student, rng, 3)


@check("triangulate", points=2, hidden=True)
def test_triangulate_hidden(student, rng):
    _check_triangulation(student, rng, 8)


@check("triangulate", points=1, hidden=True)
def test_triangulate_after_foveation_in_simulator(student, rng):
    ball = ball_position(rng)
    ctrl, scene, _ = _episode(None, None, ball, 1.0, reach=False)     # the course's own eyes foveate
    q = scene.read()[0]
    got = student.call("triangulate", q[0], q[1])
    error = math.dist((float(got[0]), float(got[1])), ball)
    expect_true(error < 0.03, f"the ball triangulated from the foveated eye angles is {error:.3f} m from the "
                "ball (allowed: 0.03 m)", what="triangulation in the simulator",
                inputs={"gamma_left": q[0], "gamma_right": q[1]}, function="triangulate")


# ---------------------------------------------------------------------------------------------
# c. reaching: arm choice and inverse kinematics
# ---------------------------------------------------------------------------------------------

def _check_arm_choice(student, rng, n):
    for _ in range(n):
        x, y = float(rng.uniform(0.2, 1.2)), float(rng.choice([-1, 1]) * rng.uniform(0.02, 1.0))
        expect_equal(student.call("choose_arm", x, y), R.choose_arm(x, y), what="arm for the ball",
                     inputs={"x": x, "y": y}, function="choose_arm",
                     hint="The left shoulder is at (0, +0.18) m, the right one at (0, -0.18) m.")


@check("choose_arm", points=1)
def test_choose_arm_public(student, rng):
    _check_arm_choice(student, rng, 4)


@check("choose_arm", points=1, hidden=True)
def test_choose_arm_hidden(student, rng):
    _check_arm_choice(student, rng, 12)


def _check_ik(student, rng, n):
    for k in range(n):
        r = float(rng.uniform(0.15, 0.98))
        a = float(rng.uniform(-math.pi, math.pi))
        x, y = r * math.cos(a), r * math.sin(a)
        elbow = ("down", "up")[k % 2]
        inputs = {"x": round(x, 6), "y": round(y, 6), "elbow": elbow}
        got = student.call("arm_inverse_kinematics", x, y, elbow)
        if not (isinstance(got, (tuple, list, np.ndarray)) and len(got) == 2):
            fail(f"expected a pair (q1, q2) in rad, got {got!r}", what="joint angles", inputs=inputs,
                 function="arm_inverse_kinematics")
        q = (float(got[0]), float(got[1]))
        expect_close(forward_kinematics(R.ARM, q), (x, y), rtol=0, atol=1e-6,
                     what="hand position reached by your angles (forward kinematics, m)", inputs=inputs,
                     function="arm_inverse_kinematics",
                     hint="cos q2 = (x^2 + y^2 - l1^2 - l2^2) / (2 l1 l2); q1 = atan2(y, x) - atan2(l2 sin q2, l1 + l2 cos q2).")
        bent = wrap_angle(q[1])
        if abs(bent) > 1e-6 and (bent > 0) != (elbow == "down"):
            fail(f"the elbow bends the wrong way: q2 = {q[1]:.4f} rad; 'down' means q2 >= 0 and 'up' q2 <= 0",
                 what="elbow solution", inputs=inputs, function="arm_inverse_kinematics")


@check("arm_inverse_kinematics", points=1)
def test_arm_inverse_kinematics_public(student, rng):
    _check_ik(student, rng, 4)


@check("arm_inverse_kinematics", points=2, hidden=True)
def test_arm_inverse_kinematics_hidden(student, rng):
    _check_ik(student, rng, 12)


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


def _check_reach(student, rng, n, limit=4.0):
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

def _check_metrics(student, rng, n):
    cases = [(float(w) ** 2, 2 * float(z) * float(w)) for w, z in
             zip(rng.uniform(2, 30, n), np.r_[[0.3, 1.0, 1.8], rng.uniform(0.05, 2.5, max(0, n - 3))])]
    for kp, kd in cases:
        zeta, wn = kd / (2 * math.sqrt(kp)), math.sqrt(kp)
        got = student.call("second_order_metrics", kp, kd)
        inputs = {"kp": round(kp, 6), "kd": round(kd, 6)}
        if not (isinstance(got, dict) and {"zeta", "omega_n", "overshoot"} <= set(got)):
            fail(f'expected a dict with keys "zeta", "omega_n", "overshoot", got {got!r}',
                 what="second-order figures", inputs=inputs, function="second_order_metrics")
        expect_close(got["omega_n"], wn, rtol=1e-9, what="natural frequency (rad/s)", inputs=inputs,
                     function="second_order_metrics", hint="qdd + kd qd + kp q = kp ref: compare with s^2 + 2 zeta wn s + wn^2.")
        expect_close(got["zeta"], zeta, rtol=1e-9, what="damping ratio", inputs=inputs, function="second_order_metrics")
        expect_close(got["overshoot"], overshoot_for_damping(zeta), rtol=1e-9, atol=1e-9,
                     what="overshoot in percent of the step", inputs=inputs, function="second_order_metrics",
                     hint="100 exp(-pi zeta / sqrt(1 - zeta^2)) below critical damping, 0 from zeta = 1 on.")


@check("second_order_metrics", points=1)
def test_second_order_metrics_public(student, rng):
    _check_metrics(student, rng, 3)


@check("second_order_metrics", points=2, hidden=True)
def test_second_order_metrics_hidden(student, rng):
    _check_metrics(student, rng, 9)


def _theory(kp, kd, t):
    y = control.step_response(control.tf([kp], [1.0, kd, kp]), timepts=t).outputs
    return step_metrics(t, np.asarray(y, dtype=float).ravel(), final_value=1.0)


_CLASSES = {"under": lambda z: z <= 0.8, "critical": lambda z: abs(z - 1.0) <= 1e-6, "over": lambda z: z >= 1.2}
_CLASS_TEXT = {"under": "zeta <= 0.8", "critical": "zeta = 1 (kd^2 = 4 kp)", "over": "zeta >= 1.2"}


def _check_damping(student, rng, side):
    got = student.call("damping_cases")
    if not (isinstance(got, dict) and set(_CLASSES) <= set(got)):
        fail(f'expected a dict with keys "under", "critical", "over", each a pair (kp, kd); got {got!r}',
             what="damping cases", function="damping_cases")
    i = 2 if side == "left" else 4
    step = np.array([float(rng.uniform(0.3, 0.8)), float(rng.uniform(-0.9, -0.4))])
    for case, ok in _CLASSES.items():
        pair = got[case]
        if not (isinstance(pair, (list, tuple, np.ndarray)) and len(pair) == 2):
            fail(f"expected a pair (kp, kd) for {case!r}, got {pair!r}", what="damping cases", function="damping_cases")
        kp, kd = float(pair[0]), float(pair[1])
        inputs = {"case": case, "kp": kp, "kd": kd}
        if not (kp > 0 and kd > 0):
            fail("the gains must be positive", what="damping cases", inputs=inputs, function="damping_cases")
        zeta, wn = kd / (2 * math.sqrt(kp)), math.sqrt(kp)
        expect_true(ok(zeta), f"zeta = {zeta:.4g}: the {case}-damped case needs {_CLASS_TEXT[case]}",
                    what="damping ratio", inputs=inputs, function="damping_cases")
        expect_true(3.0 <= wn <= 10.0, f"omega_n = {wn:.4g} rad/s: keep it between 3 and 10 rad/s so that the "
                    "motors stay inside their torque-speed limits", what="natural frequency", inputs=inputs,
                    function="damping_cases")
        scene = RogerScene()
        q0 = np.array(R.HOME)
        ref = q0[i:i + 2] + step
        ctrl = ComputedTorquePD(scene.model, (kp, kp), (kd, kd), ref, joints=(i, i + 1), n_dof=6)
        seconds = max(3.0, 10.0 / (zeta * wn) if zeta < 1 else 10.0 * zeta / wn)
        rec = run(scene, ctrl, seconds)
        theory = _theory(kp, kd, rec.time)
        for j, name in zip((i, i + 1), R.DOF_NAMES[i:i + 2]):
            y = (rec.actual[:, j] - q0[j]) / step[j - i]
            m = step_metrics(rec.time, y, final_value=1.0)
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


def _check_traces(student, rng, delayed, shifted):
    ball = ball_position(rng)
    scene = RogerScene()
    ctrl = LookAndReach()
    t_place = 0.2 if delayed else 0.0
    events = {int(round(t_place * 1000)): lambda sc: sc.place_ball(*ball)}
    if not delayed:
        scene.place_ball(*ball)
        events = {}
    rec = run(scene, ctrl, t_place + 1.0, control_period=CONTROL_PERIOD, events=events)
    t_contact = ctrl.contact_time if ctrl.contact_time is not None else float(rec.time[-1])
    time, reference, actual = rec.time, rec.reference, rec.actual.copy()
    if shifted:                       # the same pose, one arm joint counted a full turn further
        actual[:, 2] += 2 * math.pi
    got = student.call("error_traces", time, reference, actual, t_start=t_place, t_contact=t_contact)
    inputs = {"time": f"{len(time)} samples from 0 to {time[-1]:.3f} s", "t_start": t_place,
              "t_contact": round(t_contact, 4), "reference/actual": "arrays of shape (n, 6)"}
    if not (isinstance(got, dict) and {"time", "error"} <= set(got)):
        fail(f'expected a dict with keys "time" and "error", got {type(got).__name__}', what="error traces",
             inputs=inputs, function="error_traces")
    t_exp, e_exp = _reference_traces(time, reference, actual, t_place, t_contact)
    t_got, e_got = np.asarray(got["time"], dtype=float), np.asarray(got["error"], dtype=float)
    if t_got.shape != t_exp.shape or e_got.shape != e_exp.shape:
        fail(f"expected time of shape {t_exp.shape} and error of shape {e_exp.shape} (the samples from placing the "
             f"ball to the contact), got {t_got.shape} and {e_got.shape}", what="error traces", inputs=inputs,
             function="error_traces")
    expect_close(t_got, t_exp, rtol=0, atol=1e-9, what="time since the ball was placed (s)", inputs=inputs,
                 function="error_traces")
    expect_close(e_got, e_exp, rtol=0, atol=1e-9, what="errors reference - actual, wrapped to [-pi, pi) (rad)",
                 inputs=inputs, function="error_traces",
                 hint="error = reference - actual; an angle and the same angle plus 2 pi are the same pose.")


@check("error_traces", points=1)
def test_error_traces_public(student, rng):
    _check_traces(student, rng, delayed=False, shifted=False)


@check("error_traces", points=2, hidden=True)
def test_error_traces_hidden(student, rng):
    _check_traces(student, rng, delayed=True, shifted=True)
