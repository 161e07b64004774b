// The one list of buffers a user can ask for (AOVs): each names the frame-graph resource it
// reads (render/FrameNodes.hpp), which planes, the channel names written to EXR, and how a
// packed value is decoded. The CLI's --aov help, the studio's buffer menu, the renderer's
// requests to the graph and the read-back all come from this table.
#pragma once

#include "graph/FrameGraph.hpp"
#include "io/Image.hpp"

#include <string>
#include <vector>

namespace semshade {

struct AovSpec {
    enum class Decode {
        None,         ///< the resource's floats or uints as they are
        SrgbToLinear, ///< packed 8-bit sRGB RGBA → linear RGB floats (albedo)
        SrgbCodes,    ///< packed 8-bit sRGB RGBA → the encoded values in [0, 1] (display image)
    };
    const char* name;
    const char* resource;
    const char* secondResource; ///< a second uint resource appended as more channels (id), or null
    int firstPlane, planes;
    std::vector<std::string> channels;
    Decode decode = Decode::None;
};

/// position normal depth id albedo region region-next occlusion visibility bounce shadow
/// occlusion-blurred bounce-blurred shadow-blurred composite final, in this order.
const std::vector<AovSpec>& aovTable();
const AovSpec* findAov(const std::string& name);
/// The AOV names in table order.
const std::vector<std::string>& aovNameList();

/// Reads an AOV of the graph's last frame, unpadded; throws std::logic_error if the frame did
/// not produce its resource (it was not requested).
io::Image readAov(cl::Context& ctx, const FrameGraph& graph, const AovSpec& aov);

} // namespace semshade
