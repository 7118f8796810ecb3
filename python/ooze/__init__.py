"""Ooze from Python: a 2D viscoelastic particle fluid (Clavet, Beaudoin &
Poulin 2005) with NumPy views of its particles.

    import ooze
    world = ooze.World(ooze.load_scene("dam_break"))
    world.run(1.0)
    print(world.positions.shape, world.stats()["density_error"])

docs/PYTHON.md is the tutorial; help(ooze.World) lists everything.
"""

from ._core import (
    DatasetSpec,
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
    "DatasetSpec",
    "Scene",
    "SceneError",
    "SceneIssue",
    "SimulationError",
    "StateFileError",
    "World",
    "builtin_scenes",
    "load_scene",
]


def __getattr__(name):
    # ooze.dataset on first use, so that `python3 -m ooze.dataset` runs it fresh.
    if name == "dataset":
        import importlib

        return importlib.import_module(".dataset", __name__)
    raise AttributeError(f"module 'ooze' has no attribute {name!r}")
