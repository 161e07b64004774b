// Feature Congestion visual clutter (Rosenholtz, Li & Nakano, "Measuring visual clutter",
// Journal of Vision 7(2):17, 2007), following the conventions of the authors' MATLAB code and
// its Python port `visual-clutter`:
//   - RGB→Lab: sRGB linearisation of RGB in [0,1], sRGB→XYZ (D65), X,Y,Z divided by 95.047,
//     100, 108.833 although XYZ is in [0,1] (L spans ~0–9), then f(t) with the 0.008856 / 7.787
//     branch.
//   - 3-level Gaussian pyramid: 5-tap binomial [1 4 6 4 1]/16·√2 per axis (so each level is
//     scaled by 2, as matlabPyrTools' buildGpyr), odd-reflected borders, subsample at 0,2,4…
//   - Gaussian pooling "with overlap" (RRoverlapconv: zero padding, divided by the kernel's
//     overlap with the image); other filters odd-reflect the image (filt2).
//   - colour: local covariance of (L,a,b), Gaussian σ=3 (half-support 6) + (0.0007², 0.1², 0.05²)
//     on the diagonal, clutter = (√det)^(1/3);
//   - contrast: |DoG| on L (σ 0.71 / 1.14, half-support 3, reflected), local standard deviation
//     pooled with σ=3;
//   - orientation: DOOG filters (σ = 16/14·1.75, half-support 6) at 0°, 90°, ±45° (the diagonal
//     ones rotate the three Gaussians by bicubic interpolation, as imrotate 'bicubic' 'crop'),
//     squared, pooled with σ=1.75 (expand then reduce), opponent energies (H−V, R−L) divided by
//     the sum of the four + 1, their 2×2 covariance pooled with σ=14 (half-support 28) + 0.001,
//     clutter = det^(1/4);
//   - collapse over scales by the per-pixel maximum after upsampling coarser levels (pyrtools'
//     upConv: zero insertion, [0.05 0.25 0.4 0.25 0.05] per axis, the upsampled grid reflected
//     about its own first and last samples — 'reflect1'). As in the reference,
//     that filter sums to 1 over the zero-inserted grid, so a coarser level enters the maximum
//     at a quarter of its value per octave;
//   - map = colour/0.2088 + contrast/0.0660 + orientation/0.0269; scalar = mean (Minkowski p=1).
// A uniform image gives 1.248283 (the regularisers alone).
//
// Checked against an independent numpy/scipy reference written from the MATLAB code and the
// Python port (tests/reference/feature_congestion.py; ctest clutter_reference): scalar, component
// means and every map pixel agree to < 1e-5 relative on renders, photographs and RGBA images.
//
// Deliberate deviations / known differences from the reference:
//   - Input: float RGB in [0,1] (8-bit files read as k/255, identical to RGB/255); values are
//     clamped to [0,1]; a single-channel image is used as grey RGB (the reference computes only
//     contrast clutter for grey input); alpha is ignored and colour read as stored, not
//     premultiplied (as the port's cv2.imread).
//   - Lab uses the Python port's constants (6-digit sRGB matrix, Zn = 108.833, '>=' thresholds;
//     the sRGB decode is io/Srgb.hpp's, whose '<=' no k/255 input tells apart).
//     The MATLAB file's RGB2Lab has a 4-digit matrix, Zn = 108.883 and '>': −0.002% on the
//     scalar of the README render and of a photograph.
//   - Diagonal DOOG kernels use Keys cubic convolution (a = −0.5, zero outside), MATLAB's
//     imrotate 'bicubic' 'crop'. The port's skimage wrapper fills outside with the kernel's
//     minimum and clips to the kernel's range: +0.015–0.025% on the scalar (reference option
//     --rotation skimage).
//   - Everything is computed in double precision (MATLAB's default; the Python port rounds Lab
//     to float32).
#pragma once

#include "io/Image.hpp"

#include <filesystem>
#include <vector>

namespace semshade::io {
class OutputSet;
}

namespace semshade::metrics {

/// A single-channel image in double precision, row-major.
struct Plane {
    int width = 0, height = 0;
    std::vector<double> data;
    Plane() = default;
    Plane(int w, int h, double fill = 0.0) : width(w), height(h), data(size_t(w) * size_t(h), fill) {}
    double& at(int x, int y) { return data[size_t(y) * size_t(width) + size_t(x)]; }
    double at(int x, int y) const { return data[size_t(y) * size_t(width) + size_t(x)]; }
};

struct FeatureCongestion {
    int width = 0, height = 0;
    double clutter = 0.0;                                        ///< Minkowski mean (p = 1) of the map
    double colorMean = 0, contrastMean = 0, orientationMean = 0; ///< means of the collapsed maps
    std::vector<float> map;                                      ///< width × height combined clutter map
};

/// Feature Congestion of an interleaved float image (`channels` per pixel, RGB in [0,1]).
FeatureCongestion featureCongestion(int width, int height, int channels, const float* pixels);

/// Writes the clutter map atomically (temporary file + rename, via io::writeImage): EXR keeps
/// the values (channel "Y"); PNG shows map / max(map) as grey, like the reference's display.
void writeClutterMap(const std::filesystem::path& path, const FeatureCongestion& result);
/// The same, staged in `outputs` (written when the set commits; io/OutputSet.hpp).
void writeClutterMap(io::OutputSet& outputs, const std::filesystem::path& path,
                     const FeatureCongestion& result);

/// An image file as `semshade clutter` measures it: io::readImage's checks and limits, colour as
/// stored (alpha ignored), and every sample finite. Throws std::invalid_argument("image <path>:
/// ...") naming the first NaN/infinite pixel, a uint32 (id) image, or what readImage refused.
io::Image readClutterImage(const std::filesystem::path& path, size_t maxPixels = io::kMaxImagePixels);

namespace fc {

/// The reference's RGB→Lab (see the header comment); r, g, b in [0,1].
void rgbToLab(double r, double g, double b, double& L, double& A, double& B);
/// RRgaussfilter1D: exp(−(t−centre)²/2σ²) for t in [−half, half], normalised to sum 1.
std::vector<double> gaussKernel(int half, double sigma, double centre = 0.0);
/// Odd-reflected (reflect-101) convolution along x / y with an odd-length kernel (filt2).
Plane filterRows(const Plane& in, const std::vector<double>& k);
Plane filterCols(const Plane& in, const std::vector<double>& k);
/// Odd-reflected 2-D convolution with a kw × kh kernel (row-major, odd sizes).
Plane filter2D(const Plane& in, const std::vector<double>& k, int kw, int kh);
/// RRoverlapconv along x / y: zero padding, rescaled by the kernel's overlap with the image.
Plane overlapRows(const Plane& in, const std::vector<double>& k);
Plane overlapCols(const Plane& in, const std::vector<double>& k);
/// One Gaussian-pyramid reduction (binomial 5 · √2 per axis, reflected, step 2).
Plane pyramidDown(const Plane& in);
/// The diagonal DOOG kernel (13 × 13 for the default σ): rotate by `degrees`.
std::vector<double> rotatedDoog(double sigma, double degrees, int& size);

} // namespace fc
} // namespace semshade::metrics
