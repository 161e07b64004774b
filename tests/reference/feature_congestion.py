#!/usr/bin/python3
"""Feature Congestion visual clutter, an independent double-precision reference.

Rosenholtz, Li & Nakano, "Measuring visual clutter", Journal of Vision 7(2):17, 2007. This is
written from the authors' MATLAB code (getClutter_FC / computeClutter and the routines they
call) and its Python port `visual-clutter`, not from semshade's C++: it exists to check
`semshade clutter` against the reference's conventions with different code (numpy/scipy
filtering instead of hand-written loops).

Conventions (the reference's own, kept even where they look odd):
  * RGB in [0,1] (8-bit / 255); sRGB linearisation; the sRGB->XYZ (D65) matrix; X, Y, Z divided
    by 95.047, 100, 108.833 although XYZ is in [0,1] (so L spans ~0-9); f(t) with the
    0.008856 / 7.787 branch. (--lab matlab: the MATLAB file's 4-digit matrix, Zn = 108.883 and
    strict '>' thresholds, to show how little that changes.)
  * Gaussian pyramid of L, a, b with 3 levels: pyrtools' binom5 ([1 4 6 4 1]/16 * sqrt(2)),
    reflect1 edges (reflection about the edge sample), keep samples 0, 2, 4, ...
  * "overlap" filtering (RRoverlapconv): zero padding, divided by the part of the kernel that
    lies inside the image; every other filter (filt2) reflects the image about its edge sample.
  * colour: covariance of (L, a, b) pooled with a Gaussian sigma 3 (half-support 6),
    + (0.0007^2, 0.1^2, 0.05^2) on the diagonal, clutter = sqrt(det)^(1/3).
  * contrast: |DoG| of L (sigma 0.71 and 1.14, half-support 3), local standard deviation pooled
    with sigma 3.
  * orientation: second-derivative (DOOG) filters at 0, 90 and +-45 degrees (three Gaussians
    sigma 16/14*1.75 at -sigma, 0, +sigma; diagonal ones rotated by bicubic interpolation),
    squared, pooled with sigma 1.75 (expand to double size, then reduce), opponent energies
    (H-V, R-L) divided by the sum of the four + 1; their covariance pooled with sigma 14
    (half-support 28), + 0.001 on the diagonal, clutter = det^(1/4).
  * collapse: per-pixel maximum over levels, coarser levels brought up by pyrtools' upConv
    (zero insertion, [0.05 0.25 0.4 0.25 0.05] per axis, reflect1 on the upsampled grid),
    cropped to level 0.
  * map = colour/0.2088 + contrast/0.0660 + orientation/0.0269; scalar = mean (Minkowski p=1).

Usage: feature_congestion.py IMAGE... [--json] [--lab port|matlab] [--rotation matlab|skimage]
       [--map-npy PREFIX]
Prints, per image, the scalar and the means of the three collapsed component maps (before the
weights), in the same order and with the same keys as `semshade clutter --json`.
"""

import argparse
import json
import math
import sys

import numpy as np
from PIL import Image
from scipy import ndimage


# ---------------------------------------------------------------------------------------------
# colour space
def rgb_to_lab(rgb, variant="port"):
    """rgb: H x W x 3 float64 in [0,1] -> (L, a, b) float64 planes."""
    if variant == "matlab":
        lin = np.where(rgb > 0.04045, ((rgb + 0.055) / 1.055) ** 2.4, rgb / 12.92)
        m = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
        white = np.array([95.047, 100.0, 108.883])
        above = lambda t: t > 0.008856
    else:
        lin = np.where(rgb >= 0.04045, ((rgb + 0.055) / 1.055) ** 2.4, rgb / 12.92)
        m = np.array([[0.412453, 0.357580, 0.180423], [0.212671, 0.715160, 0.072169],
                      [0.019334, 0.119193, 0.950227]])
        white = np.array([95.047, 100.0, 108.833])
        above = lambda t: t >= 0.008856
    t = np.einsum("hwc,kc->hwk", lin, m) / white
    f = np.where(above(t), np.cbrt(t), 7.787 * t + 16.0 / 116.0)
    L = 116.0 * f[..., 1] - 16.0
    a = 500.0 * (f[..., 0] - f[..., 1])
    b = 200.0 * (f[..., 1] - f[..., 2])
    return L, a, b


# ---------------------------------------------------------------------------------------------
# filters
def gauss1d(half, sigma, centre=0.0):
    """RRgaussfilter1D: samples at -half..half, normalised to sum 1."""
    t = np.arange(-half, half + 1, dtype=np.float64)
    k = np.exp(-((t - centre) ** 2) / (2.0 * sigma * sigma))
    return k / k.sum()


def reflected(img, k, axis):
    """filt2 along one axis: the image reflected about its edge samples (scipy 'mirror')."""
    return ndimage.convolve1d(img, k, axis=axis, mode="mirror")


def overlap(img, k, axis):
    """RRoverlapconv along one axis: zero outside, rescaled by the kernel's overlap."""
    num = ndimage.convolve1d(img, k, axis=axis, mode="constant", cval=0.0)
    den = ndimage.convolve1d(np.ones_like(img), k, axis=axis, mode="constant", cval=0.0)
    return k.sum() * num / den


def pool(img, k):
    """Separable overlap pooling: along x (the reference's row vector) first, then y."""
    return overlap(overlap(img, k, 1), k, 0)


def reduce(img, k):
    """Filter with reflection along x, keep even columns; along y, keep even rows."""
    img = reflected(img, k, 1)[:, ::2]
    return reflected(img, k, 0)[::2, :]


BINOM5 = math.sqrt(2.0) * np.array([1.0, 4.0, 6.0, 4.0, 1.0]) / 16.0


def gaussian_pyramid(img, levels=3):
    pyr = [img]
    for _ in range(1, levels):
        pyr.append(reduce(pyr[-1], BINOM5))
    return pyr


UP5 = np.array([0.05, 0.25, 0.4, 0.25, 0.05])


def upconv(img):
    """pyrtools upConv(img, outer(UP5, UP5), 'reflect1', step [2 2], start [0 0]): samples at
    the even positions of a grid twice as large, the rest zero, that grid reflected about its
    own first and last samples, convolved with UP5 per axis."""
    for axis in (0, 1):
        shape = list(img.shape)
        shape[axis] *= 2
        fine = np.zeros(shape)
        index = [slice(None)] * 2
        index[axis] = slice(0, None, 2)
        fine[tuple(index)] = img
        img = ndimage.convolve1d(fine, UP5, axis=axis, mode="mirror")
    return img


def collapse(levels):
    out = levels[0].copy()
    h, w = out.shape
    for s in range(1, len(levels)):
        here = levels[s]
        for _ in range(s):
            here = upconv(here)
        hh, ww = min(h, here.shape[0]), min(w, here.shape[1])
        out[:hh, :ww] = np.maximum(out[:hh, :ww], here[:hh, :ww])
    return out


# ---------------------------------------------------------------------------------------------
# the three features
def color_clutter(L, a, b):
    g = gauss1d(round(2 * 3), 3.0)
    mL, ma, mb = pool(L, g), pool(a, g), pool(b, g)
    c11 = pool(L * L, g) - mL * mL + 0.0007 ** 2
    c12 = pool(L * a, g) - mL * ma
    c13 = pool(L * b, g) - mL * mb
    c22 = pool(a * a, g) - ma * ma + 0.1 ** 2
    c23 = pool(a * b, g) - ma * mb
    c33 = pool(b * b, g) - mb * mb + 0.05 ** 2
    det = (c11 * (c22 * c33 - c23 * c23) - c12 * (c12 * c33 - c23 * c13) + c13 * (c12 * c23 - c22 * c13))
    return np.sqrt(det) ** (1.0 / 3.0)


def contrast_clutter(L):
    sigma = 1.0
    half = round(3 * sigma)
    inner, outer = gauss1d(half, 0.71 * sigma), gauss1d(half, 1.14 * sigma)
    dog = np.abs(reflected(reflected(L, inner, 1), inner, 0) - reflected(reflected(L, outer, 1), outer, 0))
    g = gauss1d(round(2 * 3), 3.0)
    m, m2 = pool(dog, g), pool(dog * dog, g)
    return np.sqrt(np.abs(m2 - m * m))


def catmull_rom(t):
    t = np.abs(t)
    return np.where(t <= 1, 1.5 * t ** 3 - 2.5 * t ** 2 + 1,
                    np.where(t < 2, -0.5 * t ** 3 + 2.5 * t ** 2 - 4 * t + 2, 0.0))


def rotate(kernel, degrees, style):
    """Counter-clockwise (as displayed, rows down) rotation about the centre, same size, bicubic
    (Keys a = -0.5 / Catmull-Rom). 'matlab' (imrotate 'bicubic' 'crop'): zero outside.
    'skimage' (the port's imrotate_skimage): outside = the kernel's minimum, output clipped to
    the kernel's range."""
    n = kernel.shape[0]
    c = (n - 1) / 2.0
    th = math.radians(degrees)
    rows, cols = np.mgrid[0:n, 0:n].astype(np.float64)
    x, y = cols - c, rows - c
    # Output pixel (x, y) shows the input at R(theta)·(x, y) in row-down coordinates.
    xs = math.cos(th) * x - math.sin(th) * y + c
    ys = math.sin(th) * x + math.cos(th) * y + c
    fill = kernel.min() if style == "skimage" else 0.0
    padded = np.full((n + 8, n + 8), fill)
    padded[4:4 + n, 4:4 + n] = kernel
    out = np.zeros_like(kernel)
    for i in range(n):
        for j in range(n):
            r0, c0 = math.floor(ys[i, j]), math.floor(xs[i, j])
            acc = 0.0
            for rr in range(r0 - 1, r0 + 3):
                wr = catmull_rom(ys[i, j] - rr)
                for cc in range(c0 - 1, c0 + 3):
                    v = padded[rr + 4, cc + 4] if -4 <= rr < n + 4 and -4 <= cc < n + 4 else fill
                    acc += wr * catmull_rom(xs[i, j] - cc) * v
            out[i, j] = acc
    if style == "skimage":
        out = np.clip(out, kernel.min(), kernel.max())
    return out


def doog_filters(sigma, rotation_style):
    half = round(3 * sigma)
    gx = gauss1d(half, sigma)
    gaussians = []
    for centre in (sigma, 0.0, -sigma):
        g = np.outer(gauss1d(half, sigma, centre), gx)  # rows: y (offset), columns: x
        gaussians.append(g / g.sum())
    H = -gaussians[0] + 2 * gaussians[1] - gaussians[2]
    V = H.T

    def rotated(deg):
        r = [rotate(g, deg, rotation_style) for g in gaussians]
        r = [g / g.sum() for g in r]
        return -r[0] + 2 * r[1] - r[2]

    return H, V, rotated(-45.0), rotated(45.0)  # H, V, L, R


def expand_pool(img, k):
    """RRoverlapconvexpand: zero insertion to double size, overlap filtering with 2*k."""
    k2 = 2.0 * k
    h, w = img.shape
    wide = np.zeros((h, 2 * w))
    wide[:, ::2] = img
    wide = overlap(wide, k2, 1)
    tall = np.zeros((2 * h, 2 * w))
    tall[::2, :] = wide
    return overlap(tall, k2, 0)


def orientation_clutter(L, rotation_style):
    H, V, Lf, Rf = doog_filters(16.0 / 14.0 * 1.75, rotation_style)
    pk = gauss1d(round(2 * 1.75), 1.75)
    energy = []
    for f in (H, V, Lf, Rf):
        e = ndimage.convolve(L, f, mode="mirror") ** 2
        energy.append(reduce(expand_pool(e, pk), pk))
    total = energy[0] + energy[1] + energy[2] + energy[3] + 1.0
    hv = (energy[0] - energy[1]) / total
    dd = (energy[3] - energy[2]) / total
    g = gauss1d(round(8 * 3.5), 4 * 3.5)
    mc, ms = pool(hv, g), pool(dd, g)
    c11 = pool(hv * hv, g) - mc * mc + 0.001
    c12 = pool(hv * dd, g) - mc * ms
    c22 = pool(dd * dd, g) - ms * ms + 0.001
    return (c11 * c22 - c12 * c12) ** 0.25


# ---------------------------------------------------------------------------------------------
def feature_congestion(rgb, lab="port", rotation="matlab"):
    L, a, b = rgb_to_lab(rgb, lab)
    Lp, ap, bp = gaussian_pyramid(L), gaussian_pyramid(a), gaussian_pyramid(b)
    col = collapse([color_clutter(Lp[i], ap[i], bp[i]) for i in range(3)])
    con = collapse([contrast_clutter(Lp[i]) for i in range(3)])
    ori = collapse([orientation_clutter(Lp[i], rotation) for i in range(3)])
    cmap = col / 0.2088 + con / 0.0660 + ori / 0.0269
    return {"clutter": float(cmap.mean()), "color": float(col.mean()), "contrast": float(con.mean()),
            "orientation": float(ori.mean())}, cmap


def load_rgb(path):
    with Image.open(path) as im:
        if im.mode not in ("RGB", "RGBA", "L", "LA", "P"):
            raise SystemExit(f"{path}: 8-bit RGB/grey images only (mode {im.mode})")
        return np.asarray(im.convert("RGB"), dtype=np.float64) / 255.0


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("images", nargs="+")
    p.add_argument("--json", action="store_true")
    p.add_argument("--lab", choices=["port", "matlab"], default="port")
    p.add_argument("--rotation", choices=["matlab", "skimage"], default="matlab")
    p.add_argument("--map-npy", help="write each clutter map to PREFIX<stem>.npy")
    args = p.parse_args(argv)
    results = []
    for path in args.images:
        rgb = load_rgb(path)
        r, cmap = feature_congestion(rgb, args.lab, args.rotation)
        if args.map_npy:
            import os
            np.save(args.map_npy + os.path.splitext(os.path.basename(path))[0] + ".npy", cmap)
        entry = {"image": path, "width": rgb.shape[1], "height": rgb.shape[0]}
        entry.update(r)
        results.append(entry)
        if not args.json:
            print(f"{path}  clutter {r['clutter']:.6f}  (colour {r['color']:.5f}, contrast {r['contrast']:.5f}, "
                  f"orientation {r['orientation']:.5f}; {rgb.shape[1]}x{rgb.shape[0]})")
    if args.json:
        print(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
