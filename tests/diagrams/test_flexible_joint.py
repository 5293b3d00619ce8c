"""The two-mass flexible-joint diagram of chapters 9-10 is built, labelled and rendered."""
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams.flexible_joint import two_mass_joint  # noqa: E402
from course.models.flexible_joint import TABLE_12_1  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for t in fig.axes[0].texts)


def test_symbols_without_values():
    fig = two_mass_joint()
    assert isinstance(fig, Figure)
    text = _texts(fig)
    for sym in ("$b$", "$m$", "$k$", "$d_q$", r"$d_\theta$", r"$\theta$", "$q$", "motor torque $u$"):
        assert sym in text, sym
    labels = [t.get_text() for t in fig.axes[0].texts if "ddot" not in t.get_text()]   # all but the equations
    assert not any(" = " in t for t in labels)          # no values asked, none printed
    plt.close(fig)


def test_values_are_printed_from_the_table():
    fig = two_mass_joint(TABLE_12_1)
    text = _texts(fig)
    for name in ("k", "m", "b", "d_q"):
        assert f"{TABLE_12_1[name]:g}" in text, name
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    assert buf.tell() > 1000
