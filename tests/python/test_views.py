"""The particle arrays: NumPy views of the solver's memory, not copies; what
they show; and that an old view is never a crash, only stale."""

import gc

import numpy as np
import pytest

import ooze


def test_the_arrays_are_read_only_views_of_the_worlds_memory(dam_break):
    n = len(dam_break)
    positions = dam_break.positions
    assert positions.shape == (n, 2) and positions.dtype == np.float32
    assert dam_break.velocities.shape == (n, 2) and dam_break.velocities.dtype == np.float32
    assert dam_break.ids.dtype == np.uint32 and dam_break.ids.shape == (n,)
    assert dam_break.materials.dtype == np.uint16 and dam_break.materials.shape == (n,)
    assert dam_break.density.dtype == np.float32 and dam_break.density.shape == (n,)
    for array in (positions, dam_break.velocities, dam_break.ids, dam_break.materials,
                  dam_break.density):
        assert not array.flags.owndata  # a view, not a copy
        assert not array.flags.writeable
    with pytest.raises(ValueError):
        positions[0, 0] = 1.0
    # Until the world changes, every access shows the same memory.
    assert np.shares_memory(positions, dam_break.positions)
    assert np.shares_memory(dam_break.density, dam_break.density)


def test_the_views_track_the_world(dam_break):
    start = dam_break.order_by_id()
    dam_break.step(30)
    now = dam_break.order_by_id()
    # Fresh views after the steps show the state the copies in id order show.
    order = np.argsort(dam_break.ids)
    assert np.array_equal(dam_break.positions[order], now["positions"])
    assert np.array_equal(dam_break.velocities[order], now["velocities"])
    assert np.array_equal(dam_break.density[order], now["density"])
    assert np.array_equal(now["ids"], np.arange(len(dam_break)))
    # The column has fallen and spread: the state moved on.
    assert now["positions"][:, 1].mean() < start["positions"][:, 1].mean()
    assert now["positions"][:, 0].max() > start["positions"][:, 0].max() + 0.05
    # Density is the material's at rest, within the solver's compression.
    inside = now["density"][now["density"] > 800]
    assert abs(np.median(inside) - 1000) < 100


def test_the_order_changes_and_ids_follow_the_particles(dam_break):
    ids_before = dam_break.ids.copy()
    dam_break.step(5)
    assert not np.array_equal(ids_before, dam_break.ids)  # the solver re-sorted
    assert np.array_equal(np.sort(dam_break.ids), np.sort(ids_before))


def test_a_view_outlives_the_world_without_a_crash():
    world = ooze.World(ooze.load_scene("dam_break"), threads=1)
    positions, density = world.positions, world.density
    copy = positions.copy()
    world.close()
    with pytest.raises(RuntimeError):
        world.positions
    del world
    gc.collect()
    # The memory is the view's until it goes: still the values it showed.
    assert np.array_equal(positions, copy)
    assert np.isfinite(density).all()


def test_a_view_survives_the_arrays_moving_to_bigger_buffers(dam_break):
    positions = dam_break.positions
    copy = positions.copy()
    n = len(dam_break)
    # Enough new particles that every array outgrows its buffer, then steps
    # that trade buffers back and forth.
    for k in range(5):
        dam_break.emit("water", center=(1.4 + 0.35 * k, 1.5), radius=0.17)
    assert len(dam_break) > 1.3 * n
    dam_break.step(3)
    dam_break.emit("water", center=(2.5, 1.0), radius=0.15)
    dam_break.step(3)
    # Stale, but memory the world still holds: reading it is no crash, and a
    # buffer that was outgrown keeps what it had.
    assert positions.shape == copy.shape
    assert np.isfinite(positions).all()
    fresh = dam_break.positions
    assert fresh.shape == (len(dam_break), 2)
    del positions
    gc.collect()
    dam_break.step()  # no view of old buffers left: they are freed now
    assert dam_break.positions.shape == (len(dam_break), 2)


def test_an_empty_world_has_empty_arrays():
    world = ooze.World(ooze.Scene.from_dict({"domain": {"width": 1, "height": 1}}))
    assert world.positions.shape == (0, 2)
    assert world.ids.shape == (0,)
    assert world.density.shape == (0,)
    world.step()
    assert world.emit("water", center=(0.5, 0.5), radius=0.05) > 0
    assert world.positions.shape == (len(world), 2)
