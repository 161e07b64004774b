// Colour spaces for the colour schemes, in double: packed sRGB codes <-> linear sRGB <-> Oklab
// (Björn Ottosson, "A perceptual color space for image processing", 2020) <-> its polar form
// LCh. Oklab is where the multiscale scheme steps lightness and chroma (equal steps look
// equal) and blends between levels; hue is the angle of (a, b), so scaling a colour's linear
// RGB by k scales its Oklab (L, a, b) by cbrt(k) and keeps the hue exactly.
#pragma once

#include "io/Srgb.hpp"
#include "scene/Scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace semshade::color {

using Linear = std::array<double, 3>; ///< linear sRGB, [0, 1] inside the gamut

struct Oklab {
    double L = 0, a = 0, b = 0;
};
struct Oklch {
    double L = 0, C = 0, h = 0; ///< h in degrees, [0, 360)
};

inline constexpr double kPi = 3.14159265358979323846;

inline Oklab toOklab(const Linear& c) {
    // Linear sRGB -> cone-like LMS, cube root, then the opponent axes (Ottosson's M1, M2).
    const double l = 0.4122214708 * c[0] + 0.5363325363 * c[1] + 0.0514459929 * c[2];
    const double m = 0.2119034982 * c[0] + 0.6806995451 * c[1] + 0.1073969566 * c[2];
    const double s = 0.0883024619 * c[0] + 0.2817188376 * c[1] + 0.6299787005 * c[2];
    const double l3 = std::cbrt(l), m3 = std::cbrt(m), s3 = std::cbrt(s);
    return {0.2104542553 * l3 + 0.7936177850 * m3 - 0.0040720468 * s3,
            1.9779984951 * l3 - 2.4285922050 * m3 + 0.4505937099 * s3,
            0.0259040371 * l3 + 0.7827717662 * m3 - 0.8086757660 * s3};
}

inline Linear toLinear(const Oklab& c) {
    const double l3 = c.L + 0.3963377774 * c.a + 0.2158037573 * c.b;
    const double m3 = c.L - 0.1055613458 * c.a - 0.0638541728 * c.b;
    const double s3 = c.L - 0.0894841775 * c.a - 1.2914855480 * c.b;
    const double l = l3 * l3 * l3, m = m3 * m3 * m3, s = s3 * s3 * s3;
    return {4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
            -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
            -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s};
}

inline Oklch toOklch(const Oklab& c) {
    double h = std::atan2(c.b, c.a) * 180.0 / kPi;
    if (h < 0.0) h += 360.0;
    return {c.L, std::hypot(c.a, c.b), h};
}

inline Oklab toOklab(const Oklch& c) {
    const double r = c.h * kPi / 180.0;
    return {c.L, c.C * std::cos(r), c.C * std::sin(r)};
}

inline Oklab mix(const Oklab& x, const Oklab& y, double t) {
    return {x.L + t * (y.L - x.L), x.a + t * (y.a - x.a), x.b + t * (y.b - x.b)};
}

inline bool inGamut(const Linear& c, double eps = 1e-9) {
    return std::all_of(c.begin(), c.end(), [&](double v) { return v >= -eps && v <= 1.0 + eps; });
}

/// The most chroma at c's lightness and hue that stays inside the sRGB gamut, at most c.C
/// (bisection: hue and lightness are kept exactly, so a gamut-mapped child keeps its hue).
inline Oklch clampChroma(Oklch c) {
    c.L = std::clamp(c.L, 0.0, 1.0);
    if (inGamut(toLinear(toOklab(c)))) return c;
    double lo = 0.0, hi = c.C;
    for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        Oklch t = c;
        t.C = mid;
        (inGamut(toLinear(toOklab(t))) ? lo : hi) = mid;
    }
    c.C = lo;
    return c;
}

inline Linear unpackLinear(PackedColor p) {
    return {io::srgbToLinear(double(p & 0xffu) / 255.0), io::srgbToLinear(double(p >> 8 & 0xffu) / 255.0),
            io::srgbToLinear(double(p >> 16 & 0xffu) / 255.0)};
}

/// Nearest sRGB codes of a linear colour (clamped to the gamut), alpha 255.
inline PackedColor packLinear(const Linear& c) {
    const auto code = [](double v) { return uint8_t(std::lround(io::linearToSrgb(v) * 255.0)); };
    return packColor(code(c[0]), code(c[1]), code(c[2]));
}

inline PackedColor packOklab(const Oklab& c) {
    return packLinear(toLinear(c));
}

/// sRGB codes 0xRRGGBB as written in palettes ("#e69f00" is 0xe69f00), alpha 255.
constexpr PackedColor fromHex(uint32_t rgb) {
    return packColor(uint8_t(rgb >> 16), uint8_t(rgb >> 8), uint8_t(rgb));
}

} // namespace semshade::color
