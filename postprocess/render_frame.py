"""Renders one sinter-post .vtp frame as spheres coloured by a point array (paper Fig. 1: coordination).

Run with ParaView's pvbatch, headless under xvfb (postprocess/render does both):

    pvbatch render_frame.py FRAME.vtp OUT.png [--array coordination] [--size 1200x900] [--title TEXT]

Every particle is drawn as a shaded sphere of its own radius (Point Gaussian, sphere shader); the colour
map is discrete for integer arrays such as the coordination number.
"""
import argparse
import os
import re

from paraview import simple as pv


def parse_arguments():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("frame", help="a .vtp written by sinter-post --vtk")
    parser.add_argument("png", help="output image")
    parser.add_argument("--array", default="coordination",
                        help="point array for the colours (coordination, theta_deg, distance_change, ...)")
    parser.add_argument("--size", default="1200x900", help="image size WIDTHxHEIGHT in pixels")
    parser.add_argument("--title", default=None, help="text above the picture (default: the file name)")
    return parser.parse_args()


def fail(message):
    raise SystemExit("render_frame: " + message)


def main():
    args = parse_arguments()
    size = re.fullmatch(r"([1-9][0-9]{0,4})x([1-9][0-9]{0,4})", args.size.lower())
    if size is None:
        fail("--size: '%s' is not WIDTHxHEIGHT in pixels (accepted: e.g. 1200x900, each 1 to 99999)" % args.size)
    width, height = int(size.group(1)), int(size.group(2))
    if not os.path.isfile(args.frame):
        fail("%s: no such file" % args.frame)
    frame = pv.OpenDataFile(args.frame)
    if frame is None:
        fail("%s: not a VTK file ParaView can read" % args.frame)
    frame.UpdatePipeline()
    arrays = list(frame.PointData.keys())
    for name in (args.array, "radius"):
        if name not in arrays:
            fail("%s has no point array '%s' (it has: %s; sinter-post --vtk writes radius, coordination, "
                 "displacement, theta_deg and distance_change)" % (args.frame, name, ", ".join(arrays) or "none"))
    info = frame.PointData.GetArray(args.array)
    low, high = info.GetRange(0)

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
    pv.ColorBy(display, ("POINTS", args.array))
    colours = pv.GetColorTransferFunction(args.array)
    colours.ApplyPreset("Jet", True)
    if info.GetDataType() in ("int", "long", "long long", "vtkIdType", "short", "char") or args.array == "coordination":
        # one colour per integer value, like the paper's coordination-number legend
        colours.Discretize = 1
        colours.NumberOfTableValues = max(1, int(high - low) + 1)
        colours.RescaleTransferFunction(low - 0.5, high + 0.5)
    else:
        colours.RescaleTransferFunction(low, high)
    bar = pv.GetScalarBar(colours, view)
    bar.Title = args.array
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    bar.RangeLabelFormat = "%g"
    bar.LabelFormat = "%g"
    bar.Visibility = 1
    title = pv.Text(Text=args.title if args.title is not None else args.frame.split("/")[-1])
    title_display = pv.Show(title, view)
    title_display.Color = [0, 0, 0]
    title_display.WindowLocation = "Upper Center"

    view.CameraPosition = [1, -1.6, 0.9]  # oblique view, z up, like a photograph of the compact
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    pv.Render(view)
    pv.SaveScreenshot(args.png, view, ImageResolution=[width, height])


if __name__ == "__main__":
    main()
