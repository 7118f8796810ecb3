"""A parameter sweep from Python (docs/PYTHON.md): the dam break with water of
five viscosities, the surge front followed through the particle arrays, and a
plot of front position against time.

    PYTHONPATH=build/python python3 examples/python/viscosity_sweep.py \
        --out docs/images/python_viscosity_sweep.png
"""

import argparse

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import ooze

VISCOSITIES = [0.001, 0.01, 0.05, 0.2, 1.0]  # m^2/s: water to honey


def surge_front(world):
    """The front of the surge: the largest x of the fluid touching the floor.
    positions is a view of the solver's memory, read before the next step."""
    x, y = world.positions[:, 0], world.positions[:, 1]
    near_floor = y < 0.05
    return float(x[near_floor].max()) if near_floor.any() else 0.0


def run(viscosity, seconds):
    scene = ooze.load_scene("dam_break",
                            overrides={"materials.water.viscosity_linear": viscosity})
    world = ooze.World(scene)
    times, fronts = [world.time], [surge_front(world)]

    def record(w):
        times.append(w.time)
        fronts.append(surge_front(w))

    world.run(seconds, callback=record)
    return np.array(times), np.array(fronts), world.stats()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=0.8)
    parser.add_argument("--out", default="viscosity_sweep.png")
    args = parser.parse_args()
    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=110)
    for viscosity in VISCOSITIES:
        t, front, stats = run(viscosity, args.seconds)
        ax.plot(t, front, label=f"{viscosity:g} m²/s")
        reached = front >= 2.0
        arrival = f"{t[reached.argmax()]:.3f} s" if reached.any() else "not yet"
        print(f"viscosity {viscosity:g} m^2/s: the front reaches x = 2 m at {arrival}; "
              f"mean density error {stats['density_error']['mean']:.3f}; "
              f"{stats['wall_seconds']:.2f} s of wall time")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("surge front x (m)")
    ax.set_title("dam_break: the surge front for five viscosities")
    ax.legend(title="viscosity_linear")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
