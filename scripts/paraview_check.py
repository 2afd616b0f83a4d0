"""Run by scripts/paraview-check under ParaView's pvpython: what each XDMF
reader of ParaView makes of a heapflow run, and two renders of its last frame.
Usage: pvpython paraview_check.py RUN_DIR"""
import os
import sys

from paraview.simple import (XDMFReader, Xdmf3ReaderS, Xdmf3ReaderT, OpenDataFile, ColorBy,
                             GetActiveViewOrCreate, Render, ResetCamera, SaveScreenshot, Show)

run = sys.argv[1]
xdmf = run + "/run.xdmf"


def describe(name, reader):
    reader.UpdatePipelineInformation()
    times = list(reader.TimestepValues or [])
    last = times[-1] if times else 0.0
    reader.UpdatePipeline(last)
    info = reader.GetDataInformation()
    arrays = sorted(reader.PointData.keys())
    print(f"{name}: {len(times)} frames; last (t = {last:.4g} s): "
          f"{info.GetNumberOfPoints()} points, {info.GetNumberOfCells()} cells; "
          f"point data: {', '.join(arrays)}")
    return last


for name, make in [("XDMFReader (Xdmf 2)", lambda: XDMFReader(FileNames=[xdmf])),
                   ("Xdmf3ReaderS", lambda: Xdmf3ReaderS(FileName=[xdmf])),
                   ("Xdmf3ReaderT", lambda: Xdmf3ReaderT(FileName=[xdmf]))]:
    try:
        describe(name, make())
    except Exception as e:  # a reader that refuses the file is a result too
        print(f"{name}: failed: {e}")

fields = run + "/fields.xdmf"
if os.path.exists(fields):  # a scene with [observe.fields]
    for name, make in [("fields.xdmf, XDMFReader (Xdmf 2)", lambda: XDMFReader(FileNames=[fields])),
                       ("fields.xdmf, Xdmf3ReaderS", lambda: Xdmf3ReaderS(FileName=[fields]))]:
        try:
            describe(name, make())
        except Exception as e:
            print(f"{name}: failed: {e}")

reader = OpenDataFile(xdmf)
print(f"OpenDataFile picks {reader.GetXMLName()}")
last = describe("  that reader", reader)

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [800, 600]
view.ViewTime = last
shown = Show(reader, view)
print(f"default representation: {shown.Representation}")
ResetCamera(view)
Render(view)
SaveScreenshot(run + "/paraview-default.png", view)

# docs/data-format.md's recipe: Point Gaussian spheres of the grains' radius,
# coloured by speed, seen from the side (the channel's walls are y = const).
shown.SetRepresentationType("Point Gaussian")
shown.ShaderPreset = "Sphere"
shown.GaussianRadius = 1.0
shown.ScaleByArray = 1
shown.SetScaleArray = ["POINTS", "radius"]
shown.UseScaleFunction = 0
ColorBy(shown, ("POINTS", "speed"))
shown.RescaleTransferFunctionToDataRange(True)
view.CameraPosition = [0.0, -1.0, 0.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
ResetCamera(view)
Render(view)
SaveScreenshot(run + "/paraview-gaussian.png", view)
print(f"Point Gaussian: radius from {shown.SetScaleArray[1]}, colour by speed")
print(f"renders: {run}/paraview-default.png, {run}/paraview-gaussian.png")
