"""Tests of course.models.latency against independent results.

Independent means: python-control's margins on the exact frequency response, a second root finder
(continuation from t0 = 0, a brute-force Newton grid), the argument principle on other boxes, the
Jury conditions in closed form, and brute-force gain scans.
"""
import numpy as np
import control as ct
import pytest

from course.models import latency as L

LOOPS = [(2.0, 0.5), (1.0, 1.0), (0.5, 3.0), (5.0, 0.1), (2.0, 50.0)]


def relative_residual(r, a, K, t0):
    scale = np.abs(r) ** 2 + abs(a) * np.abs(r) + abs(K) * np.abs(np.exp(-r * t0))
    return np.abs(L.delay_characteristic(r, a, K, t0)) / scale


# --- the quasi-polynomial's roots --------------------------------------------------------------

def test_no_delay_roots_are_the_quadratic_roots():
    got = L.delay_roots(2.0, 0.5, 0.0, n=3)
    assert got.size == 2   # a quadratic has two roots, whatever n asks for
    expected = np.sort(np.roots([1.0, 2.0, 0.5]))[::-1]
    np.testing.assert_allclose(got.real, expected, rtol=1e-12)
    np.testing.assert_allclose(got.imag, 0.0, atol=0)


@pytest.mark.parametrize("t0", [1e-3, 0.1, 0.87, 2.0, 5.0, 10.0, 60.0])
@pytest.mark.parametrize("a,K", [(2.0, 0.5), (0.5, 3.0), (-1.0, 2.0)])
def test_returned_roots_have_tiny_residual(a, K, t0):
    r = L.delay_roots(a, K, t0, n=6)
    assert r.size == 6
    assert np.all(relative_residual(r, a, K, t0) < 1e-11)
    assert np.all(np.diff(r.real) <= 1e-12 * (1 + np.abs(r.real[1:]))), "not ordered rightmost first"


@pytest.mark.parametrize("a,K,t0", [(2.0, 0.5, 1.0), (2.0, 0.5, 7.0), (0.5, 3.0, 0.4), (1.0, 1.0, 3.0)])
def test_none_missed_against_a_brute_force_newton_grid(a, K, t0):
    """Seed Newton from a dense grid over a box holding every root right of the 4th; compare."""
    got = L.delay_roots(a, K, t0, n=4)
    left = got[-1].real - 0.5
    im_max = np.sqrt(K) * np.exp(-left * t0 / 2) + 1.0   # every root right of `left` has |Im| below this
    gx, gy = np.meshgrid(np.linspace(left, 2.0, 80), np.linspace(-im_max, im_max, 160))
    s = (gx + 1j * gy).ravel()
    for _ in range(80):
        s = s - L.delay_characteristic(s, a, K, t0) / L.delay_characteristic_derivative(s, a, K, t0)
    ok = np.isfinite(s) & (relative_residual(s, a, K, t0) < 1e-10) & (s.real > got[-1].real - 1e-9)
    brute = []
    for z in s[ok]:
        if not any(abs(z - q) < 1e-7 for q in brute):
            brute.append(z)
    brute = np.array(sorted(brute, key=lambda z: (-z.real, -z.imag)))
    assert brute.size >= got.size
    for z in got:   # every root the grid found at or right of the 4th is among those returned
        assert np.min(np.abs(brute - z)) < 1e-7
    right_of_last = brute[brute.real > got[-1].real + 1e-7]
    assert all(np.min(np.abs(got - z)) < 1e-7 for z in right_of_last), "a root was skipped"


@pytest.mark.parametrize("a,K,t0", [(2.0, 0.5, 1.5), (0.5, 3.0, 1.0)])
def test_argument_principle_count_in_an_independent_box(a, K, t0):
    """Count roots in a box chosen here (not by delay_roots) and compare with the roots returned."""
    roots = L.delay_roots(a, K, t0, n=10)
    re_min = roots[7].real - 0.37 * (roots[7].real - roots[8].real) if roots[7].real != roots[8].real \
        else roots[8].real - 0.01
    im_max = 3.0 * np.sqrt(K) * np.exp(-re_min * t0 / 2) + 2.0
    inside = np.sum((roots.real > re_min) & (np.abs(roots.imag) < im_max))
    assert L.count_roots_in_box(a, K, t0, re_min, 50.0, im_max) == inside


def test_roots_by_continuation_from_zero_delay():
    """Track the two roots of s^2 + 2 s + 0.5 as t0 grows in small steps; they must match delay_roots."""
    a, K = 2.0, 0.5
    tracked = np.roots([1.0, a, K]).astype(complex)
    for t0 in np.linspace(0.0, 6.0, 601)[1:]:
        # A tiny imaginary nudge lets the pair leave the real axis where the two real roots merge.
        s = tracked + 1e-6j * np.array([1.0, -1.0])
        for _ in range(50):
            s = s - L.delay_characteristic(s, a, K, t0) / L.delay_characteristic_derivative(s, a, K, t0)
        tracked = s
    got = L.delay_roots(a, K, 6.0, n=2)
    np.testing.assert_allclose(np.sort_complex(tracked), np.sort_complex(got), atol=1e-9)


def test_small_delay_roots_approach_the_undelayed_ones():
    r0 = L.delay_roots(2.0, 0.5, 0.0, n=2)
    gaps = [np.max(np.abs(L.delay_roots(2.0, 0.5, t, n=2) - r0)) for t in (1e-2, 1e-3, 1e-4)]
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 1e-3


def test_real_roots_merge_then_leave_the_axis():
    a, K = 2.0, 0.5
    t_m, sigma = L.real_root_merge(a, K)
    assert abs(L.delay_characteristic(sigma, a, K, t_m)) < 1e-12
    assert abs(L.delay_characteristic_derivative(sigma, a, K, t_m)) < 1e-10
    before = L.delay_roots(a, K, 0.99 * t_m, n=2)
    after = L.delay_roots(a, K, 1.01 * t_m, n=2)
    assert np.all(before.imag == 0) and np.all(before.real < 0)
    assert np.all(np.abs(after.imag) > 1e-3)
    np.testing.assert_allclose(after.real, sigma, atol=0.05)


def test_the_dominant_real_root_first_moves_left():
    """With a = 2, K = 0.5, a small delay speeds up the slow root and slows down the fast one."""
    r0, r1 = L.delay_roots(2.0, 0.5, 0.0, n=2), L.delay_roots(2.0, 0.5, 0.3, n=2)
    assert r1[0].real < r0[0].real and r1[1].real > r0[1].real


# --- the critical delay --------------------------------------------------------------------------

@pytest.mark.parametrize("a,K", LOOPS)
def test_critical_delay_matches_the_phase_margin_of_python_control(a, K):
    t_crit, w_c = L.critical_delay(a, K)
    w = np.logspace(np.log10(w_c) - 2, np.log10(w_c) + 2, 4001)
    gm, pm, wg, wp = ct.margin(ct.frd(L.open_loop(a, K)(1j * w), w))
    assert wp == pytest.approx(w_c, rel=1e-4)
    assert np.deg2rad(pm) / wp == pytest.approx(t_crit, rel=1e-4)
    # The exact delayed response (FRD with exp(-j w t)) has no phase margin left at t_crit.
    gm, pm_delayed, wg, wp = ct.margin(L.delayed_open_loop_frd(a, K, t_crit, w))
    assert abs(pm_delayed) < 0.01   # degrees


@pytest.mark.parametrize("a,K", LOOPS)
def test_critical_delay_matches_root_tracking(a, K):
    t_crit, w_c = L.critical_delay(a, K)
    assert L.critical_delay_by_tracking(a, K) == pytest.approx(t_crit, rel=1e-9)
    r = L.delay_roots(a, K, t_crit, n=2)
    np.testing.assert_allclose(r.real, 0.0, atol=1e-9)
    np.testing.assert_allclose(np.abs(r.imag), w_c, rtol=1e-9)


def test_stability_changes_at_the_critical_delay():
    t_crit, _ = L.critical_delay(2.0, 0.5)
    assert L.rightmost_root_real_part(2.0, 0.5, 0.98 * t_crit) < 0
    assert L.rightmost_root_real_part(2.0, 0.5, 1.02 * t_crit) > 0


@pytest.mark.parametrize("bad", [(0.0, 1.0), (1.0, -1.0), (-2.0, 1.0)])
def test_critical_delay_rejects_loops_unstable_without_delay(bad):
    with pytest.raises(ValueError, match="expected a > 0 and K > 0"):
        L.critical_delay(*bad)


def test_bad_arguments_are_refused_with_a_message():
    with pytest.raises(ValueError, match="t0 >= 0"):
        L.delay_roots(2.0, 0.5, -1.0)
    with pytest.raises(ValueError, match="nonzero loop gain"):
        L.delay_roots(2.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="whole number of delay samples"):
        L.discrete_open_loop(2.0, 0.5, 0.1, d=1.5)


# --- Padé models ---------------------------------------------------------------------------------

def test_pade_roots_converge_to_the_delay_roots():
    a, K, t0 = 2.0, 0.5, 3.0
    true = L.delay_roots(a, K, t0, n=1)[0]
    errors = [np.min(np.abs(L.pade_roots(a, K, t0, m) - true)) for m in range(1, 7)]
    assert all(e2 < e1 / 10 for e1, e2 in zip(errors, errors[1:])), errors   # beyond order 6: round-off
    assert errors[-1] < 1e-10


def test_pade_roots_are_the_poles_of_the_feedback_loop():
    a, K, t0 = 2.0, 0.5, 2.0
    for m in (1, 3, 5):
        poles = L.pade_closed_loop(a, K, t0, m).poles()
        np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(L.pade_roots(a, K, t0, m)),
                                   rtol=1e-7, atol=1e-9)


def test_pade_error_is_the_phase_mismatch_and_grows_with_frequency():
    w = np.linspace(0.01, 10.0, 500)
    num, den = ct.pade(1.0, 3)
    phase_model = np.unwrap(np.angle(np.polyval(num, 1j * w) / np.polyval(den, 1j * w)))
    expected = 2.0 * np.abs(np.sin((phase_model + w * 1.0) / 2.0))   # the delay's phase is -w t0
    np.testing.assert_allclose(L.pade_error(1.0, 3, w), expected, atol=1e-12)
    small = L.pade_error(1.0, 3, [0.1, 0.2])
    assert small[1] / small[0] == pytest.approx(2 ** 7, rel=1e-2)   # error ~ w^(2m+1) for order m


def test_pade_order_for_accuracy_is_the_first_order_that_reaches_it():
    a, K, t0, tol = 2.0, 0.5, 4.0, 1e-6
    m = L.pade_order_for_accuracy(a, K, t0, tol)
    true = L.delay_roots(a, K, t0, n=1)[0]
    assert np.min(np.abs(L.pade_roots(a, K, t0, m) - true)) <= tol
    assert np.min(np.abs(L.pade_roots(a, K, t0, m - 1) - true)) > tol


# --- sampling and the z-domain -------------------------------------------------------------------

def test_alias_frequency_matches_the_fft_peak_of_the_samples():
    fs, n = 50.0, 5000
    t = np.arange(n) / fs
    for f in (3.0, 21.0, 29.0, 47.0, 73.0):
        spectrum = np.abs(np.fft.rfft(np.sin(2 * np.pi * f * t)))
        peak = np.fft.rfftfreq(n, 1 / fs)[np.argmax(spectrum)]
        assert L.alias_frequency(f, fs) == pytest.approx(peak, abs=fs / n)


def test_zoh_plant_matches_the_closed_form_coefficients():
    a, K, T = 2.0, 0.5, 0.1
    G = L.discrete_open_loop(a, K, T, d=0)
    p = np.exp(-a * T)
    b1 = K * (a * T - 1 + p) / a ** 2
    b0 = K * (1 - p - a * T * p) / a ** 2
    num, den = np.squeeze(G.num[0][0]), np.squeeze(G.den[0][0])
    np.testing.assert_allclose(num / den[0], [b1, b0], rtol=1e-9)
    np.testing.assert_allclose(den / den[0], [1.0, -(1 + p), p], rtol=1e-9)


def _exact_zoh_coefficients(a, T):
    """The ZOH plant's numerator of 1/(s(s+a)) in 40-digit arithmetic (the closed form above, no cancellation)."""
    import mpmath

    with mpmath.workdps(40):
        a, T = mpmath.mpf(a), mpmath.mpf(T)
        if a == 0:
            return [float(T ** 2 / 2), float(T ** 2 / 2)]
        p = mpmath.exp(-a * T)
        return [float((a * T - 1 + p) / a ** 2), float((1 - p - a * T * p) / a ** 2)]


@pytest.mark.parametrize("a, T", [(2.0, 0.1), (0.8, 0.02), (4.0, 0.4), (3.0, 2.0), (300.0, 1e-4), (1e-3, 1e-4),
                                  (0.0, 0.1), (-0.5, 0.2)])
def test_zoh_plant_is_the_exact_sampling(a, T):
    # closed form, or python-control below |a T| = 1e-6 (a = 0 included): exact to 1e-12 resp. 1e-6 relative
    G = L.discrete_open_loop(a, 1.0, T, d=0)
    num, den = np.squeeze(G.num[0][0]), np.squeeze(G.den[0][0])
    np.testing.assert_allclose(num / den[0], _exact_zoh_coefficients(a, T), rtol=1e-12 if abs(a * T) >= 1e-6 else 1e-6)
    p = np.exp(-a * T)
    np.testing.assert_allclose(den / den[0], [1.0, -(1 + p), p], rtol=1e-12)
    assert G.dt == T


def test_zoh_plant_matches_python_control_sample_system_on_the_lab_range():
    z = np.exp(1j * np.array([0.3, 1.0, 2.0, 3.0]))
    for a in (0.8, 2.0, 4.0):
        for T in (0.02, 0.1, 0.4):
            ref = ct.sample_system(ct.tf([1.7], [1.0, a, 0.0]), T, method="zoh")
            np.testing.assert_allclose(L.discrete_open_loop(a, 1.7, T)(z), ref(z), rtol=1e-10)


@pytest.mark.parametrize("d", [0, 1, 3])
def test_discrete_loops_match_python_control_feedback(d):
    a, K, T = 2.0, 3.0, 0.1
    ref = ct.feedback(ct.sample_system(ct.tf([K], [1.0, a, 0.0]), T, method="zoh") * ct.tf([1.0], [1.0] + [0.0] * d, T), 1)
    poles = L.discrete_closed_loop(a, K, T, d).poles()
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(ref.poles()), atol=1e-9)
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex(L.discrete_poles(a, K, T, d)), atol=1e-9)
    assert poles.size == d + 2
    z = np.exp(1j * np.array([0.3, 1.0, 2.0, 3.0]))
    np.testing.assert_allclose(L.discrete_closed_loop(a, K, T, d)(z), ref(z), rtol=1e-9)
    np.testing.assert_allclose(L.discrete_open_loop(a, K, T, d)(z), (ref / (1 - ref))(z), rtol=1e-9)


def test_largest_stable_gain_without_delay_matches_jury():
    a, T = 2.0, 0.1
    p = np.exp(-a * T)
    b1 = (a * T - 1 + p) / a ** 2
    b0 = (1 - p - a * T * p) / a ** 2
    # z^2 + (K b1 - 1 - p) z + (p + K b0): Jury asks |p + K b0| < 1 and P(-1) = 2(1+p) - K (b1 - b0) > 0.
    jury = min((1 - p) / b0, 2 * (1 + p) / (b1 - b0))
    assert L.largest_stable_gain(a, T, 0) == pytest.approx(jury, rel=1e-8)


@pytest.mark.parametrize("a,T,d", [(2.0, 0.1, 0), (2.0, 0.1, 1), (2.0, 0.1, 3), (0.5, 0.5, 2), (5.0, 0.02, 4)])
def test_largest_stable_gain_matches_a_brute_force_scan_and_the_crossing(a, T, d):
    k_max = L.largest_stable_gain(a, T, d)
    assert L.unit_circle_crossing_gains(a, T, d)[0] == pytest.approx(k_max, rel=1e-7)
    gains = np.linspace(k_max * 0.01, k_max * 2.0, 120)
    radius = [np.max(np.abs(L.discrete_closed_loop(a, K, T, d).poles())) for K in gains]
    stable = gains[np.array(radius) < 1.0]
    # the scan's last stable gain sits within one grid step below k_max
    assert stable.max() <= k_max < stable.max() + (gains[1] - gains[0])
    assert np.all(np.diff(stable) > 0) and stable.size == np.sum(gains < k_max)


def test_more_delay_samples_lower_the_stable_gain():
    gains = [L.largest_stable_gain(2.0, 0.1, d) for d in range(5)]
    assert all(g2 < g1 for g1, g2 in zip(gains, gains[1:]))


def test_sampled_delay_approaches_the_continuous_critical_delay():
    """d samples of period T act like a delay d T plus half a period for the hold, as T shrinks."""
    a = 2.0
    for d, T in ((19, 0.05), (99, 0.01)):
        k_max = L.largest_stable_gain(a, T, d)
        t_cont, _ = L.critical_delay(a, k_max)   # the continuous delay that is marginal at this gain
        assert t_cont == pytest.approx(d * T + T / 2, rel=0.02)


# --- time responses of the delayed loop ----------------------------------------------------------

def test_delayed_step_response_matches_pade_models_as_their_order_grows():
    t, x = L.delayed_step_response(2.0, 0.5, 1.0, 30.0, dt=0.01)
    errors = [np.max(np.abs(x - ct.forced_response(L.pade_closed_loop(2.0, 0.5, 1.0, m), t,
                                                   np.ones_like(t)).outputs)) for m in (2, 6, 10)]
    assert errors[0] > errors[1] > errors[2] and errors[2] < 3e-4, errors
    # without delay it is the ordinary closed loop K/(s^2 + a s + K)
    t, x = L.delayed_step_response(2.0, 0.5, 0.0, 20.0, dt=0.01)
    y = ct.forced_response(ct.feedback(L.open_loop(2.0, 0.5), 1), t, np.ones_like(t)).outputs
    np.testing.assert_allclose(x, y, atol=1e-9)


def test_delayed_step_response_converges_in_the_step_size():
    _, x1 = L.delayed_step_response(2.0, 0.5, 1.3, 20.0, dt=0.02)
    _, x2 = L.delayed_step_response(2.0, 0.5, 1.3, 20.0, dt=0.01)
    assert np.max(np.abs(x1 - x2[::2])) < 1e-7   # fourth order: halving dt changes the result very little


def test_growth_of_the_unstable_response_is_the_rightmost_root():
    """Past the critical delay the oscillation grows like exp(Re(s1) t), with period 2 pi / Im(s1)."""
    a, K, t0 = 2.0, 0.5, 10.0
    s1 = L.delay_roots(a, K, t0, n=1)[0]
    t, x = L.delayed_step_response(a, K, t0, 400.0, dt=0.05)
    late = t > 150.0   # the other roots (Re <= -0.11) have died out by then
    err = np.abs(x[late] - 1.0)
    tt = t[late]
    peaks = np.nonzero((err[1:-1] > err[:-2]) & (err[1:-1] >= err[2:]))[0] + 1
    rate = np.polyfit(tt[peaks], np.log(err[peaks]), 1)[0]
    assert rate == pytest.approx(s1.real, rel=0.02)
    half_period = np.mean(np.diff(tt[peaks]))   # |x - 1| peaks twice per period
    assert 2 * half_period == pytest.approx(2 * np.pi / abs(s1.imag), rel=0.02)


@pytest.mark.parametrize("a,t0", [(2.0, 1.0), (0.5, 0.2), (5.0, 3.0)])
def test_critical_gain_puts_the_rightmost_roots_on_the_imaginary_axis(a, t0):
    K = L.critical_gain(a, t0)
    r = L.delay_roots(a, K, t0, n=2)
    np.testing.assert_allclose(r.real, 0.0, atol=1e-9)
    assert L.rightmost_root_real_part(a, 0.95 * K, t0) < 0 < L.rightmost_root_real_part(a, 1.05 * K, t0)


@pytest.mark.parametrize("a,K,t0", [(2.0, 0.5, 1e-5), (2.0, 0.5, 1000.0), (2.0, 1e4, 0.01), (10.0, 1e-3, 3.0)])
def test_extreme_delays_and_gains(a, K, t0):
    """Very short delays push roots to Re s ~ -1e6; very long ones crowd them near the origin."""
    r = L.delay_roots(a, K, t0, n=12)
    assert r.size == 12 and np.all(relative_residual(r, a, K, t0) < 1e-11)
    # a box edge halfway between the 4th/5th or 6th/7th distinct real parts, chosen here
    k = 4 if r[3].real - r[4].real > 1e-9 else 6
    re_min = 0.5 * (r[k - 1].real + r[k].real)
    im_max = 1.05 * np.sqrt(K) * np.exp(-re_min * t0 / 2) + 1.0
    assert L.count_roots_in_box(a, K, t0, re_min, 10.0 + np.sqrt(K), im_max) == k
