"""The pictures of docs/DATASETS.md: the first train trajectory of each
example spec at four frames, coloured by material (boundary particles grey).
ooze.dataset.simulate gives the very arrays that `ooze dataset` writes.

    PYTHONPATH=build/python python3 scripts/plot_datasets.py docs/images/datasets.png
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import ooze
import ooze.dataset

SETS = ["water_drop", "goop", "multi_density", "bodies"]
COLOURS = {"water": "#2f7fd8", "oil": "#e8b722", "mercury": "#8d9099", "honey": "#8a4b0f",
           "slime": "#5fbf3f", "jelly": "#d04a8a", "clay": "#9a5b3c"}
EXAMPLES = pathlib.Path(__file__).resolve().parent.parent / "examples" / "datasets"


def main():
    out = sys.argv[1]
    fig, axes = plt.subplots(len(SETS), 4, figsize=(11, 2.8 * len(SETS)), dpi=100)
    for row, name in zip(axes, SETS):
        spec = ooze.DatasetSpec.load(str(EXAMPLES / f"{name}.json"))
        t = ooze.dataset.simulate(spec, "train", 0)
        x, material = t["position"], t["material"]
        (x0, x1), (y0, y1) = ooze.dataset._bounds(spec)
        colours = np.array([COLOURS.get(spec.material_names[m], "k") if m >= 0 else "#444444"
                            for m in material])
        for ax, f in zip(row, np.linspace(0, len(x) - 1, 4).astype(int)):
            ax.scatter(x[f, :, 0], x[f, :, 1], s=2, c=colours, linewidths=0)
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            ax.set_title(f"{name}: t = {f * spec.dt:.2f} s, {x.shape[1]} particles", fontsize=9)
    fig.tight_layout()
    fig.savefig(out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
