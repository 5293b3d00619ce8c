"""Roger's eyes, triangulation, arm choice and motor limits against geometry computed another way."""
import math

import numpy as np
import pytest

from course.models import roger as R
from course.models.two_link_arm import forward_kinematics


def test_constants_follow_the_original_simulator():
    assert R.I_EYE == pytest.approx(R.M_EYE * R.L_EYE ** 2)
    assert math.degrees(math.atan2(R.NPIXELS / 2, R.FOCAL_LENGTH)) == pytest.approx(45.0)
    assert R.hand_positions(R.HOME)[0] == pytest.approx((0.0, R.SHOULDER_Y + R.L_ARM1 + R.L_ARM2))


def test_pinhole_interval_edges_are_the_tangent_rays():
    rng = np.random.default_rng(1)
    for _ in range(50):
        eye, theta = (0.0, 0.08), rng.uniform(-0.5, 0.5)
        d, bearing = rng.uniform(0.5, 2.0), theta + rng.uniform(-0.4, 0.4)
        centre = (eye[0] + d * math.cos(bearing), eye[1] + d * math.sin(bearing))
        lo, hi = R.pinhole_interval(eye, theta, centre, R.R_BALL)
        for u in (lo, hi):
            if 0.0 < u < R.NPIXELS:
                # the ray through image coordinate u touches the circle: distance from centre = radius
                ang = theta + math.atan2(u - R.FOCAL_LENGTH, R.FOCAL_LENGTH)
                ux, uy = math.cos(ang), math.sin(ang)
                cx, cy = centre[0] - eye[0], centre[1] - eye[1]
                assert abs(cx * uy - cy * ux) == pytest.approx(R.R_BALL, abs=1e-9)


def test_eye_image_hides_far_circles_behind_near_ones():
    far, near = (R.BALL, (1.0, 0.0), 0.2), (R.HAND, (0.6, 0.0), 0.08)
    img = R.eye_image((0.0, 0.0), 0.0, [near, far])
    assert img[63] == R.HAND and img[64] == R.HAND
    assert (img == R.BALL).any() and (img == R.HAND).sum() > 0
    assert R.eye_image((0.0, 0.0), 0.0, [(R.BALL, (-1.0, 0.0), 0.2)]).sum() == 0   # behind the eye


@pytest.mark.parametrize("bearing", [-0.6, -0.2, 0.0, 0.1, 0.5])
def test_angle_error_of_a_centred_pixel_block_is_its_bearing(bearing):
    img = R.eye_image((0.0, 0.0), 0.0, [(R.BALL, (math.cos(bearing), math.sin(bearing)), 0.01)])
    assert R.image_angle_error(img) == pytest.approx(bearing, abs=1.0 / R.FOCAL_LENGTH)
    assert R.image_angle_error(np.zeros(R.NPIXELS)) is None


def test_triangulation_inverts_the_bearings():
    rng = np.random.default_rng(2)
    for _ in range(100):
        x, y = rng.uniform(0.3, 2.0), rng.uniform(-2.0, 2.0)
        gl = math.atan2(y - R.BASELINE, x)
        gr = math.atan2(y + R.BASELINE, x)
        assert R.triangulate(gl, gr) == pytest.approx((x, y), abs=1e-9)
    with pytest.raises(ValueError, match="parallel"):
        R.triangulate(0.2, 0.2)


def test_choose_arm_takes_the_nearer_shoulder():
    rng = np.random.default_rng(4)
    for _ in range(100):
        x, y = rng.uniform(0.2, 1.5), rng.uniform(-1.5, 1.5)
        dl = math.dist((x, y), R.shoulder_position("left"))
        dr = math.dist((x, y), R.shoulder_position("right"))
        assert R.choose_arm(x, y) == ("left" if dl <= dr else "right")


@pytest.mark.parametrize("arm", ["left", "right"])
def test_reach_angles_put_the_hand_on_the_target_with_the_elbow_outward(arm):
    x, y = 0.7, 0.45 if arm == "left" else -0.45
    q = R.reach_angles(x, y, arm)
    sx, sy = R.shoulder_position(arm)
    assert tuple(forward_kinematics(R.ARM, q) + (sx, sy)) == pytest.approx((x, y))
    elbow_y = sy + R.L_ARM1 * math.sin(q[0])
    assert abs(elbow_y) > abs(sy)        # the elbow lies outside the shoulder line, away from the body


def test_motor_torque_speed_line():
    stall, free = 205.3, 30.1
    for w in np.linspace(-40, 40, 17):
        got = R.motor_torque_limit(1e6, w, stall, free)
        expected = stall if w <= 0 else max(0.0, stall - stall / free * w)
        assert got == pytest.approx(expected)
        assert R.motor_torque_limit(0.5, w, stall, free) == pytest.approx(min(0.5, expected))


def test_pd_torque_pulls_toward_the_reference_and_brakes_motion():
    assert R.pd_torque(3.0, 0.0, 1.0, 0.0, 0.0) == pytest.approx(3.0)       # spring toward the reference
    assert R.pd_torque(0.0, 0.5, 1.0, 1.0, 2.0) == pytest.approx(-1.0)      # damper against the motion
    tau = R.pd_torque(np.array([1.0, 2.0]), np.array([0.1, 0.2]), np.zeros(2), np.ones(2), np.ones(2))
    np.testing.assert_allclose(tau, [-1.1, -2.2])


def test_triangulation_jacobian_matches_finite_differences():
    rng, h = np.random.default_rng(6), 1e-7
    for _ in range(30):
        x, y = rng.uniform(0.3, 2.0), rng.uniform(-1.5, 1.5)
        g = np.array([math.atan2(y - R.BASELINE, x), math.atan2(y + R.BASELINE, x)])
        numeric = np.column_stack([(np.array(R.triangulate(*(g + h * e))) - R.triangulate(*(g - h * e))) / (2 * h)
                                   for e in np.eye(2)])
        np.testing.assert_allclose(R.triangulation_jacobian(*g), numeric, rtol=1e-6, atol=1e-6)
    with pytest.raises(ValueError, match="parallel"):
        R.triangulation_jacobian(0.3, 0.3)


@pytest.mark.parametrize("d", [0.5, 1.0, 2.0])
def test_range_error_straight_ahead_is_the_vergence_closed_form(d):
    # x depends on the vergence v = gamma_R - gamma_L alone; d = b / tan(v / 2), var(v) = 2 sigma^2
    sigma, b = math.atan2(1.0, R.FOCAL_LENGTH), R.BASELINE
    cov = R.triangulation_covariance(d, 0.0, sigma)
    assert math.sqrt(cov[0, 0]) == pytest.approx((d**2 + b**2) * sigma / (math.sqrt(2) * b), rel=1e-9)
    assert cov[0, 1] == pytest.approx(0.0, abs=1e-12)


def test_chapter_12_range_error_against_a_monte_carlo_of_triangulate():
    """Chapter 12's number: one pixel of bearing error per eye, ball 1 m ahead -> 0.139 m of range error."""
    sigma, b = math.atan2(1.0, R.FOCAL_LENGTH), R.BASELINE
    propagated = math.sqrt(R.triangulation_covariance(1.0, 0.0, sigma)[0, 0])
    assert propagated == pytest.approx(0.1390, abs=5e-4)
    noise = np.random.default_rng(0).normal(0.0, sigma, (20000, 2))
    x = np.array([R.triangulate(math.atan2(-b, 1.0) + el, math.atan2(b, 1.0) + er)[0] for el, er in noise])
    # first order is exact only for small errors: at one pixel the far tail (d is convex in the vergence)
    # inflates the standard deviation by some 10 %, while the central 68 % of the estimates spans +-sigma_d
    assert x.std() > propagated
    lo, hi = np.percentile(x, [15.865, 84.135])
    assert (hi - lo) / 2 == pytest.approx(propagated, rel=0.04)
    small = np.array([R.triangulate(math.atan2(-b, 1.0) + el / 20, math.atan2(b, 1.0) + er / 20)[0] for el, er in noise])
    assert small.std() == pytest.approx(propagated / 20, rel=0.02)


def test_the_written_out_six_motor_limiter_equals_the_loop_on_every_branch():
    """torque_limiter's fast path for six motors computes exactly what the general loop does."""
    import random

    from course.models import roger as R

    fast = R.torque_limiter()
    loop = R.torque_limiter(tuple(R.STALL_TORQUE) + (1.0,), tuple(R.NO_LOAD_SPEED) + (1.0,))
    rng = random.Random(7)
    specials = [0.0, -0.0, 1e-12, -1e-12]
    for _ in range(20000):
        tau = [rng.choice(specials) if rng.random() < 0.1 else rng.uniform(-60, 60) for _ in range(6)]
        omega = [rng.choice(specials) if rng.random() < 0.1 else rng.uniform(-40, 40) for _ in range(6)]
        assert fast(tau, omega) == loop(tau + [0.0], omega + [0.0])[:6]
    # beyond the no-load speed along the motion the motor gives nothing; against the motion, the stall torque
    free = R.NO_LOAD_SPEED[2]
    assert fast([5.0] * 6, [2 * free] * 6)[2] == 0.0
    assert fast([-1e3] * 6, [2 * free] * 6)[2] == -R.STALL_TORQUE[2]
    # arrays, tuples and other lengths take the loop and agree
    import numpy as np

    tau, omega = [3.0, -2.0, 50.0, -50.0, 0.5, 9.0], [1.0, 2.0, -3.0, 4.0, 5.0, -6.0]
    assert fast(tuple(tau), tuple(omega)) == fast(tau, omega) == [float(v) for v in fast(np.array(tau), np.array(omega))]
    assert fast(iter(tau), iter(omega)) == fast(tau, omega)
    assert len(fast(tau + [1.0], omega + [1.0])) == 6
