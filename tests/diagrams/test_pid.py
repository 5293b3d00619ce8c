"""The chapter 7 diagram is built for each anti-windup scheme, carries the labels the text uses, and renders."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams import pid as d  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts) + " " + fig.axes[0].get_title()


@pytest.mark.parametrize("scheme, needles", [
    ("back-calculation", ["K_p", "K_i", "T_f", "u_{max}", r"\tau_d", "(u - v)/T_t", "1/T_t", "back-calculation"]),
    ("clamping", ["K_p", "stop integrating", "clamping"]),
    ("none", ["winds up", "without anti-windup"]),
])
def test_pid_loop_labels_and_renders(scheme, needles):
    fig = d.pid_loop(scheme)
    assert isinstance(fig, Figure)
    text = _texts(fig)
    missing = [n for n in needles if n not in text]
    assert not missing, missing
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    assert buf.tell() > 1000


def test_unknown_scheme_is_refused():
    with pytest.raises(ValueError, match="anti_windup"):
        d.pid_loop("magic")
