"""ooze run --export, read back with VTK's own readers and meshio.

Checks: every vtu frame opens in vtkXMLUnstructuredGridReader, and so
does every file ooze.pvd names; the last frame's particles match the run's own report
(count, per-material count, centre of mass and bounds, kinetic energy, fastest
speed) and the CSV export of the same run (ids, densities); the times in
ooze.pvd are the frames' own and the steps the frame rate asks for; bodies are
polygons with their names; springs are lines; the xz plane puts y on z; PLY
frames open in meshio with the same attributes; a directory that cannot be
written is refused with exit code 2 before the run starts.

Usage: export_test.py OOZE_BINARY
"""

import json
import math
import os
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ElementTree

import meshio
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

FAILURES = []


def check(condition, message):
    print(("ok    " if condition else "FAIL  ") + message)
    if not condition:
        FAILURES.append(message)


def ooze(binary, *args):
    return subprocess.run([binary, *args], capture_output=True, text=True)


def read_vtu(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def point_array(grid, name):
    array = grid.GetPointData().GetArray(name)
    return None if array is None else vtk_to_numpy(array)


SPACING = 0.02  # set on every run: a particle's mass is density * spacing^2


def run_and_report(binary, directory, scene, seconds, *flags):
    report = os.path.join(directory, "report.json")
    result = ooze(binary, "run", scene, "--seconds", str(seconds), "--quiet", "--report", report,
                  "--set", f"spacing={SPACING}", *flags)
    if result.returncode != 0:
        raise SystemExit(f"ooze run {scene} failed: {result.stderr}")
    with open(report) as f:
        return json.load(f)


def material_indices(directory):
    with open(os.path.join(directory, "materials.json")) as f:
        return {name: k for k, name in enumerate(json.load(f)["materials"])}


def check_against_report(grid, report, plane, directory):
    points = vtk_to_numpy(grid.GetPoints().GetData())
    velocity = point_array(grid, "velocity")
    material = point_array(grid, "material")
    speed = point_array(grid, "speed")
    ids = point_array(grid, "id")
    density = point_array(grid, "density")
    check(all(a is not None for a in (velocity, material, speed, ids, density)),
          "the frame has id, material, velocity, density and speed")
    check(grid.GetNumberOfPoints() == report["particles"],
          f"particles: {grid.GetNumberOfPoints()} in the file, {report['particles']} in the report")
    up = 1 if plane == "xy" else 2
    flat = 2 if plane == "xy" else 1
    check(np.all(points[:, flat] == 0) and np.all(velocity[:, flat] == 0),
          f"plane {plane}: the unused axis is zero for points and velocities")
    xy = points[:, [0, up]]
    index_of = material_indices(directory)
    kinetic = 0.0
    for m in report["materials"]:
        mine = material == index_of[m["name"]]
        if m["count"] == 0:
            continue
        check(int(mine.sum()) == m["count"], f"{m['name']}: {int(mine.sum())} particles, report {m['count']}")
        centre = xy[mine].mean(axis=0)
        check(np.allclose(centre, m["center_of_mass"], atol=1e-5),
              f"{m['name']}: centre of mass {centre} against the report's {m['center_of_mass']}")
        check(np.allclose(xy[mine].min(axis=0), m["min"]) and np.allclose(xy[mine].max(axis=0), m["max"]),
              f"{m['name']}: bounds match the report")
        # The report's kinetic energy: (1/2) m v^2 with m = density * spacing^2 per particle.
        v2 = (velocity[mine][:, [0, up]].astype(np.float64) ** 2).sum(axis=1)
        kinetic += 0.5 * m["density"] * SPACING ** 2 * v2.sum()
    check(math.isclose(kinetic, report["kinetic_energy"], rel_tol=1e-4),
          f"kinetic energy {kinetic:.6g} against the report's {report['kinetic_energy']:.6g}")
    check(math.isclose(float(speed.max()), report["max_speed"], rel_tol=1e-6),
          f"fastest speed {speed.max():.6g} against the report's {report['max_speed']:.6g}")
    check(np.allclose(speed, np.hypot(velocity[:, 0], velocity[:, up]), rtol=1e-6),
          "speed is the velocity's length")
    return ids, density


def check_pvd(directory, fps, time_step, frames):
    pvd = os.path.join(directory, "ooze.pvd")
    entries = ElementTree.parse(pvd).getroot().find("Collection").findall("DataSet")
    particle_entries = [e for e in entries if e.get("part") == "0"]
    check(len(particle_entries) == frames, f"ooze.pvd lists {len(particle_entries)} frames of {frames}")
    times = [float(e.get("timestep")) for e in particle_entries]
    # Frame k is the first step at or after k / fps.
    expected = [math.ceil(k / fps / time_step - 1e-6) * time_step for k in range(frames)]
    check(np.allclose(times, expected, atol=1e-6), f"the frames' times are k / fps on the steps: {times[:4]}...")
    own = []
    for e in particle_entries:
        grid_reader = vtk.vtkXMLUnstructuredGridReader()
        grid_reader.SetFileName(os.path.join(directory, e.get("file")))
        grid_reader.Update()
        own.append(vtk_to_numpy(grid_reader.GetOutput().GetFieldData().GetArray("TimeValue"))[0])
    check(np.allclose(own, times, atol=1e-12), "each frame's TimeValue is its time in ooze.pvd")
    # Debian's python3-vtk9 does not wrap vtkXMLCollectionReader (ParaView's
    # PVD reader): every file the collection names must open in VTK's reader.
    unreadable = [e.get("file") for e in entries
                  if read_vtu(os.path.join(directory, e.get("file"))).GetNumberOfPoints() == 0
                  and e.get("part") == "0"]
    check(not unreadable, f"every file ooze.pvd names opens in VTK ({len(entries)} entries)")


def test_vtu_with_bodies(binary, work):
    directory = os.path.join(work, "vtu")
    report = run_and_report(binary, work, "floating_boxes", 0.5, "--export", directory,
                            "--export-fps", "10")
    frames = sorted(f for f in os.listdir(directory) if f.startswith("frame_"))
    check(len(frames) == 6, f"0.5 s at 10 fps writes frames 0 to 5: {len(frames)}")
    last = read_vtu(os.path.join(directory, frames[-1]))
    ids, density = check_against_report(last, report, "xy", directory)
    check_pvd(directory, 10, 1 / 60, len(frames))
    bodies = read_vtu(os.path.join(directory, frames[-1].replace("frame_", "bodies_")))
    names = bodies.GetCellData().GetAbstractArray("name")
    got = [names.GetValue(i) for i in range(names.GetNumberOfValues())] if names else []
    expected = [b["name"] for b in report["bodies"]]
    check(bodies.GetNumberOfCells() == len(expected) and got == expected,
          f"bodies are polygons with their names: {got}")
    check(all(bodies.GetCellType(i) == vtk.VTK_POLYGON for i in range(bodies.GetNumberOfCells())),
          "each body is a VTK polygon")
    for k, b in enumerate(report["bodies"]):
        cell = bodies.GetCell(k)
        lo, hi = [1e9, 1e9], [-1e9, -1e9]
        for p in range(cell.GetNumberOfPoints()):
            x, y, _ = bodies.GetPoint(cell.GetPointId(p))
            lo, hi = [min(lo[0], x), min(lo[1], y)], [max(hi[0], x), max(hi[1], y)]
        centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2]
        check(np.allclose(centre, b["position"], atol=0.02),
              f"{b['name']}: the polygon is where the report puts it ({b['position']})")
    # The same run as CSV: the same particles, ids and densities.
    csv_dir = os.path.join(work, "csv")
    run_and_report(binary, work, "floating_boxes", 0.5, "--export", csv_dir, "--export-format",
                   "csv", "--export-fps", "10")
    table = np.genfromtxt(os.path.join(csv_dir, "particles_000005.csv"), delimiter=",", names=True,
                          dtype=None, encoding="utf-8")
    check(np.array_equal(table["id"], ids), "the CSV export has the same particles in the same order")
    check(np.allclose(table["density"], density, rtol=1e-5), "and the same densities")


def test_springs_and_plane(binary, work):
    directory = os.path.join(work, "springs")
    report = run_and_report(binary, work, "jelly_drop", 0.2, "--export", directory, "--export-fps",
                            "10", "--export-springs", "--export-plane", "xz")
    frame = read_vtu(os.path.join(directory, "frame_000002.vtu"))
    check_against_report(frame, report, "xz", directory)
    springs = read_vtu(os.path.join(directory, "springs_000002.vtu"))
    check(springs.GetNumberOfCells() == report["springs"] and report["springs"] > 0,
          f"springs are lines: {springs.GetNumberOfCells()} of the report's {report['springs']}")
    check(all(springs.GetCellType(i) == vtk.VTK_LINE for i in range(springs.GetNumberOfCells())),
          "each spring is a VTK line")


def test_ply(binary, work):
    directory = os.path.join(work, "ply")
    report = run_and_report(binary, work, "two_fluids", 0.3, "--export", directory,
                            "--export-format", "ply", "--export-fps", "10")
    mesh = meshio.read(os.path.join(directory, "frame_000003.ply"))
    check(len(mesh.points) == report["particles"],
          f"PLY: meshio reads {len(mesh.points)} points, the report has {report['particles']}")
    names = set(mesh.point_data)
    check({"id", "material", "vx", "vy", "vz", "density", "speed"} <= names,
          f"PLY: the attributes are there ({sorted(names)})")
    index_of = material_indices(directory)
    for m in report["materials"]:
        mine = mesh.point_data["material"] == index_of[m["name"]]
        if m["count"]:
            centre = mesh.points[mine][:, :2].mean(axis=0)
            check(np.allclose(centre, m["center_of_mass"], atol=1e-5),
                  f"PLY: {m['name']}'s centre of mass matches the report")


def test_vtu_in_meshio(work):
    mesh = meshio.read(os.path.join(work, "vtu", "frame_000005.vtu"))
    check(len(mesh.points) > 0 and "density" in mesh.point_data,
          f"meshio reads the vtu too ({len(mesh.points)} points)")


def test_unwritable(binary, work):
    plain_file = os.path.join(work, "a_file")
    with open(plain_file, "w") as f:
        f.write("x")
    for target in (os.path.join(plain_file, "frames"), "/proc"):
        start = time.time()
        result = ooze(binary, "run", "dam_break", "--seconds", "100", "--export", target)
        quick = time.time() - start < 5
        check(result.returncode == 2 and "--export" in result.stderr and target in result.stderr
              and quick, f"--export {target}: exit 2 before the run: {result.stderr.strip()}")


def main():
    binary = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory(prefix="ooze-export-") as work:
        test_vtu_with_bodies(binary, work)
        test_vtu_in_meshio(work)
        test_springs_and_plane(binary, work)
        test_ply(binary, work)
        test_unwritable(binary, work)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
