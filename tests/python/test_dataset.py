"""ooze dataset: specs checked like scenes, trajectories that are the same
bytes anywhere, the two layouts read the way their loaders read them, the
statistics recomputed from the data, checksums, verify and resume."""

import json
import subprocess

import h5py
import numpy as np
import pytest

import ooze
import ooze.dataset as ds
from dataset_specs import small_spec, write_spec


def spec_of(tmp_path, **changes):
    return ooze.DatasetSpec.load(str(write_spec(tmp_path / "spec.json", small_spec(**changes))))


# --- the spec -----------------------------------------------------------------


def test_spec_problems_name_file_line_and_key(tmp_path):
    bad = small_spec()
    bad["blocks"]["materials"] = ["watr"]
    bad["trajectory"]["dt"] = 0.01
    path = write_spec(tmp_path / "bad.json", bad)
    with pytest.raises(ooze.SceneError) as caught:
        ooze.DatasetSpec.load(str(path))
    issues = {i.path: i for i in caught.value.issues}
    assert set(issues) == {"blocks.materials[0]", "trajectory.dt"}
    lines = path.read_text().splitlines()
    for issue in issues.values():
        assert issue.origin == str(path)
        key = issue.path.split(".")[-1].split("[")[0]
        assert key in lines[issue.line - 1] or "watr" in lines[issue.line - 1]
    assert "did you mean \"water\"" in issues["blocks.materials[0]"].message
    assert "time steps" in issues["trajectory.dt"].message


def test_a_dt_of_more_steps_than_a_frame_may_span_is_refused_at_its_key(tmp_path):
    bad = small_spec()
    bad["trajectory"]["dt"] = 1e20  # 6e21 steps of 1/60 s: past any int
    path = write_spec(tmp_path / "bad.json", bad)
    with pytest.raises(ooze.SceneError) as caught:
        ooze.DatasetSpec.load(str(path))
    issues = {i.path: i for i in caught.value.issues}
    assert set(issues) == {"trajectory.dt"}
    assert "at most 1000000 of the scene's time steps" in issues["trajectory.dt"].message


def test_a_spec_with_sources_or_drains_is_refused_with_the_reason(tmp_path):
    for key in ("sources", "drains"):
        scene = {"domain": {"width": 1, "height": 0.8}, "spacing": 0.025, key: []}
        with pytest.raises(ooze.SceneError) as caught:
            spec_of(tmp_path, scene=scene)
        assert any(key in i.message and "same particles" in i.message
                   for i in caught.value.issues)


def test_the_cli_checks_the_spec_before_anything_runs(cli, tmp_path):
    bad = small_spec(splits={"train": 0})
    path = write_spec(tmp_path / "bad.json", bad)
    out = tmp_path / "out"
    run = subprocess.run([cli, "dataset", str(path), "--out", str(out)], capture_output=True,
                         text=True)
    assert run.returncode == 2
    assert f"{path}:" in run.stderr and "splits" in run.stderr
    assert not (out / "metadata.json").exists()


# --- determinism ------------------------------------------------------------


def test_a_trajectory_is_the_same_bytes_for_any_thread_count_and_order(tmp_path):
    spec = spec_of(tmp_path)
    one = ds.simulate(spec, "train", 2, threads=1)
    ds.simulate(spec, "train", 0, threads=2)  # another trajectory first
    two = ds.simulate(spec, "train", 2, threads=2)
    for key in one:
        assert one[key].tobytes() == two[key].tobytes(), key
    other = ds.simulate(spec, "train", 1, threads=1)
    assert other["position"].tobytes() != one["position"].tobytes()


def test_positions_are_in_id_order_and_the_count_stays_fixed(tmp_path):
    spec = spec_of(tmp_path)
    t = ds.simulate(spec, "valid", 0)
    world = ooze.World(spec.trajectory_scene("valid", 0), threads=1)
    assert np.array_equal(t["position"][0], world.order_by_id()["positions"])
    world.step(spec.write_every)
    assert np.array_equal(t["position"][1], world.order_by_id()["positions"])
    assert t["position"].shape == (spec.frames, len(world), 2)
    assert t["particle_type"].shape == (len(world),)


def test_the_dataset_is_the_same_bytes_for_any_thread_count(tmp_path):
    spec = spec_of(tmp_path)
    ds.generate(spec, tmp_path / "a", threads=1, quiet=True)
    ds.generate(spec, tmp_path / "b", threads=2, quiet=True)
    a = json.loads((tmp_path / "a" / "checksums.json").read_text())
    b = json.loads((tmp_path / "b" / "checksums.json").read_text())
    assert a == b
    assert set(a["sha256"]) == {"metadata.json", "train.h5", "valid.h5", "test.h5"}


# --- the layouts, read as their loaders read them -----------------------------


def recomputed_statistics(trajectories, fluid_mask):
    """LagrangeBench's compute_statistics_h5, over the fluid particles."""
    vel_means, acc_means, vels, accs = [], [], [], []
    for x, fluid in zip(trajectories, fluid_mask):
        x = x[:, fluid].astype(np.float64)
        v = x[1:] - x[:-1]
        a = v[1:] - v[:-1]
        vels.append(v)
        accs.append(a)
        vel_means.append(v.mean((0, 1)))
        acc_means.append(a.mean((0, 1)))
    vm, am = np.mean(vel_means, 0), np.mean(acc_means, 0)
    vs = np.sqrt(np.mean([((v - vm) ** 2).mean((0, 1)) for v in vels], 0))
    acs = np.sqrt(np.mean([((a - am) ** 2).mean((0, 1)) for a in accs], 0))
    return vm, vs, am, acs


def test_the_lagrangebench_layout_loads_as_its_h5dataset_reads_it(tmp_path):
    spec = spec_of(tmp_path)
    out = tmp_path / "lb"
    ds.generate(spec, out, quiet=True)
    meta = json.loads((out / "metadata.json").read_text())
    for key in ("dim", "dt", "write_every", "dx", "bounds", "default_connectivity_radius",
                "sequence_length_train", "sequence_length_test", "num_trajs_train",
                "num_trajs_test", "num_particles_max", "periodic_boundary_conditions",
                "vel_mean", "vel_std", "acc_mean", "acc_std"):
        assert key in meta, key
    assert meta["dim"] == 2 and len(meta["vel_mean"]) == 2
    # LagrangeBench's time between frames is dt * write_every.
    assert meta["dt"] * meta["write_every"] == pytest.approx(spec.dt)
    assert np.asarray(meta["bounds"]).shape == (2, 2)
    assert not np.asarray(meta["periodic_boundary_conditions"]).any()
    trajectories, masks, n_max = [], [], 0
    for split, count in (("train", 3), ("valid", 1), ("test", 1)):
        with h5py.File(out / f"{split}.h5", "r") as f:
            keys = list(f.keys())
            assert keys == [f"{k:05d}" for k in range(count)]
            length = f["00000/position"].shape[0]  # the loader's sequence length
            for key in keys:
                position = f[f"{key}/position"][()]
                types = f[f"{key}/particle_type"][()]
                assert position.dtype == np.float32 and position.ndim == 3
                assert position.shape[0] == length == spec.frames
                assert position.shape[2] == 2 and types.shape == (position.shape[1],)
                assert np.issubdtype(types.dtype, np.integer)
                assert set(np.unique(types)) <= {5, 7}  # water, slime (goop)
                material = f[f"{key}/material"][()]  # Ooze's own, beside the types
                names = {spec.material_names[m] for m in np.unique(material)}
                assert names <= {"water", "slime"} and material.shape == types.shape
                assert np.array_equal(types, np.where(material == spec.material_names.index(
                    "water"), 5, 7))
                trajectories.append(position)
                masks.append(np.ones(len(types), bool))
                n_max = max(n_max, position.shape[1])
    assert meta["num_particles_max"] == n_max
    assert meta["sequence_length_train"] == spec.frames
    vm, vs, am, acs = recomputed_statistics(trajectories, masks)
    np.testing.assert_allclose(meta["vel_mean"], vm, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(meta["vel_std"], vs, rtol=1e-9)
    np.testing.assert_allclose(meta["acc_mean"], am, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(meta["acc_std"], acs, rtol=1e-9)


def test_the_gns_layout_loads_as_its_data_loader_reads_it(tmp_path):
    spec = spec_of(tmp_path, output={"format": "gns", "material_property": True},
                   gravity_changes=[{"time": 0.25, "gravity": [4.0, -9.81]}])
    out = tmp_path / "gns"
    ds.generate(spec, out, quiet=True)
    meta = json.loads((out / "metadata.json").read_text())
    for key in ("bounds", "sequence_length", "default_connectivity_radius", "dim", "dt",
                "vel_mean", "vel_std", "acc_mean", "acc_std", "context_mean", "context_std"):
        assert key in meta, key
    assert meta["sequence_length"] == spec.frames
    assert meta["nnode_in"] == 31  # 30 features in 2D and the material property
    trajectories = []
    for split in ("train", "valid", "test"):
        data = np.load(out / f"{split}.npz", allow_pickle=True)["gns_data"]
        densities = {1.0, spec.material_densities[spec.material_names.index("slime")] / 1000}
        for positions, particle_type, material_property in data:  # gns/data_loader.py
            assert all(min(abs(v - d) for d in densities) < 1e-6
                       for v in np.unique(material_property))
            assert material_property.shape == particle_type.shape
            assert positions.dtype == np.float32 and positions.shape[-1] == 2
            assert positions.shape[0] == spec.frames
            assert particle_type.shape == (positions.shape[1],)
            trajectories.append(positions)
        context = np.load(out / f"{split}_context.npz")
        assert len(context.files) == len(data)
        gravity = context["simulation_trajectory_0"]
        assert gravity.shape == (spec.frames, 2)
        # The schedule: 4 m/s^2 sideways from t = 0.25 s, frame 5 at 0.05 s a frame.
        assert gravity[4, 0] == 0 and gravity[5, 0] == pytest.approx(4.0)
        assert meta["dt"] == pytest.approx(spec.dt)  # gns: the time between frames
    vm, vs, am, acs = recomputed_statistics(trajectories, [slice(None)] * len(trajectories))
    np.testing.assert_allclose(meta["vel_std"], vs, rtol=1e-9)
    np.testing.assert_allclose(meta["acc_mean"], am, rtol=1e-9, atol=1e-15)
    # Sideways gravity shows in the data: the fluid drifts along +x after the change.
    late = np.concatenate([t[7:, :, 0] - t[6:-1, :, 0] for t in trajectories], axis=1)
    assert late.mean() > 0


def test_boundary_particles_and_normalisation(tmp_path):
    scene = {"domain": {"width": 1, "height": 0.8}, "spacing": 0.025,
             "bodies": [{"name": "crate", "shape": "box", "size": [0.1, 0.1],
                         "position": [0.5, 0.6], "density": 400}]}
    spec = spec_of(tmp_path, scene=scene,
                   output={"format": "gns", "boundary_particles": True, "normalise": True})
    t = ds.simulate(spec, "train", 0)
    types = t["particle_type"]
    fluid = int(t["fluid"])
    assert set(np.unique(types[:fluid])) <= {5, 7}
    walls, rigid = types == 3, types == 0
    assert walls.sum() > 4 * 0.8 / 0.025 - 4 and rigid.sum() >= 4 * 0.1 / 0.025
    x = t["position"]
    assert x.min() >= 0.1 - 1e-6 and x.max() <= 0.9 + 1e-6  # [0.1, 0.9]^2
    assert np.array_equal(x[0, walls], x[-1, walls])  # walls stay
    assert not np.array_equal(x[0, rigid], x[-1, rigid])  # the crate falls
    # The wall samples lie on the domain's edges, mapped like the particles.
    scale = 0.8 / 1.0
    edges = np.array([0.1, 0.1 + scale * 1.0, 0.1 + scale * 0.8])
    on_edge = np.isclose(x[0, walls][:, :, None], edges, atol=1e-6).any(axis=(1, 2))
    assert on_edge.all()


# --- checksums, verify, resume ------------------------------------------------


def test_verify_finds_a_damaged_file(cli, tmp_path):
    spec = spec_of(tmp_path)
    out = tmp_path / "d"
    ds.generate(spec, out, quiet=True)
    ok = subprocess.run([cli, "dataset", "verify", str(out)], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    data = bytearray((out / "valid.h5").read_bytes())
    data[len(data) // 2] ^= 0xFF
    (out / "valid.h5").write_bytes(bytes(data))
    bad = subprocess.run([cli, "dataset", "verify", str(out)], capture_output=True, text=True)
    assert bad.returncode == 1
    assert "valid.h5" in bad.stderr and "differs" in bad.stderr
    assert ds.verify(out) == [f"{out / 'valid.h5'}: SHA-256 differs from checksums.json"]


def test_an_interrupted_run_resumes_without_rewriting_finished_trajectories(tmp_path):
    spec = spec_of(tmp_path)
    ds.generate(spec, tmp_path / "whole", quiet=True)
    out = tmp_path / "resumed"
    ds._prepare(spec, out)
    # The run before stopped after two trajectories, with a third half written.
    for split, index in (("train", 0), ("test", 0)):
        ds.make_shard(spec.text, spec.origin, split, index, str(out))
    (out / ".shards" / "train_00001.npz.tmp").write_bytes(b"half a shard")
    written = {p.name: p.stat().st_mtime_ns for p in (out / ".shards").glob("*.npz")}
    seen = {}
    original = ds.make_shard

    def spy(*args):
        result = original(*args)
        shard = ds._shard_path(args[4], args[2], args[3])
        seen[shard.name] = (result["skipped"], shard.stat().st_mtime_ns)
        return result

    ds.make_shard = spy
    try:
        summary = ds.generate(spec, out, quiet=True)
    finally:
        ds.make_shard = original
    assert summary["resumed"] == 2
    for name, mtime in written.items():
        assert seen[name] == (True, mtime)  # skipped, untouched
    assert (out / "checksums.json").read_text() == (tmp_path / "whole" / "checksums.json").read_text()


def test_shards_of_another_spec_are_refused(tmp_path):
    out = tmp_path / "d"
    ds._prepare(spec_of(tmp_path), out)
    other = spec_of(tmp_path, seed=12)
    with pytest.raises(ds.DatasetError, match="another spec"):
        ds.generate(other, out, quiet=True)


def test_the_example_goop_spec_makes_a_dataset_the_reader_accepts(cli, tmp_path):
    # The issue's command: examples/datasets/goop.json with its full sizes.
    import os

    spec = os.path.join(os.path.dirname(__file__), "..", "..", "examples", "datasets", "goop.json")
    out = tmp_path / "goop-data"
    run = subprocess.run([cli, "dataset", spec, "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "trajectories" in run.stderr  # the summary
    meta = json.loads((out / "metadata.json").read_text())
    with h5py.File(out / "train.h5", "r") as f:
        assert f["00000/position"].shape[0] == meta["sequence_length_train"]
        assert len(f.keys()) == meta["num_trajs_train"]
    assert ds.verify(out) == []
