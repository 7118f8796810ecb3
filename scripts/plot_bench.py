#!/usr/bin/env python3
# Throughput against particle count from `ooze bench --json` files, one line per
# thread count: docs/images/throughput.png in docs/PERFORMANCE.md.
# Usage: scripts/plot_bench.py OUT.png BENCH.json [BENCH.json ...]
# Needs matplotlib (Debian: python3-matplotlib).
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

out, inputs = sys.argv[1], sys.argv[2:]
runs = [r for path in inputs for r in json.load(open(path))["runs"] if "ms_per_substep" in r]
fig, ax = plt.subplots(figsize=(7, 4))
for workload in sorted({r["workload"] for r in runs}):
    for threads in sorted({r["threads"] for r in runs}):
        rs = sorted((r for r in runs if r["workload"] == workload and r["threads"] == threads),
                    key=lambda r: r["particles"])
        if not rs:
            continue
        ax.plot([r["particles"] for r in rs], [r["particle_substeps_per_second"] / 1e6 for r in rs],
                marker="o", label=f"{workload}, {threads} thread{'s' if threads > 1 else ''}")
ax.set_xscale("log")
ax.set_ylim(bottom=0)
ax.set_xlabel("particles")
ax.set_ylabel("million particle-substeps per second")
ax.grid(True, which="both", alpha=0.3)
ax.legend()
ax.set_title("ooze bench (median of the repeats)")
fig.tight_layout()
fig.savefig(out, dpi=110)
