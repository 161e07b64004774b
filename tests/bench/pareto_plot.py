#!/usr/bin/python3
"""Pareto plot of `semshade bench accuracy` output: error vs time, front highlighted.

usage: tests/bench/pareto_plot.py ACCURACY.json OUT.png [--metric=visibility_rmse|image_rmse|...]
                                 [--time=total|shading] [--table]

x: median device ms of a whole frame, or with --time=shading of the passes the knobs change
(everything but the G-buffer and region labelling), mean over the views; y: the chosen error against the
object-space reference (mean over the views). Every configuration is a dot coloured by the knob
it varies; the non-dominated ones (no other configuration is both faster and more accurate)
are joined as the front; the quality levels low|medium|high|ultra are labelled. A second
panel shows the same against the converged screen-space frame (sampling noise alone).
--table also prints the summary as a Markdown table (front members marked) on stdout.
Uses Debian's python3-matplotlib; writes the PNG atomically (temporary file + rename)."""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def pareto(points):
    """Indices of the non-dominated points (min x, min y), sorted by x."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    metric, time = "visibility_rmse", "total"
    for a in argv[1:]:
        if a.startswith("--metric="):
            metric = a.split("=", 1)[1]
        if a.startswith("--time="):
            time = a.split("=", 1)[1]
    if len(args) != 2:
        sys.stderr.write(__doc__)
        return 2
    src, out = args
    try:
        with open(src) as f:
            data = json.load(f)
        summary = data["summary"]
    except (OSError, ValueError, KeyError) as e:
        sys.stderr.write("pareto_plot: error: %s: %s\n" % (src, e))
        return 1
    if not summary:
        sys.stderr.write("pareto_plot: error: %s: no configurations\n" % src)
        return 1
    if time == "shading":
        # Mean over views of the per-view medians, less the passes no knob changes.
        for s in summary:
            rows = [r for r in data["configs"] if r["config"] == s["config"]]
            fixed = [r["ms_passes"].get("gbuffer", 0) + r["ms_passes"].get("regions", 0) for r in rows]
            s["ms_total"] = sum(r["ms_total"] for r in rows) / len(rows) - sum(fixed) / len(rows)
    elif time != "total":
        sys.stderr.write("pareto_plot: error: --time=%s is not total or shading\n" % time)
        return 2
    families = sorted({s["family"] for s in summary})
    colours = plt.get_cmap("tab10")
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, against in zip(axes, ["vs_reference", "vs_converged"]):
        if metric not in summary[0][against]:
            ax.set_visible(False)
            continue
        pts = [(s["ms_total"], s[against][metric]) for s in summary]
        for k, fam in enumerate(families):
            xs = [p[0] for p, s in zip(pts, summary) if s["family"] == fam]
            ys = [p[1] for p, s in zip(pts, summary) if s["family"] == fam]
            ax.scatter(xs, ys, s=18, color=colours(k % 10), label=fam, alpha=0.8)
        front = pareto(pts)
        ax.plot([pts[i][0] for i in front], [pts[i][1] for i in front], "-", color="black", lw=1.2,
                label="Pareto front")
        ax.scatter([pts[i][0] for i in front], [pts[i][1] for i in front], s=50, facecolors="none",
                   edgecolors="black")
        for s, p in zip(summary, pts):
            if s["quality"]:
                ax.scatter([p[0]], [p[1]], marker="*", s=160, color="crimson", zorder=5)
                ax.annotate(s["quality"], p, textcoords="offset points", xytext=(6, 6), fontsize=9,
                            color="crimson")
        ax.set_xlabel("%s: median device ms, mean over views" % (
            "frame time" if time == "total" else "shading passes (not G-buffer, regions)"))
        ax.set_ylabel("%s %s (mean over views)" % (metric.replace("_", " "), against.replace("_", " ")))
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_title("error %s" % ("against the object-space reference" if against == "vs_reference"
                                   else "against converged screen space"), fontsize=10)
    axes[0].legend(fontsize=8)
    ref = data.get("reference", {})
    fig.suptitle("semshade bench accuracy: %s, %dx%d, reference %s %s rays/pixel/radius; %s" % (
        data.get("scene", "?"), data.get("width", 0), data.get("height", 0), ref.get("mode", "?"),
        ref.get("rays", "?"), data.get("device", "")), fontsize=9)
    if "--table" in argv:
        pts = [(s["ms_total"], s["vs_reference"][metric]) for s in summary]
        front = set(pareto(pts))
        print("| configuration | ms | vis RMSE | vis MAE | img RMSE | img MAE | vis RMSE vs conv. | front |")
        print("|---|---|---|---|---|---|---|---|")
        for i, s in enumerate(summary):
            r, c = s["vs_reference"], s["vs_converged"]
            name = ("**%s**" % s["config"]) if s["quality"] else s["config"]
            print("| %s | %.1f | %.4f | %.4f | %.4f | %.4f | %.4f | %s |" % (
                name, s["ms_total"], r["visibility_rmse"], r["visibility_mae"], r["image_rmse"], r["image_mae"],
                c["visibility_rmse"], "yes" if i in front else ""))
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)
    print("wrote %s" % out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
