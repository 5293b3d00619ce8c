"""The chapter 6 diagrams: the motor circuit and the gear pair."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams import actuators as d  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts) + " " + " ".join(a.get_title() for a in fig.axes)


def _renders(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    return buf.tell() > 1000


def test_motor_circuit():
    fig = d.motor_circuit()
    assert isinstance(fig, Figure)
    text = _texts(fig)
    for needle in ("$V$", "$R$", "$L$", "back-emf", r"K_b\,\omega", r"\tau = K_t\,I", "rotor $J$", "$I$"):
        assert needle in text, needle
    assert len(fig.axes[0].lines) > 5               # the circuit's wires and elements were drawn
    assert _renders(fig)


@pytest.mark.parametrize("reduction", [2.0, 3, 5.5])
def test_gearbox(reduction):
    fig = d.gearbox(reduction)
    text = _texts(fig)
    for needle in ("motor", "$r_M$", "$r_L$", r"\theta_L = \eta\,\theta_M", r"\tau_{in}/\eta", "J_M + \\eta^2 J_L",
                   "J_L + J_M/\\eta^2", f"drawn {reduction:g}:1"):
        assert needle in text, needle
    assert _renders(fig)


@pytest.mark.parametrize("bad", [1.0, 0.5, -2])
def test_gearbox_refuses_a_step_up(bad):
    with pytest.raises(ValueError, match="greater than 1"):
        d.gearbox(bad)
