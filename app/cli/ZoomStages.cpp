// The four shipped zoom stages (ZoomStages.hpp): each hiv-zoom-N preset and its stageN bookmark.
#include "ZoomStages.hpp"

#include "preset/Preset.hpp"
#include "preset/PresetLibrary.hpp"

#include <stdexcept>

namespace semshade::cli {

ZoomStage loadZoomStage(int number) {
    if (number < 1 || number > 4)
        throw std::invalid_argument("zoom stage " + std::to_string(number) + ": 1..4");
    ZoomStage z;
    z.name = "stage" + std::to_string(number);
    z.preset = "hiv-zoom-" + std::to_string(number);
    z.settings = loadPreset(shippedPresetPath(z.preset));
    for (const auto& b : z.settings.bookmarks)
        if (b.name == z.name) {
            z.camera.distance = b.distance;
            z.camera.viewDir = glm::dvec3(b.viewDir[0], b.viewDir[1], b.viewDir[2]);
            z.camera.up = glm::dvec3(b.up[0], b.up[1], b.up[2]);
            return z;
        }
    throw std::invalid_argument("preset " + z.preset + " has no bookmark " + z.name);
}

} // namespace semshade::cli
