"""The chapter 4 diagrams: the delayed loop and the sampled loop with its hold and computation delay."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams import latency as d  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts) + " " + " ".join(a.get_title() for a in fig.axes)


def _renders(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    return buf.tell() > 1000


def test_delayed_loop():
    fig = d.delayed_loop()
    assert isinstance(fig, Figure)
    text = _texts(fig)
    for needle in ("e^{-s t_0}", r"\dfrac{K}{s\,(s + a)}", "e(t - t_0)", "latency"):
        assert needle in text, needle
    assert _renders(fig)


@pytest.mark.parametrize("d_samples, block", [("d", "$z^{-d}$"), (2, "$z^{-2}$")])
def test_sampled_loop(d_samples, block):
    fig = d.sampled_loop(d_samples)
    text = _texts(fig)
    for needle in (block, "$T$", "hold", "zero-order", "$e_k$", "$u(t)$", "the computer", r"\mathcal{Z}"):
        assert needle in text, needle
    assert _renders(fig)
