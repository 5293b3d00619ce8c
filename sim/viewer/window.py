"""The window's behaviour: what each click and key does (:class:`Bench`), and the frame loop (:func:`run_window`)."""
from __future__ import annotations

import os

from ..bench import bench_state
from ..simulation import Simulation
from ..session import SessionLog
from .chart import draw_error_chart
from .panel import draw_panel
from .world import WorldView, draw_estimate, render_surface

__all__ = ["KEY_HELP", "PANEL_WIDTH", "HELP_HEIGHT", "GAIN_STEP", "Bench", "draw_window", "run_window"]

#: The one line of key help at the bottom of the window.
KEY_HELP = ("click: ball   shift-click: arm goal   up/down: kp   left/right: kd   G: eye/arm gains   "
            "E: error chart   space: pause   R: reset   Q: quit")
PANEL_WIDTH = 340          #: pixels of the panel beside the world
HELP_HEIGHT = 22           #: pixels of the key-help line under the world and the panel
GAIN_STEP = 1.25           #: factor of one gain nudge (up/down arrows for kp, right/left for kd)


class Bench:
    """A scene, its controller and what the user did to them: the window's state without the window.

    Parameters
    ----------
    build : callable
        ``build() -> Scene``; called again on reset.
    make_controller : callable
        ``make_controller(scene) -> controller``; called again on reset (gains the user nudged are
        applied to the new controller).
    size : int, optional
        Width and height of the world's drawing, pixels (clicks are converted with :attr:`view`).
    log : sim.session.SessionLog, optional
        Gets a row per frame and one per user action.
    **run_options
        ``dt``, ``control_period``, ``latency`` for the runner.

    Attributes
    ----------
    simulation : sim.Simulation
        The running simulation (``.scene``, ``.controller``, ``.recorder``).
    message : str
        The answer to the user's last action, shown in the panel (why Roger cannot reach a ball,
        a refused arm goal, the new gains...).
    paused, chart, running : bool
        Simulation paused; error chart shown; the window stays open.
    tuning : str
        The part (``"arm"`` or ``"eye"``) whose gains the arrow keys change.
    layout : dict of str to pygame.Rect
        Where the last frame drew the world, the eye strips and the chart (set by :func:`run_window`).
    view : sim.viewer.WorldView
        The world's metre-to-pixel mapping, from the scene's bounds.

    Examples
    --------
    >>> from sim.scenes import build
    >>> bench = Bench(lambda: build("roger"), lambda scene: scene.default_controller(), 400)
    >>> bench.place(-0.8, 0.5); bench.message
    'ball at (-0.80, 0.50) m: Roger cannot look there: the ball is 152 deg off the left eye, and the eyes turn 90 deg at most'
    >>> bench.nudge("kp", 2.0); bench.controller.gains["arm"]
    (80.0, 4.0)
    """

    def __init__(self, build, make_controller, size=700, log=None, **run_options):
        self.build, self.make_controller, self.size = build, make_controller, size
        self.log, self.run_options = log, run_options
        self.paused = self.chart = False
        self.running = True
        self.tuning, self.message = "arm", ""
        self.gains = {}            # the user's nudges, kept across resets
        self.simulation = None
        self.layout = {}
        self._start()

    @property
    def scene(self):
        """The running scene."""
        return self.simulation.scene

    @property
    def controller(self):
        """The running controller."""
        return self.simulation.controller

    def _start(self):
        scene = self.build()
        controller = self.make_controller(scene)
        for part, (kp, kd) in self.gains.items():
            controller.set_gains(part, kp, kd)
        self.simulation = Simulation(scene, controller, **self.run_options)
        self.view = WorldView(scene.bounds, self.size)

    def _note(self, text, event):
        self.message = text
        self.simulation.recorder.mark(self.scene.time, event)
        if self.log is not None:
            self.log.add(self.scene, self.controller, event)

    def reset(self):
        """Rebuild the scene and the controller (R).

        Returns
        -------
        None

        Examples
        --------
        >>> from sim.scenes import build
        >>> bench = Bench(lambda: build("direct_drive"), lambda s: s.default_controller(), 100)
        >>> first = bench.scene; bench.reset(); bench.scene is first
        False
        """
        self._start()
        self.message = "reset: a new scene"
        if self.log is not None:
            self.log.new_run()

    def place(self, x, y):
        """Put the ball at ``(x, y)`` m and let Roger look and reach for it (a click).

        The controller forgets the old ball (its arms go home, its eyes search); when the scene says
        Roger cannot see or reach the place (``target_problem``), :attr:`message` says why.

        Parameters
        ----------
        x, y : float
            The ball's centre, m.

        Returns
        -------
        None

        Examples
        --------
        >>> from sim.scenes import build
        >>> bench = Bench(lambda: build("roger"), lambda s: s.default_controller())
        >>> bench.place(0.8, -0.63); bench.scene.ball, bench.message
        ((0.8, -0.63), 'ball at (0.80, -0.63) m: Roger looks, then reaches')
        """
        scene = self.scene
        if not hasattr(scene, "place_ball"):
            self.message = f"the {scene.name} scene has no ball"
            return
        try:
            scene.place_ball(x, y)
        except ValueError as exc:            # outside the world or on Roger: say so, carry on
            self.message = f"ball not placed: {exc}"
            return
        forget = getattr(self.controller, "forget", None)
        if forget:
            forget()
        problem = getattr(scene, "target_problem", None)
        reason = problem(x, y) if problem else None
        where = f"ball at ({x:.2f}, {y:.2f}) m"
        self._note(f"{where}: {reason}" if reason else f"{where}: Roger looks, then reaches", "ball placed")

    def aim(self, x, y):
        """Send an arm's hand to ``(x, y)`` m directly, without looking (a shift-click).

        Parameters
        ----------
        x, y : float
            The hand's goal, m.

        Returns
        -------
        None

        Examples
        --------
        >>> from sim.scenes import build
        >>> bench = Bench(lambda: build("roger"), lambda s: s.default_controller())
        >>> bench.aim(0.8, -0.5); bench.controller.phase, bench.message
        ('reach', 'arm goal (0.80, -0.50) m: the right arm reaches without looking')
        >>> bench.aim(1.9, 0.0); bench.message[:26]
        'no arm goal at (1.90, 0.00'
        """
        reach_for = getattr(self.controller, "reach_for", None)
        if reach_for is None:
            self.message = f"the {self.scene.name} controller takes no arm goal"
            return
        try:
            arm = reach_for(x, y, self.scene.time)
        except ValueError as exc:
            self.message = f"no arm goal at ({x:.2f}, {y:.2f}) m: {exc}"
            return
        self._note(f"arm goal ({x:.2f}, {y:.2f}) m: the {arm} arm reaches without looking", "arm goal")

    def nudge(self, gain, factor):
        """Multiply the ``"kp"`` or ``"kd"`` gain of the part being tuned by ``factor`` (arrow keys).

        Parameters
        ----------
        gain : {"kp", "kd"}
            Which gain.
        factor : float
            The factor (:data:`GAIN_STEP` or its inverse from the keys).

        Returns
        -------
        None

        Examples
        --------
        >>> from sim.scenes import build
        >>> bench = Bench(lambda: build("roger"), lambda s: s.default_controller())
        >>> bench.nudge("kd", 0.5); bench.controller.gains["arm"], bench.message
        ((40.0, 2.0), 'arm gains: kp 40 N m/rad, kd 2 N m s/rad')
        """
        gains = getattr(self.controller, "gains", None)
        if not isinstance(gains, dict) or self.tuning not in gains:
            self.message = f"the {self.scene.name} controller has no {self.tuning} gains to change"
            return
        kp, kd = gains[self.tuning]
        kp, kd = (kp * factor, kd) if gain == "kp" else (kp, kd * factor)
        self.controller.set_gains(self.tuning, kp, kd)
        self.gains[self.tuning] = (kp, kd)
        self._note(f"{self.tuning} gains: kp {kp:.3g} N m/rad, kd {kd:.3g} N m s/rad", f"{self.tuning} gains")

    def handle(self, event):
        """Act on one pygame event (a click, a key, closing the window).

        Parameters
        ----------
        event : pygame.event.Event
            From the event queue.

        Returns
        -------
        None

        Examples
        --------
        >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        >>> import pygame
        >>> from sim.scenes import build
        >>> bench = Bench(lambda: build("roger"), lambda s: s.default_controller())
        >>> bench.handle(pygame.event.Event(pygame.KEYDOWN, key=pygame.K_e, mod=0)); bench.chart
        True
        """
        import pygame

        if event.type == pygame.QUIT:
            self.running = False
        elif event.type == pygame.KEYDOWN:
            self._key(event.key)
        elif event.type == pygame.MOUSEBUTTONDOWN and event.button in (1, 3):
            if not (0 <= event.pos[0] < self.view.size and 0 <= event.pos[1] < self.view.size):
                return                       # a click on the panel or the help line
            mods = getattr(event, "mod", None)       # posted events may carry it; real ones do not
            if mods is None:
                mods = pygame.key.get_mods()
            x, y = self.view.to_world(event.pos)
            if event.button == 3 or mods & pygame.KMOD_SHIFT:
                self.aim(x, y)
            else:
                self.place(x, y)

    def _key(self, key):
        import pygame

        if key in (pygame.K_q, pygame.K_ESCAPE):
            self.running = False
        elif key == pygame.K_SPACE:
            self.paused = not self.paused
        elif key == pygame.K_r:
            self.reset()
        elif key == pygame.K_e:
            self.chart = not self.chart
        elif key == pygame.K_g:
            self.tuning = "eye" if self.tuning == "arm" else "arm"
            self.message = f"the arrow keys now change the {self.tuning} gains"
        elif key in (pygame.K_UP, pygame.K_DOWN):
            self.nudge("kp", GAIN_STEP if key == pygame.K_UP else 1.0 / GAIN_STEP)
        elif key in (pygame.K_RIGHT, pygame.K_LEFT):
            self.nudge("kd", GAIN_STEP if key == pygame.K_RIGHT else 1.0 / GAIN_STEP)


def draw_window(screen, bench, panel=True):
    """Draw the whole window: the world with the estimate, the panel, the chart if on, the key help.

    Parameters
    ----------
    screen : pygame.Surface
        The display surface (or any surface of the window's size).
    bench : Bench
        What to draw.
    panel : bool, optional
        Draw the panel beside the world.

    Returns
    -------
    dict of str to pygame.Rect
        Where the panel's parts were drawn (see :func:`sim.viewer.panel.draw_panel`), plus
        ``"world"`` and, with the chart on, ``"chart"``.

    Examples
    --------
    >>> import os; _ = os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    >>> import pygame; pygame.font.init()
    >>> from sim.scenes import build
    >>> bench = Bench(lambda: build("roger", ball=(0.8, 0.5)), lambda s: s.default_controller(), 300)
    >>> screen = pygame.Surface((300 + PANEL_WIDTH, 300 + HELP_HEIGHT))
    >>> sorted(draw_window(screen, bench))
    ['free', 'left_eye', 'right_eye', 'world']
    """
    import pygame

    size = bench.view.size
    world = screen.subsurface(pygame.Rect(0, 0, size, size))
    state = bench_state(bench.scene, bench.controller)
    line = f"t = {state.t:6.2f} s" + (f"   {state.phase}" if state.phase else "") + ("  (paused)" if bench.paused else "")
    render_surface(world, bench.scene, bench.view, line)
    draw_estimate(world, bench.view, state.estimate, state.ball)
    places = {"world": world.get_rect()}
    if panel:
        places.update(draw_panel(screen, pygame.Rect(size, 0, PANEL_WIDTH, size), state, bench.message,
                                 bench.tuning, bench.paused))
        if bench.chart and places["free"].height > 60:
            draw_error_chart(screen, places["free"], bench.simulation.recorder)
            places["chart"] = places["free"]
    elif bench.chart:
        chart = pygame.Rect(4, size - size // 3, size - 8, size // 3 - 4)
        draw_error_chart(screen, chart, bench.simulation.recorder)
        places["chart"] = chart
    help_rect = pygame.Rect(0, size, screen.get_width(), screen.get_height() - size)
    screen.fill((40, 40, 40), help_rect)
    if pygame.font.get_init():
        font = pygame.font.Font(None, 17)
        screen.blit(font.render(KEY_HELP, True, (255, 255, 255)), (6, size + 5))
    return places


def run_window(build, make_controller, size=700, fps=50, max_frames=None, seconds=None, record=None,
               on_frame=None, realtime=None, panel=True, **run_options):
    """Open a window on a scene and run it until closed (or for ``max_frames`` / ``seconds``).

    Parameters
    ----------
    build : callable
        ``build() -> Scene``; called again on reset (scenes are rebuilt, never copied).
    make_controller : callable
        ``make_controller(scene) -> controller``; called again on reset.
    size : int, optional
        Width and height of the world's drawing in pixels (the panel and the help line add to it).
    fps : int, optional
        Frames per second (each frame advances the simulation by ``1/fps`` s).
    max_frames : int, optional
        Stop after this many frames.
    seconds : float, optional
        Stop once this much time has been simulated (pauses do not count; resets do not restart it).
    record : str or pathlib.Path, optional
        Write the session's CSV there on leaving (:class:`sim.session.SessionLog`, a row per frame).
    on_frame : callable, optional
        ``on_frame(bench, screen)`` after each frame is drawn (tests read the state and post events).
    realtime : bool, optional
        Pace frames to ``fps`` on the wall clock; by default yes, unless ``max_frames`` is given, or
        ``seconds`` with SDL's ``dummy`` video driver (a bounded run that nobody watches).
    panel : bool, optional
        Show the panel beside the world.
    **run_options
        ``dt``, ``control_period``, ``latency`` for the runner.

    Returns
    -------
    sim.Recorder
        The history since the last reset.

    Notes
    -----
    Left click: put the ball there (scenes with a ball). Shift-click (or right click): an arm goal.
    Arrows: gains (G switches between eye and arm). E: error chart. Space: pause or resume.
    R: reset. Q or Escape: quit.

    Examples
    --------
    With SDL's dummy video driver no window appears; three frames at 50 fps advance 60 ms:

    >>> import os; os.environ["SDL_VIDEODRIVER"] = "dummy"
    >>> from sim.scenes import build, default_controller
    >>> rec = run_window(lambda: build("direct_drive"), default_controller, size=100, max_frames=3)
    >>> len(rec)
    60
    """
    os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
    import pygame

    pygame.display.init()            # only what the window needs (no audio device wanted)
    pygame.font.init()
    try:
        log = None
        screen = pygame.display.set_mode((size + (PANEL_WIDTH if panel else 0), size + HELP_HEIGHT))
        bench = Bench(build, make_controller, size, **run_options)
        if record is not None:
            log = bench.log = SessionLog(bench.scene.dof_names)
        pygame.display.set_caption(f"course sim {bench.scene.name}")
        if realtime is None:         # a bounded run nobody watches goes as fast as it can
            realtime = max_frames is None and not (seconds is not None and pygame.display.get_driver() == "dummy")
        clock = pygame.time.Clock()
        frames = simulated = 0
        steps_per_frame = max(1, int(round(1.0 / (fps * bench.simulation.dt))))
        limit = None if seconds is None else int(round(seconds / bench.simulation.dt))
        while bench.running:
            for event in pygame.event.get():
                bench.handle(event)
            if not bench.running:
                break
            if not bench.paused:
                n = steps_per_frame if limit is None else min(steps_per_frame, limit - simulated)
                bench.simulation.advance(n)
                simulated += n
            bench.layout = draw_window(screen, bench, panel)
            pygame.display.flip()
            if log is not None:
                log.add(bench.scene, bench.controller)
            frames += 1
            if on_frame is not None:
                on_frame(bench, screen)
            if (max_frames is not None and frames >= max_frames) or (limit is not None and simulated >= limit):
                break
            if realtime:
                clock.tick(fps)
        return bench.simulation.recorder
    finally:
        if log is not None:
            log.to_csv(record)
        pygame.quit()
