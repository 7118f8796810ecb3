"""ooze.World against the CLI: the same states, state files and reports; and
the controls, pictures and failures."""

import inspect
import struct
import subprocess
import threading

import numpy as np
import pytest

import ooze
from conftest import cli_report


@pytest.mark.parametrize("scene", ["dam_break", "jelly_drop", "floating_boxes"])
def test_the_state_hash_equals_the_clis(cli, tmp_path, scene):
    # Fluid only; elastic springs; rigid bodies through Box2D.
    report = cli_report(cli, tmp_path, scene, "--seconds", "0.5", "--threads", "2")
    world = ooze.World(ooze.load_scene(scene), threads=1)
    world.run(0.5)
    assert world.step_count == report["steps"]
    assert f"{world.state_hash():016x}" == report["state_hash"]


def test_save_writes_the_clis_state_file_and_load_continues_exactly(cli, tmp_path):
    cli_state = tmp_path / "cli.state"
    subprocess.run([cli, "run", "jelly_drop", "--seconds", "0.25", "--quiet",
                    "--save", str(cli_state)], check=True)
    world = ooze.World(ooze.load_scene("jelly_drop"))
    world.run(0.25)
    py_state = tmp_path / "py.state"
    world.save(str(py_state))
    assert py_state.read_bytes() == cli_state.read_bytes()

    loaded = ooze.World.load(str(cli_state), threads=1)
    assert loaded.state_hash() == world.state_hash()
    world.step(15)
    loaded.step(15)
    assert loaded.time == world.time
    assert loaded.state_hash() == world.state_hash()


def test_a_file_that_is_not_a_state_file_raises(tmp_path):
    path = tmp_path / "junk.state"
    path.write_bytes(b"not a state file at all")
    with pytest.raises(ooze.StateFileError):
        ooze.World.load(str(path))
    with pytest.raises(ooze.StateFileError):
        ooze.World.load(str(tmp_path / "missing.state"))


def test_stats_are_the_report_fields(cli, tmp_path, dam_break):
    dam_break.run(0.25)
    stats = dam_break.stats()
    report = cli_report(cli, tmp_path, "dam_break", "--seconds", "0.25")
    for key in ("steps", "sim_time", "particles", "springs", "state_hash", "nan_count",
                "density_error", "materials", "bodies", "failure"):
        assert stats[key] == report[key], key
    assert stats["particles"] == len(dam_break)
    assert stats["wall_seconds"] > 0 and stats["threads"] == 2


def test_gravity_is_read_and_set(dam_break):
    assert dam_break.gravity == pytest.approx((0, -9.81))
    g_dt = 9.81 * (1 / 60)
    falling = ooze.World(ooze.load_scene("dam_break"), threads=2)
    falling.step()
    # One step of free fall for the column that starts at rest, less what the
    # floor holds back: clearly downwards.
    assert falling.velocities[:, 1].mean() < -0.5 * g_dt
    dam_break.gravity = (0.0, 0.0)
    assert dam_break.gravity == (0.0, 0.0)
    dam_break.step()
    assert abs(dam_break.velocities[:, 1].mean()) < 0.1 * g_dt
    dam_break.gravity = (3.0, 0.0)
    dam_break.step()
    assert dam_break.velocities[:, 0].mean() > 0.5 * 3.0 / 60
    with pytest.raises(ValueError):
        dam_break.gravity = (0.0, float("nan"))


def test_emit_and_erase_change_the_particles(dam_break):
    before = len(dam_break)
    added = dam_break.emit("water", center=(2.2, 1.5), radius=0.1, velocity=(0, -1))
    assert added > 50
    assert len(dam_break) == before + added
    new = dam_break.positions[dam_break.ids >= before]
    assert np.all(np.hypot(new[:, 0] - 2.2, new[:, 1] - 1.5) <= 0.1 + 1e-6)
    removed = dam_break.erase(center=(2.2, 1.5), radius=0.2)
    assert removed == added
    assert len(dam_break) == before
    with pytest.raises(ValueError):
        dam_break.emit("no_such_material", center=(1, 1), radius=0.1)
    with pytest.raises(ValueError):
        dam_break.emit("water", center=(1, 1), radius=-0.1)


def test_add_body_takes_the_keys_of_scene_files(dam_break):
    index = dam_break.add_body(name="crate", shape="box", size=[0.2, 0.2],
                               position=[2.0, 1.0], density=500)
    assert index == 0
    body = dam_break.bodies[0]
    assert body["name"] == "crate" and body["shape"] == "box"
    assert body["position"] == pytest.approx((2.0, 1.0))
    dam_break.step(10)
    assert dam_break.bodies[0]["position"][1] < 1.0  # it falls
    with pytest.raises(ooze.SceneError) as caught:
        dam_break.add_body(shape="box", size=[0.2, -0.2], position=[1, 1])
    assert caught.value.path.startswith("size")
    with pytest.raises(ooze.SceneError) as caught:
        dam_break.add_body(shape="box", sise=[0.2, 0.2], position=[1, 1])
    assert any("sise" in i.message for i in caught.value.issues)


def test_material_parameters_are_read_and_set_by_scene_keys(dam_break):
    water = dam_break.material("water")
    assert water["name"] == "water" and water["density"] == 1000
    assert dam_break.material(0) == water
    dam_break.set_material("water", viscosity_linear=0.3, stiffness=200)
    water = dam_break.material("water")
    assert water["viscosity_linear"] == pytest.approx(0.3)
    assert water["stiffness"] == 200
    with pytest.raises(ValueError):
        dam_break.set_material("water", viscosity_linear=-1)
    assert dam_break.material("water")["viscosity_linear"] == pytest.approx(0.3)
    with pytest.raises(KeyError):
        dam_break.set_material("water", viscosity=0.1)


def test_a_blow_up_raises_and_is_reported():
    scene = ooze.load_scene("dam_break", overrides={"blowup_speed": 0.5})
    world = ooze.World(scene, threads=1)
    with pytest.raises(ooze.SimulationError) as caught:
        world.run(2.0)
    assert world.failed
    assert "step" in str(caught.value)
    assert world.failure["step"] == world.step_count
    assert world.failure["particle_ids"]
    assert world.stats()["failure"]["reason"] == world.failure["reason"]
    with pytest.raises(ooze.SimulationError):
        world.step()  # a failed world steps no further


def test_run_calls_back_after_every_step_and_stops_on_false(dam_break):
    times = []

    def callback(world):
        times.append(world.time)
        return False if len(times) == 5 else None

    dam_break.run(1.0, callback=callback)
    assert len(times) == 5
    assert dam_break.step_count == 5
    assert times == sorted(times)


def png_size(path):
    data = open(path, "rb").read(24)
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_render_writes_a_png_of_the_world(tmp_path, dam_break):
    dam_break.run(0.1)
    for view in ("surface", "particles", "density", "velocity"):
        path = tmp_path / f"{view}.png"
        dam_break.render(str(path), size=(320, 200), view=view, caption="t = 0.1 s")
        assert png_size(path) == (320, 200)
    with pytest.raises(ValueError):
        dam_break.render(str(tmp_path / "x.png"), view="sideways")


def test_a_closed_world_raises_cleanly(dam_break):
    dam_break.close()
    assert dam_break.closed
    for use in (lambda: dam_break.step(), lambda: dam_break.positions,
                lambda: dam_break.time, lambda: dam_break.stats()):
        with pytest.raises(RuntimeError, match="closed"):
            use()


def test_every_public_name_has_a_docstring():
    public = [getattr(ooze, n) for n in ooze.__all__]
    members = [m for _, m in inspect.getmembers(ooze.World) if not _.startswith("_")]
    members += [m for _, m in inspect.getmembers(ooze.Scene) if not _.startswith("_")]
    for thing in public + members:
        doc = inspect.getdoc(thing)
        assert doc and len(doc.strip()) > 10, thing
