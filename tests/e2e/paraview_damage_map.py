# pvbatch script: render the damage map of the last snapshot of particles.xdmf with the reader
# ParaView itself picks for the file (OpenDataFile), as a user opening it would get.
# Usage: pvbatch paraview_damage_map.py RUN_DIR/particles.xdmf OUT.png
import os
import sys

from paraview.simple import (ColorBy, CreateRenderView, GetColorTransferFunction, OpenDataFile, Render,
                             SaveScreenshot, Show, servermanager)

# Absolute: Xdmf3 joins the HDF5 name to a bare relative XDMF path without a separator.
xdmf, png = os.path.abspath(sys.argv[1]), sys.argv[2]
reader = OpenDataFile(xdmf)
last = reader.TimestepValues[-1]
reader.UpdatePipeline(last)
grid = servermanager.Fetch(reader)
points, cells = grid.GetNumberOfPoints(), grid.GetNumberOfCells()
print(f"reader {reader.GetXMLName()}: {len(reader.TimestepValues)} times, last gamma_a = {last:.6g}, "
      f"{points} points, {cells} cells")
if cells != points:  # one vertex per particle, or nothing is drawn
    sys.exit(f"{xdmf}: {cells} cells for {points} particles")

view = CreateRenderView()
view.ViewSize = [600, 1000]
view.UseColorPaletteForBackground = 0
view.Background = [1.0, 1.0, 1.0]
view.OrientationAxesVisibility = 0
view.ViewTime = last
display = Show(reader, view)
display.SetRepresentationType("Points")
display.PointSize = 8  # larger than the particle spacing on screen, so the specimen is filled
ColorBy(display, ("POINTS", "damage"))
GetColorTransferFunction("damage").RescaleTransferFunction(0.0, 1.0)
view.ResetCamera()
Render(view)
SaveScreenshot(png, view, ImageResolution=[600, 1000])
print(f"wrote {png}")
