"""The chapter 8 diagrams are built, carry the labels the chapter's text refers to, and render."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams import tendon_finger as d  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts) + " " + fig.axes[0].get_title()


def _renders(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    return buf.tell() > 1000


@pytest.mark.parametrize("build, needles", [
    (d.tendon_routing, ["tendon 1", "tendon 2", "motor 1", "motor 2", "$q$", "P^T f_t", "pretension"]),
    (d.force_loop, ["motor", "tendon", "joint clamped", "force law", r"\theta_{des}"]),
    (d.virtual_impedance, ["target", "K_{p,imp}", "K_{d,imp}", "link $M$", r"\tau_{des}"]),
    (d.two_time_scale_loops, ["impedance law", "tendon forces", "force law", "motors + tendons", "link",
                              "fast loop", "slow loop", r"\tau_{des}", "f_{des}"]),
])
def test_diagram_has_its_parts(build, needles):
    fig = build()
    assert isinstance(fig, Figure)
    text = _texts(fig)
    missing = [n for n in needles if n not in text]
    assert not missing, f"{build.__name__} lacks {missing}"
    assert len(fig.axes[0].patches) >= 2          # blocks, pulleys: something is drawn besides text
    assert _renders(fig)


def test_routing_takes_a_radius_label():
    fig = d.tendon_routing(radius_label="r = 5 mm")
    assert "r = 5 mm" in _texts(fig)
    plt.close(fig)
