"""Pictures of a sccflow run: PNG frames (and a movie) of a run's .xmf, rendered without a display.

    xvfb-run -a -s "-screen 0 1280x1024x24" pvbatch scripts/paraview/render.py RUN.xmf [options]

Draws the fluid particles as shaded spheres coloured by a field, with a colour bar, the simulated
time written on the picture, and the formwork, gate and rebars (the boundary particles: material < 0,
first layer only) in grey: by default cut away where they stand between the camera and the
concrete ("--walls cutaway"), or all of them translucent ("--walls all"). 2D runs (z = 0) are
seen from +z whatever --view says.

options (all optional):
  --field NAME        point field to colour by (vectors by magnitude); default velocity.
                      Fields of a run: docs/output.md (pressure, viscosity, shear_rate, ...)
  --range LO HI       colour range; default the field's range over the frames drawn
  --log               logarithmic colour scale (e.g. viscosity)
  --view V            side (from -y), front (from -x), top (from +z) or perspective (default)
  --time T [T ...]    frames nearest to these simulated times (s); default the last frame
  --every DT          a frame every DT seconds of simulated time (from the first frame)
  --all               every frame
  --out PATH          the PNG; for several frames a pattern with %d (e.g. frames/lbox_%04d.png);
                      default RUN_FIELD.png, or RUN_FIELD_%04d.png for several frames
  --movie FILE        also a movie of the frames (needs ffmpeg; .mp4 or .gif); --fps N (default 10)
  --size W H          image size in pixels (default 1000 500)
  --walls MODE        cutaway (default), all (translucent) or none
  --wall-opacity A    opacity of the walls, 0..1 (default 0.35 cutaway, 0.15 all)
  --radius R          sphere radius (m); default half the particle spacing (/meta spacing of the .h5)
  --zoom F            camera zoom after fitting the whole formwork in the picture (default 1.3)
  --title TEXT        text above the time (default: the case name and the field)

Debian 12: apt-get install paraview python3-paraview xvfb (ffmpeg for --movie). Why spheres are
"Point Gaussian" with the "Sphere" shader and no scale array: with ParaView 5.11 and Mesa under
Xvfb that is the representation that is shaded and coloured (plain Points of the Xdmf3 reader's
cell-less Polyvertex grids draw nothing). Xvfb needs a 24-bit screen (-s "-screen 0 1280x1024x24").
"""
import math
import os
import shutil
import subprocess
import sys

from paraview.simple import (Clip, ColorBy, CreateView, GetColorTransferFunction,
                             GetScalarBar, Hide, MaskPoints, OpenDataFile, Render, SaveScreenshot,
                             Show, Text, Threshold)

UNITS = {"velocity": "m/s", "pressure": "Pa", "viscosity": "Pa s", "shear_rate": "1/s",
         "shear_strain": "-", "preyield_viscosity": "Pa s", "normal_stress": "Pa",
         "number_density": "-", "restraint_strain": "-", "material": "-", "branch": "-",
         "surface": "-", "kind": "-", "id": "-", "body": "-"}


def fail(msg):
    sys.stderr.write("render.py: error: %s\n" % msg)
    sys.exit(1)


def parse(argv):
    o = {"field": "velocity", "range": None, "view": "perspective", "times": None, "every": None,
         "all": False, "out": None, "movie": None, "fps": 10, "size": (1000, 500), "walls": "cutaway",
         "wall_opacity": None, "radius": None, "title": None, "run": None, "zoom": 1.3, "log": False}
    i = 0

    def take(n, what):
        nonlocal i
        if i + n >= len(argv):
            fail("%s: expected %s" % (argv[i], what))
        vals = argv[i + 1:i + 1 + n]
        i += n
        return vals

    def number(s, what):
        try:
            return float(s)
        except ValueError:
            fail("%s: expected a number, got '%s'" % (what, s))

    while i < len(argv):
        a = argv[i]
        if a == "--field":
            o["field"] = take(1, "a field name")[0]
        elif a == "--range":
            lo, hi = take(2, "two numbers LO HI")
            o["range"] = (number(lo, a), number(hi, a))
            if not o["range"][1] > o["range"][0]:
                fail("--range: expected LO < HI, got %s %s" % (lo, hi))
        elif a == "--view":
            o["view"] = take(1, "side, front, top or perspective")[0]
            if o["view"] not in ("side", "front", "top", "perspective"):
                fail("--view: expected side, front, top or perspective, got '%s'" % o["view"])
        elif a == "--time":
            ts = []
            while i + 1 < len(argv) and not argv[i + 1].startswith("--"):
                ts.append(number(argv[i + 1], a))
                i += 1
            if not ts:
                fail("--time: expected one or more times (s)")
            o["times"] = ts
        elif a == "--every":
            o["every"] = number(take(1, "a time step (s)")[0], a)
            if not o["every"] > 0:
                fail("--every: expected > 0")
        elif a == "--log":
            o["log"] = True
        elif a == "--all":
            o["all"] = True
        elif a == "--out":
            o["out"] = take(1, "a PNG path")[0]
        elif a == "--movie":
            o["movie"] = take(1, "a movie file (.mp4 or .gif)")[0]
        elif a == "--fps":
            o["fps"] = number(take(1, "frames per second")[0], a)
        elif a == "--size":
            w, h = take(2, "W H in pixels")
            o["size"] = (int(number(w, a)), int(number(h, a)))
        elif a == "--walls":
            o["walls"] = take(1, "cutaway, all or none")[0]
            if o["walls"] not in ("cutaway", "all", "none"):
                fail("--walls: expected cutaway, all or none, got '%s'" % o["walls"])
        elif a == "--wall-opacity":
            o["wall_opacity"] = number(take(1, "a number in [0, 1]")[0], a)
        elif a == "--radius":
            o["radius"] = number(take(1, "a radius (m)")[0], a)
        elif a == "--zoom":
            o["zoom"] = number(take(1, "a factor")[0], a)
            if not o["zoom"] > 0:
                fail("--zoom: expected > 0")
        elif a == "--title":
            o["title"] = take(1, "a text")[0]
        elif a in ("-h", "--help"):
            print(__doc__)
            sys.exit(0)
        elif a.startswith("--"):
            fail("unknown option '%s' (see --help)" % a)
        elif o["run"] is None:
            o["run"] = a
        else:
            fail("more than one run given ('%s', '%s')" % (o["run"], a))
        i += 1
    if o["run"] is None:
        fail("expected a run's .xmf file (see --help)")
    if not os.path.isfile(o["run"]):
        fail("cannot open '%s'" % o["run"])
    return o


def run_meta(xmf):
    """The case name and particle spacing from the HDF5 file beside the .xmf (None if unreadable)."""
    h5 = os.path.splitext(xmf)[0] + ".h5"
    try:
        import h5py
        with h5py.File(h5, "r") as f:
            a = f["meta"].attrs
            case = a.get("case")
            if isinstance(case, bytes):
                case = case.decode()
            return case, float(a["spacing"])
    except Exception:  # no h5py or another layout: the caller falls back
        return None, None


def frames_to_draw(o, ts):
    if not ts:
        return [0.0]
    if o["all"]:
        return list(ts)
    if o["every"]:
        picked, t = [], ts[0]
        while t <= ts[-1] + 1e-9:
            near = min(ts, key=lambda s: abs(s - t))
            if not picked or near != picked[-1]:
                picked.append(near)
            t += o["every"]
        return picked
    if o["times"]:
        out = []
        for t in o["times"]:
            if t < ts[0] - 1e-9 or t > ts[-1] + 1e-9:
                fail("--time %g: the run has frames from %g to %g s only" % (t, ts[0], ts[-1]))
            out.append(min(ts, key=lambda s: abs(s - t)))
        return out
    return [ts[-1]]


def main():
    o = parse(sys.argv[1:])
    case, spacing = run_meta(o["run"])
    reader = OpenDataFile(o["run"])
    if reader is None:
        fail("ParaView cannot read '%s'" % o["run"])
    ts = list(getattr(reader, "TimestepValues", []) or [])
    if isinstance(reader.TimestepValues, float):
        ts = [reader.TimestepValues]
    times = frames_to_draw(o, ts)
    reader.UpdatePipeline(times[0])
    names = reader.PointData.keys()
    field = o["field"]
    if field not in names:
        fail("--field %s: the run has no such point field (it has: %s)" % (field, ", ".join(sorted(names))))
    for need in ("material", "kind"):
        if need not in names:
            fail("the run has no '%s' field: cannot tell the fluid from the walls" % need)

    # The Xdmf3 reader gives points without cells; MaskPoints (every point) makes one vertex each,
    # so that Threshold and Clip work on particles.
    pts = MaskPoints(Input=reader, OnRatio=1, MaximumNumberofPoints=2 ** 31 - 1, GenerateVertices=1,
                     SingleVertexPerCell=1, RandomSampling=0)
    fluid = Threshold(Input=pts, Scalars=["POINTS", "material"], LowerThreshold=-0.5, UpperThreshold=1e30)
    walls = Threshold(Input=pts, Scalars=["POINTS", "kind"], LowerThreshold=0.5, UpperThreshold=1.5)

    # Bounds, colour range and spacing over the frames drawn.
    fb = [math.inf, -math.inf] * 3
    ab = [math.inf, -math.inf] * 3
    lo, hi = math.inf, -math.inf
    for t in times:
        fluid.UpdatePipeline(t)
        pts.UpdatePipeline(t)
        b = fluid.GetDataInformation().GetBounds()
        a = pts.GetDataInformation().GetBounds()
        for k in range(3):
            fb[2 * k], fb[2 * k + 1] = min(fb[2 * k], b[2 * k]), max(fb[2 * k + 1], b[2 * k + 1])
            ab[2 * k], ab[2 * k + 1] = min(ab[2 * k], a[2 * k]), max(ab[2 * k + 1], a[2 * k + 1])
        arr = fluid.PointData[field]
        if arr is not None and fluid.GetDataInformation().GetNumberOfPoints() > 0:
            r = arr.GetRange(-1 if arr.GetNumberOfComponents() > 1 else 0)
            lo, hi = min(lo, r[0]), max(hi, r[1])
    if not math.isfinite(fb[0]):
        fail("no fluid particles in the frames drawn")
    if o["range"]:
        lo, hi = o["range"]
    elif not hi > lo:
        lo, hi = (lo - 1, hi + 1) if math.isfinite(lo) else (0, 1)
    two_d = ab[5] - ab[4] < 1e-12
    if spacing is None:  # estimate: the fluid's bounding volume per particle
        n = max(fluid.GetDataInformation().GetNumberOfPoints(), 1)
        ext = [max(ab[2 * k + 1] - ab[2 * k], 1e-9) for k in range(2 if two_d else 3)]
        spacing = (math.prod(ext) / n) ** (1 / len(ext)) * 0.5
    radius = o["radius"] or 0.5 * spacing
    view_name = "front2d" if two_d else o["view"]

    size = o["size"]
    view = CreateView("RenderView")
    view.ViewSize = list(size)
    view.Background = [1, 1, 1]
    try:  # ParaView >= 5.10 keeps the background per view only when told so
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 1

    # Camera: direction from the focal point to the camera, and the up vector.
    c = [(ab[2 * k] + ab[2 * k + 1]) / 2 for k in range(3)]
    direction, up = {
        "side": ((0, -1, 0), (0, 0, 1)),
        "front": ((-1, 0, 0), (0, 0, 1)),
        "top": ((0, 0, 1), (0, 1, 0)),
        "perspective": ((-0.45, -1.0, 0.75), (0, 0, 1)),
        "front2d": ((0, 0, 1), (0, 1, 0)),
    }[view_name]

    # Walls: the first boundary layer, cut away between the camera and the fluid.
    wall_src = walls
    if o["walls"] == "cutaway" and not two_d:
        # The axis the camera looks along most (horizontal axes first, so the perspective view
        # loses the near side wall, not the floor).
        axis = max(range(3), key=lambda k: abs(direction[k]) * (1.0 if k < 2 or view_name == "top" else 0.5))
        sign = 1 if direction[axis] > 0 else -1
        cut = fb[2 * axis + 1] + 0.5 * spacing if sign > 0 else fb[2 * axis] - 0.5 * spacing
        normal = [0, 0, 0]
        normal[axis] = 1
        wall_src = Clip(Input=walls, ClipType="Plane", Crinkleclip=1)
        wall_src.ClipType.Origin = [cut if k == axis else c[k] for k in range(3)]
        wall_src.ClipType.Normal = normal
        wall_src.Invert = 1 if sign > 0 else 0  # keep the far side
    if o["walls"] != "none":
        wd = Show(wall_src, view)
        wd.SetRepresentationType("Point Gaussian")
        wd.ShaderPreset = "Sphere"
        wd.ScaleByArray = 0
        wd.GaussianRadius = 0.9 * radius
        ColorBy(wd, None)
        wd.AmbientColor = wd.DiffuseColor = [0.62, 0.62, 0.62]
        wd.Opacity = o["wall_opacity"] if o["wall_opacity"] is not None else (0.35 if o["walls"] == "cutaway" else 0.15)

    # The view starts at the first frame drawn, not at the run's t = 0: a cast may have no fluid
    # then (nothing poured yet), and an empty Threshold has no arrays to colour by.
    view.ViewTime = times[0]
    fluid.UpdatePipeline(times[0])
    fd = Show(fluid, view)
    fd.SetRepresentationType("Point Gaussian")
    fd.ShaderPreset = "Sphere"
    fd.ScaleByArray = 0
    fd.GaussianRadius = radius
    ColorBy(fd, ("POINTS", field, "Magnitude") if fluid.PointData[field].GetNumberOfComponents() > 1 else ("POINTS", field))
    lut = GetColorTransferFunction(field)
    lut.ApplyPreset("Viridis (matplotlib)", True)
    if o["log"]:
        if not lo > 0:
            lo = max(lo, hi * 1e-6) if hi > 0 else fail("--log: the field has no positive values")
        lut.UseLogScale = 1
    lut.RescaleTransferFunction(lo, hi)
    lut.AutomaticRescaleRangeMode = "Never"
    fd.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    comp = " magnitude" if fluid.PointData[field].GetNumberOfComponents() > 1 else ""
    bar.Title = "%s%s (%s)" % (field, comp, UNITS.get(field, "?"))
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.1, 0.1, 0.1]
    bar.TitleFontSize = bar.LabelFontSize = 14
    bar.RangeLabelFormat = "%.3g"
    bar.WindowLocation = "Any Location"
    bar.Orientation = "Horizontal"
    bar.Position = [0.60, 0.84]
    bar.ScalarBarLength = 0.36

    label = Text()
    ld = Show(label, view)
    ld.Color = [0.1, 0.1, 0.1]
    ld.FontSize = 16
    ld.WindowLocation = "Upper Left Corner"
    ld.Justification = "Left"
    title = o["title"] if o["title"] is not None else "%s: %s" % (case or os.path.basename(o["run"]), field)


    # Output names.
    base = os.path.splitext(o["run"])[0] + "_" + field
    if o["out"]:
        pattern = o["out"]
    else:
        pattern = base + ("_%04d.png" if len(times) > 1 or o["movie"] else ".png")
    if (len(times) > 1 or o["movie"]) and "%" not in pattern:
        fail("--out %s: several frames need a pattern with %%d (e.g. frames/run_%%04d.png)" % pattern)
    outdir = os.path.dirname(pattern % 0 if "%" in pattern else pattern)
    if outdir:
        os.makedirs(outdir, exist_ok=True)

    first = True
    written = []
    for n, t in enumerate(times):
        view.ViewTime = t
        label.Text = "%s\nt = %.2f s" % (title, t) if title else "t = %.2f s" % t
        fluid.UpdatePipeline(t)
        if first:
            # paraview.simple resets the camera on a view's first render: render once, then aim.
            Render(view)
            view.CameraFocalPoint = c
            dist = 3 * max(ab[1] - ab[0], ab[3] - ab[2], ab[5] - ab[4])
            norm = math.sqrt(sum(d * d for d in direction))
            view.CameraPosition = [c[k] + dist * direction[k] / norm for k in range(3)]
            view.CameraViewUp = list(up)
            view.CameraParallelProjection = 0 if view_name == "perspective" else 1
            view.ResetCamera(False)  # fits the formwork (at ParaView's 30 degree lens)
            cam = view.GetActiveCamera()
            if view_name == "perspective":
                # A 15 degree lens (less distortion of a long formwork) from as far away as fits the
                # same, then closer by the zoom factor. (ResetCamera would put the lens back to 30.)
                f, p = cam.GetFocalPoint(), cam.GetPosition()
                back = math.tan(math.radians(15)) / math.tan(math.radians(7.5)) / o["zoom"]
                cam.SetViewAngle(15)
                cam.SetPosition(*[f[k] + (p[k] - f[k]) * back for k in range(3)])
            else:
                cam.SetParallelScale(cam.GetParallelScale() / o["zoom"])
            first = False
        Render(view)
        png = pattern % n if "%" in pattern else pattern
        SaveScreenshot(png, view, ImageResolution=list(size), TransparentBackground=0)
        count = fluid.GetDataInformation().GetNumberOfPoints()
        print("%s: t = %g s, %d fluid particles, %s in [%.4g, %.4g] -> %s" % (o["run"], t, count, field, lo, hi, png))
        written.append(png)

    if o["movie"]:
        ffmpeg = shutil.which("ffmpeg")
        if not ffmpeg:
            fail("--movie: ffmpeg is not installed (Debian: apt-get install ffmpeg); the frames are written: %s"
                 % ", ".join(written[:3]) + (" ..." if len(written) > 3 else ""))
        cmd = [ffmpeg, "-y", "-loglevel", "error", "-framerate", "%g" % o["fps"], "-i", pattern]
        if o["movie"].endswith(".gif"):
            cmd += ["-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse"]
        else:
            cmd += ["-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"]
        cmd.append(o["movie"])
        if subprocess.call(cmd) != 0:
            fail("ffmpeg failed: %s" % " ".join(cmd))
        print("movie: %d frames at %g fps -> %s" % (len(written), o["fps"], o["movie"]))


main()
