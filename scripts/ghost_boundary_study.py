#!/usr/bin/env python3
"""The body boundary's two models, the table and the ghosts, under a setting.

    PYTHONPATH=build/python python3 scripts/ghost_boundary_study.py [--cohesions C,C,...] [KEY=VALUE ...]

KEY=VALUE are overrides by JSON path for every world, as `ooze run --set`;
`ratio=R` sets h = R x spacing. Prints, for each boundary (the table, then the
ghosts at each body cohesion):
  - the rms speed from 6 to 8 s of a 2.4 x 0.5 m pool with a 0.2 m box, and
    with a circle of 0.1 m radius, held in it (docs/MODEL.md section 13);
  - how far the water climbs a held wall above the far surface (meniscus_rise);
  - floating_boxes at 12 s: each box's submerged fraction, by the measure of
    scripts/issue10_targets.py, and its angle.
Single runs (docs/MODEL.md section 4, "The body boundary as ghost particles").
"""
import argparse
import json
import math
import sys

import numpy as np
import ooze
from issue10_targets import floating_box_depths
from scene_overrides import parse_overrides

SPACING = 0.02


def settings(base):
    out = {k: v for k, v in base.items() if k != "ratio"}
    if "ratio" in base:
        out["h"] = base["ratio"] * SPACING
        out["spacing"] = SPACING
    return out


def held_pool_rms(body, sets):
    scene = {
        "name": "held_pool",
        "domain": {"width": 2.4, "height": 1.0},
        "blocks": [{"shape": "rectangle", "material": "water", "min": [0, 0], "max": [2.4, 0.5]}],
        "bodies": [dict(body, name="held", position=[1.2, 0.4], dynamic=False)],
    }
    w = ooze.World(ooze.Scene.from_json(json.dumps(scene), overrides=sets))
    w.run(6.0)
    squares = []
    for _ in range(120):
        w.step()
        v = w.velocities.astype(np.float64)
        squares.append((v**2).sum(1).mean())
    return math.sqrt(np.mean(squares))


def meniscus_rise(sets):
    """How far the water climbs a held wall (a 0.2 x 0.6 m box standing in the
    pool) over the surface far from it, at 8 s: the highest particle within a
    spacing of each side, over the median top of 2 cm columns 0.5 m away. > 0:
    the fluid wets the wall (contact angle under 90 degrees)."""
    scene = {
        "name": "held_wall",
        "domain": {"width": 2.4, "height": 1.0},
        "blocks": [{"shape": "rectangle", "material": "water", "min": [0, 0], "max": [2.4, 0.5]}],
        "bodies": [{"name": "wall", "shape": "box", "size": [0.2, 0.6], "position": [1.2, 0.4],
                    "dynamic": False}],
    }
    w = ooze.World(ooze.Scene.from_json(json.dumps(scene), overrides=sets))
    w.run(8.0)
    x = w.positions.astype(np.float64)
    far = [x[(x[:, 0] >= x0) & (x[:, 0] < x0 + 0.02), 1].max()
           for x0 in np.arange(0.1, 0.6, 0.02)] + \
          [x[(x[:, 0] >= x0) & (x[:, 0] < x0 + 0.02), 1].max()
           for x0 in np.arange(1.8, 2.3, 0.02)]
    at_left = x[(x[:, 0] > 1.1 - 0.02) & (x[:, 0] < 1.1), 1].max()
    at_right = x[(x[:, 0] > 1.3) & (x[:, 0] < 1.3 + 0.02), 1].max()
    return 0.5 * (at_left + at_right) - float(np.median(far))


def report(label, sets):
    box = held_pool_rms({"shape": "box", "size": [0.2, 0.2]}, sets)
    circle = held_pool_rms({"shape": "circle", "radius": 0.1}, sets)
    w = ooze.World(ooze.load_scene("floating_boxes", overrides=sets))
    w.run(12.0)
    depths = " ".join(f"{name} {sub:.3f} (angle {angle:+.2f})"
                      for name, sub, angle in floating_box_depths(w))
    rise = meniscus_rise(sets)
    print(f"{label}: held pool rms {box:.4f} (box) {circle:.4f} (circle) m/s; "
          f"meniscus {rise * 100:+.1f} cm; {depths}",
          flush=True)


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("--cohesions", default="1,0.5,0.25,0")
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args(argv)
    base = settings(parse_overrides(args.overrides))
    report("table", dict(base, **{"relaxation.body_boundary": "table"}))
    for c in (float(x) for x in args.cohesions.split(",")):
        report(f"ghosts, body_cohesion {c}",
               dict(base, **{"relaxation.body_boundary": "ghosts", "relaxation.body_cohesion": c}))


if __name__ == "__main__":
    main(sys.argv[1:])
