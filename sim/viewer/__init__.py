"""The pygame window of ``course sim NAME``: the world, a panel of what Roger sees and does, the keys.

Modules: :mod:`~sim.viewer.world` (metres to pixels, the scene's shapes, the ball estimate),
:mod:`~sim.viewer.panel` (eye strips and the state's text), :mod:`~sim.viewer.chart` (the live
error chart) and :mod:`~sim.viewer.window` (what each click and key does, and the frame loop).
pygame is imported only inside the functions that draw, so importing this package needs no display.
"""
from .chart import draw_error_chart, recent_errors
from .panel import draw_eye_strip, draw_panel, panel_lines
from .window import GAIN_STEP, KEY_HELP, Bench, draw_window, run_window
from .world import WorldView, draw_estimate, render_surface

__all__ = ["WorldView", "render_surface", "draw_estimate", "draw_eye_strip", "draw_panel", "panel_lines",
           "draw_error_chart", "recent_errors", "Bench", "draw_window", "run_window", "KEY_HELP", "GAIN_STEP"]
