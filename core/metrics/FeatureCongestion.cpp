// Feature Congestion visual clutter on the host (FeatureCongestion.hpp has the conventions and deviations).
#include "metrics/FeatureCongestion.hpp"

#include "io/Image.hpp"
#include "io/InputFile.hpp"
#include "io/OutputSet.hpp"
#include "io/Srgb.hpp"
#include "task/TaskSystem.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semshade::metrics {
namespace {

/// Runs fn(begin, end) over chunks of rows (or columns) of [0, n): each writes only its own.
template <class F> void parallelFor(int n, F&& fn) {
    task::forChunks(n, 16, fn);
}

/// Odd reflection (reflect-101) of an index into [0, n).
inline int reflect(int i, int n) {
    if (n == 1) return 0;
    const int period = 2 * (n - 1);
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - i;
}

Plane map2(const Plane& a, const Plane& b, double (*f)(double, double)) {
    Plane out(a.width, a.height);
    for (size_t i = 0; i < a.data.size(); ++i)
        out.data[i] = f(a.data[i], b.data[i]);
    return out;
}

Plane poolOverlap(const Plane& in, const std::vector<double>& k) {
    return fc::overlapCols(fc::overlapRows(in, k), k);
}

/// Takes every other column / row starting at 0.
Plane subsample(const Plane& in, bool xs, bool ys) {
    const int w = xs ? (in.width + 1) / 2 : in.width, h = ys ? (in.height + 1) / 2 : in.height;
    Plane out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            out.at(x, y) = in.at(xs ? 2 * x : x, ys ? 2 * y : y);
    return out;
}

/// RRoverlapconvexpand: zero insertion to double size, overlap filtering with 2·k per axis.
Plane overlapExpand(const Plane& in, const std::vector<double>& k) {
    std::vector<double> k2(k);
    for (double& v : k2)
        v *= 2.0;
    Plane wide(2 * in.width, in.height);
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x)
            wide.at(2 * x, y) = in.at(x, y);
    wide = fc::overlapRows(wide, k2);
    Plane tall(wide.width, 2 * in.height);
    for (int y = 0; y < in.height; ++y)
        std::copy_n(&wide.data[size_t(y) * wide.width], wide.width, &tall.data[size_t(2 * y) * tall.width]);
    return fc::overlapCols(tall, k2);
}

/// reduce(): reflected filtering along x, keep even columns, along y, keep even rows.
Plane reduceWith(const Plane& in, const std::vector<double>& k) {
    Plane t = subsample(fc::filterRows(in, k), true, false);
    return subsample(fc::filterCols(t, k), false, true);
}

/// pyrtools upConv with the 5-tap [0.05 0.25 0.4 0.25 0.05] per axis, step 2, start 0 and
/// 'reflect1' edges. upConv folds the filter at the borders of the *upsampled* grid: the result
/// is the zero-inserted grid (coarse sample s at fine 2s, length 2n) reflected about its own
/// first and last samples, then filtered. At the far end the mirror is fine 2n−1, an empty
/// position, so the virtual sample beyond the edge repeats the last coarse one. 1-D along x
/// then y.
Plane upsample(const Plane& in) {
    static const double f[5] = {0.05, 0.25, 0.4, 0.25, 0.05};
    const auto up1 = [&](const double* src, int n, int stride, double* dst, int dstStride) {
        for (int o = 0; o < 2 * n; ++o) {
            double acc = 0.0;
            for (int j = 0; j < 5; ++j) {
                const int pos = reflect(o + 2 - j, 2 * n); // fine-grid position of the tap
                if (pos % 2 != 0) continue;
                acc += f[j] * src[size_t(pos / 2) * stride];
            }
            dst[size_t(o) * dstStride] = acc;
        }
    };
    Plane wide(2 * in.width, in.height);
    parallelFor(in.height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            up1(&in.data[size_t(y) * in.width], in.width, 1, &wide.data[size_t(y) * wide.width], 1);
    });
    Plane out(wide.width, 2 * in.height);
    parallelFor(wide.width, [&](int x0, int x1) {
        for (int x = x0; x < x1; ++x)
            up1(&wide.data[x], wide.height, wide.width, &out.data[x], out.width);
    });
    return out;
}

/// Collapse: per-pixel maximum over levels upsampled to level 0.
Plane collapse(const std::vector<Plane>& levels) {
    Plane map = levels[0];
    for (size_t s = 1; s < levels.size(); ++s) {
        Plane here = levels[s];
        for (size_t k = s; k > 0; --k)
            here = upsample(here);
        const int w = std::min(map.width, here.width), h = std::min(map.height, here.height);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                map.at(x, y) = std::max(map.at(x, y), here.at(x, y));
    }
    return map;
}

Plane colorClutter(const Plane& L, const Plane& A, const Plane& B) {
    const std::vector<double> g = fc::gaussKernel(6, 3.0);
    const auto mul = [](double a, double b) { return a * b; };
    const Plane mL = poolOverlap(L, g), mA = poolOverlap(A, g), mB = poolOverlap(B, g);
    const Plane LL = poolOverlap(map2(L, L, mul), g), LA = poolOverlap(map2(L, A, mul), g),
                LB = poolOverlap(map2(L, B, mul), g), AA = poolOverlap(map2(A, A, mul), g),
                AB = poolOverlap(map2(A, B, mul), g), BB = poolOverlap(map2(B, B, mul), g);
    const double dL = 0.0007 * 0.0007, dA = 0.1 * 0.1, dB = 0.05 * 0.05;
    Plane out(L.width, L.height);
    for (size_t i = 0; i < out.data.size(); ++i) {
        const double c00 = LL.data[i] - mL.data[i] * mL.data[i] + dL;
        const double c01 = LA.data[i] - mL.data[i] * mA.data[i];
        const double c02 = LB.data[i] - mL.data[i] * mB.data[i];
        const double c11 = AA.data[i] - mA.data[i] * mA.data[i] + dA;
        const double c12 = AB.data[i] - mA.data[i] * mB.data[i];
        const double c22 = BB.data[i] - mB.data[i] * mB.data[i] + dB;
        const double det =
            c00 * (c11 * c22 - c12 * c12) - c01 * (c01 * c22 - c12 * c02) + c02 * (c01 * c12 - c11 * c02);
        out.data[i] = std::cbrt(std::sqrt(std::max(det, 0.0)));
    }
    return out;
}

Plane contrastClutter(const Plane& L) {
    const std::vector<double> gi = fc::gaussKernel(3, 0.71), go = fc::gaussKernel(3, 1.14);
    const Plane inner = fc::filterCols(fc::filterRows(L, gi), gi);
    const Plane outer = fc::filterCols(fc::filterRows(L, go), go);
    Plane c(L.width, L.height), c2(L.width, L.height);
    for (size_t i = 0; i < c.data.size(); ++i) {
        c.data[i] = std::fabs(inner.data[i] - outer.data[i]);
        c2.data[i] = c.data[i] * c.data[i];
    }
    const std::vector<double> g = fc::gaussKernel(6, 3.0);
    const Plane m = poolOverlap(c, g), m2 = poolOverlap(c2, g);
    Plane out(L.width, L.height);
    for (size_t i = 0; i < out.data.size(); ++i)
        out.data[i] = std::sqrt(std::fabs(m2.data[i] - m.data[i] * m.data[i]));
    return out;
}

struct Doog {
    std::vector<double> gx, hy; // H = hy (along y) ⊗ gx (along x); V = transpose
    std::vector<double> R, L;   // rotated, size × size
    int size = 0;
};

const Doog& doogFilters() {
    static const Doog d = [] {
        Doog f;
        const double sigma = 16.0 / 14.0 * 1.75;
        const int half = int(std::lround(3 * sigma));
        f.gx = fc::gaussKernel(half, sigma);
        const auto ga = fc::gaussKernel(half, sigma, sigma), gb = fc::gaussKernel(half, sigma),
                   gc = fc::gaussKernel(half, sigma, -sigma);
        f.hy.resize(ga.size());
        for (size_t i = 0; i < ga.size(); ++i)
            f.hy[i] = -ga[i] + 2 * gb[i] - gc[i];
        f.R = fc::rotatedDoog(sigma, 45.0, f.size);
        f.L = fc::rotatedDoog(sigma, -45.0, f.size);
        return f;
    }();
    return d;
}

Plane orientationClutter(const Plane& Lum) {
    const Doog& d = doogFilters();
    std::vector<Plane> e(4);
    e[0] = fc::filterCols(fc::filterRows(Lum, d.gx), d.hy); // H
    e[1] = fc::filterCols(fc::filterRows(Lum, d.hy), d.gx); // V
    e[2] = fc::filter2D(Lum, d.L, d.size, d.size);
    e[3] = fc::filter2D(Lum, d.R, d.size, d.size);
    const std::vector<double> pk = fc::gaussKernel(int(std::lround(2 * 1.75)), 1.75);
    for (Plane& p : e) {
        for (double& v : p.data)
            v = v * v;
        p = reduceWith(overlapExpand(p, pk), pk);
    }
    Plane hv(Lum.width, Lum.height), dd(Lum.width, Lum.height);
    for (size_t i = 0; i < hv.data.size(); ++i) {
        const double total = e[0].data[i] + e[1].data[i] + e[2].data[i] + e[3].data[i] + 1.0;
        hv.data[i] = (e[0].data[i] - e[1].data[i]) / total;
        dd.data[i] = (e[3].data[i] - e[2].data[i]) / total;
    }
    const std::vector<double> g = fc::gaussKernel(28, 14.0);
    const auto mul = [](double a, double b) { return a * b; };
    const Plane mc = poolOverlap(hv, g), ms = poolOverlap(dd, g);
    const Plane cc = poolOverlap(map2(hv, hv, mul), g), cs = poolOverlap(map2(hv, dd, mul), g),
                ss = poolOverlap(map2(dd, dd, mul), g);
    Plane out(Lum.width, Lum.height);
    for (size_t i = 0; i < out.data.size(); ++i) {
        const double c00 = cc.data[i] - mc.data[i] * mc.data[i] + 0.001;
        const double c01 = cs.data[i] - mc.data[i] * ms.data[i];
        const double c11 = ss.data[i] - ms.data[i] * ms.data[i] + 0.001;
        out.data[i] = std::pow(std::max(c00 * c11 - c01 * c01, 0.0), 0.25);
    }
    return out;
}

double mean(const Plane& p) {
    double s = 0.0;
    for (double v : p.data)
        s += v;
    return p.data.empty() ? 0.0 : s / double(p.data.size());
}

/// Keys cubic convolution kernel, a = −0.5.
double keys(double t) {
    t = std::fabs(t);
    if (t <= 1) return 1.5 * t * t * t - 2.5 * t * t + 1;
    if (t < 2) return -0.5 * t * t * t + 2.5 * t * t - 4 * t + 2;
    return 0.0;
}

} // namespace

namespace fc {

void rgbToLab(double r, double g, double b, double& L, double& A, double& B) {
    // The port's '>=' at 0.04045 and io's '<=' differ only at c == 0.04045 exactly, which no
    // code k/255 is, and there by under 1e-9 (the two branches meet).
    r = io::srgbToLinear(r), g = io::srgbToLinear(g), b = io::srgbToLinear(b);
    double X = 0.412453 * r + 0.357580 * g + 0.180423 * b;
    double Y = 0.212671 * r + 0.715160 * g + 0.072169 * b;
    double Z = 0.019334 * r + 0.119193 * g + 0.950227 * b;
    X /= 95.047, Y /= 100.0, Z /= 108.833;
    const auto f = [](double t) { return t >= 0.008856 ? std::cbrt(t) : 7.787 * t + 16.0 / 116.0; };
    X = f(X), Y = f(Y), Z = f(Z);
    L = 116.0 * Y - 16.0;
    A = 500.0 * (X - Y);
    B = 200.0 * (Y - Z);
}

std::vector<double> gaussKernel(int half, double sigma, double centre) {
    std::vector<double> k(size_t(2 * half + 1));
    double s = 0.0;
    for (int t = -half; t <= half; ++t)
        s += k[size_t(t + half)] = std::exp(-(t - centre) * (t - centre) / (2 * sigma * sigma));
    for (double& v : k)
        v /= s;
    return k;
}

Plane filterRows(const Plane& in, const std::vector<double>& k) {
    const int r = int(k.size()) / 2, w = in.width;
    Plane out(in.width, in.height);
    parallelFor(in.height, [&](int y0, int y1) {
        std::vector<double> pad(size_t(w + 2 * r));
        for (int y = y0; y < y1; ++y) {
            const double* src = &in.data[size_t(y) * w];
            for (int x = -r; x < w + r; ++x)
                pad[size_t(x + r)] = src[reflect(x, w)];
            double* dst = &out.data[size_t(y) * w];
            // convolution: out[x] = sum_j k[j] in[x + r - j]
            for (int j = 0; j <= 2 * r; ++j) {
                const double kj = k[size_t(j)];
                const double* p = &pad[size_t(2 * r - j)];
                for (int x = 0; x < w; ++x)
                    dst[x] += kj * p[x];
            }
        }
    });
    return out;
}

Plane filterCols(const Plane& in, const std::vector<double>& k) {
    const int r = int(k.size()) / 2, w = in.width, h = in.height;
    Plane out(w, h);
    parallelFor(h, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            double* dst = &out.data[size_t(y) * w];
            for (int j = 0; j <= 2 * r; ++j) {
                const double kj = k[size_t(j)];
                const double* src = &in.data[size_t(reflect(y + r - j, h)) * w];
                for (int x = 0; x < w; ++x)
                    dst[x] += kj * src[x];
            }
        }
    });
    return out;
}

Plane filter2D(const Plane& in, const std::vector<double>& k, int kw, int kh) {
    const int rx = kw / 2, ry = kh / 2, w = in.width, h = in.height;
    Plane out(w, h);
    parallelFor(h, [&](int y0, int y1) {
        std::vector<double> pad(size_t(w + 2 * rx));
        for (int y = y0; y < y1; ++y) {
            double* dst = &out.data[size_t(y) * w];
            for (int i = 0; i < kh; ++i) {
                const double* src = &in.data[size_t(reflect(y + ry - i, h)) * w];
                for (int x = -rx; x < w + rx; ++x)
                    pad[size_t(x + rx)] = src[reflect(x, w)];
                for (int j = 0; j < kw; ++j) {
                    const double kij = k[size_t(i) * kw + j];
                    const double* p = &pad[size_t(2 * rx - j)];
                    for (int x = 0; x < w; ++x)
                        dst[x] += kij * p[x];
                }
            }
        }
    });
    return out;
}

namespace {
/// ksum / (sum of the kernel taps that fall inside [0, n)) at each output index.
std::vector<double> overlapNorm(const std::vector<double>& k, int n) {
    const int r = int(k.size()) / 2;
    double ksum = 0.0;
    for (double v : k)
        ksum += v;
    std::vector<double> norm(static_cast<size_t>(n));
    for (int x = 0; x < n; ++x) {
        double s = 0.0;
        for (int j = 0; j <= 2 * r; ++j) {
            const int src = x + r - j;
            if (src >= 0 && src < n) s += k[size_t(j)];
        }
        norm[size_t(x)] = ksum / s;
    }
    return norm;
}
} // namespace

Plane overlapRows(const Plane& in, const std::vector<double>& k) {
    const int r = int(k.size()) / 2, w = in.width;
    const std::vector<double> norm = overlapNorm(k, w);
    Plane out(in.width, in.height);
    parallelFor(in.height, [&](int y0, int y1) {
        std::vector<double> pad(size_t(w + 2 * r), 0.0);
        for (int y = y0; y < y1; ++y) {
            std::copy_n(&in.data[size_t(y) * w], w, &pad[size_t(r)]);
            double* dst = &out.data[size_t(y) * w];
            for (int j = 0; j <= 2 * r; ++j) {
                const double kj = k[size_t(j)];
                const double* p = &pad[size_t(2 * r - j)];
                for (int x = 0; x < w; ++x)
                    dst[x] += kj * p[x];
            }
            for (int x = 0; x < w; ++x)
                dst[x] *= norm[size_t(x)];
        }
    });
    return out;
}

Plane overlapCols(const Plane& in, const std::vector<double>& k) {
    const int r = int(k.size()) / 2, w = in.width, h = in.height;
    const std::vector<double> norm = overlapNorm(k, h);
    Plane out(w, h);
    parallelFor(h, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            double* dst = &out.data[size_t(y) * w];
            for (int j = 0; j <= 2 * r; ++j) {
                const int sy = y + r - j;
                if (sy < 0 || sy >= h) continue;
                const double kj = k[size_t(j)];
                const double* src = &in.data[size_t(sy) * w];
                for (int x = 0; x < w; ++x)
                    dst[x] += kj * src[x];
            }
            for (int x = 0; x < w; ++x)
                dst[x] *= norm[size_t(y)];
        }
    });
    return out;
}

Plane pyramidDown(const Plane& in) {
    const double s2 = std::sqrt(2.0);
    const std::vector<double> k = {s2 / 16, 4 * s2 / 16, 6 * s2 / 16, 4 * s2 / 16, s2 / 16};
    return reduceWith(in, k);
}

std::vector<double> rotatedDoog(double sigma, double degrees, int& size) {
    const int half = int(std::lround(3 * sigma));
    size = 2 * half + 1;
    const auto gx = gaussKernel(half, sigma);
    const double rad = degrees * 3.14159265358979323846 / 180.0, c = std::cos(rad), s = std::sin(rad);
    std::vector<double> out(size_t(size) * size, 0.0);
    const double offs[3] = {sigma, 0.0, -sigma}, weights[3] = {-1.0, 2.0, -1.0};
    for (int g = 0; g < 3; ++g) {
        const auto gy = gaussKernel(half, sigma, offs[g]);
        // G(i, j) = gy[i] gx[j] (row i = y); rotate counter-clockwise about the centre pixel.
        std::vector<double> rot(size_t(size) * size, 0.0);
        double sum = 0.0;
        for (int i = 0; i < size; ++i)
            for (int j = 0; j < size; ++j) {
                const double x = j - half, y = -(i - half); // y up
                const double sx = c * x + s * y, sy = -s * x + c * y;
                const double fj = sx + half, fi = -sy + half;
                const int j0 = int(std::floor(fj)), i0 = int(std::floor(fi));
                double v = 0.0;
                for (int ii = i0 - 1; ii <= i0 + 2; ++ii)
                    for (int jj = j0 - 1; jj <= j0 + 2; ++jj) {
                        if (ii < 0 || ii >= size || jj < 0 || jj >= size) continue;
                        v += keys(fi - ii) * keys(fj - jj) * gy[size_t(ii)] * gx[size_t(jj)];
                    }
                rot[size_t(i) * size + j] = v;
                sum += v;
            }
        for (size_t n = 0; n < rot.size(); ++n)
            out[n] += weights[g] * rot[n] / sum;
    }
    return out;
}

} // namespace fc

FeatureCongestion featureCongestion(int width, int height, int channels, const float* pixels) {
    if (width <= 0 || height <= 0 || channels <= 0 || !pixels)
        throw std::invalid_argument("clutter: empty image");
    Plane L(width, height), A(width, height), B(width, height);
    parallelFor(height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < width; ++x) {
                const float* p = pixels + (size_t(y) * width + x) * size_t(channels);
                const auto c = [&](int ch) {
                    return std::clamp(double(p[channels >= 3 ? ch : 0]), 0.0, 1.0);
                };
                fc::rgbToLab(c(0), c(1), c(2), L.at(x, y), A.at(x, y), B.at(x, y));
            }
    });
    constexpr int levels = 3;
    std::vector<Plane> pl{L}, pa{A}, pb{B};
    for (int i = 1; i < levels; ++i) {
        pl.push_back(fc::pyramidDown(pl.back()));
        pa.push_back(fc::pyramidDown(pa.back()));
        pb.push_back(fc::pyramidDown(pb.back()));
    }
    std::vector<Plane> col, con, ori;
    for (int i = 0; i < levels; ++i) {
        col.push_back(colorClutter(pl[size_t(i)], pa[size_t(i)], pb[size_t(i)]));
        con.push_back(contrastClutter(pl[size_t(i)]));
        ori.push_back(orientationClutter(pl[size_t(i)]));
    }
    const Plane mc = collapse(col), mk = collapse(con), mo = collapse(ori);
    FeatureCongestion r;
    r.width = width;
    r.height = height;
    r.colorMean = mean(mc);
    r.contrastMean = mean(mk);
    r.orientationMean = mean(mo);
    r.map.resize(size_t(width) * height);
    double sum = 0.0;
    for (size_t i = 0; i < r.map.size(); ++i) {
        const double v = mc.data[i] / 0.2088 + mk.data[i] / 0.0660 + mo.data[i] / 0.0269;
        r.map[i] = float(v);
        sum += v;
    }
    r.clutter = sum / double(r.map.size());
    return r;
}

void writeClutterMap(const std::filesystem::path& path, const FeatureCongestion& result) {
    io::OutputSet one;
    writeClutterMap(one, path, result);
    one.commit();
}

void writeClutterMap(io::OutputSet& outputs, const std::filesystem::path& path,
                     const FeatureCongestion& result) {
    io::Image img;
    img.width = result.width;
    img.height = result.height;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return char(std::tolower(ch)); });
    if (ext == ".exr") {
        img.channels = {"Y"};
        img.floats = result.map;
    } else {
        float peak = 0.0f;
        for (float v : result.map)
            peak = std::max(peak, v);
        img.channels = {"R", "G", "B"};
        img.floats.resize(result.map.size() * 3);
        for (size_t i = 0; i < result.map.size(); ++i)
            img.floats[3 * i] = img.floats[3 * i + 1] = img.floats[3 * i + 2] =
                peak > 0 ? result.map[i] / peak : 0.0f;
    }
    io::writeImage(outputs, path, img);
}

io::Image readClutterImage(const std::filesystem::path& path, size_t maxPixels) {
    io::Image img =
        io::readImage(path, /*straightColour=*/true, maxPixels); // alpha ignored, as the reference
    const std::string label = "image " + io::quoteForMessage(path.string(), 200);
    if (img.isUint) throw std::invalid_argument(label + ": not a colour image (32-bit integer channels)");
    // std::clamp lets NaN through, and the measure spreads one NaN over the whole map and the
    // score; an infinity is no display-encoded colour either.
    if (const std::string bad = io::firstNonFinite(img); !bad.empty())
        throw std::invalid_argument(label + ": " + bad + " (clutter needs finite colour values)");
    return img;
}

} // namespace semshade::metrics
