"""The observer-loop diagram of chapter 11 is built, labelled and rendered."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams.observer import observer_loop  # noqa: E402


def test_plant_observer_and_feedback_are_labelled():
    fig = observer_loop()
    assert isinstance(fig, Figure)
    text = " ".join(t.get_text() for t in fig.axes[0].texts)
    for label in ("plant", "sensor", "observer", "$L$", "$-K$", "$y$", r"$\hat x$", r"$C\hat x$", r"\theta"):
        assert label in text, label
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    assert buf.tell() > 1000


def test_the_measured_signal_is_named_by_the_caller():
    fig = observer_loop(measured="q")
    text = " ".join(t.get_text() for t in fig.axes[0].texts)
    assert "($q$)" in text and r"\theta" not in text
    plt.close(fig)
