#!/usr/bin/env python3
# Submerged area fraction of each box in a run: the area of the rotated box below
# the free surface (the median top of the water columns away from every body).
# Usage: ooze run floating_boxes --seconds 8 --report r.json --dump d --dump-every 8
#        scripts/archimedes.py r.json d [half_size=0.1]
import json, csv, math, sys, glob
r = json.load(open(sys.argv[1])); rows = list(csv.DictReader(open(sorted(glob.glob(sys.argv[2] + "/particles_*.csv"))[-1])))
bodies = r["bodies"]
def surface_at(x0, x1):
    ys = [float(p["y"]) for p in rows if x0 <= float(p["x"]) < x1]
    return max(ys) + 0.01 if ys else None
# free surface: columns away from every body
cols = []
for k in range(0, 120):
    x0 = k * 0.02; x1 = x0 + 0.02
    if any(abs(x0 + 0.01 - b["position"][0]) < 0.25 for b in bodies): continue
    s = surface_at(x0, x1)
    if s: cols.append(s)
cols.sort(); surf = cols[len(cols)//2]
def clip_area(poly, y):  # area of polygon below y (Sutherland-Hodgman)
    out = []
    for i in range(len(poly)):
        a, b = poly[i], poly[(i+1) % len(poly)]
        ain, bin_ = a[1] <= y, b[1] <= y
        if ain: out.append(a)
        if ain != bin_:
            t = (y - a[1]) / (b[1] - a[1]); out.append((a[0] + t*(b[0]-a[0]), y))
    return abs(sum(out[i][0]*out[(i+1)%len(out)][1] - out[(i+1)%len(out)][0]*out[i][1] for i in range(len(out)))) / 2 if len(out) > 2 else 0
print("surface", round(surf, 4))
for b in bodies:
    c, s_ = math.cos(b["angle"]), math.sin(b["angle"]); px, py = b["position"]; hx = hy = float(sys.argv[3]) if len(sys.argv) > 3 else 0.1
    poly = [(px + c*x - s_*y, py + s_*x + c*y) for x, y in ((-hx,-hy),(hx,-hy),(hx,hy),(-hx,hy))]
    total = 4*hx*hy
    print(b["name"], "density", b["density"], "submerged fraction", round(clip_area(poly, surf)/total, 3), "expected", b["density"]/1000, "angle", round(b["angle"], 3))
