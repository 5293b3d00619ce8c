"""Jupyter helpers: an inline animation of a run, and an interactive ball placer (click or sliders).

For Roger the animation shows what the pygame window's panel shows (see :func:`sim.draw.draw_bench`):
the eye images as strips, the phase and the arm, the triangulated estimate against the ball.
"""
from __future__ import annotations

import matplotlib

from .draw import animation_html, capture, draw_scene

__all__ = ["show_run", "BallPlacer"]


def show_run(scene, controller, seconds, every=40, **run_options):
    """Run a scene and return ``(recorder, HTML animation)`` for display in a notebook.

    Parameters
    ----------
    scene, controller, seconds
        As for :func:`sim.run`.
    every : int, optional
        Steps between animation frames.
    **run_options
        ``dt``, ``control_period``, ``latency``.

    Returns
    -------
    recorder : sim.Recorder
        The run's history.
    html : IPython.display.HTML
        A self-contained JavaScript player (no ffmpeg).

    Examples
    --------
    >>> from sim.direct_drive import DirectDriveScene
    >>> rec, html = show_run(DirectDriveScene(), lambda t, s: [0.01], 0.02, every=10)
    >>> len(rec), type(html).__name__
    (20, 'HTML')
    """
    from IPython.display import HTML

    rec, frames = capture(scene, controller, seconds, every=every, **run_options)
    return rec, HTML(animation_html(frames, scene.bounds, title=scene.name))


def _interactive_backend():
    backend = matplotlib.get_backend().lower()
    return "ipympl" in backend or "widget" in backend


class BallPlacer:
    """Place Roger's ball in a notebook and watch the reach.

    With the interactive backend (``%matplotlib widget``, from ipympl) a click on the
    drawing places the ball; otherwise two sliders and a button do. Each placement
    builds a fresh scene, runs it for ``seconds`` and shows the animation and the
    error plot. Without a front end (headless execution) nothing is displayed and
    :meth:`place` still works.

    Parameters
    ----------
    build : callable
        ``build() -> Scene`` (a scene with ``place_ball``).
    make_controller : callable
        ``make_controller(scene) -> controller``.
    seconds : float, optional
        Simulated time per placement.
    **run_options
        ``dt``, ``control_period``, ``latency``.

    Attributes
    ----------
    recorder : sim.Recorder or None
        History of the last placement.
    frames : list of tuple
        The last placement's frames (:func:`sim.draw.capture`): time, drawing, bench state.
    message : str
        What the last placement said: why Roger cannot see or reach the ball there, or where it was placed.

    Examples
    --------
    >>> from sim.scenes import build, default_controller
    >>> placer = BallPlacer(lambda: build("roger"), default_controller, seconds=0.05)
    >>> len(placer.place(0.8, 0.5, show=False))
    50
    """

    def __init__(self, build, make_controller, seconds=3.0, **run_options):
        import ipywidgets as widgets

        self.build, self.make_controller = build, make_controller
        self.seconds, self.run_options = seconds, run_options
        self.recorder, self.frames, self.message = None, [], ""
        self.output = widgets.Output()
        scene = build()
        xmin, xmax, ymin, ymax = scene.bounds
        if _interactive_backend():
            import matplotlib.pyplot as plt
            self.figure, self.axes = plt.subplots(figsize=(5, 5))
            draw_scene(self.axes, scene.draw_items(), scene.bounds, "click to place the ball")
            self.figure.canvas.mpl_connect("button_press_event", self._on_click)
            self.widget = widgets.VBox([self.figure.canvas, self.output])
        else:
            self.x = widgets.FloatSlider(value=0.8, min=xmin, max=xmax, step=0.05, description="ball x [m]")
            self.y = widgets.FloatSlider(value=0.5, min=ymin, max=ymax, step=0.05, description="ball y [m]")
            button = widgets.Button(description="place and run")
            button.on_click(lambda _: self.place(self.x.value, self.y.value))
            self.widget = widgets.VBox([widgets.HBox([self.x, self.y, button]), self.output])

    def _on_click(self, event):
        if event.xdata is not None and event.ydata is not None:
            self.place(event.xdata, event.ydata)

    def place(self, x, y, show=True):
        """Build a scene with the ball at ``(x, y)``, run it and (unless ``show`` is False) display the result.

        Parameters
        ----------
        x, y : float
            Ball position in m, world frame.
        show : bool, optional
            Display the animation and the error plot in the widget's output area (default True).

        Returns
        -------
        sim.Recorder or None
            The run's history, or None when the scene refused the position (outside the world
            or on Roger's body); with ``show`` the refusal is printed in the output area.

        Examples
        --------
        >>> from sim.scenes import build, default_controller
        >>> placer = BallPlacer(lambda: build("roger"), default_controller, seconds=0.02)
        >>> len(placer.place(0.8, 0.5, show=False)), placer.place(0.0, 0.0, show=False)
        (20, None)
        """
        from IPython.display import HTML, display
        import matplotlib.pyplot as plt

        scene = self.build()
        try:
            scene.place_ball(x, y)
        except ValueError as exc:
            self.message = f"ball not placed: {exc}"
            if show:
                with self.output:
                    print(self.message)
            return None
        problem = getattr(scene, "target_problem", None)
        reason = problem(x, y) if problem else None
        self.message = f"ball at ({x:.2f}, {y:.2f}) m" + (f": {reason}" if reason else "")
        rec, frames = capture(scene, self.make_controller(scene), self.seconds, **self.run_options)
        self.recorder, self.frames = rec, frames
        if not show:
            return rec
        self.output.clear_output()
        with self.output:
            if reason:
                print(self.message)
            display(HTML(animation_html(frames, scene.bounds, title=f"ball at ({x:.2f}, {y:.2f}) m")))
            ax = rec.plot("error", title=f"errors after placing the ball at ({x:.2f}, {y:.2f}) m")
            plt.show()
            plt.close(ax.figure)
        return rec

    def _ipython_display_(self):
        from IPython.display import display
        display(self.widget)
