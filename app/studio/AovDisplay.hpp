// How the buffer inspector shows a buffer: any AOV image (floats or uint ids) to 8-bit RGBA
// for a GL texture, and the raw values under a pixel for the probe. Display mapping only:
// ids and regions through a hash palette, depth and positions normalised over the foreground,
// normals as colour, linear buffers sRGB-encoded. No shading happens here.
#pragma once

#include "io/Image.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace semshade::studio {

struct DisplayImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba; ///< row-major, top row first
};

/// Display colours of buffer `name` (a Renderer::aovNames() entry) read into `image`.
DisplayImage toDisplay(const std::string& name, const io::Image& image);

/// `image` shrunk to `width` pixels wide (aspect kept; nearest sample, so ids stay ids), for
/// the inspector's thumbnails. Narrower images are returned as they are.
io::Image shrinkNearest(const io::Image& image, int width);

/// Stable pseudo-random colour of an id (never black).
uint32_t hashColor(uint32_t id);

/// "instance 12, atom 3" / "R 0.125 G ... " for pixel (x, y); "" outside the image.
std::string probeText(const io::Image& image, int x, int y);

} // namespace semshade::studio
