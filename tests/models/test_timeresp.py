"""course.models.timeresp.TimeResponse, and the rule that every time response of the models is one."""
import copy
import math
import pickle

import numpy as np
import pytest

from course.examples.tendon import lyapunov_along_held_loop
from course.models import frequency, jitter, observer, pid
from course.models import latency as lat
from course.models import tendon_finger as tf
from course.models.direct_drive import DirectDriveArm
from course.models.flexible_joint import TABLE_13_1_Q, FlexibleJoint, MassSpringDamper
from course.models.timeresp import TimeResponse

T = np.linspace(0.0, 2.0, 5)


def _response():
    return TimeResponse(T, np.sin(T), x=np.column_stack([np.sin(T), np.cos(T)]), u=-T,
                        signals={"theta": np.sin(T), "xhat": np.zeros((5, 2))})


def test_unpacks_as_time_and_output():
    resp = _response()
    t, y = resp
    assert t is resp.t and y is resp.y
    assert len(resp) == 2 and resp[0] is resp.t and resp[1] is resp.y and resp[-1] is resp.y
    with pytest.raises(ValueError, match="expected 3, got 2"):    # an old three-way unpacking fails loudly
        t, y, x = resp
    with pytest.raises(IndexError):
        resp[2]


def test_signals_are_attributes():
    resp = _response()
    np.testing.assert_array_equal(resp.x[:, 1], np.cos(T))
    np.testing.assert_array_equal(resp.u, -T)
    np.testing.assert_array_equal(resp.theta, np.sin(T))
    assert resp.xhat.shape == (5, 2)
    assert sorted(resp.signals) == ["theta", "xhat"] and {"theta", "xhat"} <= set(dir(resp))
    with pytest.raises(AttributeError, match="no signal 'q'.*theta, xhat"):
        resp.q
    plain = TimeResponse(T, T)
    assert plain.x is None and plain.u is None and plain.signals == {}
    with pytest.raises(AttributeError, match="named signals: none"):
        plain.theta


def test_cannot_be_changed():
    resp = _response()
    with pytest.raises(AttributeError, match="cannot be changed"):
        resp.y = T
    with pytest.raises(AttributeError, match="cannot be changed"):
        resp.theta = T
    resp.signals["theta"] = None                    # a copy: the response keeps its signal
    assert resp.theta is not None


def test_repr_is_one_short_line():
    text = repr(_response())
    assert text == "TimeResponse(5 samples, t 0..2 s; y (5,), x (5, 2), u (5,); signals: theta, xhat)"
    assert repr(TimeResponse([], [])) == "TimeResponse(0 samples, no time points; y (0,))"


def test_copies_and_pickles():
    resp = _response()
    for other in (copy.deepcopy(resp), pickle.loads(pickle.dumps(resp))):
        assert isinstance(other, TimeResponse)
        np.testing.assert_array_equal(other.xhat, resp.xhat)
        np.testing.assert_array_equal(other.u, resp.u)


@pytest.mark.parametrize("kwargs, message", [
    ({"t": np.zeros((2, 2)), "y": np.zeros(2)}, "t must be one-dimensional"),
    ({"t": T, "y": np.zeros(4)}, "signal 'y' must have one row per time point"),
    ({"t": T, "y": T, "x": np.zeros((4, 2))}, "signal 'x' must have one row per time point"),
    ({"t": T, "y": T, "u": 1.0}, "signal 'u' must have one row per time point"),
    ({"t": T, "y": T, "signals": {"theta": np.zeros(3)}}, "signal 'theta' must have one row"),
    ({"t": T, "y": T, "signals": {"x": T}}, "signal name 'x' is not allowed"),
    ({"t": T, "y": T, "signals": {"_private": T}}, "signal name '_private' is not allowed"),
    ({"t": T, "y": T, "signals": {"not a name": T}}, "not allowed"),
])
def test_bad_signals_fail_loudly(kwargs, message):
    with pytest.raises(ValueError, match=message):
        TimeResponse(**kwargs)


# --- the rule: every time response of course.models is a TimeResponse (listed by hand) ------------------------

def _finger_run(mode):
    fg = tf.default_finger()
    Kp, Kd = tf.force_gains_for_bandwidth(fg, 300.0)
    ctrl = tf.FingerController(fg, Kp, Kd)
    reference = (lambda t: np.array([25.0, 25.0])) if mode == "force" else (lambda t: np.zeros(fg.n))
    return tf.simulate(ctrl, 0.004, reference, mode=mode, link_locked=mode == "force")


def _joint():
    joint = FlexibleJoint.table_12_1()
    return joint, joint.lqr_gains(TABLE_13_1_Q, 1.0)


def _pid_run():
    arm = pid.PendulumArm(0.05, 0.1, 0.5)
    p = dict(pid.gains_for_poles(arm, 0.5, [-8, -8, -8]).as_dict(), Ts=0.01, u_max=math.inf, Tt=1.0)
    return pid.simulate_pid(arm, p, 0.5, 0.1)


A2, B2, C2 = [[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]]

TIME_RESPONSES = {
    # name: (call, names of the signals beyond t and y that it must carry)
    "direct_drive.DirectDriveArm.step_response": (lambda: DirectDriveArm(1.0, 1.0, 2.0).step_response(5.0, n=11), ()),
    "frequency.delayed_step_response": (lambda: frequency.delayed_step_response([0.5], [1, 2, 0], 1.0, 5.0), ()),
    "latency.delayed_step_response": (lambda: lat.delayed_step_response(2.0, 0.5, 1.0, 2.0), ("x",)),
    "jitter.jittered_step_response": (lambda: jitter.jittered_step_response(2.0, 0.5, 0.1, [0.05] * 5), ("theta",)),
    "pid.simulate_pid": (_pid_run, ("u", "theta")),
    "flexible_joint.MassSpringDamper.initial_response":
        (lambda: MassSpringDamper().initial_response([2.0, 0.0], [1.0, 0.0], T), ("x", "u")),
    "flexible_joint.FlexibleJoint.setpoint_response":
        (lambda: _joint()[0].setpoint_response(_joint()[1], 1.0, T), ("x", "u")),
    "observer.simulate_output_feedback":
        (lambda: observer.simulate_output_feedback(A2, B2, C2, [1.0, 2.0], [4.0, 4.0], [1.0, 0.0], [0.0, 0.0], T),
         ("x", "u", "xhat")),
    "tendon_finger.simulate (position)":
        (lambda: _finger_run("position"), ("x", "u", "theta", "q", "theta_dot", "q_dot", "tau", "force", "reference")),
    "tendon_finger.simulate (force)": (lambda: _finger_run("force"), ("x", "u", "force", "tau")),
    "examples.tendon.lyapunov_along_held_loop": (lambda: lyapunov_along_held_loop(t_final=0.002), ("x", "V")),
}


@pytest.mark.parametrize("name", TIME_RESPONSES)
def test_every_time_response_of_the_models_is_a_TimeResponse(name):
    call, names = TIME_RESPONSES[name]
    resp = call()
    assert isinstance(resp, TimeResponse), f"{name} returned {type(resp).__name__}"
    t, y = resp
    assert t.ndim == 1 and t.size > 1 and np.all(np.diff(t) > 0)
    assert y.shape[0] == t.size
    for signal in names:
        value = getattr(resp, signal)
        assert value is not None and np.shape(value)[0] == t.size, f"{name}: {signal}"


def test_the_named_signals_say_what_they_hold():
    # a few identities that pin each output to the right signal (not, say, the state's wrong column)
    joint, K = _joint()
    resp = joint.setpoint_response(K, 1.0, T)
    np.testing.assert_array_equal(resp.y, resp.x[:, 0])                       # the link angle q
    np.testing.assert_allclose(resp.u, -(resp.x - [1.0, 0.0, 1.0, 0.0]) @ K, rtol=1e-9, atol=1e-12)
    obs = observer.simulate_output_feedback(A2, B2, C2, [1.0, 2.0], [4.0, 4.0], [1.0, 0.0], [0.0, 0.0], T)
    np.testing.assert_allclose(obs.y, obs.x[:, 0])                            # y = C x with C = [1, 0]
    np.testing.assert_allclose(obs.u, -obs.xhat @ [1.0, 2.0])                 # u = -K xhat
    run = _finger_run("position")
    np.testing.assert_array_equal(run.y, run.q)
    np.testing.assert_array_equal(run.u, run.tau)
    np.testing.assert_array_equal(_finger_run("force").y, _finger_run("force").force)
    t, x = lat.delayed_step_response(2.0, 0.5, 0.5, 2.0)
    speed = lat.delayed_step_response(2.0, 0.5, 0.5, 2.0).x[:, 1]
    # the second column is the rate: central differences of the angle agree to 1 % of its peak
    np.testing.assert_allclose(np.gradient(x, t)[1:-1], speed[1:-1], atol=1e-2 * np.abs(speed).max())


def _documented_time_responses():
    """Every public function or method of course.models and course.examples whose Returns is a TimeResponse."""
    import importlib
    import inspect
    import pkgutil

    import course.examples
    import course.models
    found = set()
    for info in [*pkgutil.walk_packages(course.models.__path__, "course.models."),
                 *pkgutil.walk_packages(course.examples.__path__, "course.examples.")]:
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != info.name:
                continue
            members = [(name, obj)]
            if inspect.isclass(obj):
                members = [(f"{name}.{m}", f) for m, f in vars(obj).items() if not m.startswith("_") and callable(f)]
            for qual, func in members:
                doc = inspect.getdoc(func) or ""
                returns = doc.split("Returns\n-------\n", 1)[1:] if "Returns\n-------\n" in doc else []
                if returns and returns[0].lstrip().startswith("TimeResponse"):
                    found.add(f"{info.name.removeprefix('course.models.').removeprefix('course.')}.{qual}")
    return found


def test_the_list_above_is_every_documented_time_response():
    # a new simulation that documents a TimeResponse must be added to TIME_RESPONSES (and so be tested)
    listed = {name.split(" ")[0] for name in TIME_RESPONSES}
    found = {name.replace("latency.response.", "latency.").replace("tendon_finger.simulate.simulate",
                                                                   "tendon_finger.simulate")
             .replace("flexible_joint.joint.", "flexible_joint.").replace("flexible_joint.mass_spring.",
                                                                          "flexible_joint.")
             for name in _documented_time_responses()}
    assert found == listed
