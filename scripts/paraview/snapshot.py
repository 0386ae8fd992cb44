# Renders the last frame of a run (the fluid particles as Point Gaussian spheres, seen from -y) to a
# PNG without a display, and prints the range of a field there:
#   xvfb-run -a pvbatch scripts/paraview/snapshot.py out/lbox_spmp_1.xmf lbox.png [field]
# With ParaView 5.10 under xvfb (Mesa) here the spheres come out uncoloured: the PNG shows the
# shape of the concrete; open the .xmf in the ParaView GUI to colour by a field.
# (Debian: apt-get install paraview python3-paraview xvfb). Fluid particles are those with
# material >= 0; boundary particles carry -1 - wall id.
import sys
from paraview.simple import *

path, png = sys.argv[1], sys.argv[2]
field = sys.argv[3] if len(sys.argv) > 3 else "pressure"
r = OpenDataFile(path)
ts = r.TimestepValues
t = ts[-1] if ts else 0.0
view = CreateView("RenderView")
view.ViewSize = [1100, 500]
view.ViewTime = t
fluid = Clip(Input=r)
fluid.ClipType = "Scalar"
fluid.Scalars = ["POINTS", "material"]
fluid.Value = -0.5
fluid.Invert = 0
fluid.UpdatePipeline(t)
d = Show(fluid, view)
d.SetRepresentationType("Point Gaussian")
b = fluid.GetDataInformation().GetBounds()
d.GaussianRadius = 0.4 * min(b[1] - b[0], b[3] - b[2], b[5] - b[4]) / 8 if b[1] > b[0] else 0.01
arr = fluid.PointData[field] or r.PointData[field]
lo, hi = arr.GetRange() if arr else (0.0, 1.0)
cx, cy, cz = (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2
view.CameraFocalPoint = [cx, cy, cz]
view.CameraPosition = [cx, cy - 3 * max(b[1] - b[0], b[5] - b[4]), cz + 0.3 * (b[5] - b[4])]
view.CameraViewUp = [0, 0, 1]
Render(view)
SaveScreenshot(png, view, ImageResolution=[1100, 500])
print("%s: t = %g s, %d fluid particles, %s in [%g, %g] -> %s" % (path, t, fluid.GetDataInformation().GetNumberOfPoints(), field, lo, hi, png))
