"""The Roger diagram of lab 7 is drawn from the model's numbers: arms where forward kinematics puts them."""
import math
import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from course.diagrams.roger import geometry  # noqa: E402
from course.models import roger as R  # noqa: E402


def _texts(fig):
    return " ".join(t.get_text() for ax in fig.axes for t in ax.texts) + " " + " ".join(a.get_title() for a in fig.axes)


def _renders(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    plt.close(fig)
    return buf.tell() > 1000


def _arm_lines(fig):
    return {line.get_gid(): line for line in fig.axes[0].lines if (line.get_gid() or "").startswith("arm-")}


@pytest.mark.parametrize("q", [R.HOME, (0.3, -0.2, 1.0, -0.8, -1.1, 0.9)])
def test_arms_follow_forward_kinematics(q):
    fig = geometry(q=q)
    lines = _arm_lines(fig)
    hands = R.hand_positions(q)
    for arm, hand in zip(("left", "right"), hands):
        xs, ys = lines[f"arm-{arm}"].get_data()
        assert (xs[0], ys[0]) == pytest.approx(R.shoulder_position(arm))
        assert (xs[-1], ys[-1]) == pytest.approx(hand, abs=1e-12)
        assert math.dist((xs[0], ys[0]), (xs[1], ys[1])) == pytest.approx(R.L_ARM1)
    plt.close(fig)


def test_default_pose_touches_the_ball_and_labels_the_numbers():
    ball = (0.8, 0.35)
    fig = geometry(ball=ball)
    xs, ys = _arm_lines(fig)["arm-left"].get_data()          # the ball is on the left: the left arm reaches
    assert math.dist((xs[-1], ys[-1]), ball) == pytest.approx(R.R_BALL + R.R_TACTILE)
    text = _texts(fig)
    for needle in (f"2b = {2 * R.BASELINE:g} m", f"$l_1$ = {R.L_ARM1:g} m", f"radius {R.R_TACTILE:g} m",
                   f"radius {R.R_BALL:g} m", f"body, radius {R.R_BASE:g} m", f"{R.NPIXELS} pixels",
                   f"(0, +{R.SHOULDER_Y:g})", r"$\gamma_L$", r"$\gamma_R$"):
        assert needle in text, needle
    assert _renders(fig)


def test_ball_on_the_right_uses_the_right_arm():
    ball = (0.7, -0.4)
    fig = geometry(ball=ball)
    xs, ys = _arm_lines(fig)["arm-right"].get_data()
    assert math.dist((xs[-1], ys[-1]), ball) == pytest.approx(R.R_BALL + R.R_TACTILE)
    plt.close(fig)


def test_wrong_length_is_refused():
    with pytest.raises(ValueError, match="needs 6 angles"):
        geometry(q=(0.0, 0.0))
