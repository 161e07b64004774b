// The sRGB transfer functions (IEC 61966-2-1), once for every caller: host colour parsing, the
// kernels' decode/encode tables, LOD colour averaging, AOV read-back and display.
//
// Templates so that float callers compute in float and double callers in double, each with the
// same formula; the constants convert to T exactly as the float literals the float code used
// to spell would (checked below), so float results are unchanged bit for bit.
#pragma once

#include <algorithm>
#include <cmath>

namespace semshade::io {

static_assert(float(0.04045) == 0.04045f && float(12.92) == 12.92f && float(0.055) == 0.055f &&
                  float(1.055) == 1.055f && float(2.4) == 2.4f && float(0.0031308) == 0.0031308f,
              "sRGB constants must round to float as their float literals do");

/// Linear value of an encoded sRGB value c in [0, 1].
template <class T> T srgbToLinear(T c) {
    return c <= T(0.04045) ? c / T(12.92) : std::pow((c + T(0.055)) / T(1.055), T(2.4));
}

/// Encoded sRGB value of a linear value, clamped to [0, 1] first.
template <class T> T linearToSrgb(T c) {
    c = std::clamp(c, T(0), T(1));
    return c <= T(0.0031308) ? T(12.92) * c : T(1.055) * std::pow(c, T(1) / T(2.4)) - T(0.055);
}

} // namespace semshade::io
