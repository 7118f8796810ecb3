"""Training data for learned simulators (docs/DATASETS.md).

    ooze.dataset.generate("examples/datasets/goop.json", "goop-data")
    ooze.dataset.generate(spec, "goop-data", client=distributed.Client(...))
    ooze.dataset.verify("goop-data")        # [] when every checksum matches

Each trajectory is one task: it simulates its scene (drawn from the spec's
seeded stream, so the same on every machine) and writes its own shard. The
shards are then merged in order into the final files, so a run on a Dask
cluster gives the same bytes as a serial one, and an interrupted run resumes
from the shards already written. `python3 -m ooze.dataset` (and `ooze
dataset`) is the command line.
"""

import argparse
import hashlib
import json
import os
import pathlib
import shutil
import sys
import time
import uuid
import zipfile

import numpy as np

from ._core import DatasetSpec, SceneError, SimulationError, World, _boundary_samples

SPLITS = ("train", "valid", "test")
SHARDS = ".shards"
# LagrangeBench's NodeType (lagrangebench/utils.py): walls are kinematic there.
LAGRANGEBENCH_WALL, LAGRANGEBENCH_MOVING_WALL = 1, 2
# The graph-network datasets' table (learning_to_simulate).
GNS_RIGID, GNS_BOUNDARY = 0, 3
# LagrangeBench's convention: a standard deviation this small is taken as 1.
MIN_STD = 1e-7


class DatasetError(Exception):
    """A dataset that cannot be generated or verified as asked."""


class OutputError(DatasetError):
    """An --out directory that cannot take this dataset."""


# --- one trajectory ---------------------------------------------------------


def _gravity_at(spec, t, initial, time_step):
    """The scheduled gravity at time t; a change counts from the step that
    starts within half a step of its time (the clock adds up float steps)."""
    gravity = initial
    for start, g in spec.gravity_changes:
        if t + 0.5 * time_step >= start:
            gravity = g
    return gravity


def _boundary_types(spec):
    if spec.format == "gns":
        return GNS_BOUNDARY, GNS_RIGID
    return LAGRANGEBENCH_WALL, LAGRANGEBENCH_MOVING_WALL


def _body_points(local, body):
    c, s = np.cos(body["angle"]), np.sin(body["angle"])
    x, y = body["position"]
    return np.stack([x + c * local[:, 0] - s * local[:, 1],
                     y + s * local[:, 0] + c * local[:, 1]], axis=1).astype(np.float32)


def simulate(spec, split, index, threads=1):
    """Runs one trajectory and returns its arrays: position (T x N x 2
    float32, fluid particles in id order, then boundary particles),
    particle_type (N int64), material (N int64, -1 for boundary particles),
    gravity (T x 2 float32, the gravity of each frame) and fluid (how many of
    the N are fluid)."""
    world = World(spec.trajectory_scene(split, index), threads=threads)
    initial = world.gravity
    time_step = spec.dt / spec.write_every
    fluid_types = np.asarray(spec.material_types, dtype=np.int64)
    ids = world.order_by_id(density=False)
    n_fluid = len(ids["ids"])
    fixed, body_local = np.zeros((0, 2), np.float32), []
    if spec.boundary_particles:
        samples = _boundary_samples(world, spec.spacing)
        fixed, body_local = samples["fixed"], samples["bodies"]
    wall_type, body_type = _boundary_types(spec)
    types = np.concatenate([fluid_types[ids["materials"]],
                            np.full(len(fixed), wall_type, np.int64)]
                           + [np.full(len(p), body_type, np.int64) for p in body_local])
    # Ooze's material of each particle (-1 for boundary particles): the layouts'
    # types cannot tell water from oil, this can.
    material = np.concatenate([ids["materials"].astype(np.int64),
                               np.full(len(types) - n_fluid, -1, np.int64)])
    position = np.empty((spec.frames, len(types), 2), np.float32)
    gravity = np.empty((spec.frames, 2), np.float32)
    for frame in range(spec.frames):
        if frame > 0:
            for _ in range(spec.write_every):
                world.gravity = _gravity_at(spec, world.time, initial, time_step)
                world.step()
        by_id = world.order_by_id(density=False)
        if len(by_id["ids"]) != n_fluid:
            raise DatasetError(f"{split} trajectory {index}: the particle count changed")
        parts = [by_id["positions"], fixed]
        parts += [_body_points(p, b) for p, b in zip(body_local, world.bodies)]
        position[frame] = np.concatenate(parts)
        # The gravity from this frame on: what the next steps feel.
        gravity[frame] = _gravity_at(spec, world.time, initial, time_step)
    world.close()
    if spec.normalise:
        position = _normalised(spec, position)
    return {"position": position, "particle_type": types, "material": material,
            "gravity": gravity, "fluid": np.int64(n_fluid)}


def _scale(spec):
    return 0.8 / max(spec.domain)


def _normalised(spec, position):
    """The domain into [0.1, 0.9]^2, its aspect kept, as the learned-physics sets do."""
    return (0.1 + _scale(spec) * position).astype(np.float32)


# --- shards: one file per trajectory, written whole or not at all -----------


def write_npz(path, arrays):
    """An uncompressed .npz with fixed timestamps, so the same arrays always
    give the same bytes (numpy's savez stamps the time). Written to a
    temporary name, then renamed: a file that exists is complete."""
    path = pathlib.Path(path)
    # A name of its own: two runs of one task (a worker Dask gave up on) never
    # write the same file.
    tmp = path.with_name(f"{path.name}.{os.getpid()}.{uuid.uuid4().hex}.tmp")
    with open(tmp, "wb") as raw:
        with zipfile.ZipFile(raw, "w", compression=zipfile.ZIP_STORED) as z:
            for name, array in arrays.items():
                info = zipfile.ZipInfo(name + ".npy", date_time=(1980, 1, 1, 0, 0, 0))
                info.external_attr = 0o644 << 16
                with z.open(info, "w", force_zip64=True) as f:
                    np.lib.format.write_array(f, np.asanyarray(array), allow_pickle=True)
        raw.flush()
        os.fsync(raw.fileno())  # on disk before the name says it is complete
    os.replace(tmp, path)


def _shard_path(out, split, index):
    return pathlib.Path(out) / SHARDS / f"{split}_{index:05d}.npz"


def make_shard(spec_text, origin, split, index, out, threads=1):
    """One task: simulates a trajectory and writes its shard, unless a shard
    is there already (a resumed run). Returns what the progress display needs.
    Takes the spec's text, not the spec, so that it travels to Dask workers."""
    path = _shard_path(out, split, index)
    spec = DatasetSpec.from_json(spec_text, origin)
    if path.exists():
        if _shard_ok(path, spec.frames):
            return {"split": split, "index": index, "skipped": True, "seconds": 0.0,
                    "particles": 0, "frames": 0}
        path.unlink()  # damaged since it was written: made again
    start = time.perf_counter()
    try:
        arrays = simulate(spec, split, index, threads)
    except SimulationError as e:
        raise DatasetError(f"{split} trajectory {index}: {e}") from None
    write_npz(path, arrays)
    return {"split": split, "index": index, "skipped": False,
            "seconds": time.perf_counter() - start,
            "particles": int(arrays["position"].shape[1]), "frames": spec.frames}


def _shard_ok(path, frames):
    try:
        with np.load(path) as z:
            return (set(z.files) >= {"position", "particle_type", "material", "gravity",
                                     "fluid"} and z["position"].shape[0] == frames)
    except (OSError, ValueError, zipfile.BadZipFile, EOFError):
        return False


def _read_shard(out, split, index):
    with np.load(_shard_path(out, split, index)) as z:
        return {k: z[k] for k in z.files}


# --- statistics, as LagrangeBench computes them -----------------------------


def _differences(t):
    x = t["position"][:, : int(t["fluid"])].astype(np.float64)
    vel = x[1:] - x[:-1]
    return vel, vel[1:] - vel[:-1]


def statistics(trajectories):
    """vel and acc mean and std per component, over the fluid particles:
    velocity x_t - x_{t-1} and acceleration v_t - v_{t-1} per frame (not over
    dt: the models step with dt = 1). Each trajectory's mean over frames and
    particles, averaged over trajectories; the std from the mean squares about
    that mean, likewise; a std under 1e-7 is 1 (lagrangebench data_gen).
    trajectories() gives an iterator over them: two passes, one trajectory in
    memory at a time."""
    vel_means, acc_means = [], []
    for t in trajectories():
        if int(t["fluid"]) == 0:
            continue  # no fluid, nothing to average
        vel, acc = _differences(t)
        vel_means.append(vel.mean(axis=(0, 1)))
        acc_means.append(acc.mean(axis=(0, 1)))
    if not vel_means:
        return {"vel_mean": [0.0, 0.0], "vel_std": [1.0, 1.0], "acc_mean": [0.0, 0.0],
                "acc_std": [1.0, 1.0]}
    vel_mean, acc_mean = np.mean(vel_means, axis=0), np.mean(acc_means, axis=0)
    vel_squares, acc_squares = [], []
    for t in trajectories():
        if int(t["fluid"]) == 0:
            continue
        vel, acc = _differences(t)
        vel_squares.append(((vel - vel_mean) ** 2).mean(axis=(0, 1)))
        acc_squares.append(((acc - acc_mean) ** 2).mean(axis=(0, 1)))
    vel_std, acc_std = np.sqrt(np.mean(vel_squares, axis=0)), np.sqrt(np.mean(acc_squares, axis=0))
    vel_std[vel_std < MIN_STD] = 1.0
    acc_std[acc_std < MIN_STD] = 1.0
    return {"vel_mean": vel_mean.tolist(), "vel_std": vel_std.tolist(),
            "acc_mean": acc_mean.tolist(), "acc_std": acc_std.tolist()}


def _context_statistics(trajectories):
    g = np.concatenate([t["gravity"].astype(np.float64) for t in trajectories()])
    std = g.std(axis=0)
    std[std < MIN_STD] = 1.0
    return {"context_mean": g.mean(axis=0).tolist(), "context_std": std.tolist()}


# --- the final files ----------------------------------------------------------


def _bounds(spec):
    w, h = spec.domain
    if spec.normalise:
        s = _scale(spec)
        return [[0.1, 0.1 + s * w], [0.1, 0.1 + s * h]]
    return [[0.0, w], [0.0, h]]


def _length_scale(spec):
    return _scale(spec) if spec.normalise else 1.0


def _write_lagrangebench(spec, out, split, count):
    import h5py

    path = pathlib.Path(out) / f"{split}.h5"
    tmp = path.with_name(path.name + ".tmp")
    # No timestamps in the objects, so the bytes depend on the data alone.
    with h5py.File(tmp, "w", track_order=False) as f:
        for index in range(count):
            shard = _read_shard(out, split, index)
            group = f.create_group(f"{index:05d}")
            group.create_dataset("position", data=shard["position"], track_times=False)
            group.create_dataset("particle_type", data=shard["particle_type"],
                                 track_times=False)
            # Read by nothing in LagrangeBench: Ooze's material per particle.
            group.create_dataset("material", data=shard["material"], track_times=False)
    os.replace(tmp, path)


def _material_property(spec, shard):
    """Each particle's density over water's (0 for boundary particles): the
    optional third element of a graph-network trajectory."""
    names = spec.material_names
    water = spec.material_densities[names.index("water")] if "water" in names else 1000.0
    densities = np.asarray(spec.material_densities, dtype=np.float64) / water
    m = shard["material"]
    return np.where(m >= 0, densities[np.maximum(m, 0)], 0.0)


def _write_gns(spec, out, split, count, with_context):
    trajectories = np.empty(count, dtype=object)
    contexts = {}
    for index in range(count):
        shard = _read_shard(out, split, index)
        item = (shard["position"], shard["particle_type"])
        if spec.material_property:
            item += (_material_property(spec, shard),)
        trajectories[index] = item
        contexts[f"simulation_trajectory_{index}"] = shard["gravity"]
    write_npz(pathlib.Path(out) / f"{split}.npz", {"gns_data": trajectories})
    if with_context:
        write_npz(pathlib.Path(out) / f"{split}_context.npz", contexts)


def _metadata(spec, counts, stats, particles_max):
    radius = spec.h * _length_scale(spec)
    common = {"dim": 2, "bounds": _bounds(spec), "default_connectivity_radius": radius, **stats}
    if spec.format == "gns":
        # dt: the time between frames, as in the WaterDrop set's metadata.
        meta = {**common, "dt": spec.dt, "sequence_length": spec.frames}
        if spec.material_property:
            # gns/learned_simulator.py: 30 node and 3 edge features in 2D, one more
            # node feature for the material property.
            meta.update({"nnode_in": 31, "nedge_in": 3, "material_feature_len": 1})
    else:
        # LagrangeBench takes dt * write_every as the time between frames.
        meta = {**common, "dt": spec.dt / spec.write_every, "write_every": spec.write_every,
                "dx": spec.spacing * _length_scale(spec),
                "sequence_length_train": spec.frames, "sequence_length_test": spec.frames,
                "num_trajs_train": counts["train"], "num_trajs_test": counts["test"],
                "num_particles_max": particles_max,
                "periodic_boundary_conditions": [False, False],
                "case": spec.name, "solver": "Ooze (Clavet, Beaudoin & Poulin 2005)"}
    meta["ooze"] = {"spec": spec.name, "seed": spec.seed, "format": spec.format,
                    "num_trajs_valid": counts["valid"], "normalised": spec.normalise,
                    "boundary_particles": spec.boundary_particles,
                    "particle_types": dict(zip(spec.material_names, spec.material_types)),
                    "gravity_changes": spec.gravity_changes}
    return meta


def _sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _final_files(spec, with_context):
    names = ["metadata.json"]
    for split in SPLITS:
        names.append(f"{split}.npz" if spec.format == "gns" else f"{split}.h5")
        if spec.format == "gns" and with_context:
            names.append(f"{split}_context.npz")
    return names


def merge(spec, out):
    """The final files from the shards, in order, then metadata.json and
    checksums.json; the shards are removed once all is written."""
    counts = spec.trajectories
    with_context = bool(spec.gravity_changes)

    def everything():
        return (_read_shard(out, s, k) for s in SPLITS for k in range(counts[s]))

    stats = statistics(everything)
    if spec.format == "gns" and with_context:
        stats.update(_context_statistics(everything))
    particles_max = max(int(t["position"].shape[1]) for t in everything())
    for split in SPLITS:
        if spec.format == "gns":
            _write_gns(spec, out, split, counts[split], with_context)
        else:
            _write_lagrangebench(spec, out, split, counts[split])
    meta = _metadata(spec, counts, stats, particles_max)
    (pathlib.Path(out) / "metadata.json").write_text(json.dumps(meta, indent=2) + "\n")
    sums = {name: _sha256(pathlib.Path(out) / name) for name in _final_files(spec, with_context)}
    (pathlib.Path(out) / "checksums.json").write_text(
        json.dumps({"sha256": sums}, indent=2, sort_keys=True) + "\n")
    shutil.rmtree(pathlib.Path(out) / SHARDS)
    return sums


def verify(out):
    """Every problem with a dataset's files against its checksums.json; [] when none."""
    out = pathlib.Path(out)
    try:
        sums = json.loads((out / "checksums.json").read_text())["sha256"]
    except (OSError, ValueError, KeyError) as e:
        return [f"{out / 'checksums.json'}: cannot be read ({e})"]
    problems = []
    for name, expected in sorted(sums.items()):
        path = out / name
        if not path.is_file():
            problems.append(f"{path}: missing")
        elif _sha256(path) != expected:
            problems.append(f"{path}: SHA-256 differs from checksums.json")
    return problems


# --- the run ----------------------------------------------------------------


class Progress:
    """Trajectories done, throughput and ETA on one line (plain lines off a terminal)."""

    def __init__(self, total, quiet):
        self.total, self.quiet = total, quiet
        self.done = self.frames = 0
        self.start = time.perf_counter()
        self.tty = sys.stderr.isatty()

    def update(self, result):
        self.done += 1
        self.frames += result["frames"]
        if self.quiet:
            return
        elapsed = time.perf_counter() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else 0.0
        width = 30
        filled = int(width * self.done / self.total)
        line = (f"[{'#' * filled}{'.' * (width - filled)}] {self.done}/{self.total} "
                f"trajectories  {self.frames / max(elapsed, 1e-9):.0f} frames/s  "
                f"ETA {eta:.0f} s")
        end = "" if self.tty and self.done < self.total else "\n"
        print(("\r" if self.tty else "") + line, end=end, file=sys.stderr, flush=True)


def _as_spec(spec):
    return spec if isinstance(spec, DatasetSpec) else DatasetSpec.load(str(spec))


def _prepare(spec, out):
    """Makes DIR and its shard folder, refusing a DIR with another spec's shards."""
    shards = pathlib.Path(out) / SHARDS
    shards.mkdir(parents=True, exist_ok=True)
    marker = shards / "spec.sha256"
    digest = hashlib.sha256(spec.text.encode()).hexdigest()
    if marker.exists() and marker.read_text().strip() != digest:
        raise OutputError(f"{out} holds the shards of another spec: give a new --out, "
                           f"or delete {shards}")
    marker.write_text(digest + "\n")
    for stale in shards.glob("*.tmp"):  # shards a killed run left half-written
        stale.unlink()


def _client(client):
    if client is None or not isinstance(client, str):
        return client
    import distributed

    return distributed.Client(client)


def generate(spec, out, client=None, threads=1, quiet=False):
    """Generates the dataset of a spec (a path or a DatasetSpec) into out.

    client: None to run here, a distributed.Client, or a scheduler address
    ("tcp://host:8786"). Each trajectory is one task writing its own shard;
    Dask retries a task whose worker dies. Returns a summary dict."""
    spec = _as_spec(spec)
    out = pathlib.Path(out).resolve()  # the workers' working directories differ
    _prepare(spec, out)
    tasks = [(spec.text, spec.origin, split, index, str(out), threads)
             for split in SPLITS for index in range(spec.trajectories[split])]
    progress = Progress(len(tasks), quiet)
    results = []
    start = time.perf_counter()
    own_client = isinstance(client, str)
    client = _client(client)
    if client is None:
        for task in tasks:
            results.append(make_shard(*task))
            progress.update(results[-1])
    else:
        import distributed

        run_id = uuid.uuid4().hex  # keys of this run only, never an old run's futures
        try:
            futures = [client.submit(make_shard, *task, pure=False, retries=3,
                                     key=f"ooze-{spec.name}-{task[2]}-{task[3]}-{run_id}")
                       for task in tasks]
            for future in distributed.as_completed(futures):
                results.append(future.result())
                progress.update(results[-1])
        finally:
            if own_client:
                client.close()
    sums = merge(spec, out)
    made = [r for r in results if not r["skipped"]]
    summary = {
        "trajectories": len(tasks), "resumed": len(tasks) - len(made),
        "particles": sum(r["particles"] for r in made), "frames": sum(r["frames"] for r in made),
        "bytes": sum((out / name).stat().st_size for name in sums),
        "seconds": time.perf_counter() - start,
        "seconds_per_trajectory": (sum(r["seconds"] for r in made) / len(made)) if made else 0.0,
    }
    if not quiet:
        made_count = max(len(made), 1)
        print(f"{out}: {summary['trajectories']} trajectories ({summary['resumed']} resumed): "
              f"{summary['frames']} frames, {summary['particles']} particles in all "
              f"({summary['particles'] / made_count:.0f} a trajectory), "
              f"{summary['bytes'] / 1e6:.1f} MB, {summary['seconds']:.1f} s "
              f"({summary['seconds_per_trajectory']:.2f} s per trajectory)", file=sys.stderr)
    return summary


def main(argv=None):
    """`python3 -m ooze.dataset SPEC --out DIR` and `... verify DIR`; exit 0, 1 or 2."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["verify"]:
        parser = argparse.ArgumentParser(prog="ooze dataset verify")
        parser.add_argument("dir")
        args = parser.parse_args(argv[1:])
        problems = verify(args.dir)
        for p in problems:
            print(f"ooze dataset verify: {p}", file=sys.stderr)
        if not problems:
            print(f"{args.dir}: every checksum matches")
        return 1 if problems else 0
    parser = argparse.ArgumentParser(prog="ooze dataset",
                                     description="Generate a dataset for learned simulators")
    parser.add_argument("spec")
    parser.add_argument("--out", required=True)
    parser.add_argument("--scheduler", help="a Dask scheduler's address, tcp://HOST:8786")
    parser.add_argument("--threads", type=int, default=1,
                        help="solver threads per trajectory (default 1)")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    if not 0 <= args.threads <= 1024:
        parser.error("--threads must be 0 (all cores) to 1024")
    try:
        generate(args.spec, args.out, client=args.scheduler, threads=args.threads,
                 quiet=args.quiet)
    except SceneError as e:
        print(e, file=sys.stderr)
        return 2
    except (OSError, OutputError) as e:
        print(f"ooze dataset: {e}", file=sys.stderr)
        return 2
    except DatasetError as e:
        print(f"ooze dataset: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
