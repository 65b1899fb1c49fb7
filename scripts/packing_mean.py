#!/usr/bin/env python3
"""Mean of sinter-post curves over packings, at equal densification.

    scripts/packing_mean.py [--step S] OUT.csv RUN1/post.csv RUN2/post.csv ...

Each input is a sinter-post CSV (step,time,n,densification,variance,theta_mean_deg,coordination_mean).
Every column is interpolated linearly in densification onto the grid 0, S, 2S, ... (default S = 0.005) up
to the smallest final densification of the inputs, then averaged over the inputs. OUT.csv has the same
columns (so postprocess/plot can draw it; step is the mean step, rounded); OUT_sd.csv (OUT without .csv,
plus _sd.csv) has densification and the standard deviation over the packings of variance, theta and time
(variance_sd, theta_sd_deg, time_sd) and the number of packings. A column that is
empty in an input at a grid point (theta in the first frame) stays empty in the mean. Densification must
increase along each curve (the free compact only shrinks); a decreasing point is skipped.
Only the Python standard library is used.
"""
import csv
import math
import sys

COLUMNS = ["step", "time", "n", "densification", "variance", "theta_mean_deg", "coordination_mean"]


def read_curve(path):
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows or list(rows[0].keys())[: len(COLUMNS)] != COLUMNS:
        sys.exit(f"packing_mean.py: {path}: not a sinter-post CSV")
    curve, last = [], -math.inf
    for row in rows:
        d = float(row["densification"])
        if d <= last:
            continue
        last = d
        curve.append({k: (float(row[k]) if row[k] not in ("", "nan") else None) for k in COLUMNS})
    return curve


def interpolate(curve, key, d):
    for a, b in zip(curve, curve[1:]):
        if a["densification"] <= d <= b["densification"]:
            if a[key] is None or b[key] is None:
                # theta is undefined in the first frame: take the next point when d is on it
                return b[key] if d == b["densification"] else (a[key] if d == a["densification"] else None)
            w = (d - a["densification"]) / (b["densification"] - a["densification"])
            return a[key] + w * (b[key] - a[key])
    if curve and d == curve[0]["densification"]:
        return curve[0][key]
    return None


def main(argv):
    step = 0.005
    if len(argv) > 1 and argv[0] == "--step":
        step = float(argv[1])
        argv = argv[2:]
    if len(argv) < 2:
        sys.exit(__doc__)
    out, inputs = argv[0], argv[1:]
    curves = [read_curve(path) for path in inputs]
    end = min(c[-1]["densification"] for c in curves)
    grid = [k * step for k in range(int(end / step + 1e-9) + 1)]
    if grid and grid[0] < curves[0][0]["densification"]:
        grid[0] = max(c[0]["densification"] for c in curves)  # the first frame (densification ~ 1e-15)
    sd_out = (out[:-4] if out.endswith(".csv") else out) + "_sd.csv"
    with open(out, "w", newline="") as handle, open(sd_out, "w", newline="") as sd_handle:
        writer = csv.writer(handle, lineterminator="\n")
        sd_writer = csv.writer(sd_handle, lineterminator="\n")
        writer.writerow(COLUMNS)
        sd_writer.writerow(["densification", "variance_sd", "theta_sd_deg", "time_sd", "packings"])
        for d in grid:
            row, spread = [], []
            for key in COLUMNS:
                values = [interpolate(c, key, d) for c in curves]
                if key == "densification":
                    row.append(f"{d:.6g}")
                    continue
                if any(v is None for v in values):
                    row.append("")
                    if key in ("variance", "theta_mean_deg", "time"):
                        spread.append((key, ""))
                    continue
                mean = sum(values) / len(values)
                row.append(str(int(round(mean))) if key == "step" else f"{mean:.10g}")
                if key in ("variance", "theta_mean_deg", "time"):
                    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / max(len(values) - 1, 1))
                    spread.append((key, f"{sd:.4g}"))
            lookup = dict(spread)
            writer.writerow(row)
            sd_writer.writerow([f"{d:.6g}", lookup.get("variance", ""), lookup.get("theta_mean_deg", ""),
                                lookup.get("time", ""), len(curves)])


if __name__ == "__main__":
    main(sys.argv[1:])
