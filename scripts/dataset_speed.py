"""docs/DATASETS.md, "Speed": PYTHONPATH=build/python python3 scripts/dataset_speed.py SPEC"""
import shutil
import sys

import distributed

import ooze.dataset as ds

def main():
    """Times ooze.dataset.generate on a LocalCluster of 2 worker processes, twice."""
    spec = sys.argv[1]
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as c, distributed.Client(c) as client:
        for rep in range(2):
            shutil.rmtree("/tmp/dask_out", ignore_errors=True)
            s = ds.generate(spec, "/tmp/dask_out", client=client, quiet=True)
            print(spec.split("/")[-1], "dask 2 workers", round(s["seconds"], 2), "s", round(s["seconds_per_trajectory"], 2), "s/traj", flush=True)

if __name__ == "__main__":
    main()
