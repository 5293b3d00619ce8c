"""The chapter 1 diagrams: the loop, the three rules, and each step of the tachometer-loop reduction."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams import closed_loop as d  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts) + " " + " ".join(a.get_title() for a in fig.axes)


def _renders(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    return buf.tell() > 1000


def test_feedback_loop_names_every_signal():
    fig = d.feedback_loop()
    assert isinstance(fig, Figure)
    text = _texts(fig)
    for needle in ("$R$", "$E$", "$C$", "$B$", "$G$", "$H$", "sensor", "comparator"):
        assert needle in text, needle
    assert _renders(fig)


def test_feedback_loop_takes_block_labels():
    text = _texts(d.feedback_loop(forward="K/(s(s+a))", feedback="1"))
    assert "$K/(s(s+a))$" in text and "$1$" in text
    plt.close("all")


def test_rules_show_each_rule_and_its_result():
    fig = d.reduction_rules()
    text = _texts(fig)
    for needle in ("series", "parallel", "feedback", "G_2\\,G_1", "G_1 + G_2", "1 + G\\,H"):
        assert needle in text, needle
    assert _renders(fig)


@pytest.mark.parametrize("step", [0, 1, 2, 3])
def test_each_reduction_step_is_drawn(step):
    fig = d.tachometer_reduction(step)
    text = _texts(fig)
    assert d.REDUCTION_STEPS[step] in text
    # what the step holds: the blocks still separate at that stage, and none of the later ones
    holds = {0: ["k_v$", "$A$", "\\dfrac{1}{Js + B}", "\\dfrac{1}{s}", "reduced next"],
             1: ["\\dfrac{A}{Js + B + A k_v}", "\\dfrac{1}{s}", "reduced next"],
             2: ["\\dfrac{A}{s\\,(Js + B + A k_v)}", "reduced next"],
             3: ["\\dfrac{A}{Js^2 + (B + A k_v)\\,s + A}"]}[step]
    for needle in holds:
        assert needle in text, (step, needle)
    if step == 3:
        assert "reduced next" not in text
    assert _renders(fig)


def test_reduction_steps_agree_with_sympy():
    """The formulas printed in the diagrams are the reductions the chapter computes."""
    import sympy as sp
    A, J, B, kv, s = sp.symbols("A J B k_v s", positive=True)
    inner = sp.cancel((A / (J * s + B)) / (1 + A / (J * s + B) * kv))
    series = sp.cancel(inner / s)
    outer = sp.cancel(series / (1 + series))
    assert sp.simplify(inner - A / (J * s + B + A * kv)) == 0
    assert sp.simplify(series - A / (s * (J * s + B + A * kv))) == 0
    assert sp.simplify(outer - A / (J * s**2 + (B + A * kv) * s + A)) == 0


@pytest.mark.parametrize("bad", [-1, 4, "1"])
def test_unknown_step_is_refused(bad):
    with pytest.raises(ValueError, match="step must be"):
        d.tachometer_reduction(bad)
