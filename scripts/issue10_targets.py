#!/usr/bin/env python3
"""Issue 10's targets, measured on this build in one command, for any setting.

    PYTHONPATH=build/python python3 scripts/issue10_targets.py [--quick] [--skip-speed] [KEY=VALUE ...]

KEY=VALUE are overrides by JSON path applied to every scene, as `ooze run
--set`; `ratio=R` sets h = R x the scene's spacing in each (for example
ratio=4.4). --quick leaves out the zero-g square of 10,000 particles (the
slowest run); --skip-speed leaves out the real-time bench, which wants a
quiet machine. Each line is one target of the issue, what it measured and
whether it is met; the same measures as the tests and docs/MODEL.md use
(single runs: the layered scenes depend on their first seconds' splashing).
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import ooze
from scene_overrides import parse_overrides

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE_SPACING = 0.02  # the built-in scenes' spacing where they give none


def overrides_for(base, spacing):
    """The user's overrides for a scene at this spacing, `ratio` turned into h."""
    out = {k: v for k, v in base.items() if k != "ratio"}
    if "ratio" in base:
        out["h"] = base["ratio"] * spacing
    return out


def world(scene, base, spacing=SCENE_SPACING, extra=None):
    sets = overrides_for(base, spacing)
    if spacing != SCENE_SPACING or "ratio" in base:
        sets["spacing"] = spacing  # an h alone would set the spacing to h / 3
    sets.update(extra or {})
    return ooze.World(ooze.load_scene(scene, overrides=sets))


def roundness(positions):
    """Smallest over largest outline radius, over 36 sectors about the centre."""
    d = positions - positions.mean(0)
    sector = ((np.arctan2(d[:, 1], d[:, 0]) + math.pi) / (2 * math.pi) * 36).astype(int) % 36
    reach = np.zeros(36)
    np.maximum.at(reach, sector, np.hypot(d[:, 0], d[:, 1]))
    return reach.min() / reach.max()


def heights(w, name):
    return w.positions[w.materials == w.material_names.index(name), 1].astype(np.float64)


def zero_g(base, quick):
    out = []
    for spacing in (0.02, 0.01) + (() if quick else (0.005,)):
        w = world("zero_g_drop", base, spacing)
        w.run(10.0)
        r = roundness(w.positions.astype(np.float64))
        out.append((f"zero-g square, {w.particle_count} particles: roundness at 10 s",
                    f"{r:.3f}", ">= 0.95", r >= 0.95))
    return out


def three_layers(base):
    w = world("three_layers", base)
    w.run(20.0)
    oil = heights(w, "oil")
    below_water = int((oil < heights(w, "water").mean()).sum())
    below_mercury = int((oil < heights(w, "mercury").mean()).sum())
    return [("three_layers at 20 s: oil below water's centre of mass",
             f"{below_water} of {len(oil)}", "< 1%", below_water < 0.01 * len(oil)),
            ("three_layers at 20 s: oil below mercury's centre of mass",
             f"{below_mercury}", "0", below_mercury == 0)]


def two_fluids(base):
    w = world("two_fluids", base)
    w.run(10.0)
    oil, water = heights(w, "oil"), heights(w, "water")
    return [("two_fluids at 10 s: oil's centre of mass over water's",
             f"{oil.mean():.3f} m against {water.mean():.3f} m", "above",
             oil.mean() > water.mean())]


def floating_box_depths(w):
    """(name, submerged fraction, angle) of each box: its area below the free
    surface away from the boxes (the median top of 2 cm columns, plus half a
    spacing)."""
    x, bodies = w.positions.astype(np.float64), w.bodies
    tops = []
    for k in range(int(round(2.4 / 0.02))):  # the free surface away from the boxes
        x0 = k * 0.02
        if any(abs(x0 + 0.01 - b["position"][0]) < 0.25 for b in bodies):
            continue
        column = (x[:, 0] >= x0) & (x[:, 0] < x0 + 0.02)
        if column.any():
            tops.append(x[column, 1].max() + 0.01)
    surface = float(np.median(tops))
    u = (np.arange(200) + 0.5) / 200 * 0.2 - 0.1
    U, V = np.meshgrid(u, u)
    out = []
    for b in bodies:
        c, s = math.cos(b["angle"]), math.sin(b["angle"])
        submerged = float((b["position"][1] + s * U + c * V < surface).mean())
        out.append((b["name"], submerged, b["angle"]))
    return out


def floating_boxes(base):
    w = world("floating_boxes", base)
    w.run(12.0)
    density = {b["name"]: b["density"] for b in w.bodies}
    out = []
    for name, submerged, _ in floating_box_depths(w):
        expected = density[name] / 1000
        out.append((f"floating_boxes at 12 s: {name} submerged",
                    f"{submerged:.3f}", f"{expected:.2f} +- 0.05",
                    abs(submerged - expected) <= 0.05))
    return out


def martin_moyce(base):
    result = subprocess.run(
        [sys.executable, os.path.join(ROOT, "scripts", "martin_moyce_front.py")]
        + [f"{k}={json.dumps(v) if isinstance(v, bool) else v}" for k, v in base.items()
           if k != "ratio"]
        + ([f"h={base['ratio'] * 0.01}"] if "ratio" in base else []),
        capture_output=True, text=True, check=True)
    diffs = [float(line.split()[-1].rstrip("%")) for line in result.stdout.splitlines()[2:]]
    worst = max(diffs, key=abs)
    return [("dam break front against Martin & Moyce, T = 1.22 to 5.09",
             f"{diffs[0]:+.1f}% at T = 1.22, worst {worst:+.1f}%", "within 7.8%",
             abs(worst) <= 7.8)]


def speed(base):
    ooze_binary = os.path.join(ROOT, "build", "ooze")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "rt.json")
        sets = []
        for k, v in overrides_for(base, 0.006).items():
            sets += ["--set", f"{k}={json.dumps(v) if isinstance(v, bool) else v}"]
        subprocess.run([ooze_binary, "bench", "--workload", "realtime", "--spacings", "0.006",
                        "--repeat", "1", "--json", out] + sets, capture_output=True, check=True)
        r = json.load(open(out))["runs"][0]
    met = (not r["failed"] and r["realtime_factor"] >= 1.0 and r["density_error_final"] <= 0.03)
    return [("dam_break at spacing 0.006 on 2 threads (one run)",
             f"{r['realtime_factor']:.3f} of real time, {r['substeps']:.1f} substeps, "
             f"error {100 * r['density_error_final']:.2f}% at 2 s, "
             f"relaxation strength {r['relaxation_strength_mean']:.3f}",
             ">= 1.0, <= 3%", met)]


def main(args):
    quick = "--quick" in args
    skip_speed = "--skip-speed" in args
    base = parse_overrides(a for a in args if not a.startswith("--"))
    rows = zero_g(base, quick) + three_layers(base) + two_fluids(base) + floating_boxes(base)
    rows += martin_moyce(base)
    if not skip_speed:
        rows += speed(base)
    print(f"issue 10's targets with {base or 'the defaults'}:")
    for what, measured, target, met in rows:
        print(f"  {'met  ' if met else 'UNMET'}  {what}: {measured} (target {target})")


if __name__ == "__main__":
    main(sys.argv[1:])
