#!/usr/bin/env python3
"""Numbers of a figure's sweep CSV, one markdown row per curve (the tables of docs/results.md).

    scripts/sweep_table.py RESULTS/FIGURE/REGIME.csv [D1 D2 ...]

The CSV is the sweep's (first column the curve label, then sinter-post's columns). For each curve: the
variance at densification 0 and at D1, D2, ... (default 0.1 and 0.34, linear interpolation; the last one
is clipped to the curve's end, marked with *), its maximum and the densification there, theta at 0.05
and at the D's, and the simulated time to each D. Standard library only.
"""
import csv
import sys
from collections import OrderedDict


def at(curve, key, d):
    for a, b in zip(curve, curve[1:]):
        if a["densification"] <= d <= b["densification"]:
            if a[key] is None or b[key] is None:
                return b[key] if d == b["densification"] else None
            w = (d - a["densification"]) / (b["densification"] - a["densification"]) if b["densification"] > a["densification"] else 0
            return a[key] + w * (b[key] - a[key])
    return None


def main(argv):
    if not argv:
        sys.exit(__doc__)
    marks = [float(x) for x in argv[1:]] or [0.1, 0.34]
    curves = OrderedDict()
    with open(argv[0], newline="") as handle:
        for row in csv.DictReader(handle):
            point = {k: (float(v) if v not in ("", "nan") else None) for k, v in row.items() if k != "label"}
            curve = curves.setdefault(row["label"], [])
            if not curve or point["densification"] > curve[-1]["densification"]:
                curve.append(point)
    f = lambda v, fmt: (fmt % v) if v is not None else "-"
    print("| curve | variance 0 / " + " / ".join("%g" % m for m in marks) + " (max at D) | theta 0.05 / "
          + " / ".join("%g" % m for m in marks) + " [deg] | time to " + " / ".join("%g" % m for m in marks) + " [s] |")
    print("|---|---|---|---|")
    for label, curve in curves.items():
        end = curve[-1]["densification"]
        ds = [min(m, end) for m in marks]
        star = ["*" if m > end else "" for m in marks]
        top = max(curve, key=lambda p: p["variance"])
        var = [f(curve[0]["variance"], "%.4f")] + [f(at(curve, "variance", d), "%.4f") + s for d, s in zip(ds, star)]
        theta = [f(at(curve, "theta_mean_deg", 0.05), "%.2f")] + [f(at(curve, "theta_mean_deg", d), "%.2f") for d in ds]
        time = [f(at(curve, "time", d), "%.3g") for d in ds]
        print("| %s | %s (%.4f at %.3f) | %s | %s |" % (label, " / ".join(var), top["variance"], top["densification"],
                                                        " / ".join(theta), " / ".join(time)))


if __name__ == "__main__":
    main(sys.argv[1:])
