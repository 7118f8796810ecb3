"""ooze dataset on a real Dask cluster: a distributed.LocalCluster of two
worker processes on loopback gives the serial run's bytes, and a worker
killed mid-run loses no trajectory."""

import json
import os
import signal
import threading
import time

import distributed
import pytest

import ooze
import ooze.dataset as ds
from dataset_specs import small_spec, write_spec


@pytest.fixture
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as c:
        with distributed.Client(c) as client:
            yield client


def checksums(out):
    return json.loads((out / "checksums.json").read_text())


def test_a_local_cluster_gives_the_serial_bytes(tmp_path, cluster):
    spec = ooze.DatasetSpec.load(str(write_spec(tmp_path / "spec.json", small_spec())))
    ds.generate(spec, tmp_path / "serial", quiet=True)
    summary = ds.generate(spec, tmp_path / "dask", client=cluster, quiet=True)
    assert summary["trajectories"] == 5 and summary["resumed"] == 0
    assert checksums(tmp_path / "dask") == checksums(tmp_path / "serial")


def test_a_killed_worker_loses_no_trajectory(tmp_path, cluster):
    # Longer trajectories, so that the kill lands while tasks run.
    spec = ooze.DatasetSpec.load(str(write_spec(
        tmp_path / "spec.json",
        small_spec(trajectory={"frames": 40, "dt": 0.05},
                   splits={"train": 6, "valid": 1, "test": 1}))))
    ds.generate(spec, tmp_path / "serial", quiet=True)
    pids = cluster.run(os.getpid)
    killed = {}

    def kill_one_busy_worker():
        deadline = time.time() + 60
        while time.time() < deadline and not killed:
            processing = cluster.processing()
            busy = [w for w, tasks in processing.items() if tasks and w in pids]
            if busy:
                killed["worker"], killed["tasks"] = busy[0], list(processing[busy[0]])
                os.kill(pids[busy[0]], signal.SIGKILL)
            time.sleep(0.05)

    killer = threading.Thread(target=kill_one_busy_worker)
    killer.start()
    summary = ds.generate(spec, tmp_path / "dask", client=cluster, quiet=True)
    killer.join()
    assert killed, "no worker was busy to kill"
    assert killed["tasks"]  # it held a trajectory when it died
    assert summary["trajectories"] == 8
    # Every trajectory made, the lost one again elsewhere: the serial bytes.
    assert checksums(tmp_path / "dask") == checksums(tmp_path / "serial")
