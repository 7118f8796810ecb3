"""Renders an exported frame (ooze run --export DIR) with VTK, as ParaView
would show it: the particles as points coloured by speed, the bodies as
polygons. Makes the README's picture; run under xvfb-run on a machine with
no display.

Usage: render_export.py FRAME.vtu [BODIES.vtu] OUT.png
"""

import sys

import vtk


def actor_for_particles(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    grid.GetPointData().SetActiveScalars("speed")
    mapper = vtk.vtkDataSetMapper()
    mapper.SetInputData(grid)
    mapper.SetScalarRange(0.0, max(0.5, grid.GetPointData().GetArray("speed").GetRange()[1]))
    lut = vtk.vtkLookupTable()
    lut.SetHueRange(0.62, 0.5)
    lut.SetSaturationRange(0.9, 0.2)
    lut.SetValueRange(0.8, 1.0)
    lut.Build()
    mapper.SetLookupTable(lut)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetPointSize(3)
    actor.GetProperty().SetRepresentationToPoints()
    return actor, mapper


def actor_for_bodies(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    mapper = vtk.vtkDataSetMapper()
    mapper.SetInputData(reader.GetOutput())
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(0.78, 0.55, 0.3)
    return actor


def main():
    frame, out = sys.argv[1], sys.argv[-1]
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.08, 0.09, 0.11)
    particles, mapper = actor_for_particles(frame)
    renderer.AddActor(particles)
    if len(sys.argv) == 4:
        renderer.AddActor(actor_for_bodies(sys.argv[2]))
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(mapper.GetLookupTable())
    bar.SetTitle("speed (m/s)")
    bar.SetNumberOfLabels(3)
    bar.SetWidth(0.08)
    renderer.AddActor2D(bar)
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.AddRenderer(renderer)
    window.SetSize(960, 540)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Zoom(1.3)
    window.Render()
    shot = vtk.vtkWindowToImageFilter()
    shot.SetInput(window)
    shot.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(out)
    writer.SetInputConnection(shot.GetOutputPort())
    writer.Write()


if __name__ == "__main__":
    main()
