#!/usr/bin/python3
"""Compares `semshade clutter --json` with the independent reference (feature_congestion.py).

Usage: compare_clutter.py SEMSHADE [--tolerance 0.01] [--pixel-tolerance T] [--crop WxH+X+Y]
                          IMAGE[@WxH+X+Y]...

Each image is optionally cropped (`--crop` for all, `IMAGE@WxH+X+Y` for one; a lossless PNG
crop, so both sides read identical pixels, and a short check on large images) and measured by
both implementations. Prints
the scalar and the three component means side by side with their relative differences, and
exits non-zero when any of them differs by more than the tolerance (default 1%). With
--pixel-tolerance it also compares the clutter maps pixel by pixel (semshade's --map EXR,
converted to a float TIFF with oiiotool): the largest relative difference of any pixel must be
within T; borders and coarse levels show up here long before they move the mean.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import feature_congestion as reference  # noqa: E402


def parse_crop(text):
    size, _, offset = text.partition("+")
    w, h = (int(v) for v in size.split("x"))
    x, y = (int(v) for v in offset.split("+")) if offset else (0, 0)
    return w, h, x, y


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("semshade")
    p.add_argument("images", nargs="+")
    p.add_argument("--tolerance", type=float, default=0.01)
    p.add_argument("--pixel-tolerance", type=float, help="also compare the maps pixel by pixel")
    p.add_argument("--crop", help="WxH+X+Y (clamped to the image)")
    args = p.parse_args(argv)

    with tempfile.TemporaryDirectory(prefix="semshade_clutter_ref_") as tmp:
        inputs = []
        names = []
        for i, arg in enumerate(args.images):
            path, _, crop = arg.rpartition("@") if "@" in arg else (arg, "", "")
            crop = crop or args.crop
            names.append(os.path.basename(path) + (f"@{crop}" if crop else ""))
            if not os.path.isfile(path):
                print(f"compare_clutter: {path}: no such file", file=sys.stderr)
                return 2
            if crop:
                w, h, x, y = parse_crop(crop)
                with Image.open(path) as im:
                    x, y = min(x, max(0, im.width - w)), min(y, max(0, im.height - h))
                    box = (x, y, min(im.width, x + w), min(im.height, y + h))
                    out = os.path.join(tmp, f"{i}_{os.path.splitext(os.path.basename(path))[0]}.png")
                    im.crop(box).save(out)
                inputs.append(out)
            else:
                inputs.append(path)

        command = [args.semshade, "clutter", "--json", *inputs]
        map_base = os.path.join(tmp, "map.exr")
        if args.pixel_tolerance is not None:
            command += ["--map", map_base]
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            print(f"compare_clutter: semshade clutter failed ({run.returncode}): {run.stderr.strip()}", file=sys.stderr)
            return 1
        ours = json.loads(run.stdout)
        if len(ours) != len(inputs):
            print(f"compare_clutter: semshade printed {len(ours)} results for {len(inputs)} images", file=sys.stderr)
            return 1

        worst, pixels_ok = 0.0, True
        keys = ("clutter", "color", "contrast", "orientation")
        print(f"{'image':<40} {'quantity':<12} {'semshade':>12} {'reference':>12} {'rel. diff':>10}")
        for original, path, mine in zip(names, inputs, ours):
            rgb = reference.load_rgb(path)
            ref, ref_map = reference.feature_congestion(rgb)
            if (mine["width"], mine["height"]) != (rgb.shape[1], rgb.shape[0]):
                print(f"compare_clutter: {original}: size {mine['width']}x{mine['height']} vs "
                      f"{rgb.shape[1]}x{rgb.shape[0]}", file=sys.stderr)
                return 1
            for k in keys:
                rel = abs(mine[k] - ref[k]) / abs(ref[k])
                worst = max(worst, rel)
                flag = "" if rel <= args.tolerance else "  <-- over tolerance"
                print(f"{original:<40} {k:<12} {mine[k]:>12.6f} {ref[k]:>12.6f} {100 * rel:>9.4f}%{flag}")
            if args.pixel_tolerance is not None:
                stem = os.path.splitext(os.path.basename(path))[0]
                exr = os.path.join(tmp, f"map_{stem}.exr") if len(inputs) > 1 else map_base
                tif = os.path.join(tmp, f"map_{stem}.tif")
                subprocess.run(["oiiotool", exr, "-d", "float", "-o", tif], check=True)
                with Image.open(tif) as im:
                    our_map = np.asarray(im, dtype=np.float64)
                rel = np.abs(our_map - ref_map) / ref_map
                y, x = np.unravel_index(int(rel.argmax()), rel.shape)
                worst_pixel = float(rel.max())
                flag = "" if worst_pixel <= args.pixel_tolerance else "  <-- over tolerance"
                print(f"{original:<40} {'map pixels':<12} worst {100 * worst_pixel:.5f}% at x={x} y={y}{flag}")
                pixels_ok = pixels_ok and worst_pixel <= args.pixel_tolerance
        print(f"worst relative difference {100 * worst:.4f}% (tolerance {100 * args.tolerance:g}%)")
        if args.pixel_tolerance is not None:
            print(f"map pixels {'within' if pixels_ok else 'NOT within'} {100 * args.pixel_tolerance:g}%")
        return 0 if worst <= args.tolerance and pixels_ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
