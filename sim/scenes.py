"""The catalogue of scenes by name, for the viewer and the command line, built from the scene classes.

A scene class registers itself under its ``name`` when it is defined (:class:`sim.scene.Scene`)
and carries its own default controller and target, so adding a scene means writing its class:
in a module of this package (found here by looking through the package), in a test, or in a
notebook. Nothing else lists the scenes.
"""
from __future__ import annotations

import importlib
import pkgutil

from .scene import REGISTRY

__all__ = ["SCENES", "build", "default_controller"]

#: Modules of the package that hold no scene and import a plotting or window library.
_NOT_SCENES = frozenset({"draw", "notebook", "viewer", "scenes"})


def _import_scene_modules():
    package = __name__.rpartition(".")[0]
    for info in pkgutil.iter_modules(importlib.import_module(package).__path__):
        if info.name not in _NOT_SCENES and not info.name.startswith("_"):
            importlib.import_module(f"{package}.{info.name}")


_import_scene_modules()

#: Scene classes by the name ``course sim NAME`` takes (the live registry: later classes appear too).
SCENES = REGISTRY


def build(name, **kwargs):
    """Build a fresh scene by name.

    Parameters
    ----------
    name : str
        One of :data:`SCENES`.
    **kwargs
        Passed to the scene's constructor.

    Returns
    -------
    sim.scene.Scene

    Raises
    ------
    KeyError
        For a name no scene class has.

    Examples
    --------
    >>> build("direct_drive").dof_names
    ('theta',)
    """
    if name not in SCENES:
        raise KeyError(f"no scene named {name!r}; the scenes are {', '.join(sorted(SCENES))}")
    return SCENES[name](**kwargs)


def default_controller(scene):
    """Return the scene's own demonstration controller (:meth:`sim.scene.Scene.default_controller`).

    Parameters
    ----------
    scene : sim.scene.Scene
        Any scene.

    Returns
    -------
    callable
        ``controller(t, sensors) -> torques``.

    Examples
    --------
    >>> from sim import run
    >>> rec = run(build("two_link_arm"), default_controller(build("two_link_arm")), 0.01)
    >>> rec.reference[0].round(2)
    array([ 1. , -1.2])
    """
    return scene.default_controller()
