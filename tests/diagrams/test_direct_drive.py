"""The chapter 2 diagram: the arm in its position loop, with and without printed values."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams.direct_drive import arm_loop  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts) + " " + " ".join(a.get_title() for a in fig.axes)


def _renders(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    return buf.tell() > 1000


def test_parts_of_the_loop():
    fig = arm_loop()
    assert isinstance(fig, Figure)
    text = _texts(fig)
    for needle in ("amplifier", r"\tau = A\,e", "rotor + link", "viscous load", "position sensor", "$H = 1$",
                   r"\theta_{ref}", r"\theta_{act}"):
        assert needle in text, needle
    assert " = 2 " not in text                    # no values asked, none printed
    assert _renders(fig)


def test_values_are_printed():
    text = _texts(arm_loop({"A": 2.0, "J": 0.5, "B": 0.6}))
    for needle in ("= 2 N m/rad", "= 0.5 kg m²", "= 0.6 N m s/rad"):
        assert needle in text, needle
    plt.close("all")
