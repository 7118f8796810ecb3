"""Scenes from names, files, dicts and JSON text, and the errors they raise."""

import json

import pytest

import ooze


def test_builtin_scenes_load_by_name():
    names = ooze.builtin_scenes()
    assert "dam_break" in names and "two_fluids" in names
    scene = ooze.load_scene("dam_break")
    assert scene.name == "dam_break"
    assert scene.material_names == ["water"]
    assert scene.particle_count > 0


def test_a_scene_file_loads_by_path(tmp_path):
    path = tmp_path / "drop.json"
    path.write_text('{"name": "drop", "domain": {"width": 1, "height": 1},\n'
                    ' "blocks": [{"shape": "circle", "material": "water",\n'
                    '             "center": [0.5, 0.5], "radius": 0.1}]}\n')
    scene = ooze.load_scene(str(path))
    assert scene.name == "drop" and scene.particle_count > 0


def test_a_bad_value_in_a_dict_raises_with_its_json_path():
    bad = {"domain": {"width": 1, "height": 1},
           "materials": [{"name": "water", "viscosity_linear": -1}]}
    with pytest.raises(ooze.SceneError) as caught:
        ooze.Scene.from_dict(bad)
    error = caught.value
    assert isinstance(error, ValueError)
    assert error.path == "materials[0].viscosity_linear"
    assert error.origin == "<dict>"
    # The line and column of the value in json.dumps(bad, indent=2).
    lines = json.dumps(bad, indent=2).splitlines()
    assert "viscosity_linear" in lines[error.line - 1]
    assert lines[error.line - 1][error.column - 1:].startswith("-1")
    assert "viscosity_linear" in str(error)
    assert [i.path for i in error.issues] == ["materials[0].viscosity_linear"]


def test_every_problem_is_listed():
    bad = {"domain": {"width": -1, "height": 1}, "gravty": [0, -9.81]}
    with pytest.raises(ooze.SceneError) as caught:
        ooze.Scene.from_dict(bad)
    issues = caught.value.issues
    assert len(issues) == 2
    assert any(i.path == "domain.width" for i in issues)
    assert any("gravty" in i.message and "gravity" in i.message for i in issues)


def test_broken_json_text_names_line_and_column():
    with pytest.raises(ooze.SceneError) as caught:
        ooze.Scene.from_json('{"domain": {"width": 1,\n "height": }}', origin="mine.json")
    error = caught.value
    assert error.origin == "mine.json"
    assert error.line == 2 and error.column > 0


def test_an_unknown_scene_name_raises():
    with pytest.raises(ooze.SceneError) as caught:
        ooze.load_scene("no_such_scene")
    assert "no_such_scene" in str(caught.value)


def test_overrides_are_checked_like_scene_values():
    scene = ooze.load_scene("dam_break", overrides={"materials.water.viscosity_linear": 0.5})
    world = ooze.World(scene, threads=1)
    assert world.material("water")["viscosity_linear"] == pytest.approx(0.5)
    with pytest.raises(ooze.SceneError) as caught:
        ooze.load_scene("dam_break", overrides={"materials.water.viscosity_linear": -2})
    assert caught.value.path.endswith("viscosity_linear")
    assert caught.value.origin.startswith("--set")
