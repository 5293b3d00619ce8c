"""course.models.frequency against python-control (margins, stability margin) and against a second simulator."""
import math

import control as ct
import numpy as np
import pytest

from course.models import frequency as fr
from course.models import latency as lat
from course.models.dc_motor import DCMotor

# loops with one gain crossover: the arm of chapter 4, a third pole, a phase margin near 0, a crossover
# far from 1 rad/s, coefficients that are not monic, and a motor position loop with a gain
LOOPS = {
    "arm a=2 K=0.5": ([0.5], [1, 2, 0]),
    "third pole": ([0.5], [1, 3, 2, 0]),
    "pm near 0": ([5.9], [1, 3, 2, 0]),
    "unstable": ([7.0], [1, 3, 2, 0]),
    "fast, not monic": ([3e4], [1e-3, 0.5, 30, 0]),
    "slow": ([2e-6], [1.0, 0.01, 0.0]),
}


def _motor_loop(kp=5.0):
    m = DCMotor(R=2.0, L=1e-3, Kt=0.05, J=1e-5, B=1e-6)
    G = m.position_tf()
    return kp * np.asarray(G.num[0][0], float), np.asarray(G.den[0][0], float)


LOOPS["motor"] = _motor_loop()


@pytest.mark.parametrize("name", list(LOOPS))
def test_loop_margins_match_control_margin(name):
    num, den = LOOPS[name]
    gm, pm, wpc, wgc = ct.margin(ct.tf(num, den))
    m = fr.loop_margins(num, den)
    assert m.gain_crossover == pytest.approx(wgc, rel=1e-7)
    assert m.phase_margin == pytest.approx(pm, rel=1e-7, abs=1e-7)
    if math.isfinite(gm):
        assert m.gain_margin == pytest.approx(gm, rel=1e-7)
        assert m.phase_crossover == pytest.approx(wpc, rel=1e-7)
    else:
        assert m.gain_margin == math.inf


@pytest.mark.parametrize("name", list(LOOPS))
def test_margins_from_arrays_close_to_exact(name):
    num, den = LOOPS[name]
    w = fr.frequency_grid(num, den, points_per_decade=400)
    m = fr.margins_from_response(w, fr.evaluate(num, den, w))
    exact = fr.loop_margins(num, den)
    assert m.gain_crossover == pytest.approx(exact.gain_crossover, rel=1e-4)
    assert m.phase_margin == pytest.approx(exact.phase_margin, abs=1e-2)


def test_chapter_numbers_three_ways():
    """Crossover, phase margin and critical delay of a = 2, K = 0.5: own code, control.margin, root tracking."""
    a, K = 2.0, 0.5
    m = fr.loop_margins([K], [1, a, 0])
    gm, pm, _, wgc = ct.margin(ct.tf([K], [1, a, 0]))
    t_closed, w_closed = lat.critical_delay(a, K)
    assert m.gain_crossover == pytest.approx(wgc, rel=1e-9) == pytest.approx(w_closed, rel=1e-9)
    assert m.phase_margin == pytest.approx(pm, rel=1e-9)
    assert m.delay_margin == pytest.approx(t_closed, rel=1e-9)
    # independent of the phase-margin formula: the delay where the rightmost root crosses the axis
    assert m.delay_margin == pytest.approx(lat.critical_delay_by_tracking(a, K), rel=1e-6)
    assert round(m.gain_crossover, 4) == 0.2481 and round(m.phase_margin, 2) == 82.93
    assert round(m.delay_margin, 3) == 5.834


def test_delay_margin_puts_nyquist_through_minus_one():
    num, den = [0.5], [1, 3, 2, 0]
    dm = fr.delay_margin(num, den)
    wc = fr.loop_margins(num, den).gain_crossover
    assert abs(complex(fr.evaluate(num, den, wc, dm)) + 1) < 1e-9
    assert fr.loop_margins(num, den, delay=dm).phase_margin == pytest.approx(0.0, abs=1e-7)


def test_sensitivity_peak_matches_stability_margins():
    for name in ("arm a=2 K=0.5", "third pole", "pm near 0", "motor"):
        num, den = LOOPS[name]
        _, _, sm, _, _, wms = ct.stability_margins(ct.tf(num, den))
        ms, w = fr.sensitivity_peak(num, den)
        assert ms == pytest.approx(1 / sm, rel=1e-5), name
        assert w == pytest.approx(wms, rel=1e-3), name


def test_complementary_peak_against_closed_loop():
    num, den = LOOPS["pm near 0"]
    mt, w = fr.sensitivity_peak(num, den, which="T")
    T = ct.feedback(ct.tf(num, den), 1)
    wg = np.linspace(0.9 * w, 1.1 * w, 20001)      # a sharp peak: search the closed loop finely near it
    assert mt == pytest.approx(np.abs(T(1j * wg)).max(), rel=1e-6)
    assert np.abs(T(1j * np.logspace(-2, 2, 2001))).max() <= mt * (1 + 1e-9)
    s, t = fr.sensitivity(2 + 1j), fr.complementary_sensitivity(2 + 1j)
    assert abs(s + t - 1) < 1e-15


@pytest.mark.parametrize("delay", [0.0, 0.05])
def test_lead_design_meets_target(delay):
    num, den = [4.0], [1, 2, 0]
    nc, dc = fr.lead_design(num, den, 55.0, 4.0, delay)
    L = ct.tf(nc, dc) * ct.tf(num, den)
    if delay == 0:
        _, pm, _, wgc = ct.margin(L)
    else:
        w = np.logspace(-1, 2, 3000)
        _, pm, _, wgc = ct.margin(ct.frd(L(1j * w) * np.exp(-1j * w * delay), w))
    assert wgc == pytest.approx(4.0, rel=1e-4)
    assert pm == pytest.approx(55.0, abs=1e-2)
    z, p = -np.roots(nc)[0], -np.roots(dc)[0]
    assert 0 < z < p and math.sqrt(z * p) == pytest.approx(4.0)


def test_lead_outside_range_is_refused():
    with pytest.raises(ValueError):
        fr.lead_parameters(95.0, 1.0)
    with pytest.raises(ValueError):
        fr.lead_design([0.5], [1, 2, 0], 10.0, 0.25)    # needs negative lead: a lag, not a lead


def test_lag_keeps_crossover_phase():
    n, d = fr.lag_compensator(10.0, 2.0)
    lag = complex(fr.evaluate(n, d, 2.0))
    # phase of (s + z)/(s + z/beta) at w_c = 10 z: atan(10) - atan(100), about -5.1 deg
    expected = math.degrees(math.atan(10.0)) - math.degrees(math.atan(100.0))
    assert math.degrees(np.angle(lag)) == pytest.approx(expected, abs=1e-9)
    assert abs(complex(fr.evaluate(n, d, 0.0)) - 10.0) < 1e-12


def test_delayed_step_against_latency_integrator():
    """Two simulators of the delayed arm loop: exponential first-order hold here, RK4 in course.models.latency."""
    a, K = 2.0, 0.5
    for t0 in (0.0, 1.0, 4.0):
        t, y = fr.delayed_step_response([K], [1, a, 0], t0, 40.0)
        tt, x = lat.delayed_step_response(a, K, t0, 40.0, dt=0.01)
        assert np.max(np.abs(np.interp(tt, t, y) - x)) < 1e-4, t0


def _step_by_step(num, den, delay, t_final, dt, blowup=1e6):
    """The recursion of fr.delayed_step_response one step at a time (exact exponentials, first-order hold)."""
    from scipy import linalg
    num, den = np.trim_zeros(np.asarray(num, float), "f"), np.trim_zeros(np.asarray(den, float), "f")
    n = den.size - 1
    A = np.zeros((n, n))
    A[0, :] = -den[1:] / den[0]
    A[1:, :-1] = np.eye(n - 1)
    B, C = np.eye(n)[0], np.zeros(n)
    C[n - num.size:] = num / den[0]
    N = int(math.ceil(delay / dt - 1e-9))
    dt = delay / N if N else dt
    steps = int(math.ceil(t_final / dt))
    M = np.zeros((n + 2, n + 2))
    M[:n, :n], M[:n, n], M[n, n + 1] = (A - (0 if N else np.outer(B, C))) * dt, B * dt, 1.0
    E = linalg.expm(M)
    y, e, x = np.full(steps + 1, np.nan), np.zeros(steps + 1), np.zeros(n)
    for k in range(steps + 1):
        y[k] = C @ x
        e[k] = 1.0 - y[k]
        if abs(y[k]) > blowup or k == steps:
            break
        if N == 0:
            x = E[:n, :n] @ x + E[:n, n]
        else:
            u0, u1 = (e[k - N], e[k + 1 - N]) if k >= N else (0.0, 0.0)
            x = E[:n, :n] @ x + E[:n, n] * u0 + E[:n, n + 1] * (u1 - u0)
    return y


@pytest.mark.parametrize("num, den, delay, t_final, dt", [
    ([0.5], [1, 2, 0], 1.0, 30.0, None),               # the arm: blocks of N = 100 steps
    ([0.5], [1, 3, 2, 0], 0.0, 40.0, None),            # no delay
    ([7.0], [1, 3, 2, 0], 0.0, 40.0, None),            # no delay, unstable: stops at the blow-up
    ([20.0], [1, 1, 0], 2.0, 100.0, None),             # delayed and unstable: stops at the blow-up
    ([2.0, 3.0], [1, 4, 1, 0], 0.3, 20.0, 0.3 / 700),  # N = 700 steps, longer than a block
    ([0.5], [1, 2, 0], 5.0, 3.0, None),                # the run ends before the delay does
])
def test_delayed_step_blocks_match_step_by_step(num, den, delay, t_final, dt):
    t, y = fr.delayed_step_response(num, den, delay, t_final, dt=dt)
    ref = _step_by_step(num, den, delay, t_final, t[1] - t[0])
    assert y.shape == ref.shape
    assert np.array_equal(np.isnan(y), np.isnan(ref))
    ok = ~np.isnan(ref)
    assert np.max(np.abs(y[ok] - ref[ok]) / np.maximum(1.0, np.abs(ref[ok]))) < 1e-9


def test_pointwise_response_is_evaluate():
    num, den = LOOPS["fast, not monic"]
    at = fr._pointwise(num, den, 0.002)
    w = np.logspace(-2, 5, 50)
    assert np.allclose([at(x) for x in w], fr.evaluate(num, den, w, 0.002), rtol=1e-13, atol=0.0)


def test_delayed_step_stability_follows_delay_margin():
    num, den = LOOPS["third pole"]
    dm = fr.delay_margin(num, den)
    _, y_in = fr.delayed_step_response(num, den, 0.8 * dm, 400.0)
    _, y_out = fr.delayed_step_response(num, den, 1.2 * dm, 400.0)
    assert abs(y_in[-1] - 1) < 0.02
    tail = y_out[~np.isnan(y_out)]
    assert np.nanmax(np.abs(tail[-len(tail) // 4:] - 1)) > np.nanmax(np.abs(tail[len(tail) // 4: len(tail) // 2] - 1))


def test_bad_input_is_refused():
    with pytest.raises(ValueError):
        fr.evaluate([0.0], [1, 2], 1.0)
    with pytest.raises(ValueError):
        fr.evaluate([1.0], [1, 2], 1.0, delay=-1.0)
    with pytest.raises(ValueError):
        fr.delayed_step_response([1, 0], [1, 1], 0.0, 1.0)
    with pytest.raises(ValueError):
        fr.margins_from_response([2.0, 1.0], [1.0, 0.5])


def test_phase_crossings_in_one_pass_match_level_by_level():
    """The -180 + 360 k crossings of a delayed loop (hundreds of levels), found in one pass, in the same order."""
    num, den = [3.0, 6.0], [1.0, 8.0, 2.0, 0.0]
    w = np.logspace(-2, 3, 20001)
    phase = fr.unwrapped_phase(fr.evaluate(num, den, w, 0.3))
    expected = [i for k in range(int(np.floor(phase.min() / 360.0)) - 1, int(np.ceil(phase.max() / 360.0)) + 1)
                for i in fr._bracket_crossings(w, phase - (-180.0 + 360.0 * k))]
    assert len(expected) > 40
    assert fr._phase_crossings(phase).tolist() == expected
    # a phase that lands exactly on a level counts once, as level by level
    flat = np.array([-90.0, -180.0, -180.0, -200.0, -540.0, -500.0])
    assert fr._phase_crossings(flat).tolist() == [i for k in (-1, 0) for i in fr._bracket_crossings(
        np.arange(1.0, 7.0), flat - (-180.0 + 360.0 * k))]
