// Downsampling of a supersampled frame (--supersample N) to the output size, through
// OpenImageIO's filtered resize, with the sample kinds an image's channels need.
#pragma once

#include "io/Image.hpp"

namespace semshade::io {

/// How the values of an image combine when many pixels become one.
enum class SampleKind {
    Linear,      ///< linear quantities (HDR colour, occlusion, shadow): filtered as they are
    SrgbEncoded, ///< display values in [0, 1]: decoded to linear, filtered, encoded again
    Nearest,     ///< ids, positions, normals, depth: the sample nearest each block's centre
};

/// Total width, in output pixels, of the Blackman–Harris filter of downsample() (the same
/// filter the antialiasing resolve of progressive refinement uses, kernels/resolve.cl).
constexpr float kDownsampleFilterWidth = 3.0f;

/// `src` reduced by `factor` per axis (its width and height must be multiples of it; factor 1
/// returns a copy). Filtered kinds go through OIIO::ImageBufAlgo::resize with
/// "blackman-harris" of kDownsampleFilterWidth; throws std::runtime_error if OIIO fails.
Image downsample(const Image& src, int factor, SampleKind kind);

/// `src` resized to width × height by taking, for each output pixel, the input pixel under its
/// centre (no filtering, so ids stay ids). For a whole factor this is the sample at each block's
/// centre, which downsample() uses for SampleKind::Nearest; the studio shrinks buffers with it.
Image resizeNearest(const Image& src, int width, int height);

} // namespace semshade::io
