"""The chapter 5 loop diagram is built, carries its signals and renders."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams.frequency import loop_with_disturbance_and_noise  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for t in fig.axes[0].texts)


def test_signals_and_blocks_are_labelled():
    fig = loop_with_disturbance_and_noise()
    assert isinstance(fig, Figure)
    text = _texts(fig)
    for label in ("$r$", "$e$", "$u$", "$y$", "disturbance $d$", "sensor noise $n$", "$C(s)$", "$P(s)$",
                  "e^{-s t_0}", "S\\,d", "T\\,n"):
        assert label in text, label
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    assert buf.tell() > 1000


def test_without_delay_block():
    fig = loop_with_disturbance_and_noise(controller="K_p", plant=r"\frac{K}{s(s+a)}", delay=False)
    text = _texts(fig)
    assert "e^{-s t_0}" not in text and "$K_p$" in text
    plt.close(fig)
