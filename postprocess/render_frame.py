"""Renders one sinter-post .vtp frame as spheres coloured by a point array (paper Fig. 1: coordination).

Run with ParaView's pvbatch, headless under xvfb (postprocess/render does both):

    pvbatch render_frame.py FRAME.vtp OUT.png [--array coordination] [--size 1200x900] [--title TEXT]

Every particle is drawn as a shaded sphere of its own radius (Point Gaussian, sphere shader); the colour
map is discrete for integer arrays such as the coordination number, and for the coordination number it
spans 0 to 12 (or the frame's largest, if more) in every frame, so that a colour means one number.
A vector array (displacement) is coloured by its magnitude.
"""
import argparse
import math
import os
import re

from paraview import simple as pv
from vtkmodules.vtkCommonCore import VTK_DOUBLE, VTK_FLOAT

# Measured with Mesa llvmpipe (Debian 12, ParaView 5.11): 16384 pixels a side render, 16385x100 gave an
# all-black picture (beyond OpenGL's texture limit), 30000x30000 was reported to abort; 10000x10000 took 45 s and
# 4.6 GB of memory.
MAX_SIDE = 16384
MAX_PIXELS = 100_000_000


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frame", help="a .vtp written by sinter-post --vtk")
    parser.add_argument("png", help="output image, a .png file")
    parser.add_argument("--array", default="coordination",
                        help="point array for the colours (coordination, theta_deg, distance_change, ...)")
    parser.add_argument("--size", default="1200x900", help="image size WIDTHxHEIGHT in pixels")
    parser.add_argument("--title", default=None, help="text above the picture (default: the file name)")
    return parser.parse_args()


def fail(message):
    raise SystemExit("render_frame: " + message)


def parse_size(text):
    accepted = "accepted: WIDTHxHEIGHT, e.g. 1200x900, each side 1 to %d, at most %d pixels in all" % (
        MAX_SIDE, MAX_PIXELS)
    size = re.fullmatch(r"([1-9][0-9]*)x([1-9][0-9]*)", text.lower())
    if size is None:
        fail("--size: '%s' is not WIDTHxHEIGHT in pixels (%s)" % (text, accepted))
    width, height = int(size.group(1)), int(size.group(2))
    if max(width, height) > MAX_SIDE:
        fail("--size: '%s': a side of %d pixels is more than OpenGL renders here (%s)"
             % (text, max(width, height), accepted))
    if width * height > MAX_PIXELS:
        fail("--size: '%s' is %d pixels (%s)" % (text, width * height, accepted))
    return width, height


def check_output(png):
    """Refuses an output that cannot be written before the (slow) rendering, not after it."""
    if not png.lower().endswith(".png"):
        fail("output '%s' does not end in .png (accepted: a PNG file name, e.g. frame.png)" % png)
    if os.path.isdir(png):
        fail("output '%s' is a directory (accepted: a PNG file name, e.g. %s/frame.png)"
             % (png, png.rstrip("/")))
    folder = os.path.dirname(png) or "."
    if not os.path.isdir(folder):
        fail("output '%s': its directory '%s' does not exist" % (png, folder))
    if not os.access(folder, os.W_OK | os.X_OK):
        fail("output '%s': its directory '%s' is not writable" % (png, folder))


def open_frame(path):
    if os.path.isdir(path):
        fail("%s: is a directory, not a .vtp file" % path)
    if not os.path.isfile(path):
        fail("%s: no such file" % path)
    if path.lower().endswith(".pvd"):
        # a collection: ParaView would silently show its first time step
        try:
            last = re.findall(r'file="([^"]+)"', open(path, errors="replace").read())
        except OSError:
            last = []
        fail("%s is a collection of frames: give one .vtp of it%s" % (
            path, " (the last: %s)" % os.path.join(os.path.dirname(path), last[-1]) if last else ""))
    try:
        frame = pv.OpenDataFile(path)
    except RuntimeError:  # ParaView has no reader for it
        frame = None
    if frame is None:
        fail("%s: not a VTK file ParaView can read" % path)
    frame.UpdatePipeline()
    if frame.GetDataInformation().GetNumberOfPoints() == 0:
        fail("%s: no particles (a damaged or cut .vtp? sinter-post --vtk writes them)" % path)
    return frame


def main():
    args = parse_arguments()
    width, height = parse_size(args.size)
    check_output(args.png)
    frame = open_frame(args.frame)
    arrays = list(frame.PointData.keys())
    for name in (args.array, "radius"):
        if name not in arrays:
            fail("%s has no point array '%s' (it has: %s; sinter-post --vtk writes radius, coordination, "
                 "displacement, theta_deg and distance_change)" % (args.frame, name, ", ".join(arrays) or "none"))
    info = frame.PointData.GetArray(args.array)
    vector = info.GetNumberOfComponents() > 1
    low, high = info.GetRange(-1 if vector else 0)  # -1: the magnitude, which the spheres are coloured by
    # NaN values are left out of the range; with no other value the range is reversed (1e299, -1e299)
    if low > high:
        fail("%s: array '%s' has no finite value%s" % (
            args.frame, args.array, " (theta is undefined in the first frame: nothing has moved yet)"
            if args.array == "theta_deg" else ""))
    if not (math.isfinite(low) and math.isfinite(high)):
        fail("%s: array '%s' has infinite values (from %g to %g): no colour scale"
             % (args.frame, args.array, low, high))

    view = pv.CreateView("RenderView")
    view.ViewSize = [width, height]
    view.UseColorPaletteForBackground = 0
    view.Background = [1, 1, 1]
    view.OrientationAxesVisibility = 1
    display = pv.Show(frame, view)
    display.SetRepresentationType("Point Gaussian")
    display.ShaderPreset = "Sphere"
    display.ScaleByArray = 1
    display.SetScaleArray = ["POINTS", "radius"]
    display.UseScaleFunction = 0  # the array value is the sphere radius
    display.GaussianRadius = 1.0
    pv.ColorBy(display, ("POINTS", args.array, "Magnitude") if vector else ("POINTS", args.array))
    colours = pv.GetColorTransferFunction(args.array)
    colours.ApplyPreset("Jet", True)
    colours.AutomaticRescaleRangeMode = "Never"  # keep the range set here
    bar = pv.GetScalarBar(colours, view)
    if args.array == "coordination" or (info.GetDataType() not in (VTK_FLOAT, VTK_DOUBLE) and not vector):
        # one colour per integer value, like the paper's coordination-number legend; the coordination
        # number always from 0 to 12 (or more) so that a colour is the same number in every frame
        if args.array == "coordination":
            low, high = 0, max(12, int(high))
        low, high = int(low), int(high)
        colours.Discretize = 1
        colours.NumberOfTableValues = high - low + 1
        colours.RescaleTransferFunction(low - 0.5, high + 0.5)
        # integer labels, as many as fit the bar (about 20 pixels each) without overlapping
        step = math.ceil((high - low + 1) / max(2, height * bar.ScalarBarLength // 20))
        bar.UseCustomLabels = 1
        bar.CustomLabels = list(range(low, high + 1, step))
        bar.AddRangeLabels = 0
        bar.LabelFormat = "%.0f"
    else:
        colours.RescaleTransferFunction(low, high)
        bar.RangeLabelFormat = "%g"
        bar.LabelFormat = "%g"
    bar.Title = args.array + (" (magnitude)" if vector else "")
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.Visibility = 1
    title = pv.Text(Text=args.title if args.title is not None else args.frame.split("/")[-1])
    title_display = pv.Show(title, view)
    title_display.Color = [0, 0, 0]
    title_display.WindowLocation = "Upper Center"

    view.CameraPosition = [1, -1.6, 0.9]  # oblique view, z up, like a photograph of the compact
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    # The bounds are those of the centres: grown by the largest radius, they hold the spheres, and a
    # single particle (zero-size bounds, an empty picture) is framed too.
    bounds = list(frame.GetDataInformation().GetBounds())
    grow = max(frame.PointData.GetArray("radius").GetRange(0)[1], 0.0)
    if grow == 0 and bounds[1] - bounds[0] + bounds[3] - bounds[2] + bounds[5] - bounds[4] == 0:
        grow = 1.0  # radius 0 at one point: any box
    # (six numbers: a list of them is an ambiguous call)
    view.ResetCamera(*[b + (grow if k % 2 else -grow) for k, b in enumerate(bounds)], False)
    view.StillRender()  # not pv.Render, whose first call resets the camera to the centres' bounds
    error = save(view, args.png, width, height)
    if error:
        pv.Delete(view)  # else closing it at exit fails with an X error (GLXBadContext)
        fail("%s: could not be written: %s" % (args.png, error))
    # what the colours mean, said (a wrong scale had gone unnoticed)
    print("render_frame: %s: %dx%d, %d particles, colours: %s from %g to %g" % (
        args.png, width, height, frame.GetDataInformation().GetNumberOfPoints(), bar.Title, low, high))


def save(view, png, width, height):
    """Writes the picture to a temporary name and then moves it, so that a failed write leaves an earlier
    PNG as it was. Returns the reason of a failure, or None."""
    temporary = "%s.%d.tmp.png" % (png[:-4], os.getpid())
    try:
        written = pv.SaveScreenshot(temporary, view, ImageResolution=[width, height])
        if not written or not os.path.isfile(temporary) or os.path.getsize(temporary) == 0:
            return "see VTK's message above"
        os.replace(temporary, png)
    except OSError as error:
        return error.strerror
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    return None


if __name__ == "__main__":
    main()
