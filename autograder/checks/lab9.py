"""Checks of lab 9, "Integral action, anti-windup and PID": expected values come from course.models.pid.

Input design (every check draws its values from its own per-student stream, ``rng``):

* The arm: ``J`` from 0.02 to 0.2 kg m^2 (log-uniform, never 1), ``B = J x (0.5 .. 3)`` N m s/rad,
  ``mgl`` from 0.3 to 1.5 N m; a reference ``r`` from 0.5 to 1.3 rad (the load needs a holding torque).
* Gains are never 1: they come from pole placement on the arm linearised at ``r`` (poles
  ``-w, -1.25 w, -1.5 w`` and a filter pole ``-6 w``, ``w`` from 6 to 9 rad/s), so ``Kp``, ``Ki``,
  ``Kd`` and ``Tf`` all differ from 1 and from each other.
* Fixed edge cases every student gets (values still drawn): a torque limit that binds hard (``u_max`` is
  1.3 to 1.6 times the holding torque, while ``Kp r`` is more than 1.5 times ``u_max``: a draw whose gains
  miss that is drawn again, so the output saturates at the start of every step); a disturbance torque of
  25 to 50 % of ``mgl`` opposing the motor; an unfiltered derivative (``Tf = 0``); in the hidden checks no
  limit at all (``u_max = inf``), a negative reference, and for the poles an arm held above the
  horizontal (``r > pi/2``: negative stiffness) and one hanging at ``r = 0``.
* The discrete PID is compared sample by sample with the reference on a scripted measurement (so every
  term of the update is tested), then run in the simulator: overshoot, 2 % settling time and
  steady-state error (before and after the disturbance) are measured on the simulated response and
  compared with limits derived from the reference controller on the same arm.
"""
import functools
import math

import numpy as np

from autograder.framework import check, expect_close, expect_true, fail
from course.models import pid as ref
from course.models.direct_drive import step_metrics
from sim import run
from sim.pendulum_arm import PendulumArmScene, PIDController, step_at

LAB = "lab9"

#: What the graded functions may not call (enforced while each one runs, see autograder.rules); the lab
#: text states the rules where the tasks are set: the PID update and the polynomial are the student's own.
FORBIDDEN_CALLS = {
    "*": ("course.models", "sim.pendulum_arm", "sim.controllers"),
    "closed_loop_poles": ("control.feedback", "control.TransferFunction.feedback", "control.StateSpace.feedback",
                          "control.poles", "control.TransferFunction.poles", "control.StateSpace.poles",
                          "control.damp"),
}

#: Control period of the lab (s) and the simulator's physics step (s). The physics step is the control
#: period (the scene integrates it in two pymunk sub-steps of 5 ms; a step of 2 ms cost five times the
#: physics). Reference and student run in the same simulator, so the limits move with it: over 300 tasks
#: the reference's overshoot moved by 0.004 % points (median; at most 0.25: the record is sampled every
#: 10 ms) and its settling time by 1 ms (median; 99 % within 25 ms, once 0.23 s where the peak sat at the
#: 2 % band's edge); over 160 ids the 7 PID mutants, 2 alternatives and the reference kept all 3,200
#: verdicts of the two simulator checks but one, a mutant right at its settling limit, now caught.
TS = 0.01
DT = TS
#: Length of the step phase of the simulated run (s); the disturbance comes on at its end.
PHASE = 2.0
#: Length of the disturbance phase (s). 1.5 s, not 2: over 886 tasks (443 ids, both simulator checks) the
#: reference's error 1.5 s after the disturbance is at most 0.24 mrad (median 0.01), well inside SS_TOL, so
#: every limit is what it was with 2 s, and the 7 PID mutants, 2 alternatives and the reference kept every
#: one of their 8,860 verdicts (at 1.25 s the reference itself was up to 1.6 mrad away: too short).
DISTURBED = 1.5
#: Steady-state error allowed at the end of each phase (rad).
SS_TOL = 2e-3


# ---------------------------------------------------------------------------------------------
# random inputs
# ---------------------------------------------------------------------------------------------

def arm_and_task(rng, negative=False):
    """A seeded arm, reference, torque limit, disturbance and PID parameters (see the input design).

    About one draw in twenty gives gains so low that ``Kp r`` hardly reaches ``u_max`` (the output would not
    saturate and the anti-windup would go untested); such a draw is replaced by the next one from ``rng``.
    """
    for _ in range(200):
        task = _draw_task(rng, negative)
        if abs(task["params"]["Kp"] * task["r"]) > 1.5 * task["params"]["u_max"]:
            return task
    raise RuntimeError("lab9: 200 draws without a binding torque limit; the input design is broken")


def _draw_task(rng, negative):
    J = round(float(10 ** rng.uniform(math.log10(0.02), math.log10(0.2))), 4)
    B = round(J * float(rng.uniform(0.5, 3.0)), 4)
    mgl = round(float(rng.uniform(0.3, 1.5)), 3)
    r = round(float(rng.uniform(0.5, 1.3)), 3)
    tau_d = round(float(rng.uniform(0.25, 0.5)) * mgl, 3)
    if negative:
        r = -r
    tau_d = -math.copysign(tau_d, r)                  # against the motor: more holding torque needed
    hold = abs(mgl * math.sin(r)) + abs(tau_d)
    u_max = round(hold * float(rng.uniform(1.3, 1.6)), 3)
    w = float(rng.uniform(6.0, 9.0))
    arm = ref.PendulumArm(J, B, mgl)
    gains = ref.gains_for_poles(arm, r, [-w, -1.25 * w, -1.5 * w, -6.0 * w])
    params = {k: round(v, 6) for k, v in gains.as_dict().items()}
    params.update(Ts=TS, u_max=u_max, Tt=round(float(rng.uniform(0.03, 0.1)), 3))
    return {"arm": {"J": J, "B": B, "mgl": mgl}, "r": r, "tau_d": tau_d, "params": params}


def _model(arm):
    return ref.PendulumArm(arm["J"], arm["B"], arm["mgl"])


# ---------------------------------------------------------------------------------------------
# the student's step, wrapped so that a wrong shape fails with a message (not a crash)
# ---------------------------------------------------------------------------------------------

def _student_step(student):
    def step(params, state, r, y):
        out = student.call("pid_step", params, state, r, y)
        if not (isinstance(out, (tuple, list)) and len(out) == 2):
            fail(f"pid_step must return a pair (u, state), got {out!r}", function="pid_step")
        u = out[0]
        if isinstance(u, np.ndarray) and u.size == 1:
            u = u.reshape(())[()]
        if not (isinstance(u, (int, float, np.integer, np.floating)) and math.isfinite(float(u))):
            fail(f"pid_step must return a finite torque u (a float), got {u!r}", function="pid_step",
                 inputs={"params": params, "r": r, "y": y})
        return float(u), out[1]
    return step


# ---------------------------------------------------------------------------------------------
# A. the discrete PID, sample by sample
# ---------------------------------------------------------------------------------------------

def _measurement(rng, r, n):
    """A measurement that rises toward r with an overshoot and noise: every term of the update moves."""
    k = np.arange(n)
    y = r * (1 - np.exp(-k / 12.0) * np.cos(k / 7.0)) + rng.normal(0.0, 0.01 * abs(r), n)
    return [round(float(v), 6) for v in y]


_HINTS = {
    0: "The first call has no previous measurement: take y_prev = y (no derivative kick), I = 0 and D = 0.",
    1: "From the second call on the derivative acts: D = (Tf D_prev - Kd (y - y_prev)) / (Tf + Ts), on the "
       "measurement y, not on the error.",
}


def _check_sequence(student, params, r, y, label):
    step = _student_step(student)
    state_got, state_ref = None, None
    for k, yk in enumerate(y):
        u, state_got = step(params, state_got, r, yk)
        u_ref, state_ref = ref.pid_step(params, state_ref, r, yk)
        if not math.isclose(u, u_ref, rel_tol=1e-7, abs_tol=1e-9):
            hint = _HINTS.get(k, "Check the integral update: I <- I + Ts (Ki e + (u - v)/Tt), after u is computed "
                                 "from the limited v = P + I + D, and that |u| <= u_max.")
            expect_close(u, u_ref, rtol=1e-7, atol=1e-9, function="pid_step",
                         what=f"u at sample {k} of a scripted run ({label}; the states your function returned were "
                              "passed back unchanged)",
                         inputs={"params": params, "r": r, "y[0..k]": y[:k + 1]}, hint=hint)


def _check_pid_sequences(student, rng, hidden):
    task = arm_and_task(rng, negative=hidden)
    r, p = task["r"], task["params"]
    cases = [(p, "limit binding, filtered derivative"), (dict(p, Tf=0.0), "unfiltered derivative (Tf = 0)")]
    if hidden:
        cases.append((dict(p, u_max=math.inf), "no torque limit (u_max = inf)"))
        cases.append((dict(p, u_max=round(0.3 * p["u_max"], 4), Tt=round(2 * p["Tt"], 4)),
                      "a limit below the holding torque: the output never leaves it"))
    for params, label in cases:
        _check_sequence(student, params, r, _measurement(rng, r, 40), label)


@check("pid_step", points=3)
def test_pid_step_public(student, rng):
    _check_pid_sequences(student, rng, hidden=False)


@check("pid_step", points=3, hidden=True)
def test_pid_step_hidden(student, rng):
    _check_pid_sequences(student, rng, hidden=True)


# ---------------------------------------------------------------------------------------------
# B. the discrete PID in the simulator: step with a hard limit, then a disturbance
# ---------------------------------------------------------------------------------------------

def simulate(task, step):
    """Run the step (0 -> r) and the disturbance phase in the simulator; return (time, theta, torques)."""
    arm, p = task["arm"], task["params"]
    scene = PendulumArmScene(arm["J"], arm["B"], arm["mgl"], max_torque=p["u_max"])
    ctrl = PIDController(p, task["r"], TS, step=step)
    rec = run(scene, ctrl, PHASE + DISTURBED, dt=DT, control_period=int(round(TS / DT)),
              events=step_at(PHASE, DT, "disturbance", disturbance=task["tau_d"]))
    u = np.array([row[3] for row in ctrl.log])
    return rec.time, rec.actual[:, 0], u


def response_figures(task, t, theta):
    """Overshoot and settling of the step phase, and the errors at the end of both phases."""
    r = task["r"]
    first = t < PHASE - 1e-9
    m = step_metrics(t[first], np.sign(r) * theta[first], final_value=abs(r))
    end1 = np.flatnonzero(first)[-1]
    return {"overshoot": m.overshoot, "settling_time": m.settling_time,
            "error_before": float(r - theta[end1]), "error_after": float(r - theta[-1])}


def limits(task):
    """The limits a correct PID meets on this arm: the reference controller's figures with a margin."""
    return dict(_limits(_task_key(task)))


def _task_key(task):
    arm, p = task["arm"], task["params"]
    return (tuple(sorted(arm.items())), task["r"], task["tau_d"], tuple(sorted(p.items())), DT, PHASE, DISTURBED)


@functools.lru_cache(maxsize=64)
def _limits(key):
    """Limits of one task, cached: they depend on the task only (the same student graded again, course check)."""
    arm, r, tau_d, params = key[:4]
    task = {"arm": dict(arm), "r": r, "tau_d": tau_d, "params": dict(params)}
    t, theta, _ = simulate(task, ref.pid_step)
    fig = response_figures(task, t, theta)
    # a slow, saturated arm may still be SS_TOL away at the end of a phase with the reference itself
    # (1 id in 1,000 in the reference sweep): the error limit is then twice the reference's own
    return tuple({"overshoot": fig["overshoot"] + 2.0, "settling_time": 1.1 * fig["settling_time"] + 2 * TS,
                  "error": max(SS_TOL, 2.0 * abs(fig["error_before"]), 2.0 * abs(fig["error_after"]))}.items())


def _check_simulated(student, rng, hidden):
    task = arm_and_task(rng, negative=hidden)
    lim = limits(task)
    p = task["params"]
    what = (f"your pid_step in the simulator (arm {task['arm']}, step 0 -> {task['r']} rad with |u| <= "
            f"{p['u_max']} N m, then a disturbance of {task['tau_d']} N m at t = {PHASE:g} s; gains {p})")
    student_step = _student_step(student)

    def step(params, state, r, y):
        # a torque beyond the limit fails the check whatever follows: the run stops at the first one
        u, state = student_step(params, state, r, y)
        expect_true(abs(u) <= p["u_max"] * (1 + 1e-9),
                    f"the torque reached {u:.4g} N m, beyond the limit u_max: return the limited u",
                    what=what, function="pid_step")
        return u, state

    t, theta, _ = simulate(task, step)
    if not np.all(np.isfinite(theta)):
        fail("the simulation blew up: look for a sign error", what=what, function="pid_step")
    fig = response_figures(task, t, theta)
    expect_true(abs(fig["error_before"]) <= lim["error"] and abs(fig["error_after"]) <= lim["error"],
                f"the error was {fig['error_before']:.3g} rad at t = {PHASE:g} s and {fig['error_after']:.3g} rad at "
                f"t = {PHASE + DISTURBED:g} s (allowed here: {lim['error']:.3g} rad); integral action removes the "
                "error the load and the disturbance leave", what=what, function="pid_step")
    expect_true(fig["overshoot"] <= lim["overshoot"],
                f"the step overshot by {fig['overshoot']:.2f} % (allowed here: {lim['overshoot']:.2f} %); a large "
                "overshoot after a saturated rise is integrator windup: check the back-calculation term",
                what=what, function="pid_step")
    expect_true(fig["settling_time"] <= lim["settling_time"],
                f"the step settled (2 %) after {fig['settling_time']:.3f} s (allowed here: {lim['settling_time']:.3f} s)",
                what=what, function="pid_step")


@check("pid_step", points=3)
def test_pid_in_simulator_public(student, rng):
    _check_simulated(student, rng, hidden=False)


@check("pid_step", points=3, hidden=True)
def test_pid_in_simulator_hidden(student, rng):
    _check_simulated(student, rng, hidden=True)


# ---------------------------------------------------------------------------------------------
# C. closed-loop poles of the linearised PID loop
# ---------------------------------------------------------------------------------------------

def _pole_cases(rng, hidden):
    cases = []
    for i in range(4 if hidden else 2):
        task = arm_and_task(rng)
        gains = {k: task["params"][k] for k in ("Kp", "Ki", "Kd", "Tf")}
        cases.append((task["arm"], task["r"], gains))
    arm, r, gains = cases[0]
    cases.append((arm, r, dict(gains, Tf=0.0)))                               # three poles
    if hidden:
        cases.append((arm, round(float(rng.uniform(2.0, 2.8)), 3), gains))    # above the horizontal: k < 0
        cases.append((arm, 0.0, gains))                                       # hanging straight down
    return cases


def _check_poles(student, rng, hidden):
    for arm, r, gains in _pole_cases(rng, hidden):
        got = student.call("closed_loop_poles", arm, r, gains)
        expected = ref.closed_loop_poles(_model(arm), r, ref.PIDGains(**gains))
        expect_close(got, expected, rtol=1e-6, atol=1e-8, sort="complex", function="closed_loop_poles",
                     what=f"{len(expected)} closed-loop poles (rad/s, any order)",
                     inputs={"arm": arm, "r": r, "gains": gains},
                     hint="The linearised stiffness is k = mgl cos r; with the filter the polynomial has degree 4, "
                          "without it (Tf = 0) degree 3.")


@check("closed_loop_poles", points=2)
def test_closed_loop_poles_public(student, rng):
    _check_poles(student, rng, hidden=False)


@check("closed_loop_poles", points=3, hidden=True)
def test_closed_loop_poles_hidden(student, rng):
    _check_poles(student, rng, hidden=True)
