"""Ooze from Python: a 2D viscoelastic particle fluid (Clavet, Beaudoin &
Poulin 2005) with NumPy views of its particles.

    import ooze
    world = ooze.World(ooze.load_scene("dam_break"))
    world.run(1.0)
    print(world.positions.shape, world.stats()["density_error"])

docs/PYTHON.md is the tutorial; help(ooze.World) lists everything.
"""

from ._core import (
    Scene,
    SceneError,
    SceneIssue,
    SimulationError,
    StateFileError,
    World,
    builtin_scenes,
    load_scene,
)

__all__ = [
    "Scene",
    "SceneError",
    "SceneIssue",
    "SimulationError",
    "StateFileError",
    "World",
    "builtin_scenes",
    "load_scene",
]
