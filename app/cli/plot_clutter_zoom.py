#!/usr/bin/python3
"""Line plot of `semshade experiment clutter-zoom`: Feature Congestion vs zoom level, one line per
configuration (the paper's Fig. 5 as a chart).

Usage: plot_clutter_zoom.py CLUTTER_ZOOM_CSV OUT_PNG
Reads the CSV the experiment writes (zoom,distance,config,clutter,...), writes the PNG
atomically (temporary file in the same directory, then rename).
"""

import csv
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"ssao": "SSAO baseline", "semantic": "semantic SSDO", "semantic-shadows": "semantic SSDO + shadows",
          "flat": "flat (reference)", "semantic-outlines": "semantic SSDO + outlines"}
STYLES = {"ssao": ("tab:red", "o", "-"), "semantic": ("tab:blue", "s", "-"),
          "semantic-shadows": ("tab:green", "^", "-"), "flat": ("0.45", "d", "--"),
          "semantic-outlines": ("tab:purple", "v", "-")}


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
        return 2
    src, dst = argv
    series, distances = {}, {}
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    need = {"zoom", "distance", "config", "clutter"}
    if not rows or not need <= set(rows[0]):
        print(f"{src}: expected a clutter-zoom CSV with columns {sorted(need)}", file=sys.stderr)
        return 1
    for line, r in enumerate(rows, start=2):
        try:
            zoom, clutter = int(r["zoom"]), float(r["clutter"])
            distances[zoom] = float(r["distance"])
        except ValueError:
            print(f"{src}:{line}: not a number", file=sys.stderr)
            return 1
        series.setdefault(r["config"], []).append((zoom, clutter))

    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    for key, points in series.items():
        points.sort()
        colour, marker, line = STYLES.get(key, ("black", "x", ":"))
        ax.plot([p[0] for p in points], [p[1] for p in points], color=colour, marker=marker, linestyle=line,
                label=LABELS.get(key, key))
    zooms = sorted(distances)
    ax.set_xticks(zooms)
    ax.set_xticklabels([f"{z}\n{distances[z]:.0f} Å" for z in zooms])
    ax.set_xlabel("zoom level (camera distance)")
    ax.set_ylabel("Feature Congestion clutter")
    ax.set_title("Visual clutter vs zoom, builtin:hiv")
    ax.grid(True, alpha=0.3)
    ax.legend(frameon=False)
    fig.tight_layout()

    directory = os.path.dirname(os.path.abspath(dst))
    fd, tmp = tempfile.mkstemp(prefix=".plot_", suffix=".png", dir=directory)
    os.close(fd)
    try:
        fig.savefig(tmp, format="png")
        os.replace(tmp, dst)
    except BaseException:
        os.unlink(tmp)
        raise
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
